//! 3D: [`softbody::Dim3`] bodies among [`rapier3d`]'s rigid bodies.
//!
//! Everything here is also in [`crate::dim2`], from the same source; only the few functions at
//! the bottom of this file, which convert vectors and shapes, differ.

pub use rapier3d as rapier;

use rapier::math::{AngVector, Pose, Vector};
use rapier::prelude::{ColliderBuilder, RigidBody};
use softbody::world::Shape;

/// The dimension of this module's soft bodies.
pub type D = softbody::Dim3;

// The files under `shared/` are this module's and `dim2`'s alike, compiled once for each with
// `D` and `rapier` of its dimension (rapier's own way of one source for two dimensions).
#[allow(clippy::duplicate_mod)]
#[path = "shared/attachment.rs"]
mod attachment;
#[allow(clippy::duplicate_mod)]
#[path = "shared/contacts.rs"]
mod contacts;
#[allow(clippy::duplicate_mod)]
#[path = "shared/coupled.rs"]
mod coupled;
#[allow(clippy::duplicate_mod)]
#[path = "shared/mirror.rs"]
mod mirror;

pub use attachment::{Anchor, Attachment};
pub use coupled::Coupled;

/// Our vector as Rapier's.
pub fn to_rapier(v: glam::Vec3) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// Rapier's vector as ours.
pub fn from_rapier(v: Vector) -> glam::Vec3 {
    glam::Vec3::new(v.x, v.y, v.z)
}

/// The pose of a soft world's obstacle at `position`, turned by `angle` radians about the z axis.
pub fn pose_of(position: glam::Vec3, angle: f32) -> Pose {
    Pose::from_parts(
        to_rapier(position),
        rapier::math::Rotation::from_rotation_z(angle),
    )
}

/// The torque impulse of an impulse `j` applied at offset `r` from a body's centre of mass.
fn torque(r: Vector, j: Vector) -> AngVector {
    r.cross(j)
}

/// The inverse mass that a push along the unit vector `n` at offset `r` from the centre of mass
/// meets: `1/m + (r × n)ᵀ I⁻¹ (r × n)`, with the body's locked axes taken out.
fn inv_mass_along(body: &RigidBody, r: Vector, n: Vector) -> f32 {
    let m = body.mass_properties();
    let rn = r.cross(n);
    n.dot(m.effective_inv_mass * n) + rn.dot(m.effective_world_inv_inertia * rn)
}

/// The speed of the point farthest from the centre, `radius` away, of a body turning at `angvel`.
fn spin_speed(angvel: AngVector, radius: f32) -> f32 {
    angvel.length() * radius
}

/// The velocity, relative to the centre of mass, of the point at offset `r` of a body turning at
/// `angvel`.
fn spin_at(angvel: AngVector, r: Vector) -> Vector {
    angvel.cross(r)
}

/// A collider with the shape of an obstacle of the soft world (every shape has one).
fn obstacle_collider(shape: &Shape<D>) -> ColliderBuilder {
    match shape {
        Shape::Ball { radius } => ColliderBuilder::ball(*radius),
        Shape::Cuboid { half } => ColliderBuilder::cuboid(half.x, half.y, half.z),
        Shape::Capsule {
            half_length,
            radius,
        } => ColliderBuilder::capsule_x(*half_length, *radius),
        Shape::Convex { vertices, .. } => {
            let points: Vec<Vector> = vertices.iter().map(|&v| to_rapier(v)).collect();
            ColliderBuilder::convex_hull(&points)
                .unwrap_or_else(|| ColliderBuilder::ball(shape.bounding_radius()))
        }
    }
}

/// A box collider of half-extents `half`.
fn cuboid(half: Vector) -> ColliderBuilder {
    ColliderBuilder::cuboid(half.x, half.y, half.z)
}
