//! Soft bodies in Bevy: [`softbody`]'s elastic bodies of particles (meshless shape matching) as
//! entities of a game.
//!
//! - [`SoftBodyPlugin`] (once per dimension: [`SoftBodyPlugin2d`], [`SoftBodyPlugin3d`]) steps a
//!   [`SoftBodyWorld`] in `FixedUpdate` at the world's own step.
//! - A [`SoftBody`] component, made from the core's [`BodyBuilder`](softbody::BodyBuilder), is a
//!   body; its `Transform` places it, then follows it. [`SoftBodyParticles`] holds its particles
//!   for other systems; [`SoftBodyAtRest`] messages tell when a body comes to rest.
//! - [`SoftBodyMesh`] draws it as a deforming mesh textured from its rest shape (`Mesh2d` or
//!   `Mesh3d`); [`SoftBodyPoints`] draws its particles with gizmos.
//! - Bevy's picking drags particles ([`SoftBodyDrag`]); [`SoftBodyWorld::release`] is the
//!   thesis's `s`.
//!
//! The plugin needs only Bevy's ECS, assets, meshes, picking and gizmos (no renderer or window):
//! a headless app steps the same bodies the core does, bit for bit.
//!
//! ```
//! use bevy::prelude::*;
//! use bevy_softbody::prelude::*;
//! use softbody::{BodyBuilder, Builtin, Mode};
//!
//! let mut app = App::new();
//! app.add_plugins((MinimalPlugins, SoftBodyPlugin2d::default()));
//! app.world_mut().resource_mut::<SoftBodyWorld<Dim2>>().set_gravity(Vec3::new(0.0, -300.0, 0.0)).unwrap();
//! let builder = BodyBuilder::builtin(Builtin::Rectangle { width: 4, height: 3 })
//!     .unwrap()
//!     .spacing(5.0)
//!     .mode(Mode::Continuous);
//! let body = app
//!     .world_mut()
//!     .spawn((SoftBody::new(builder), Transform::from_xyz(0.0, 100.0, 0.0)))
//!     .id();
//! app.update(); // the body joins the world
//! for _ in 0..10 {
//!     app.world_mut().run_schedule(FixedUpdate); // one step each
//! }
//! let particles = app.world().get::<SoftBodyParticles>(body).unwrap();
//! assert_eq!(particles.steps, 10);
//! assert!(app.world().get::<Transform>(body).unwrap().translation.y < 100.0, "falling");
//! ```
//!
//! | bevy_softbody | Bevy |
//! |---|---|
//! | 0.1 | 0.19 |

mod body;
mod dim;
mod mesh;
pub mod picking;
mod plugin;
mod points;
pub mod surface;
mod texture;
mod world;

pub use body::{SoftBody, SoftBodyError, SoftBodyParticles};
pub use dim::BevyDim;
pub use mesh::SoftBodyMesh;
pub use picking::{Held, SoftBodyDrag};
pub use plugin::{
    SoftBodyAtRest, SoftBodyPlugin, SoftBodyPlugin2d, SoftBodyPlugin3d, SoftBodySystems,
};
pub use points::SoftBodyPoints;
pub use texture::image_of;
pub use world::SoftBodyWorld;

/// The core library (bodies, builders, worlds, parameters), as the plugin uses it.
pub use softbody;
/// The CPU renderer, for its textures ([`image_of`]) and the 2D mesh.
pub use softbody_render;

/// The plugin's types, and the core's dimensions, in one `use`.
pub mod prelude {
    pub use crate::{
        SoftBody, SoftBodyAtRest, SoftBodyDrag, SoftBodyError, SoftBodyMesh, SoftBodyParticles,
        SoftBodyPlugin, SoftBodyPlugin2d, SoftBodyPlugin3d, SoftBodyPoints, SoftBodySystems,
        SoftBodyWorld,
    };
    pub use softbody::{Dim2, Dim3};
}
