//! # softbody-gpu
//!
//! softbody's bodies on the GPU: the same steps as the CPU's ([`softbody::Body::step`]), as
//! wgpu compute shaders in WGSL, for 2D and 3D bodies. The core knows nothing of it.
//!
//! ```no_run
//! use softbody::{BodyBuilder, Builtin, Dim2, World};
//! use softbody_gpu::{Gpu, GpuWorld};
//!
//! let mut world = World::<Dim2>::new(1.0 / 60.0).unwrap();
//! let mut body = BodyBuilder::<Dim2>::builtin(Builtin::Rectangle { width: 300, height: 200 })
//!     .unwrap()
//!     .build()
//!     .unwrap();
//! body.drag(0, [-20.0, -10.0].into(), softbody::Falloff::Gaussian { radius: 30.0 }).unwrap();
//! body.release();
//! world.add(body);
//! let gpu = Gpu::new()?; // a clear message where there is no GPU (and no lavapipe)
//! let mut on_gpu = GpuWorld::upload(&gpu, &world)?;
//! on_gpu.step_many(600);
//! let bodies = on_gpu.read()?; // positions, velocities and states, read back
//! assert_eq!(bodies.len(), 1);
//! # Ok::<(), softbody_gpu::GpuError>(())
//! ```
//!
//! # Design
//!
//! The particles of every body live in a few flat storage buffers (positions, velocities, goals,
//! rest offsets: `f32`, two or three a particle, as the CPU's struct-of-arrays; the owning body of
//! each particle), each body starting at a multiple of 256 so that a workgroup is one body's; and
//! per body its constants, state, pose and rigid motion. Everything is uploaded once. A step is a
//! handful of dispatches recorded into one command buffer; many steps go into one submission, and
//! nothing is read back until [`GpuWorld::read`] asks: no round trip between CPU and GPU per step,
//! no allocation or pipeline creation per step.
//!
//! The step constants are the CPU's own ([`softbody::Body::release_constants`],
//! [`softbody::Body::continuous_start`]), and the shader does the CPU's arithmetic in the CPU's
//! order. The release mode gives the CPU's bits (the example scenes' results are identical); the
//! continuous mode fits the pose on the GPU every step in f32 where the CPU sums in f64, and
//! agrees to about 1e-4 of a spacing after 200 steps (or as closely as the CPU agrees with itself
//! when its start is nudged by one unit in the last place: a body spun far from the origin is that
//! sensitive). Flags are set by `atomicOr` and sums reduced in a fixed tree, which do not depend on
//! the order threads run in: one device gives the same bits run to run.
//!
//! What runs on the GPU so far: any number of 2D or 3D bodies in the **release mode** (the
//! thesis's settle: fixed goals, the rest test, stopping at rest) or the **continuous mode** with
//! rigid, linear or quadratic goals (equal particle masses, the least-squares rotation), damped
//! towards their rigid motion, with air drag and a body's own acceleration; and the **physical
//! world**: gravity, walls and static obstacles (balls, boxes, capsules, convex polygons) with
//! friction and restitution, substeps counted from the fastest particle as the CPU counts them,
//! **plasticity** and **lattice regions** (FastLSM: the regions' sums are box sums on the lattice,
//! one axis at a time, a thread a cell) (`shaders/physical.wgsl`, seven dispatches a substep, the
//! stages of the CPU's `world::pipeline`, and the regions' between them). Collisions between
//! bodies' particles, moving obstacles, regions over a point set (clusters), held particles,
//! fracture and rigid bodies are refused by [`GpuWorld::upload`] with a message naming what.
//!
//! A physical world's step takes as many substeps as its fastest particle needs, which only the
//! GPU knows. Each submission records a number of substep slots per step (the stages of a slot
//! past the step's count do nothing); a step that needs more halts the rest of its submission on
//! the GPU, and the host, reading a 32-byte plan back after each submission of 16 steps, records
//! them again with enough. The pipelines are compiled once per [`Gpu`] and shared by every world
//! uploaded to it.

mod error;
mod gpu;
mod gpu_world;
mod kernels;
mod layout;
mod physical;

pub use error::GpuError;
pub use gpu::Gpu;
pub use gpu_world::{GpuBody, GpuWorld};

/// The WGSL source of the compute shaders: the steps (`shaders/step.wgsl`), then the physical
/// world's stages (`shaders/physical.wgsl`), one module.
pub fn shader_source() -> String {
    concat!(
        include_str!("shaders/step.wgsl"),
        "\n",
        include_str!("shaders/physical.wgsl")
    )
    .to_string()
}
