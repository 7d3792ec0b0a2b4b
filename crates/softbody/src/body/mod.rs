//! Bodies: blueprints, the particles built from them, and the body type that steps them.

mod blueprint;
mod body;
mod body_builder;
mod builtin;
mod lattice;
mod outline;
mod rest_shape;
mod voxels;

pub use blueprint::{Blueprint, MAX_BLUEPRINT_BYTES, MAX_BLUEPRINT_SIDE, MAX_CELLS, MAX_PARTICLES};
pub(crate) use body::Clamp;
pub use body::{Body, BodyState, REST_HOLD_STEPS};
pub use body_builder::BodyBuilder;
pub use builtin::{BUILTIN_NAMES, Builtin};
pub use lattice::Lattice;
pub use outline::{DrawnBlueprint, MAX_OUTLINE_POINTS, Outline};
pub use rest_shape::RestShape;
pub use voxels::{MAX_VOXEL_ROWS, VoxelBlueprint};
