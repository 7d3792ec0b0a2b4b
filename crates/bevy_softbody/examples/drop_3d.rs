//! Soft boxes dropped on a floor, lit, under a camera: they fall, bounce, squash and settle.
//!
//! `cargo run --release -p bevy_softbody --example drop_3d`
//!
//! - drag a box: the grabbed particle is held at the mouse and the box swings after it;
//! - `space`: drop another box; `r`: drop them all again; `p`: show or hide the particles.

use bevy::core_pipeline::tonemapping::Tonemapping;
use bevy::picking::mesh_picking::MeshPickingPlugin;
use bevy::prelude::*;
use bevy_softbody::prelude::*;
use softbody::body::VoxelBlueprint;
use softbody::{BodyBuilder, Mode};

/// The room: a floor at `y = 0` and walls `HALF` from the centre.
const HALF: f32 = 150.0;

fn main() {
    let mut world = SoftBodyWorld::<Dim3>::default();
    let room = world
        .set_gravity(Vec3::new(0.0, -400.0, 0.0))
        .and_then(|()| world.set_walls(Vec3::new(-HALF, 0.0, -HALF), Vec3::new(HALF, 600.0, HALF)));
    if let Err(e) = room {
        eprintln!("the room: {e}");
        return;
    }
    world.set_particle_collisions(true);
    App::new()
        .add_plugins((
            DefaultPlugins.set(WindowPlugin {
                primary_window: Some(Window {
                    title:
                        "softbody · drop 3D — drag a box · space: another · r: again · p: particles"
                            .into(),
                    resolution: (1024, 720).into(),
                    ..default()
                }),
                ..default()
            }),
            MeshPickingPlugin,
            SoftBodyPlugin3d::default(),
        ))
        .insert_resource(world)
        .insert_resource(ClearColor(Color::srgb(0.55, 0.65, 0.78)))
        .init_resource::<Drops>()
        .add_systems(Startup, setup)
        .add_systems(Update, keys)
        .run();
}

/// What a new box is drawn with, and how many have fallen.
#[derive(Resource, Default)]
struct Drops {
    materials: Vec<Handle<StandardMaterial>>,
    count: usize,
}

#[derive(Component)]
struct Dropped;

fn setup(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    mut images: ResMut<Assets<Image>>,
    mut drops: ResMut<Drops>,
) {
    commands.spawn((
        Camera3d::default(),
        // The tonemappers that need lookup tables are left out of the build.
        Tonemapping::Reinhard,
        Transform::from_xyz(0.0, 220.0, 420.0).looking_at(Vec3::new(0.0, 40.0, 0.0), Vec3::Y),
    ));
    commands.spawn((
        DirectionalLight {
            illuminance: 9_000.0,
            shadow_maps_enabled: true,
            ..default()
        },
        Transform::from_xyz(120.0, 300.0, 160.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    commands.spawn((
        Mesh3d(meshes.add(Plane3d::default().mesh().size(2.0 * HALF, 2.0 * HALF))),
        MeshMaterial3d(materials.add(Color::srgb(0.35, 0.42, 0.33))),
    ));
    let checker = images.add(bevy_softbody::image_of(&softbody_render::Texture::checker(
        4,
    )));
    drops.materials = [
        Color::srgb(1.0, 0.55, 0.45),
        Color::srgb(0.55, 0.8, 1.0),
        Color::srgb(0.75, 1.0, 0.5),
        Color::srgb(1.0, 0.9, 0.45),
    ]
    .into_iter()
    .map(|tint| {
        materials.add(StandardMaterial {
            base_color: tint,
            base_color_texture: Some(checker.clone()),
            perceptual_roughness: 0.6,
            ..default()
        })
    })
    .collect();
    for _ in 0..4 {
        drop_box(&mut commands, &mut drops);
    }
}

/// Drops one more box, from a height and place that change with each.
fn drop_box(commands: &mut Commands, drops: &mut Drops) {
    let k = drops.count;
    drops.count += 1;
    let size = [(5, 5, 5), (7, 4, 4), (4, 6, 4), (6, 3, 6)][k % 4];
    let Ok(voxels) = VoxelBlueprint::cuboid(size.0, size.1, size.2) else {
        return;
    };
    let builder = BodyBuilder::voxels(&voxels)
        .spacing(10.0)
        .stiffness(0.35)
        .damping(0.02)
        .mode(Mode::Continuous);
    let x = [-60.0, 50.0, -10.0, 80.0, -90.0][k % 5];
    let z = [20.0, -40.0, 60.0, 0.0, -70.0][k % 5];
    let turn = Quat::from_euler(EulerRot::XYZ, 0.3 * k as f32, 0.7 * k as f32, 0.2);
    let Some(material) = drops
        .materials
        .get(k % drops.materials.len().max(1))
        .cloned()
    else {
        return;
    };
    commands.spawn((
        Dropped,
        SoftBody::new(builder),
        SoftBodyMesh::default(),
        MeshMaterial3d(material),
        Transform::from_xyz(x, 120.0 + 70.0 * (k % 4) as f32, z).with_rotation(turn),
    ));
}

fn keys(
    input: Res<ButtonInput<KeyCode>>,
    mut commands: Commands,
    mut drops: ResMut<Drops>,
    boxes: Query<(Entity, Option<&SoftBodyPoints>), With<Dropped>>,
) {
    if input.just_pressed(KeyCode::Space) {
        drop_box(&mut commands, &mut drops);
    }
    if input.just_pressed(KeyCode::KeyR) {
        let n = boxes.iter().count();
        for (entity, _) in &boxes {
            commands.entity(entity).despawn();
        }
        drops.count = 0;
        for _ in 0..n.max(1) {
            drop_box(&mut commands, &mut drops);
        }
    }
    if input.just_pressed(KeyCode::KeyP) {
        for (entity, points) in &boxes {
            if points.is_some() {
                commands.entity(entity).remove::<SoftBodyPoints>();
            } else {
                commands.entity(entity).insert(SoftBodyPoints {
                    radius: 2.0,
                    ..default()
                });
            }
        }
    }
}
