//! Bodies: blueprints, the particles built from them, and the body type that steps them.

mod activation;
mod blueprint;
mod body;
mod body_builder;
mod body_scratch;
mod builtin;
mod extent;
mod fit_state;
mod lattice;
mod material;
mod outline;
mod particles;
mod rest_shape;
mod voxels;

pub use activation::{BodyState, REST_HOLD_STEPS};
pub use blueprint::{Blueprint, MAX_BLUEPRINT_BYTES, MAX_BLUEPRINT_SIDE, MAX_CELLS, MAX_PARTICLES};
pub use body::{Body, ContinuousStart, QuadraticRest, ReleaseConstants};
pub use body_builder::BodyBuilder;
pub use builtin::{BUILTIN_NAMES, Builtin};
pub use lattice::Lattice;
pub use material::{Material, REFERENCE_STEP, stiffness_over};
pub use outline::{DrawnBlueprint, MAX_OUTLINE_POINTS, Outline};
pub use rest_shape::RestShape;
pub use voxels::{MAX_VOXEL_ROWS, VoxelBlueprint};
