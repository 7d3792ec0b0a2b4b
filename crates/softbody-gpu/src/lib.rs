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
//! The particles of every body live in a few flat storage buffers (positions, velocities, goals:
//! `f32`, two or three a particle, as the CPU's struct-of-arrays; the owning body of each
//! particle; each body's step constants and state), uploaded once. A step is a handful of
//! dispatches recorded into one command buffer; many steps go into one submission, and nothing is
//! read back until [`GpuWorld::read`] asks: no round trip between CPU and GPU per step, no
//! allocation or pipeline creation per step. The step constants are the CPU's own
//! ([`softbody::Body::release_constants`]), and the shader does the CPU's arithmetic in the
//! CPU's order, so the two agree to rounding (a GPU may fuse a multiply and an add). Flags are
//! set by `atomicOr`, which does not depend on the order threads run in: one device gives the
//! same bits run to run.
//!
//! What runs on the GPU so far: the **release mode** (the thesis's settle: fixed goals, the rest
//! test, stopping at rest) of any number of 2D or 3D bodies stepped alone. The continuous mode,
//! the physical world (gravity, walls, obstacles) and regions come next; a world that needs them
//! is refused by [`GpuWorld::upload`] with a message naming what.

mod error;
mod gpu;
mod release;

pub use error::GpuError;
pub use gpu::Gpu;
pub use release::{GpuBody, GpuWorld};
