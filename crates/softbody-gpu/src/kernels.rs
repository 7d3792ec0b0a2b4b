//! [`Kernels`]: the compiled compute pipelines of `shaders/step.wgsl` and `shaders/physical.wgsl`
//! and their bind group layouts, made once per device ([`crate::Gpu`] keeps them) and shared by
//! every [`crate::GpuWorld`] uploaded to it: a world is uploaded without compiling anything.

/// The compute passes of a step, in order, and the seed pass.
#[derive(Debug)]
pub(crate) struct Pipelines {
    pub release: wgpu::ComputePipeline,
    pub continuous: wgpu::ComputePipeline,
    pub quadratic: wgpu::ComputePipeline,
    pub bodies: wgpu::ComputePipeline,
    pub zero: wgpu::ComputePipeline,
    pub seed: wgpu::ComputePipeline,
    /// The physical world's: the substep count, then a substep's stages in order.
    pub plan: wgpu::ComputePipeline,
    pub physical: [wgpu::ComputePipeline; 7],
    /// Lattice regions': the moments into the grid, the box sum along x, y, z, the regions' fits.
    pub region_moments: wgpu::ComputePipeline,
    pub region_boxes: [wgpu::ComputePipeline; 3],
    pub region_fit: wgpu::ComputePipeline,
}

/// The pipelines and the layouts of their bind groups: group 0 the world's buffers, group 1 the
/// substep slot's uniform (at a dynamic offset).
#[derive(Debug)]
pub(crate) struct Kernels {
    pub layout: wgpu::BindGroupLayout,
    pub slot_layout: wgpu::BindGroupLayout,
    pub pipelines: Pipelines,
}

impl Kernels {
    /// Compiles every entry point for `device`.
    pub(crate) fn new(device: &wgpu::Device) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("step"),
            source: wgpu::ShaderSource::Wgsl(crate::shader_source().into()),
        });
        // One layout for every entry point, so that one bind group serves them all.
        let entry = |binding: u32, ty: wgpu::BufferBindingType| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let rw = wgpu::BufferBindingType::Storage { read_only: false };
        let ro = wgpu::BufferBindingType::Storage { read_only: true };
        let kinds = [
            wgpu::BufferBindingType::Uniform,
            rw,
            rw,
            rw,
            ro,
            ro,
            rw,
            rw,
            ro,
            rw,
            rw,
            rw,
            rw,
            ro,
            // The physical world: its constants, obstacles, bodies, substep starts, contact
            // patches, plan and tables.
            ro,
            ro,
            rw,
            rw,
            rw,
            rw,
            ro,
            rw,
            ro,
            // Lattice regions: particles, cells, rotations, the two grids.
            ro,
            ro,
            rw,
            rw,
            rw,
        ];
        let entries: Vec<wgpu::BindGroupLayoutEntry> = kinds
            .iter()
            .enumerate()
            .map(|(i, &k)| entry(i as u32, k))
            .collect();
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("step"),
            entries: &entries,
        });
        let slot_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("substep slot"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::COMPUTE,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: true,
                    min_binding_size: wgpu::BufferSize::new(16),
                },
                count: None,
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("step"),
            bind_group_layouts: &[Some(&layout), Some(&slot_layout)],
            immediate_size: 0,
        });
        let pipeline = |entry: &str| {
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(entry),
                layout: Some(&pipeline_layout),
                module: &module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                cache: None,
            })
        };
        let pipelines = Pipelines {
            release: pipeline("release_step"),
            continuous: pipeline("continuous_step"),
            quadratic: pipeline("quadratic_step"),
            bodies: pipeline("bodies_step"),
            zero: pipeline("zero"),
            seed: pipeline("seed"),
            plan: pipeline("plan_step"),
            physical: [
                "physical_predict",
                "physical_fit",
                "physical_goals",
                "physical_turn",
                "physical_pull",
                "physical_respond",
                "physical_finish",
            ]
            .map(pipeline),
            region_moments: pipeline("region_moments"),
            region_boxes: [0.0, 1.0, 2.0].map(|axis| {
                device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some("region_box"),
                    layout: Some(&pipeline_layout),
                    module: &module,
                    entry_point: Some("region_box"),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &[("AXIS", axis)],
                        ..Default::default()
                    },
                    cache: None,
                })
            }),
            region_fit: pipeline("region_fit"),
        };
        Self {
            layout,
            slot_layout,
            pipelines,
        }
    }
}
