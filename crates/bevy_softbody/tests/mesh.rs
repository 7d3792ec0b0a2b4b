//! The mesh view in a headless app: the plugin makes a mesh for a body with `SoftBodyMesh`, inserts
//! the `Mesh2d` / `Mesh3d` that draws it, and keeps its vertices on the particles as the body
//! moves, with texture coordinates from the rest shape and an up-to-date bounding box.

#![allow(clippy::unwrap_used)]

use bevy::camera::primitives::Aabb;
use bevy::mesh::{MeshPlugin, VertexAttributeValues};
use bevy::prelude::*;
use bevy_softbody::prelude::*;
use softbody::body::VoxelBlueprint;
use softbody::{BodyBuilder, Builtin, Mode, WorldSettings};

fn app<D: bevy_softbody::BevyDim>(settings: WorldSettings<D>) -> App {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        AssetPlugin::default(),
        MeshPlugin,
        SoftBodyPlugin::<D>::default(),
    ));
    app.world_mut()
        .resource_mut::<SoftBodyWorld<D>>()
        .set_settings(settings)
        .unwrap();
    app
}

/// Spawns a body drawn with a mesh.
fn spawn_drawn<D: bevy_softbody::BevyDim>(
    app: &mut App,
    builder: BodyBuilder<D>,
    transform: Transform,
) -> Entity {
    app.world_mut()
        .spawn((SoftBody::new(builder), SoftBodyMesh::default(), transform))
        .id()
}

/// The mesh's vertices in world coordinates (through the entity's transform).
fn world_vertices(app: &App, entity: Entity, handle: &Handle<Mesh>) -> Vec<Vec3> {
    let mesh = app.world().resource::<Assets<Mesh>>().get(handle).unwrap();
    let Some(VertexAttributeValues::Float32x3(local)) = mesh.attribute(Mesh::ATTRIBUTE_POSITION)
    else {
        panic!("positions are Float32x3");
    };
    let transform = app.world().get::<Transform>(entity).unwrap();
    local
        .iter()
        .map(|&p| transform.transform_point(Vec3::from_array(p)))
        .collect()
}

fn step(app: &mut App, n: usize) {
    for _ in 0..n {
        app.world_mut().run_schedule(FixedUpdate);
    }
    app.update();
}

fn check_follows(app: &App, entity: Entity) -> Handle<Mesh> {
    let drawn = app.world().get::<SoftBodyMesh>(entity).unwrap();
    let handle = drawn.handle().unwrap().clone();
    let particles = app.world().get::<SoftBodyParticles>(entity).unwrap();
    let vertices = world_vertices(app, entity, &handle);
    assert_eq!(vertices.len(), drawn.surface().vertex_count());
    for (v, &i) in vertices.iter().zip(&drawn.surface().vertex_particle) {
        let p = particles.positions[i as usize];
        assert!(v.distance(p) < 1e-3, "vertex at {v}, particle at {p}");
    }
    let aabb = app.world().get::<Aabb>(entity).unwrap();
    let mesh = app.world().resource::<Assets<Mesh>>().get(&handle).unwrap();
    let Some(VertexAttributeValues::Float32x3(local)) = mesh.attribute(Mesh::ATTRIBUTE_POSITION)
    else {
        panic!("positions are Float32x3");
    };
    let (lo, hi) = (aabb.min(), aabb.max());
    for p in local {
        let p = Vec3::from_array(*p);
        assert!(p.cmpge(Vec3::from(lo) - 1e-4).all() && p.cmple(Vec3::from(hi) + 1e-4).all());
    }
    handle
}

#[test]
fn a_2d_body_s_mesh_is_made_drawn_with_mesh2d_and_follows_its_particles() {
    let mut app = app(WorldSettings::<Dim2> {
        gravity: [0.0, -200.0].into(),
        ..WorldSettings::default()
    });
    let builder = BodyBuilder::builtin(Builtin::Human)
        .unwrap()
        .spacing(3.0)
        .mode(Mode::Continuous);
    let entity = spawn_drawn(&mut app, builder, Transform::from_xyz(0.0, 0.0, 1.0));
    app.update();
    let handle = check_follows(&app, entity);
    assert_eq!(app.world().get::<Mesh2d>(entity).unwrap().0, handle);
    let mesh = app.world().resource::<Assets<Mesh>>().get(&handle).unwrap();
    let Some(VertexAttributeValues::Float32x2(uv)) = mesh.attribute(Mesh::ATTRIBUTE_UV_0) else {
        panic!("texture coordinates are Float32x2");
    };
    // The texture coordinates are the CPU renderer's, laid over the rest shape.
    let world = app.world().resource::<SoftBodyWorld<Dim2>>();
    let expected = softbody_render::Mesh::of(world.body(entity).unwrap()).uv;
    assert_eq!(*uv, expected);
    let before = uv.clone();
    assert!(mesh.indices().unwrap().len() > 3 * 100);
    // Falling: the vertices stay on the particles, the texture on the body.
    step(&mut app, 25);
    check_follows(&app, entity);
    let mesh = app.world().resource::<Assets<Mesh>>().get(&handle).unwrap();
    let Some(VertexAttributeValues::Float32x2(uv)) = mesh.attribute(Mesh::ATTRIBUTE_UV_0) else {
        panic!("texture coordinates are Float32x2");
    };
    assert_eq!(*uv, before);
    let y = app.world().get::<Transform>(entity).unwrap().translation.y;
    assert!(y < -10.0, "fell: {y}");
}

#[test]
fn a_3d_body_s_surface_mesh_follows_it_as_it_turns() {
    let mut app = app(WorldSettings::<Dim3>::default());
    let builder = BodyBuilder::voxels(&VoxelBlueprint::cuboid(4, 3, 3).unwrap())
        .spacing(5.0)
        .mode(Mode::Continuous);
    let entity = spawn_drawn(&mut app, builder, Transform::from_xyz(5.0, 20.0, -3.0));
    app.update();
    // Spin it about y: the transform turns with the fitted rotation, the mesh stays on the body.
    {
        let mut world = app.world_mut().resource_mut::<SoftBodyWorld<Dim3>>();
        let body = world.body_mut(entity).unwrap();
        let c = body.centre_of_mass();
        let v: Vec<glam::Vec3> = body
            .positions()
            .iter()
            .map(|p| {
                let r = p.as_dvec3() - c;
                glam::Vec3::new(r.z as f32, 0.0, -r.x as f32) * 2.0
            })
            .collect();
        body.set_velocities(&v).unwrap();
    }
    step(&mut app, 20);
    let handle = check_follows(&app, entity);
    assert_eq!(app.world().get::<Mesh3d>(entity).unwrap().0, handle);
    let turned = app.world().get::<Transform>(entity).unwrap().rotation;
    assert!(turned.angle_between(Quat::IDENTITY) > 0.3, "{turned:?}");
    let mesh = app.world().resource::<Assets<Mesh>>().get(&handle).unwrap();
    assert!(mesh.attribute(Mesh::ATTRIBUTE_NORMAL).is_some());
}
