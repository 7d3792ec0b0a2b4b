//! [`GpuWorld`]: a world's bodies on the GPU, stepped in the release mode
//! (`shaders/release.wgsl`).

use std::marker::PhantomData;

use bytemuck::{Pod, Zeroable};
use softbody::{BodyState, Dim, Mode, World};
use wgpu::util::DeviceExt;

use crate::{Gpu, GpuError};

/// Threads of a particle workgroup (the shader's `@workgroup_size`).
const PARTICLE_GROUP: u32 = 256;
/// Threads of a body workgroup.
const BODY_GROUP: u32 = 64;
/// The widest dispatch, workgroups.
const MAX_GROUPS: u32 = 65_535;
/// Steps recorded into one submission.
const STEPS_PER_SUBMIT: u64 = 256;

/// The shader's `Globals`.
#[repr(C)]
#[derive(Copy, Clone, Debug, Pod, Zeroable)]
struct Globals {
    particles: u32,
    dims: u32,
    bodies: u32,
    row: u32,
}

/// The shader's `Body`: one body's step constants.
#[repr(C)]
#[derive(Copy, Clone, Debug, Pod, Zeroable)]
struct BodyConstants {
    keep: f32,
    pull: f32,
    h: f32,
    tol_position2: f32,
    tol_velocity2: f32,
    pad: [f32; 3],
    accel_h: [f32; 4],
}

/// The shader's `Status`.
#[repr(C)]
#[derive(Copy, Clone, Debug, Pod, Zeroable)]
struct Status {
    state: u32,
    just_rested: u32,
    steps: u32,
    rest_step: u32,
}

const DEFORMING: u32 = 0;
const MOVING: u32 = 1;
const AT_REST: u32 = 2;

/// One body as read back from the GPU.
#[derive(Clone, Debug, PartialEq)]
pub struct GpuBody<D: Dim> {
    /// Particle positions.
    pub positions: Vec<D::Vector>,
    /// Particle velocities.
    pub velocities: Vec<D::Vector>,
    /// Its state, with the step it came to rest at counted as the CPU counts
    /// ([`softbody::Body::steps`]).
    pub state: BodyState,
}

/// The bodies of a [`World`] on the GPU: uploaded once, stepped there, read back when asked.
#[derive(Debug)]
pub struct GpuWorld<D: Dim> {
    device: wgpu::Device,
    queue: wgpu::Queue,
    pipelines: [wgpu::ComputePipeline; 3],
    bind_group: wgpu::BindGroup,
    x: wgpu::Buffer,
    v: wgpu::Buffer,
    status: wgpu::Buffer,
    /// Each body's first particle and particle count.
    ranges: Vec<(usize, usize)>,
    /// Each body's steps and state at upload.
    steps_at_upload: Vec<u64>,
    states_at_upload: Vec<BodyState>,
    particles: u32,
    bodies: u32,
    /// The particle dispatch grid, workgroups.
    grid: (u32, u32),
    steps: u64,
    dim: PhantomData<D>,
}

/// Why `world` cannot run on the GPU yet, if it cannot.
fn refusal<D: Dim>(world: &World<D>) -> Option<GpuError> {
    let unsupported = |what: String| GpuError::Unsupported {
        what,
        instead: "use the CPU backend".to_string(),
    };
    if world.is_physical() {
        return Some(unsupported(
            "the physical world (gravity, walls, obstacles, collisions between bodies)".into(),
        ));
    }
    for (i, b) in world.bodies().iter().enumerate() {
        if b.mode() == Mode::Continuous {
            return Some(unsupported(format!("body {i}'s continuous mode")));
        }
        if b.pinned().is_some() {
            return Some(unsupported(format!("body {i}'s pinned particle")));
        }
        if b.fracture().is_some() {
            return Some(unsupported(format!("body {i}'s fracture")));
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
        let particles: usize = bodies.iter().map(|b| b.len()).sum();
        let floats = particles * D::N;
        let bytes = (floats * 4) as u64;
        if bytes > gpu.max_buffer() || particles > u32::MAX as usize / 4 {
            return Err(GpuError::TooLarge {
                bytes,
                limit: gpu.max_buffer(),
            });
        }
        let mut x = Vec::with_capacity(floats);
        let mut v = Vec::with_capacity(floats);
        let mut goals = Vec::with_capacity(floats);
        let mut owner = Vec::with_capacity(particles);
        let mut constants = Vec::with_capacity(bodies.len());
        let mut status = Vec::with_capacity(bodies.len());
        let mut ranges = Vec::with_capacity(bodies.len());
        for (i, b) in bodies.iter().enumerate() {
            ranges.push((owner.len(), b.len()));
            let flat = |vs: &[D::Vector], out: &mut Vec<f32>| {
                out.extend(
                    vs.iter()
                        .flat_map(|&p| (0..D::N).map(move |k| D::component(p, k))),
                );
            };
            flat(b.positions(), &mut x);
            flat(b.velocities(), &mut v);
            flat(b.goals(), &mut goals);
            owner.extend(std::iter::repeat_n(i as u32, b.len()));
            let c = b.release_constants(h);
            constants.push(BodyConstants {
                keep: c.keep,
                pull: c.pull,
                h,
                tol_position2: c.tolerance.position * c.tolerance.position,
                tol_velocity2: c.tolerance.velocity * c.tolerance.velocity,
                pad: [0.0; 3],
                accel_h: std::array::from_fn(|k| {
                    if k < D::N {
                        D::component(c.accel_h, k)
                    } else {
                        0.0
                    }
                }),
            });
            status.push(Status {
                state: match b.state() {
                    BodyState::Deforming => DEFORMING,
                    BodyState::Moving => MOVING,
                    BodyState::AtRest { .. } => AT_REST,
                },
                just_rested: 0,
                steps: 0,
                rest_step: 0,
            });
        }
        let groups = (particles as u32).div_ceil(PARTICLE_GROUP).max(1);
        let grid = (groups.min(MAX_GROUPS), groups.div_ceil(MAX_GROUPS));
        let globals = Globals {
            particles: particles as u32,
            dims: D::N as u32,
            bodies: bodies.len() as u32,
            row: grid.0 * PARTICLE_GROUP,
        };
        let device = &gpu.device;
        let storage = wgpu::BufferUsages::STORAGE;
        let io = storage | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST;
        // Zero-length buffers are not bindable: every buffer holds at least one element.
        let buffer = |label: &str, bytes: &[u8], usage| {
            let contents = if bytes.is_empty() {
                &[0u8; 16][..]
            } else {
                bytes
            };
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        let globals_buffer = buffer(
            "globals",
            bytemuck::bytes_of(&globals),
            wgpu::BufferUsages::UNIFORM,
        );
        let x_buffer = buffer("positions", bytemuck::cast_slice(&x), io);
        let v_buffer = buffer("velocities", bytemuck::cast_slice(&v), io);
        let goals_buffer = buffer("goals", bytemuck::cast_slice(&goals), storage);
        let owner_buffer = buffer("owners", bytemuck::cast_slice(&owner), storage);
        let constants_buffer = buffer("bodies", bytemuck::cast_slice(&constants), storage);
        let status_buffer = buffer("status", bytemuck::cast_slice(&status), io);
        let moving_buffer = buffer(
            "moving",
            bytemuck::cast_slice(&vec![0u32; bodies.len()]),
            storage,
        );
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("release"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shaders/release.wgsl").into()),
        });
        // One layout for the three entry points, so that one bind group serves them all.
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
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("release"),
            entries: &[
                entry(0, wgpu::BufferBindingType::Uniform),
                entry(1, rw),
                entry(2, rw),
                entry(3, ro),
                entry(4, ro),
                entry(5, ro),
                entry(6, rw),
                entry(7, rw),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("release"),
            bind_group_layouts: &[Some(&layout)],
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
        let pipelines = [pipeline("step"), pipeline("settle"), pipeline("zero")];
        let entries: Vec<wgpu::BindGroupEntry> = [
            &globals_buffer,
            &x_buffer,
            &v_buffer,
            &goals_buffer,
            &owner_buffer,
            &constants_buffer,
            &status_buffer,
            &moving_buffer,
        ]
        .iter()
        .enumerate()
        .map(|(i, b)| wgpu::BindGroupEntry {
            binding: i as u32,
            resource: b.as_entire_binding(),
        })
        .collect();
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("release"),
            layout: &layout,
            entries: &entries,
        });
        Ok(Self {
            device: device.clone(),
            queue: gpu.queue.clone(),
            pipelines,
            bind_group,
            x: x_buffer,
            v: v_buffer,
            status: status_buffer,
            ranges,
            steps_at_upload: bodies.iter().map(|b| b.steps()).collect(),
            states_at_upload: bodies.iter().map(|b| b.state()).collect(),
            particles: particles as u32,
            bodies: bodies.len() as u32,
            grid,
            steps: 0,
            dim: PhantomData,
        })
    }

    /// Steps taken on the GPU since the upload.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Runs `n` steps: recorded and submitted in batches, nothing read back.
    pub fn step_many(&mut self, n: u64) {
        let mut left = n;
        while left > 0 {
            let batch = left.min(STEPS_PER_SUBMIT);
            let mut encoder = self
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("steps"),
                });
            {
                let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some("release"),
                    timestamp_writes: None,
                });
                pass.set_bind_group(0, &self.bind_group, &[]);
                let body_groups = self.bodies.div_ceil(BODY_GROUP).max(1);
                for _ in 0..batch {
                    if self.particles > 0 {
                        pass.set_pipeline(&self.pipelines[0]);
                        pass.dispatch_workgroups(self.grid.0, self.grid.1, 1);
                    }
                    pass.set_pipeline(&self.pipelines[1]);
                    pass.dispatch_workgroups(body_groups, 1, 1);
                    if self.particles > 0 {
                        pass.set_pipeline(&self.pipelines[2]);
                        pass.dispatch_workgroups(self.grid.0, self.grid.1, 1);
                    }
                }
            }
            self.queue.submit([encoder.finish()]);
            left -= batch;
        }
        self.steps += n;
    }

    /// Waits until the GPU has run every step submitted.
    ///
    /// # Errors
    /// [`GpuError::Readback`] when the device is lost.
    pub fn finish(&self) -> Result<(), GpuError> {
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map(|_| ())
            .map_err(|e| GpuError::Readback(e.to_string()))
    }

    /// Particles in all bodies.
    pub fn particle_count(&self) -> usize {
        self.particles as usize
    }

    /// Waits for the steps submitted and reads every body back.
    ///
    /// # Errors
    /// [`GpuError::Readback`] when the device is lost or the copy cannot be mapped.
    pub fn read(&self) -> Result<Vec<GpuBody<D>>, GpuError> {
        let x: Vec<f32> = self.read_buffer(&self.x)?;
        let v: Vec<f32> = self.read_buffer(&self.v)?;
        let status: Vec<Status> = self.read_buffer(&self.status)?;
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
                    state: match s.state {
                        MOVING => BodyState::Moving,
                        DEFORMING => BodyState::Deforming,
                        _ if s.rest_step == 0 => self.states_at_upload[i],
                        _ => BodyState::AtRest {
                            step: at_upload + u64::from(s.rest_step),
                        },
                    },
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
