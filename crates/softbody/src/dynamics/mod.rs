//! Dynamics: the integrator, the simulation modes and rest detection.

mod integrate;
mod mode;
mod rest;
mod rigid_motion;

pub(crate) use integrate::{Integrator, integrate, integrate_many, integrate_with_goals};
pub use mode::Mode;
pub use rest::{RESOLVED_STEPS, RestTolerance};
pub use rigid_motion::RigidMotion;
pub(crate) use rigid_motion::{MotionSums, dot};
