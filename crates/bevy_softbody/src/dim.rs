//! What the plugin needs to know of a dimension: how its vectors and rotations become Bevy's, and
//! which mesh component draws it.
//!
//! The core uses its own `glam`; Bevy uses another version. Values cross between them as plain
//! `f32` components, never by casting one library's types into the other's.

use bevy::ecs::bundle::Bundle;
use bevy::math::{Quat, Vec3};
use bevy::prelude::{Handle, Mesh, Mesh2d, Mesh3d};
use softbody::{Body, Dim, Dim2, Dim3};

use crate::surface::Surface;

/// A dimension the plugin runs in: [`Dim2`] (bodies in the `xy` plane, drawn with [`Mesh2d`]) or
/// [`Dim3`] (drawn with [`Mesh3d`]). Sealed: the two are all there is.
pub trait BevyDim: Dim + private::Sealed + Send + Sync + 'static {
    /// The core vector as Bevy's `Vec3`; a 2D vector lies at `z = 0`.
    fn to_vec3(v: Self::Vector) -> Vec3;
    /// Bevy's `Vec3` as the core's vector; 2D drops `z`.
    fn from_vec3(v: Vec3) -> Self::Vector;
    /// A core rotation as a quaternion (2D: about `z`).
    fn to_quat(r: Self::Rotation) -> Quat;
    /// The part of a quaternion the dimension can turn by, as a core rotation: in 2D the twist
    /// about `z` (a tilt about `x` or `y` is dropped), in 3D all of it.
    fn from_quat(r: Quat) -> Self::Rotation;
    /// `v` turned by [`BevyDim::from_quat`]`(r)`.
    fn turn(r: Quat, v: Self::Vector) -> Self::Vector;
    /// The render mesh over the body's particles (see [`Surface`]).
    fn surface(body: &Body<Self>) -> Surface;
    /// What the mesh's topology depends on (the body's key, its particle count and broken links):
    /// when it changes (the body was replaced, or tore), the mesh is rebuilt.
    fn topology(body: &Body<Self>) -> (u64, usize, u64);
    /// The component that draws `mesh` in this dimension.
    fn mesh_component(mesh: Handle<Mesh>) -> impl Bundle;
}

mod private {
    pub trait Sealed {}
    impl Sealed for softbody::Dim2 {}
    impl Sealed for softbody::Dim3 {}
}

impl BevyDim for Dim2 {
    fn to_vec3(v: glam::Vec2) -> Vec3 {
        Vec3::new(v.x, v.y, 0.0)
    }
    fn from_vec3(v: Vec3) -> glam::Vec2 {
        glam::Vec2::new(v.x, v.y)
    }
    fn to_quat(r: f32) -> Quat {
        Quat::from_rotation_z(r)
    }
    fn from_quat(r: Quat) -> f32 {
        // The twist about z of r = (x, y, z, w): the angle 2 atan2(z, w).
        2.0 * r.z.atan2(r.w)
    }
    fn turn(r: Quat, v: glam::Vec2) -> glam::Vec2 {
        glam::Vec2::from_angle(Self::from_quat(r)).rotate(v)
    }
    fn surface(body: &Body<Dim2>) -> Surface {
        Surface::flat(body)
    }
    fn topology(body: &Body<Dim2>) -> (u64, usize, u64) {
        let (len, broken) = softbody_render::Mesh::topology(body);
        (body.key(), len, broken)
    }
    fn mesh_component(mesh: Handle<Mesh>) -> impl Bundle {
        Mesh2d(mesh)
    }
}

impl BevyDim for Dim3 {
    fn to_vec3(v: glam::Vec3) -> Vec3 {
        Vec3::new(v.x, v.y, v.z)
    }
    fn from_vec3(v: Vec3) -> glam::Vec3 {
        glam::Vec3::new(v.x, v.y, v.z)
    }
    fn to_quat(r: glam::DQuat) -> Quat {
        Quat::from_xyzw(r.x as f32, r.y as f32, r.z as f32, r.w as f32).normalize()
    }
    fn from_quat(r: Quat) -> glam::DQuat {
        let r = r.normalize();
        glam::DQuat::from_xyzw(
            f64::from(r.x),
            f64::from(r.y),
            f64::from(r.z),
            f64::from(r.w),
        )
    }
    fn turn(r: Quat, v: glam::Vec3) -> glam::Vec3 {
        Self::from_vec3(r.normalize() * Self::to_vec3(v))
    }
    fn surface(body: &Body<Dim3>) -> Surface {
        Surface::voxel(body)
    }
    fn topology(body: &Body<Dim3>) -> (u64, usize, u64) {
        (body.key(), body.len(), body.broken_links())
    }
    fn mesh_component(mesh: Handle<Mesh>) -> impl Bundle {
        Mesh3d(mesh)
    }
}
