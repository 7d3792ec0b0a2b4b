//! The thesis's human figure as a textured jelly: drag it with the mouse, press `s` and it springs
//! back to its shape.
//!
//! `cargo run --release -p bevy_softbody --example jelly_2d`
//!
//! - drag: the grabbed particle follows the mouse, the rest of the body by the thesis's falloff;
//! - `q`: drag one particle alone (again: with the falloff);
//! - `s`: release: fit the rigid pose, fix the goals, spring back;
//! - `p`: show or hide the particles; `r`: the figure as built.

use bevy::picking::mesh_picking::MeshPickingPlugin;
use bevy::prelude::*;
use bevy_softbody::prelude::*;
use softbody::{BodyBuilder, Builtin, Falloff};

fn main() {
    App::new()
        .add_plugins((
            DefaultPlugins.set(WindowPlugin {
                primary_window: Some(Window {
                    title: title(false),
                    resolution: (960, 720).into(),
                    ..default()
                }),
                ..default()
            }),
            MeshPickingPlugin,
            SoftBodyPlugin2d::default(),
        ))
        .insert_resource(ClearColor(Color::srgb(0.12, 0.13, 0.16)))
        // The thesis's falloff, min(1, L / d), with L one particle spacing: the thesis measured d
        // in pixels with its particles a pixel or so apart.
        .insert_resource(SoftBodyDrag {
            falloff: SPREAD,
            ..default()
        })
        .add_systems(Startup, setup)
        .add_systems(Update, keys)
        .run();
}

/// Particle spacing, world units (pixels at the default zoom).
const SPACING: f32 = 16.0;
/// How the rest of the figure follows a dragged particle.
const SPREAD: Falloff = Falloff::InverseDistance { length: SPACING };

fn title(alone: bool) -> String {
    let drag = if alone {
        "one particle"
    } else {
        "with falloff"
    };
    format!(
        "softbody · jelly 2D — drag ({drag}) · q: one particle · s: release · p: particles · r: reset"
    )
}

#[derive(Component)]
struct Figure;

fn setup(
    mut commands: Commands,
    mut images: ResMut<Assets<Image>>,
    mut materials: ResMut<Assets<ColorMaterial>>,
) {
    commands.spawn(Camera2d);
    let face = images.add(bevy_softbody::image_of(&softbody_render::Texture::face()));
    // 21 × 31 particles one spacing apart: about 330 × 500 on screen.
    let figure = match BodyBuilder::builtin(Builtin::Human) {
        Ok(b) => b.spacing(SPACING).stiffness(0.5),
        Err(e) => {
            error!("the built-in figure: {e}");
            return;
        }
    };
    commands.spawn((
        Figure,
        SoftBody::new(figure),
        SoftBodyMesh::default(),
        MeshMaterial2d(materials.add(ColorMaterial::from(face))),
        Transform::from_xyz(0.0, -20.0, 0.0),
    ));
}

fn keys(
    input: Res<ButtonInput<KeyCode>>,
    mut world: ResMut<SoftBodyWorld<Dim2>>,
    mut drag: ResMut<SoftBodyDrag>,
    mut commands: Commands,
    figures: Query<(Entity, Option<&SoftBodyPoints>), With<Figure>>,
    mut windows: Query<&mut Window>,
) {
    if input.just_pressed(KeyCode::KeyS) {
        world.release_all();
    }
    if input.just_pressed(KeyCode::KeyQ) {
        let alone = drag.falloff != Falloff::Individual;
        drag.falloff = if alone { Falloff::Individual } else { SPREAD };
        for mut window in &mut windows {
            window.title = title(alone);
        }
    }
    for (entity, points) in &figures {
        if input.just_pressed(KeyCode::KeyR)
            && let Some(body) = world.body_mut(entity)
        {
            body.reset();
        }
        if input.just_pressed(KeyCode::KeyP) {
            if points.is_some() {
                commands.entity(entity).remove::<SoftBodyPoints>();
            } else {
                commands.entity(entity).insert(SoftBodyPoints {
                    radius: 3.0,
                    ..default()
                });
            }
        }
    }
}
