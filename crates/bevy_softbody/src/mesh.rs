//! Drawing a body as a deforming mesh that any material can texture.

use bevy::asset::RenderAssetUsages;
use bevy::camera::primitives::Aabb;
use bevy::mesh::{Indices, PrimitiveTopology};
use bevy::prelude::*;

use crate::surface::Surface;
use crate::{BevyDim, SoftBody, SoftBodyParticles, SoftBodyWorld};

/// Draws a soft body as a mesh that follows its particles: put it on a [`SoftBody`] entity with a
/// material (`MeshMaterial2d` in 2D, `MeshMaterial3d` in 3D). The plugin makes the mesh asset when
/// the body is added and inserts the `Mesh2d` or `Mesh3d` that draws it; the mesh's texture
/// coordinates come from the rest shape, so a texture stays on the same part of the body however
/// it bends (see [`Surface`] for the mesh itself). Its vertices are in the entity's frame (its
/// translation and rotation, which the plugin moves with the body), and its bounding box is kept
/// up to date for culling and picking.
///
/// See also [`SoftBodyPoints`](crate::SoftBodyPoints), the particles drawn one by one.
#[derive(Component, Clone, Debug, Default)]
pub struct SoftBodyMesh {
    handle: Option<Handle<Mesh>>,
    surface: Surface,
    topology: (u64, usize, u64),
    /// The body's step count and transform when the mesh was last moved.
    drawn: Option<(u64, Transform)>,
}

impl SoftBodyMesh {
    /// The mesh asset, once made.
    pub fn handle(&self) -> Option<&Handle<Mesh>> {
        self.handle.as_ref()
    }

    /// The mesh's vertices, texture coordinates and triangles.
    pub fn surface(&self) -> &Surface {
        &self.surface
    }
}

pub(crate) fn build<D: BevyDim>(app: &mut App) {
    // Meshes are assets: without them (a headless app with no asset plugin) there is nothing to
    // draw into, and the system waits.
    app.add_systems(
        PostUpdate,
        sync_meshes::<D>.run_if(resource_exists::<Assets<Mesh>>),
    );
}

type Drawn<'a, D> = (
    Entity,
    &'a mut SoftBodyMesh,
    &'a SoftBodyParticles,
    &'a Transform,
    &'a SoftBody<D>,
);

/// Makes the meshes of bodies just added, and moves every mesh to its particles.
fn sync_meshes<D: BevyDim>(
    mut commands: Commands,
    mut bodies: Query<Drawn<D>>,
    world: Res<SoftBodyWorld<D>>,
    mut meshes: ResMut<Assets<Mesh>>,
) {
    for (entity, mut drawn, particles, transform, _) in &mut bodies {
        let Some(body) = world.body(entity) else {
            continue;
        };
        let topology = D::topology(body);
        if drawn.handle.is_none() || drawn.topology != topology {
            drawn.surface = D::surface(body);
            drawn.topology = topology;
            drawn.drawn = None;
        }
        let now = (particles.steps, *transform);
        if drawn.drawn == Some(now) {
            continue;
        }
        // The entity's frame without its scale (the physics never applies it): a scale other than
        // one still draws the mesh scaled about the body's centre, and a zero scale cannot make
        // the positions non-finite.
        let to_local = Transform::from_translation(transform.translation)
            .with_rotation(transform.rotation)
            .compute_affine()
            .inverse();
        let local: Vec<Vec3> = particles
            .positions
            .iter()
            .map(|&p| to_local.transform_point3(p))
            .collect();
        let positions = drawn.surface.positions(&local);
        let normals = drawn.surface.normals(&positions);
        let aabb = bounds(&positions);
        let mesh = match drawn.handle.as_ref().and_then(|h| meshes.get_mut(h)) {
            Some(mut mesh) => {
                if drawn.drawn.is_none() {
                    mesh.insert_indices(Indices::U32(drawn.surface.indices.clone()));
                    mesh.insert_attribute(Mesh::ATTRIBUTE_UV_0, drawn.surface.uv.clone());
                }
                mesh.insert_attribute(Mesh::ATTRIBUTE_POSITION, positions);
                mesh.insert_attribute(Mesh::ATTRIBUTE_NORMAL, normals);
                None
            }
            None => Some(
                Mesh::new(
                    PrimitiveTopology::TriangleList,
                    RenderAssetUsages::default(),
                )
                .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
                .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, normals)
                .with_inserted_attribute(Mesh::ATTRIBUTE_UV_0, drawn.surface.uv.clone())
                .with_inserted_indices(Indices::U32(drawn.surface.indices.clone())),
            ),
        };
        let mut entity = commands.entity(entity);
        if let Some(mesh) = mesh {
            let handle = meshes.add(mesh);
            entity.insert(D::mesh_component(handle.clone()));
            drawn.handle = Some(handle);
        }
        entity.insert(aabb);
        drawn.drawn = Some(now);
    }
}

/// The box around `positions` (an empty box at the origin for none).
fn bounds(positions: &[[f32; 3]]) -> Aabb {
    let (lo, hi) = positions.iter().fold(
        (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
        |(lo, hi), &p| (lo.min(Vec3::from_array(p)), hi.max(Vec3::from_array(p))),
    );
    if positions.is_empty() {
        Aabb::from_min_max(Vec3::ZERO, Vec3::ZERO)
    } else {
        Aabb::from_min_max(lo, hi)
    }
}
