//! # softbody-rapier
//!
//! Soft bodies among [Rapier](https://rapier.rs)'s rigid bodies, each pushing the other: a jelly
//! that tips a crate over, a ball that sinks into a cushion and rolls off, a soft body hanging
//! from a rigid arm. The core crate, `softbody`, knows nothing of Rapier; this crate steps a
//! softbody [`World`](softbody::World) and a Rapier world together. It has one module per
//! dimension, [`dim2`] (with `rapier2d`) and [`dim3`] (with `rapier3d`), compiled from one
//! source.
//!
//! ```
//! use softbody::{BodyBuilder, Builtin, Mode, World, WorldSettings};
//! use softbody_rapier::dim2::{Coupled, rapier::prelude::*};
//!
//! // A jelly block falling on a dynamic crate that rests on a fixed floor.
//! let jelly = BodyBuilder::builtin(Builtin::Rectangle { width: 6, height: 4 }).unwrap()
//!     .spacing(1.0).origin([0.0, 4.0]).mode(Mode::Continuous).stiffness(0.5).build().unwrap();
//! let mut soft = World::new(1.0 / 60.0).unwrap();
//! soft.add(jelly);
//! let mut settings = soft.settings();
//! settings.gravity = [0.0, -10.0].into();
//! soft.set_settings(settings).unwrap();
//! let mut world = Coupled::new(soft);
//! let rapier = world.rapier_mut();
//! let floor = rapier.bodies.insert(RigidBodyBuilder::fixed());
//! rapier.colliders.insert_with_parent(
//!     ColliderBuilder::cuboid(20.0, 1.0).translation(Vector::new(0.0, -1.0)),
//!     floor, &mut rapier.bodies);
//! let crate_ = rapier.bodies.insert(RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 1.0)));
//! rapier.colliders.insert_with_parent(ColliderBuilder::cuboid(3.0, 1.0), crate_, &mut rapier.bodies);
//! for _ in 0..120 {
//!     world.step().unwrap();
//! }
//! // The jelly rests on the crate (its top at y = 2), the crate on the floor.
//! let lowest = world.soft().bodies()[0].positions().iter().map(|p| p.y).fold(f32::MAX, f32::min);
//! assert!(lowest > 2.0, "on the crate, not through it: {lowest}");
//! let y = world.rapier().bodies[crate_].translation().y;
//! assert!((y - 1.0).abs() < 0.05, "the crate on the floor: {y}");
//! ```
//!
//! # Design
//!
//! **One step.** [`Coupled::step`](dim2::Coupled::step) runs one step of the soft world with an
//! external stage ([`softbody::world::ExternalStage`]) that does the coupling in every substep, and
//! steps Rapier once per substep, with the substep's length, so that the two worlds advance in
//! lockstep. The soft world's gravity is the one gravity of both. The world takes enough substeps
//! that neither a particle nor a rigid body's collider moves further than a collision radius in
//! one (the stage reports the rigid bodies' sweep).
//!
//! **Contacts.** In each substep, after the soft world's own collisions, each soft body's box of
//! predicted positions is looked up in Rapier's broad phase (its BVH, through its query pipeline),
//! widened by how far any rigid body can have moved since the BVH was built. Each collider found
//! is placed at its predicted pose at the end of the substep, and each particle inside its box is
//! tested as a ball of the body's collision radius against its shape with parry's contact query:
//! every shape parry has works (balls, cuboids, capsules, convex polygons and hulls, triangle
//! meshes, heightfields, compounds).
//!
//! **Impulses.** A penetrating particle is pushed out along the contact normal, in four passes,
//! the push shared between it and a dynamic rigid body by their inverse masses at the contact
//! point (the rigid body's split among all its contacts of the substep: mass splitting, so that a
//! hundred light particles under a box do not each treat it as theirs alone), the rigid body moved
//! by its share between passes. Coulomb friction limits the
//! relative tangential slide by μ times the normal push; restitution adds a normal push
//! proportional to the approach speed. Every positional correction `Δx` of a particle of mass `m`
//! changes its velocity by `Δx / h` (the soft world's velocity pass), and the rigid body receives
//! the opposite impulse, `−m Δx / h`, at the contact point: the momentum of the pair is kept. The
//! impulses act as a force over Rapier's step, as gravity does, so a box resting on a soft body
//! reads at rest. Fixed and moving colliders take no friction or restitution of their own: their
//! pushes go to the soft world's contact response ([`softbody::world::ExternalContacts`]), so a
//! soft body bounces off and rests on them exactly as on a static obstacle of the same shape.
//! Rapier's own cap on rigid speeds (400 units/s by default) is lifted
//! ([`dim2::Coupling::new`]): the substeps bound every collider's travel instead.
//! Fixed and kinematic bodies take no impulse, as the soft world's own obstacles.
//!
//! **Attachments** ([`dim2::Attachment`]) hold particles to points in a rigid body's frame or to
//! fixed points with a stiffness (the fraction of the gap closed per reference step of 1/60 s, as
//! a soft body's stiffness is, so the same at any substep count), after the soft bodies' pull;
//! the pull is shared and returned to the rigid body as an impulse on its velocity before
//! Rapier's step, so a hanging soft body pulls its rigid body down and a hinge makes no energy.
//!
//! **Holding by a point** ([`dim2::Hold`]): an app's pointer picks a rigid body by a point or a
//! ray ([`dim2::Coupling::pick`]) and takes hold of it there ([`dim2::Coupling::hold`]); each
//! substep then drives the held point's velocity towards the pointer, by impulses at that point,
//! so the body swings about it and pushes what it meets (and is pushed back) as any moving body.
//!
//! **Determinism.** Rapier runs single-threaded with its `enhanced-determinism` feature; the
//! contacts are found body by body (on the thread pool for large worlds) and applied in the order
//! of bodies, particles and colliders, so results are bit-identical run to run and for any thread
//! count.
//!
//! **Mirrored surfaces.** The soft world's walls and obstacles are the soft bodies' own; a scene
//! whose rigid bodies should meet them too asks for fixed colliders in their place
//! ([`Coupled::mirror_surfaces`](dim2::Coupled::mirror_surfaces)). Particles skip those mirrors.

mod desc;
#[cfg(feature = "rapier")]
pub mod dim2;
#[cfg(feature = "rapier")]
pub mod dim3;
mod error;
mod stats;

pub use desc::{
    CouplingOf, MAX_SHAPE_POINTS, RigidBodyDesc, RigidKind, RigidOutline, RigidShape, RigidState,
};
pub use error::CouplingError;
pub use stats::CouplingStats;
