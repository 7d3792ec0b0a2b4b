//! Dynamics: the integrator, the simulation modes and rest detection.

mod integrate;
mod mode;
mod rest;

pub(crate) use integrate::{Integrator, integrate, integrate_many, integrate_with_goals};
pub use mode::Mode;
pub use rest::RestTolerance;
