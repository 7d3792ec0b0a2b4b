//! 3D: [`softbody::Dim3`] bodies among [`rapier3d`]'s rigid bodies.
//!
//! Everything here is also in [`crate::dim2`], from the same source; only the few functions at
//! the bottom of this file, which convert vectors and shapes, differ.

pub use rapier3d as rapier;

use crate::CouplingError;
use rapier::math::{AngVector, Pose, Vector};
use rapier::prelude::{Collider, ColliderBuilder, RigidBody};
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

/// How a positional impulse `p` at offset `r` from the centre of mass moves a body: its centre
/// by `p/m` (locked axes left out) and its turn by `I⁻¹ (r × p)`.
fn displacement(body: &RigidBody, r: Vector, p: Vector) -> (Vector, AngVector) {
    let m = body.mass_properties();
    (
        m.effective_inv_mass * p,
        m.effective_world_inv_inertia * r.cross(p),
    )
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

/// Numbers per point.
const DIM: usize = 3;

/// A vector from `v` (3 finite numbers); `what` names it in the error.
fn vector_of(v: &[f32], what: &str) -> Result<Vector, CouplingError> {
    match v {
        [x, y, z] if x.is_finite() && y.is_finite() && z.is_finite() => Ok(Vector::new(*x, *y, *z)),
        _ => Err(CouplingError::invalid(
            what,
            format!("{v:?}"),
            "3 finite numbers",
        )),
    }
}

/// A pose at `position` turned by `rotation` (a quaternion `[x, y, z, w]`, normalised).
fn pose_from(position: Vector, rotation: &[f32]) -> Result<Pose, CouplingError> {
    if let [x, y, z, w] = rotation {
        let q = rapier::math::Rotation::from_xyzw(*x, *y, *z, *w);
        let l = q.length();
        if l.is_finite() && l > 1e-6 {
            return Ok(Pose::from_parts(position, q * (1.0 / l)));
        }
    }
    Err(CouplingError::invalid(
        "the rotation",
        format!("{rotation:?}"),
        "a quaternion [x, y, z, w] of finite numbers, not zero",
    ))
}

/// An angular velocity from `[ωx, ωy, ωz]`.
fn angvel_of(v: &[f32]) -> Result<AngVector, CouplingError> {
    vector_of(v, "the angular velocity")
}

/// A pose's rotation as numbers: `[x, y, z, w]`.
fn rotation_out(pose: &Pose) -> Vec<f32> {
    pose.rotation.to_array().to_vec()
}

/// An angular velocity as numbers.
fn angvel_out(w: AngVector) -> Vec<f32> {
    w.to_array().to_vec()
}

/// A heightfield of rows (along z) of heights (along x) over `scale.x × scale.z`, heights times
/// `scale.y`.
fn heightfield_of(heights: &[Vec<f32>], scale: Vector) -> Result<ColliderBuilder, CouplingError> {
    let cols = heights.first().map_or(0, Vec::len);
    if heights.len() < 2 || cols < 2 || heights.iter().any(|r| r.len() != cols) {
        return Err(CouplingError::invalid(
            "a heightfield's heights",
            format!("{} rows", heights.len()),
            "at least 2 rows of the same length, at least 2 each, in 3D",
        ));
    }
    // Column-major: the element (row i, column j) at j × rows + i.
    let rows = heights.len();
    let mut data = vec![0.0; rows * cols];
    for (i, row) in heights.iter().enumerate() {
        for (j, &h) in row.iter().enumerate() {
            data[j * rows + i] = h;
        }
    }
    let grid = rapier::parry::utils::Array2::new(rows, cols, data);
    Ok(ColliderBuilder::heightfield(grid, scale))
}

/// A collider's outline in world coordinates: closed or open polylines.
fn outline_of(co: &Collider) -> Vec<(Vec<Vec<f32>>, bool)> {
    let pose = co.position();
    let shape = co.shape();
    let world = |ps: &[Vector]| -> Vec<Vec<f32>> {
        ps.iter()
            .map(|&p| pose.transform_point(p).to_array().to_vec())
            .collect()
    };
    let circle = |c: Vector, u: Vector, v: Vector, r: f32| -> Vec<Vector> {
        (0..24)
            .map(|k| {
                let a = std::f32::consts::TAU * k as f32 / 24.0;
                c + (u * a.cos() + v * a.sin()) * r
            })
            .collect()
    };
    let (x, y, z) = (Vector::X, Vector::Y, Vector::Z);
    if let Some(b) = shape.as_ball() {
        let r = b.radius;
        return [(x, y), (y, z), (z, x)]
            .iter()
            .map(|&(u, v)| (world(&circle(Vector::ZERO, u, v, r)), true))
            .collect();
    }
    let boxed = |lo: Vector, hi: Vector| -> Vec<(Vec<Vec<f32>>, bool)> {
        let c = |i: u32| {
            Vector::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            )
        };
        let mut lines = vec![
            (world(&[c(0), c(1), c(3), c(2)]), true),
            (world(&[c(4), c(5), c(7), c(6)]), true),
        ];
        for i in 0..4 {
            lines.push((world(&[c(i), c(i + 4)]), false));
        }
        lines
    };
    if let Some(c) = shape.as_cuboid() {
        return boxed(-c.half_extents, c.half_extents);
    }
    if let Some(c) = shape.as_capsule() {
        let (a, b, r) = (c.segment.a, c.segment.b, c.radius);
        let d = (b - a).normalize_or(Vector::X);
        let u = d.any_orthonormal_vector();
        let v = d.cross(u);
        let mut lines = vec![
            (world(&circle(a, u, v, r)), true),
            (world(&circle(b, u, v, r)), true),
        ];
        for w in [u, -u, v, -v] {
            lines.push((world(&[a + w * r, b + w * r]), false));
        }
        return lines;
    }
    if let Some(p) = shape.as_convex_polyhedron() {
        let pts = p.points();
        return p
            .edges()
            .iter()
            .map(|e| {
                let [i, j] = e.vertices;
                (world(&[pts[i as usize], pts[j as usize]]), false)
            })
            .collect();
    }
    if let Some(t) = shape.as_trimesh() {
        return t
            .triangles()
            .map(|t| (world(&[t.a, t.b, t.c]), true))
            .collect();
    }
    if let Some(h) = shape.as_heightfield() {
        return h
            .triangles()
            .map(|t| (world(&[t.a, t.b, t.c]), true))
            .collect();
    }
    let b = shape.compute_local_aabb();
    boxed(b.mins, b.maxs)
}
