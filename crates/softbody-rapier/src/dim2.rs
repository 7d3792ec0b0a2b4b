//! 2D: [`softbody::Dim2`] bodies among [`rapier2d`]'s rigid bodies.
//!
//! Everything here is also in [`crate::dim3`], from the same source; only the few functions at
//! the bottom of this file, which convert vectors and shapes, differ.

pub use rapier2d as rapier;

use crate::CouplingError;
use rapier::math::{AngVector, Pose, Vector};
use rapier::prelude::{Collider, ColliderBuilder, RigidBody};
use softbody::world::Shape;

/// The dimension of this module's soft bodies.
pub type D = softbody::Dim2;

// The files under `shared/` are this module's and `dim3`'s alike, compiled once for each with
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
#[path = "shared/coupling.rs"]
mod coupling;
#[allow(clippy::duplicate_mod)]
#[path = "shared/hold.rs"]
mod hold;
#[allow(clippy::duplicate_mod)]
#[path = "shared/mirror.rs"]
mod mirror;
#[allow(clippy::duplicate_mod)]
#[path = "shared/rigid_bodies.rs"]
mod rigid_bodies;

pub use attachment::{Anchor, Attachment};
pub use coupled::Coupled;
pub use coupling::Coupling;
pub use hold::Hold;

/// Our vector as Rapier's.
pub fn to_rapier(v: glam::Vec2) -> Vector {
    Vector::new(v.x, v.y)
}

/// Rapier's vector as ours.
pub fn from_rapier(v: Vector) -> glam::Vec2 {
    glam::Vec2::new(v.x, v.y)
}

/// The pose of a soft world's obstacle at `position`, turned by `angle` radians.
pub fn pose_of(position: glam::Vec2, angle: f32) -> Pose {
    Pose::new(to_rapier(position), angle)
}

/// The torque impulse of an impulse `j` applied at offset `r` from a body's centre of mass.
fn torque(r: Vector, j: Vector) -> AngVector {
    r.perp_dot(j)
}

/// The inverse mass that a push along the unit vector `n` at offset `r` from the centre of mass
/// meets: `1/m + (r × n)ᵀ I⁻¹ (r × n)`, with the body's locked axes taken out.
fn inv_mass_along(body: &RigidBody, r: Vector, n: Vector) -> f32 {
    let m = body.mass_properties();
    let rn = r.perp_dot(n);
    n.dot(m.effective_inv_mass * n) + rn * m.effective_world_inv_inertia * rn
}

/// How a positional impulse `p` at offset `r` from the centre of mass moves a body: its centre
/// by `p/m` (locked axes left out) and its turn by `I⁻¹ (r × p)`.
fn displacement(body: &RigidBody, r: Vector, p: Vector) -> (Vector, AngVector) {
    let m = body.mass_properties();
    (
        m.effective_inv_mass * p,
        m.effective_world_inv_inertia * r.perp_dot(p),
    )
}

/// The speed of the point farthest from the centre, `radius` away, of a body turning at `angvel`.
fn spin_speed(angvel: AngVector, radius: f32) -> f32 {
    angvel.abs() * radius
}

/// The velocity, relative to the centre of mass, of the point at offset `r` of a body turning at
/// `angvel`.
fn spin_at(angvel: AngVector, r: Vector) -> Vector {
    Vector::new(-angvel * r.y, angvel * r.x)
}

/// A collider with the shape of an obstacle of the soft world (every shape has one).
fn obstacle_collider(shape: &Shape<D>) -> ColliderBuilder {
    match shape {
        Shape::Ball { radius } => ColliderBuilder::ball(*radius),
        Shape::Cuboid { half } => ColliderBuilder::cuboid(half.x, half.y),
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
    ColliderBuilder::cuboid(half.x, half.y)
}

/// Numbers per point.
const DIM: usize = 2;

/// A vector from `v` (2 finite numbers); `what` names it in the error.
fn vector_of(v: &[f32], what: &str) -> Result<Vector, CouplingError> {
    match v {
        [x, y] if x.is_finite() && y.is_finite() => Ok(Vector::new(*x, *y)),
        _ => Err(CouplingError::invalid(
            what,
            format!("{v:?}"),
            "2 finite numbers",
        )),
    }
}

/// A pose at `position` turned by `rotation` (`[angle]`).
fn pose_from(position: Vector, rotation: &[f32]) -> Result<Pose, CouplingError> {
    match rotation {
        [a] if a.is_finite() => Ok(Pose::new(position, *a)),
        _ => Err(CouplingError::invalid(
            "the rotation",
            format!("{rotation:?}"),
            "one finite angle in radians",
        )),
    }
}

/// An angular velocity from `[ω]`.
fn angvel_of(v: &[f32]) -> Result<AngVector, CouplingError> {
    match v {
        [w] if w.is_finite() => Ok(*w),
        _ => Err(CouplingError::invalid(
            "the angular velocity",
            format!("{v:?}"),
            "one finite number (radians/s)",
        )),
    }
}

/// A pose's rotation as numbers: `[angle]`.
fn rotation_out(pose: &Pose) -> Vec<f32> {
    vec![pose.rotation.angle()]
}

/// An angular velocity as numbers.
fn angvel_out(w: AngVector) -> Vec<f32> {
    vec![w]
}

/// A heightfield of one row of heights over the width `scale[0]`, heights times `scale[1]`.
fn heightfield_of(heights: &[Vec<f32>], scale: Vector) -> Result<ColliderBuilder, CouplingError> {
    match heights {
        [row] if row.len() >= 2 => Ok(ColliderBuilder::heightfield(row.clone(), scale)),
        _ => Err(CouplingError::invalid(
            "a heightfield's heights",
            format!("{} rows", heights.len()),
            "one row of at least 2 heights in 2D",
        )),
    }
}

/// A collider's outline in world coordinates: closed or open polylines.
fn outline_of(co: &Collider) -> Vec<(Vec<Vec<f32>>, bool)> {
    let pose = co.position();
    let shape = co.shape();
    let world = |ps: &[Vector]| -> Vec<Vec<f32>> {
        ps.iter()
            .map(|&p| {
                let w = pose.transform_point(p);
                vec![w.x, w.y]
            })
            .collect()
    };
    let arc = |c: Vector, r: f32, from: f32, to: f32, n: usize| -> Vec<Vector> {
        (0..=n)
            .map(|k| {
                let a = from + (to - from) * k as f32 / n as f32;
                c + Vector::new(a.cos(), a.sin()) * r
            })
            .collect()
    };
    if let Some(b) = shape.as_ball() {
        let mut ps = arc(Vector::ZERO, b.radius, 0.0, std::f32::consts::TAU, 32);
        ps.pop();
        return vec![(world(&ps), true)];
    }
    if let Some(c) = shape.as_cuboid() {
        let h = c.half_extents;
        let ps = [
            Vector::new(-h.x, -h.y),
            Vector::new(h.x, -h.y),
            Vector::new(h.x, h.y),
            Vector::new(-h.x, h.y),
        ];
        return vec![(world(&ps), true)];
    }
    if let Some(c) = shape.as_capsule() {
        let (a, b) = (c.segment.a, c.segment.b);
        let d = b - a;
        let angle = d.y.atan2(d.x);
        let half = std::f32::consts::FRAC_PI_2;
        let mut ps = arc(b, c.radius, angle - half, angle + half, 12);
        ps.extend(arc(a, c.radius, angle + half, angle + 3.0 * half, 12));
        return vec![(world(&ps), true)];
    }
    if let Some(p) = shape.as_convex_polygon() {
        return vec![(world(p.points()), true)];
    }
    if let Some(t) = shape.as_trimesh() {
        return t
            .triangles()
            .map(|t| (world(&[t.a, t.b, t.c]), true))
            .collect();
    }
    if let Some(h) = shape.as_heightfield() {
        return h.segments().map(|s| (world(&[s.a, s.b]), false)).collect();
    }
    if let Some(p) = shape.as_polyline() {
        return p.segments().map(|s| (world(&[s.a, s.b]), false)).collect();
    }
    let b = shape.compute_local_aabb();
    let ps = [
        b.mins,
        Vector::new(b.maxs.x, b.mins.y),
        b.maxs,
        Vector::new(b.mins.x, b.maxs.y),
    ];
    vec![(world(&ps), true)]
}
