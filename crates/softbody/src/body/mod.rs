//! Bodies: blueprints, the particles built from them, and the body type that steps them.

mod blueprint;
mod body;
mod body_builder;
mod builtin;
mod rest_shape;

pub use blueprint::{Blueprint, MAX_BLUEPRINT_BYTES, MAX_BLUEPRINT_SIDE, MAX_PARTICLES};
pub use body::{Body, BodyState};
pub use body_builder::BodyBuilder;
pub use builtin::{BUILTIN_NAMES, Builtin};
pub use rest_shape::RestShape;
