//! # softbody
//!
//! Real-time elastic bodies made of particles, by meshless shape matching.
//!
//! A body is a set of particles built from a 0/1 [`Blueprint`] (or any point set). Drag its
//! particles to deform it ([`Body::pick`], [`Body::drag`] with a [`Falloff`]); [`Body::release`] fits
//! the rigid pose — centre of mass and rotation — fixes goal positions, and [`Body::step`] springs the
//! particles back with semi-implicit Euler until [`Body::is_at_rest`]. That is the thesis program
//! this crate grew from; beyond it are the linear and quadratic [`Deformation`] modes of Müller et
//! al. 2005, a [`Mode::Continuous`] mode that refits every step, per-particle masses, and a
//! fixed-step [`FixedClock`].
//!
//! ```
//! use softbody::{BodyBuilder, Builtin, Falloff, Mode, RotationEstimator};
//!
//! let mut body = BodyBuilder::builtin(Builtin::Rectangle { width: 16, height: 8 })?
//!     .spacing(6.0)
//!     .origin([256.0, 256.0])
//!     .stiffness(0.1)
//!     .damping(0.1)
//!     .rotation(RotationEstimator::Optimal)
//!     .mode(Mode::Release)
//!     .build()?;
//! let grabbed = body.pick([301.0, 277.0].into(), 12.0).expect("a corner particle");
//! body.drag(grabbed, [40.0, 25.0].into(), Falloff::default())?;
//! body.release();
//! let mut steps = 0;
//! while !body.is_at_rest() && steps < 10_000 {
//!     body.step(0.1)?;
//!     steps += 1;
//! }
//! assert!(body.is_at_rest());
//! # Ok::<(), softbody::Error>(())
//! ```
//!
//! ## Layout
//!
//! * [`dim`]: the dimension abstraction ([`Dim`], [`Dim2`]); the only place that names `Vec2`.
//! * [`body`]: blueprints, built-ins, the rest shape and the [`Body`].
//! * [`shape`]: pose fitting — [`RotationEstimator`], [`Deformation`], [`Pose`].
//! * [`dynamics`]: the integrator, [`Mode`], [`RestTolerance`].
//! * [`drag`], [`clock`], [`stats`], [`params`]: dragging, the fixed-step clock, stage timers, the
//!   parameter table.
//!
//! Results are deterministic: the same inputs give bit-identical positions, run to run and for any
//! number of threads (see [`parallel`]).

pub mod body;
pub mod clock;
pub mod dim;
pub mod drag;
pub mod dynamics;
mod error;
pub mod fracture;
mod kernels;
pub mod math;
pub mod parallel;
pub mod params;
pub mod shape;
pub mod stats;
pub mod world;

pub use body::{
    Blueprint, Body, BodyBuilder, BodyState, Builtin, ContinuousStart, ReleaseConstants, RestShape,
};
pub use clock::FixedClock;
pub use dim::{Dim, Dim2, Dim3};
pub use drag::Falloff;
pub use dynamics::{Mode, RestTolerance, RigidMotion};
pub use error::Error;
pub use params::{PARAMS, ParamSpec};
pub use shape::{Deformation, Plasticity, Pose, RotationEstimator};
pub use stats::{Stage, StepStats};
pub use world::World;
pub use world::{Bounds, Keyframe, Motion, Obstacle, Shape, WorldSettings};

/// The README's Rust example, compiled and run as a doc-test.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
