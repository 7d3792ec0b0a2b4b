//! A world: bodies on one clock, with gravity, walls, rigid obstacles and particle collisions.

mod contact;
pub(crate) mod contact_patch;
pub(crate) mod contact_response;
mod external_contacts;
mod motion;
mod obstacle;
mod particle_contacts;
pub(crate) mod pipeline;
mod settings;
mod world;

pub use external_contacts::{ExternalContacts, Surface};
pub use motion::{Keyframe, MAX_KEYFRAMES, Motion};
pub use obstacle::{MAX_OBSTACLE_SIZE, MAX_POLYGON_VERTICES, Obstacle, Shape};
pub use pipeline::{ExternalStage, Substep};
pub use settings::{Bounds, WorldSettings};
pub use world::{Clipped, MAX_AUTO_SUBSTEPS, World};
