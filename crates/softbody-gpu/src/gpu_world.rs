//! [`GpuWorld`]: a world's bodies on the GPU, stepped in the release and continuous modes
//! (`shaders/step.wgsl`).

use std::marker::PhantomData;

use bytemuck::Pod;
use softbody::{BodyState, Dim, Mode, Pose, RotationEstimator, World};
use wgpu::util::DeviceExt;

use crate::layout::{
    DEFORMING, GROUP, Globals, MOVING, MotionState, NONE, PARTIAL, Status, StepConstants,
    constants_of, motion_of, motion_of_pose, pose_of, quad_of, status_of,
};
use crate::physical::{
    PATCH, PhysState, PlanState, fastest_of, is_physical, obstacle_constants, parts, phys_of,
    physical_refusal, region_data, slots_of, start_pose, surfaces, tables_of, world_constants,
};
use crate::{Gpu, GpuError};

/// Threads of a body workgroup of the `seed` pass.
const SEED_GROUP: u32 = 64;
/// The widest dispatch, workgroups.
const MAX_GROUPS: u32 = 65_535;
/// Steps recorded into one submission.
const STEPS_PER_SUBMIT: u64 = 256;
/// Steps of a physical world recorded into one submission, after which its substep plan is read
/// back.
const PHYSICAL_STEPS_PER_SUBMIT: u64 = 16;
/// Bytes between two substep slots' uniforms (at least the device's offset alignment).
const SLOT_STRIDE: u64 = 256;

/// Which of a substep's stages (`Pipelines::physical`) run a thread per particle; the others run
/// a workgroup per body.
const PHYSICAL_PER_PARTICLE: [bool; 7] = [true, false, true, false, true, false, true];
/// Byte offset of `Plan::halt`, from which the host clears the plan before a submission.
const PLAN_CLEARED: u64 = 12;

/// One body as read back from the GPU.
#[derive(Clone, Debug, PartialEq)]
pub struct GpuBody<D: Dim> {
    /// Particle positions.
    pub positions: Vec<D::Vector>,
    /// Particle velocities.
    pub velocities: Vec<D::Vector>,
    /// Goal positions: the last step's in the continuous mode, the release's in the release mode.
    pub goals: Vec<D::Vector>,
    /// In the continuous mode, the pose fitted to `positions`: what the next step's goals come
    /// from ([`softbody::Body::adopt_pose`] takes it). `None` in the release mode.
    pub pose: Option<Pose<D>>,
    /// Its state, with the step it came to rest at counted as the CPU counts
    /// ([`softbody::Body::steps`]).
    pub state: BodyState,
    /// Its calm steps ([`softbody::Body::calm_steps`]): counted on the GPU in a physical world,
    /// else as uploaded. [`softbody::Body::adopt_calm_steps`] takes it.
    pub calm_steps: u32,
    /// A plastic body's plastic state ([`softbody::Body::plastic_deformation`]); `None` for an
    /// elastic one. [`softbody::Body::adopt_plastic_deformation`] takes it.
    pub plastic: Option<D::DMatrix>,
}

/// The bodies of a [`World`] on the GPU: uploaded once, stepped there, read back when asked.
#[derive(Debug)]
pub struct GpuWorld<D: Dim> {
    device: wgpu::Device,
    queue: wgpu::Queue,
    kernels: std::sync::Arc<crate::kernels::Kernels>,
    bind_group: wgpu::BindGroup,
    /// Group 1: the substep slot's uniform, at a dynamic offset.
    slot_group: wgpu::BindGroup,
    phys: wgpu::Buffer,
    plan: wgpu::Buffer,
    x: wgpu::Buffer,
    v: wgpu::Buffer,
    goals: wgpu::Buffer,
    status: wgpu::Buffer,
    motion: wgpu::Buffer,
    resting: wgpu::Buffer,
    /// Which bodies are in the continuous mode.
    continuous: Vec<bool>,
    /// Each body's first particle slot and particle count.
    ranges: Vec<(usize, usize)>,
    /// Each body's steps and state at upload.
    steps_at_upload: Vec<u64>,
    states_at_upload: Vec<BodyState>,
    particles: usize,
    bodies: u32,
    /// Whether some body is in the release mode.
    any_release: bool,
    /// Whether some continuous body takes the continuous mode's step (not the physical one).
    any_plain: bool,
    /// Whether some physical body has lattice regions, and the dispatch grid of the region cells.
    any_regions: bool,
    cell_grid: (u32, u32),
    /// Whether some continuous body has quadratic goals.
    any_quadratic: bool,
    /// Whether the world takes the physical step; its substeps setting, the most substeps a step
    /// may take, and the substep slots each step of the next submission records.
    physical: bool,
    base_substeps: u32,
    slots: u32,
    recorded: u32,
    /// Why stepping stopped, when the device failed between submissions of a physical world.
    lost: Option<String>,
    /// Substeps the last step took (read back with the plan in a physical world).
    last_substeps: u32,
    /// Each body's calm steps at upload.
    calm_at_upload: Vec<u32>,
    /// Which bodies take the physical step, and which of those are plastic.
    physical_bodies: Vec<bool>,
    plastic_bodies: Vec<bool>,
    /// Each body's quadratic basis length (0: rigid or linear goals).
    terms: Vec<usize>,
    /// The particle dispatch grid, workgroups.
    grid: (u32, u32),
    steps: u64,
    /// Whether the device writes timestamps, and nanoseconds per tick.
    timestamps: bool,
    period: f64,
    dim: PhantomData<D>,
}

/// Why `world` cannot run on the GPU yet, if it cannot.
fn refusal<D: Dim>(world: &World<D>) -> Option<GpuError> {
    let unsupported = |what: String| GpuError::Unsupported {
        what,
        instead: "use the CPU backend".to_string(),
    };
    if let Some(what) = physical_refusal(world) {
        return Some(unsupported(what));
    }
    if world.bodies().len() > MAX_GROUPS as usize {
        return Some(unsupported(format!(
            "{} bodies in one world (at most {MAX_GROUPS})",
            world.bodies().len()
        )));
    }
    for (i, b) in world.bodies().iter().enumerate() {
        if b.pinned().is_some() {
            return Some(unsupported(format!("body {i}'s pinned particle")));
        }
        if b.fracture().is_some() {
            return Some(unsupported(format!("body {i}'s fracture")));
        }
        if b.mode() != Mode::Continuous {
            continue;
        }
        if b.rotation_estimator() != RotationEstimator::Optimal {
            return Some(unsupported(format!(
                "body {i}'s average-angle rotation estimator in the continuous mode"
            )));
        }
        if b.rest().masses().is_some() {
            return Some(unsupported(format!(
                "body {i}'s particle masses (not all equal) in the continuous mode"
            )));
        }
    }
    None
}

impl<D: Dim> GpuWorld<D> {
    /// Uploads `world`'s bodies to `gpu`, with the constants of the world's step.
    ///
    /// # Errors
    /// [`GpuError::Unsupported`] for a world that needs what the GPU does not run yet (naming it),
    /// [`GpuError::TooLarge`] for one past the device's buffers; `world` is not changed.
    pub fn upload(gpu: &Gpu, world: &World<D>) -> Result<Self, GpuError> {
        if let Some(e) = refusal(world) {
            return Err(e);
        }
        let h = world.dt() as f32;
        let bodies = world.bodies();
        // Every body starts at a multiple of GROUP slots.
        let mut ranges = Vec::with_capacity(bodies.len());
        let mut slots = 0usize;
        for b in bodies {
            ranges.push((slots, b.len()));
            slots += b.len().div_ceil(GROUP as usize) * GROUP as usize;
        }
        let particles: usize = bodies.iter().map(|b| b.len()).sum();
        // The largest buffers: the particles' vectors; in a physical world the contact patches
        // (two passes' records per workgroup, surface and part) and the lattice regions' grid.
        let stepped_physically = bodies.iter().any(|b| is_physical(world, b));
        let patch_bytes = if stepped_physically {
            slots / GROUP as usize * 2 * surfaces(world) * parts::<D>() * PATCH * 4
        } else {
            0
        };
        let grid_bytes: usize = bodies
            .iter()
            .filter_map(|b| b.region_layout())
            .map(|l| l.dims.iter().product::<usize>() * 12 * 4)
            .sum();
        let bytes = ((slots * D::N * 4).max(patch_bytes).max(grid_bytes)) as u64;
        if bytes > gpu.max_buffer() || slots > u32::MAX as usize / 4 {
            return Err(GpuError::TooLarge {
                bytes,
                limit: gpu.max_buffer(),
            });
        }
        let any_continuous = bodies.iter().any(|b| b.mode() == Mode::Continuous);
        let any_release = bodies.iter().any(|b| b.mode() == Mode::Release);
        // Which continuous bodies take the physical step, and whether any does, or any does not.
        let physical_bodies: Vec<bool> = bodies.iter().map(|b| is_physical(world, b)).collect();
        let physical = physical_bodies.iter().any(|&p| p);
        let any_plain = bodies
            .iter()
            .zip(&physical_bodies)
            .any(|(b, &p)| b.mode() == Mode::Continuous && !p);
        let floats = slots * D::N;
        let mut x = vec![0.0f32; floats];
        let mut v = vec![0.0f32; floats];
        let mut goals = vec![0.0f32; floats];
        let mut q = vec![0.0f32; if any_continuous { floats } else { 0 }];
        let mut owner = vec![NONE; slots];
        let mut constants = Vec::with_capacity(bodies.len());
        let mut status = Vec::with_capacity(bodies.len());
        let mut motion = Vec::with_capacity(bodies.len());
        let mut quads = Vec::with_capacity(bodies.len().max(1));
        let flat = |vs: &[D::Vector], out: &mut [f32]| {
            for (p, o) in vs.iter().zip(out.chunks_exact_mut(D::N)) {
                for (k, o) in o.iter_mut().enumerate() {
                    *o = D::component(*p, k);
                }
            }
        };
        for (i, (b, &(first, count))) in bodies.iter().zip(&ranges).enumerate() {
            let span = first * D::N..(first + count) * D::N;
            flat(b.positions(), &mut x[span.clone()]);
            flat(b.velocities(), &mut v[span.clone()]);
            flat(b.goals(), &mut goals[span.clone()]);
            owner[first..first + count].fill(i as u32);
            let start = (b.mode() == Mode::Continuous).then(|| b.continuous_start());
            if start.is_some() {
                flat(b.rest().offsets(), &mut q[span]);
            }
            let mut c = constants_of(b, start.as_ref(), h, first as u32);
            if physical_bodies[i] {
                c.physical = 1;
                motion.push(motion_of_pose(&start_pose(b)));
            } else {
                motion.push(motion_of(start.as_ref()));
            }
            constants.push(c);
            quads.push(quad_of(start.as_ref()));
            status.push(status_of(b));
        }
        let groups = (slots as u32).div_ceil(GROUP).max(1);
        let grid = (groups.min(MAX_GROUPS), groups.div_ceil(MAX_GROUPS));
        // The physical world's data (placeholders in any other).
        let substep_slots = if physical { slots_of(world) } else { 1 };
        let mut world_constants = world_constants(world, h, substep_slots, grid);
        let regions = region_data(world, &ranges, slots);
        let cell_groups = (regions.cells.len() as u32).div_ceil(GROUP).max(1);
        let cell_grid = (
            cell_groups.min(MAX_GROUPS),
            cell_groups.div_ceil(MAX_GROUPS),
        );
        world_constants.cells = regions.cells.len() as u32;
        world_constants.cell_row = cell_grid.0 * GROUP;
        let any_regions = regions.first.iter().any(|&(_, dims)| dims[0] > 0);
        let (obstacles, corners) = obstacle_constants(world);
        let phys: Vec<PhysState> = if bodies.is_empty() {
            vec![<PhysState as bytemuck::Zeroable>::zeroed()]
        } else {
            bodies
                .iter()
                .zip(&regions.first)
                .map(|(b, &(first, dims))| PhysState {
                    cell_first: first,
                    cell_dims: [dims[0], dims[1], dims[2], 0],
                    ..phys_of(world, b, h)
                })
                .collect()
        };
        let grid_floats = if any_regions {
            vec![0.0f32; regions.cells.len() * 12]
        } else {
            Vec::new()
        };
        let rotations: Vec<[f32; 4]> = vec![
            if D::N == 2 {
                [1.0, 0.0, 0.0, 0.0]
            } else {
                [0.0, 0.0, 0.0, 1.0]
            };
            slots.max(1)
        ];
        let (x0, patches) = if physical {
            let records = groups as usize * 2 * surfaces(world) * parts::<D>() * PATCH;
            (vec![0.0f32; floats], vec![0.0f32; records])
        } else {
            (Vec::new(), Vec::new())
        };
        let plan = PlanState {
            fastest: fastest_of(world, h),
            count: 1,
            ..<PlanState as bytemuck::Zeroable>::zeroed()
        };
        let tables = tables_of(world, h, substep_slots);
        let globals = Globals {
            particles: slots as u32,
            dims: D::N as u32,
            bodies: bodies.len() as u32,
            row: grid.0 * GROUP,
        };
        let device = &gpu.device;
        let storage = wgpu::BufferUsages::STORAGE;
        let io = storage | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST;
        // Zero-length buffers are not bindable, and a binding must hold one element of its array:
        // every buffer holds at least 256 bytes (the largest struct but `Quad` is 256; `quads`
        // has an entry even in a world of no bodies).
        let buffer = |label: &str, bytes: &[u8], usage| {
            let contents = if bytes.is_empty() {
                &[0u8; 256][..]
            } else {
                bytes
            };
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        if quads.is_empty() {
            quads.push(quad_of::<D>(None));
        }
        let partials = if any_continuous {
            vec![0.0f32; groups as usize * PARTIAL]
        } else {
            Vec::new()
        };
        let step_constants = vec![<StepConstants as bytemuck::Zeroable>::zeroed(); bodies.len()];
        let buffers = [
            buffer(
                "globals",
                bytemuck::bytes_of(&globals),
                wgpu::BufferUsages::UNIFORM,
            ),
            buffer("positions", bytemuck::cast_slice(&x), io),
            buffer("velocities", bytemuck::cast_slice(&v), io),
            buffer("goals", bytemuck::cast_slice(&goals), io),
            buffer("owners", bytemuck::cast_slice(&owner), storage),
            buffer("bodies", bytemuck::cast_slice(&constants), storage),
            buffer("status", bytemuck::cast_slice(&status), io),
            buffer(
                "moving",
                bytemuck::cast_slice(&vec![0u32; bodies.len()]),
                storage,
            ),
            buffer("offsets", bytemuck::cast_slice(&q), storage),
            buffer("steps", bytemuck::cast_slice(&step_constants), storage),
            buffer("partials", bytemuck::cast_slice(&partials), storage),
            buffer("motion", bytemuck::cast_slice(&motion), io),
            buffer("resting", bytemuck::cast_slice(&[0u32; 4]), io),
            buffer(
                "quadratic rest moments",
                bytemuck::cast_slice(&quads),
                storage,
            ),
            buffer(
                "physical world",
                bytemuck::bytes_of(&world_constants),
                storage,
            ),
            buffer("obstacles", bytemuck::cast_slice(&obstacles), storage),
            buffer("physical bodies", bytemuck::cast_slice(&phys), io),
            buffer(
                "substep start positions",
                bytemuck::cast_slice(&x0),
                storage,
            ),
            buffer("contact patches", bytemuck::cast_slice(&patches), storage),
            buffer("substep plan", bytemuck::bytes_of(&plan), io),
            buffer("substep tables", bytemuck::cast_slice(&tables), storage),
            buffer("predicted positions", bytemuck::cast_slice(&x0), storage),
            buffer("polygon corners", bytemuck::cast_slice(&corners), storage),
            buffer(
                "region particles",
                bytemuck::cast_slice(&regions.particles),
                storage,
            ),
            buffer(
                "region cells",
                bytemuck::cast_slice(&regions.cells),
                storage,
            ),
            buffer(
                "region rotations",
                bytemuck::cast_slice(&rotations),
                storage,
            ),
            buffer("region grid", bytemuck::cast_slice(&grid_floats), storage),
            buffer("region grid 2", bytemuck::cast_slice(&grid_floats), storage),
        ];
        // One uniform per substep slot, read at a dynamic offset.
        let slot_bytes: Vec<u8> = (0..substep_slots)
            .flat_map(|k| {
                let mut entry = vec![0u8; SLOT_STRIDE as usize];
                entry[..4].copy_from_slice(&k.to_le_bytes());
                entry
            })
            .collect();
        let slot_buffer = buffer("substep slots", &slot_bytes, wgpu::BufferUsages::UNIFORM);

        let kernels = gpu.kernels();
        let entries: Vec<wgpu::BindGroupEntry> = buffers
            .iter()
            .enumerate()
            .map(|(i, b)| wgpu::BindGroupEntry {
                binding: i as u32,
                resource: b.as_entire_binding(),
            })
            .collect();
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("step"),
            layout: &kernels.layout,
            entries: &entries,
        });
        let slot_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("substep slot"),
            layout: &kernels.slot_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &slot_buffer,
                    offset: 0,
                    size: wgpu::BufferSize::new(16),
                }),
            }],
        });
        let [
            _,
            x,
            v,
            goals,
            _,
            _,
            status,
            _,
            _,
            _,
            _,
            motion,
            resting,
            _,
            _,
            _,
            phys,
            _,
            _,
            plan,
            ..,
        ] = buffers;
        let terms: Vec<usize> = constants.iter().map(|c| c.terms as usize).collect();
        let world = Self {
            device: device.clone(),
            queue: gpu.queue.clone(),
            kernels,
            bind_group,
            slot_group,
            phys,
            plan,
            x,
            v,
            goals,
            status,
            motion,
            resting,
            continuous: bodies
                .iter()
                .map(|b| b.mode() == Mode::Continuous)
                .collect(),
            ranges,
            steps_at_upload: bodies.iter().map(|b| b.steps()).collect(),
            states_at_upload: bodies.iter().map(|b| b.state()).collect(),
            particles,
            bodies: bodies.len() as u32,
            any_release,
            any_plain,
            any_regions,
            cell_grid,
            any_quadratic: terms.iter().any(|&t| t > 0),
            physical,
            base_substeps: world.settings().substeps.max(1),
            slots: substep_slots,
            // The setting's count to start with: a first step that needs more halts its
            // submission, which is then recorded again with enough.
            recorded: world_constants.base.min(substep_slots),
            lost: None,
            last_substeps: world.last_substeps(),
            calm_at_upload: bodies.iter().map(|b| b.calm_steps()).collect(),
            plastic_bodies: bodies
                .iter()
                .zip(&physical_bodies)
                .map(|(b, &p)| p && b.plasticity().is_some())
                .collect(),
            physical_bodies,
            terms,
            grid,
            steps: 0,
            timestamps: gpu.has_timestamps(),
            period: f64::from(gpu.queue.get_timestamp_period()),
            dim: PhantomData,
        };
        if any_continuous {
            // The first step's constants, from the pose and rigid motion uploaded.
            world.record(None, |pass| {
                pass.set_pipeline(&world.kernels.pipelines.seed);
                pass.dispatch_workgroups(world.bodies.div_ceil(SEED_GROUP).max(1), 1, 1);
            });
        }
        Ok(world)
    }

    /// Records one compute pass with the bind group set, and submits it; with `timing`, the
    /// pass's start and end timestamps go to that query set at that index and the next.
    fn record(
        &self,
        timing: Option<(&wgpu::QuerySet, u32)>,
        f: impl FnOnce(&mut wgpu::ComputePass<'_>),
    ) {
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("steps"),
            });
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("step"),
                timestamp_writes: timing.map(|(query_set, i)| wgpu::ComputePassTimestampWrites {
                    query_set,
                    beginning_of_pass_write_index: Some(i),
                    end_of_pass_write_index: Some(i + 1),
                }),
            });
            pass.set_bind_group(0, &self.bind_group, &[]);
            pass.set_bind_group(1, &self.slot_group, &[0]);
            f(&mut pass);
        }
        self.queue.submit([encoder.finish()]);
    }

    /// Steps taken on the GPU since the upload.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Substeps the last step took: in a physical world as many as its fastest particle needed,
    /// counted on the GPU as the CPU counts them ([`World::last_substeps`]); else as uploaded.
    pub fn last_substeps(&self) -> u32 {
        self.last_substeps
    }

    /// Runs `n` steps: recorded and submitted in batches, nothing read back (a physical world
    /// reads its 32-byte substep plan back after each batch of
    /// 16 steps, to record the next with as many substeps as its steps take).
    pub fn step_many(&mut self, n: u64) {
        if self.physical {
            if let Err(e) = self.physical_steps(n, false) {
                self.lost = Some(e.to_string());
            }
            return;
        }
        let mut left = n;
        while left > 0 {
            let batch = left.min(STEPS_PER_SUBMIT);
            self.submit_steps(batch, None);
            left -= batch;
        }
        self.steps += n;
    }

    /// Runs `n` steps as [`GpuWorld::step_many`] does, and returns the seconds the GPU spent on
    /// them by its own timestamps (the start and end of each submission's pass): `None` where the
    /// device has none ([`Gpu::has_timestamps`]).
    ///
    /// # Errors
    /// [`GpuError::Readback`] when the timestamps cannot be read back.
    pub fn step_many_timed(&mut self, n: u64) -> Result<Option<f64>, GpuError> {
        if self.physical {
            return self.physical_steps(n, self.timestamps);
        }
        if !self.timestamps {
            self.step_many(n);
            return Ok(None);
        }
        let mut seconds = 0.0;
        let mut left = n;
        while left > 0 {
            // A query set holds at most 4096 timestamps: two per submission.
            let batches = left.div_ceil(STEPS_PER_SUBMIT).min(2048) as u32;
            let set = self.timestamp_set(2 * batches);
            for k in 0..batches {
                let batch = left.min(STEPS_PER_SUBMIT);
                self.submit_steps(batch, Some((&set, 2 * k)));
                left -= batch;
            }
            seconds += self.timed_seconds(&set, batches)?;
        }
        self.steps += n;
        Ok(Some(seconds))
    }

    /// A query set of `count` timestamps.
    fn timestamp_set(&self, count: u32) -> wgpu::QuerySet {
        self.device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("step times"),
            ty: wgpu::QueryType::Timestamp,
            count,
        })
    }

    /// The seconds between the start and end timestamps of `passes` passes in `set`.
    fn timed_seconds(&self, set: &wgpu::QuerySet, passes: u32) -> Result<f64, GpuError> {
        let resolve = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("step times"),
            size: u64::from(2 * passes) * 8,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("step times"),
            });
        encoder.resolve_query_set(set, 0..2 * passes, &resolve, 0);
        self.queue.submit([encoder.finish()]);
        let ticks: Vec<u64> = self.read_buffer(&resolve)?;
        let total: u64 = ticks
            .chunks_exact(2)
            .map(|t| t[1].saturating_sub(t[0]))
            .sum();
        Ok(total as f64 * self.period * 1e-9)
    }

    /// Runs `n` steps of a physical world, in submissions of at most 16 steps, each recording
    /// `recorded` substep slots per step. A step that needs more halts its submission on the GPU
    /// (nothing of it is done); the plan read back says how many steps were done and how many
    /// substeps the halted one needs, and the rest are recorded again with that many. With
    /// `timed`, returns the GPU's seconds by its timestamps.
    fn physical_steps(&mut self, n: u64, timed: bool) -> Result<Option<f64>, GpuError> {
        if let Some(e) = &self.lost {
            return Err(GpuError::Readback(e.clone()));
        }
        let mut seconds = 0.0;
        let mut left = n;
        while left > 0 {
            let batch = left.min(PHYSICAL_STEPS_PER_SUBMIT);
            // halt, done, needed, recorded, most.
            let cleared = [0u32, 0, 0, self.recorded, 0];
            self.queue
                .write_buffer(&self.plan, PLAN_CLEARED, bytemuck::cast_slice(&cleared));
            let set = timed.then(|| self.timestamp_set(2));
            self.submit_steps(batch, set.as_ref().map(|s| (s, 0)));
            if let Some(set) = &set {
                seconds += self.timed_seconds(set, 1)?;
            }
            let plan: Vec<PlanState> = self.read_buffer(&self.plan)?;
            let plan = plan[0];
            let done = u64::from(plan.done).min(left);
            left -= done;
            self.steps += done;
            if done > 0 {
                self.last_substeps = plan.count;
            }
            if plan.halt == 1 {
                if plan.needed <= self.recorded || plan.needed > self.slots {
                    return Err(GpuError::Readback(format!(
                        "the GPU's substep plan asked for {} substeps with {} recorded",
                        plan.needed, self.recorded
                    )));
                }
                self.recorded = plan.needed;
            } else {
                // As many as the last batch took: fewer slots to record, more if the next needs.
                self.recorded = plan.most.max(self.base_substeps).min(self.slots);
            }
        }
        Ok(timed.then_some(seconds))
    }

    /// Records `batch` steps into one submission.
    fn submit_steps(&self, batch: u64, timing: Option<(&wgpu::QuerySet, u32)>) {
        self.record(timing, |pass| {
            for _ in 0..batch {
                if self.physical {
                    // First, so that a halted step runs nothing of itself.
                    pass.set_pipeline(&self.kernels.pipelines.plan);
                    pass.dispatch_workgroups(1, 1, 1);
                }
                if self.any_release {
                    pass.set_pipeline(&self.kernels.pipelines.release);
                    pass.dispatch_workgroups(self.grid.0, self.grid.1, 1);
                }
                if self.physical {
                    self.record_substeps(pass);
                }
                if self.any_plain {
                    pass.set_pipeline(&self.kernels.pipelines.continuous);
                    pass.dispatch_workgroups(self.grid.0, self.grid.1, 1);
                }
                if self.any_quadratic {
                    pass.set_pipeline(&self.kernels.pipelines.quadratic);
                    pass.dispatch_workgroups(self.grid.0, self.grid.1, 1);
                }
                pass.set_pipeline(&self.kernels.pipelines.bodies);
                pass.dispatch_workgroups(self.bodies.max(1), 1, 1);
                if self.any_release {
                    pass.set_pipeline(&self.kernels.pipelines.zero);
                    pass.dispatch_workgroups(self.grid.0, self.grid.1, 1);
                }
            }
        });
    }

    /// Records the substep slots of a physical step: each slot's stages (doing nothing past the
    /// step's substep count).
    fn record_substeps(&self, pass: &mut wgpu::ComputePass<'_>) {
        for slot in 0..self.recorded {
            pass.set_bind_group(1, &self.slot_group, &[slot * SLOT_STRIDE as u32]);
            let pipelines = &self.kernels.pipelines;
            for (k, (stage, &per_particle)) in pipelines
                .physical
                .iter()
                .zip(&PHYSICAL_PER_PARTICLE)
                .enumerate()
            {
                pass.set_pipeline(stage);
                if per_particle {
                    pass.dispatch_workgroups(self.grid.0, self.grid.1, 1);
                } else {
                    pass.dispatch_workgroups(self.bodies.max(1), 1, 1);
                }
                if k == 1 && self.any_regions {
                    // After the fit: the regions' goals, two box sums around the regions' fits.
                    let boxes = &pipelines.region_boxes[..D::N];
                    let cells = |pass: &mut wgpu::ComputePass<'_>, p: &wgpu::ComputePipeline| {
                        pass.set_pipeline(p);
                        pass.dispatch_workgroups(self.cell_grid.0, self.cell_grid.1, 1);
                    };
                    cells(pass, &pipelines.region_moments);
                    boxes.iter().for_each(|b| cells(pass, b));
                    cells(pass, &pipelines.region_fit);
                    boxes.iter().for_each(|b| cells(pass, b));
                }
            }
        }
        pass.set_bind_group(1, &self.slot_group, &[0]);
    }

    /// Waits until the GPU has run every step submitted.
    ///
    /// # Errors
    /// [`GpuError::Readback`] when the device is lost.
    pub fn finish(&self) -> Result<(), GpuError> {
        if let Some(e) = &self.lost {
            return Err(GpuError::Readback(e.clone()));
        }
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map(|_| ())
            .map_err(|e| GpuError::Readback(e.to_string()))
    }

    /// Particles in all bodies.
    pub fn particle_count(&self) -> usize {
        self.particles
    }

    /// Waits for the steps submitted and returns the first of them after which every body was at
    /// rest, counted from the upload (`None`: never, or no step taken). A world of continuous
    /// bodies may move on from there (they move within the tolerances, and may leave them), so
    /// this is where a run until rest stops.
    ///
    /// # Errors
    /// [`GpuError::Readback`] when the device is lost or the copy cannot be mapped.
    pub fn first_rest(&self) -> Result<Option<u64>, GpuError> {
        if self.steps == 0 || self.bodies == 0 {
            return Ok(None);
        }
        let resting: Vec<u32> = self.read_buffer(&self.resting)?;
        if resting[2] != 0 {
            return Ok(Some(u64::from(resting[2])));
        }
        // The last step's count is not read on the GPU until the next step.
        let status: Vec<Status> = self.read_buffer(&self.status)?;
        let last = status[0].steps;
        Ok((resting[(last % 2) as usize] == 0).then_some(u64::from(last)))
    }

    /// Waits for the steps submitted and reads every body back.
    ///
    /// # Errors
    /// [`GpuError::Readback`] when the device is lost or the copy cannot be mapped.
    pub fn read(&self) -> Result<Vec<GpuBody<D>>, GpuError> {
        if let Some(e) = &self.lost {
            return Err(GpuError::Readback(e.clone()));
        }
        let x: Vec<f32> = self.read_buffer(&self.x)?;
        let v: Vec<f32> = self.read_buffer(&self.v)?;
        let g: Vec<f32> = self.read_buffer(&self.goals)?;
        let status: Vec<Status> = self.read_buffer(&self.status)?;
        let motion: Vec<MotionState> = if self.continuous.iter().any(|&c| c) {
            self.read_buffer(&self.motion)?
        } else {
            Vec::new()
        };
        let phys: Vec<PhysState> = if self.physical {
            self.read_buffer(&self.phys)?
        } else {
            Vec::new()
        };
        let vectors = |fs: &[f32], first: usize, count: usize| -> Vec<D::Vector> {
            fs[first * D::N..(first + count) * D::N]
                .chunks_exact(D::N)
                .map(D::from_slice)
                .collect()
        };
        Ok(self
            .ranges
            .iter()
            .enumerate()
            .map(|(i, &(first, count))| {
                let s = status[i];
                let at_upload = self.steps_at_upload[i];
                GpuBody {
                    positions: vectors(&x, first, count),
                    velocities: vectors(&v, first, count),
                    goals: vectors(&g, first, count),
                    pose: self.continuous[i].then(|| pose_of::<D>(&motion[i], self.terms[i])),
                    state: match s.state {
                        MOVING => BodyState::Moving,
                        DEFORMING => BodyState::Deforming,
                        _ if s.rest_step == 0 => self.states_at_upload[i],
                        _ => BodyState::AtRest {
                            step: at_upload + u64::from(s.rest_step),
                        },
                    },
                    calm_steps: if self.physical_bodies[i] {
                        phys[i].calm
                    } else {
                        self.calm_at_upload[i]
                    },
                    plastic: self.plastic_bodies[i]
                        .then(|| D::dmat_from_fn(|r, c| f64::from(phys[i].plastic[c][r]))),
                }
            })
            .collect())
    }

    /// The contents of `buffer`, through a staging copy.
    fn read_buffer<T: Pod>(&self, buffer: &wgpu::Buffer) -> Result<Vec<T>, GpuError> {
        let size = buffer.size();
        let staging = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("readback"),
            });
        encoder.copy_buffer_to_buffer(buffer, 0, &staging, 0, size);
        self.queue.submit([encoder.finish()]);
        let (tx, rx) = std::sync::mpsc::channel();
        staging.slice(..).map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        rx.recv()
            .map_err(|e| GpuError::Readback(e.to_string()))?
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        let data = staging
            .slice(..)
            .get_mapped_range()
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        let out = bytemuck::pod_collect_to_vec::<u8, T>(&data);
        drop(data);
        staging.unmap();
        Ok(out)
    }
}
