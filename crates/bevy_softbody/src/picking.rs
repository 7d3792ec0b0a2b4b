//! Dragging particles with the mouse, through Bevy's picking.
//!
//! A press on a body's mesh grabs the particle nearest the point hit. While the pointer drags,
//! the particle is moved to where the pointer's ray meets a plane through the particle: the
//! body's own plane in 2D, the plane facing the camera in 3D. What the move does depends on the
//! body's mode, as in the app: a release-mode body deforms (other particles follow by the
//! [`SoftBodyDrag::falloff`]) and stays deformed until released (`s` in the examples); a
//! continuous-mode body has the particle held, and swings after it, until the button is let go.

use bevy::picking::events::{Drag, DragEnd, DragStart, Pointer};
use bevy::picking::pointer::PointerButton;
use bevy::prelude::*;
use softbody::Falloff;

use crate::{BevyDim, SoftBodyParticles, SoftBodyWorld};

/// How the mouse drags soft bodies, and what it holds now. The plugin inserts the default; change
/// it as a resource.
#[derive(Resource, Clone, Debug)]
pub struct SoftBodyDrag {
    /// Whether dragging is on.
    pub enabled: bool,
    /// The button that drags.
    pub button: PointerButton,
    /// How the rest of a release-mode body follows the grabbed particle (the thesis's falloff by
    /// default; [`Falloff::Individual`] is its `q`).
    pub falloff: Falloff,
    /// The grab takes the particle nearest the point hit within this many particle spacings (the
    /// nearest of all where none is that near).
    pub reach: f32,
    /// What is held now.
    pub held: Option<Held>,
}

/// A particle held by the mouse.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Held {
    /// The body's entity.
    pub entity: Entity,
    /// The particle.
    pub particle: usize,
    /// The camera the body was grabbed through: the pointer's rays come from it.
    pub camera: Entity,
}

impl Default for SoftBodyDrag {
    fn default() -> Self {
        Self {
            enabled: true,
            button: PointerButton::Primary,
            falloff: Falloff::default(),
            reach: 2.0,
            held: None,
        }
    }
}

pub(crate) fn build<D: BevyDim>(app: &mut App) {
    app.init_resource::<SoftBodyDrag>()
        .add_observer(grab::<D>)
        .add_observer(pull::<D>)
        .add_observer(let_go::<D>);
}

fn grab<D: BevyDim>(
    press: On<Pointer<DragStart>>,
    mut drag: ResMut<SoftBodyDrag>,
    world: Res<SoftBodyWorld<D>>,
) {
    let entity = press.entity;
    if !drag.enabled || press.event.button != drag.button {
        return;
    }
    let (Some(body), Some(at)) = (world.body(entity), press.event.hit.position) else {
        return;
    };
    let reach = drag.reach * body.spacing();
    if let Some(particle) = world.grab(entity, at, reach) {
        drag.held = Some(Held {
            entity,
            particle,
            camera: press.event.hit.camera,
        });
    }
}

fn pull<D: BevyDim>(
    moved: On<Pointer<Drag>>,
    drag: Res<SoftBodyDrag>,
    cameras: Query<(&Camera, &GlobalTransform)>,
    particles: Query<&SoftBodyParticles>,
    mut world: ResMut<SoftBodyWorld<D>>,
) {
    let Some(Held {
        entity,
        particle,
        camera,
    }) = drag.held
    else {
        return;
    };
    if moved.entity != entity || moved.event.button != drag.button {
        return;
    }
    let Some(&at) = particles
        .get(entity)
        .ok()
        .and_then(|p| p.positions.get(particle))
    else {
        return;
    };
    let Ok((camera, eye)) = cameras.get(camera) else {
        return;
    };
    let Some(target) = pointer_target::<D>(camera, eye, moved.pointer_location.position, at) else {
        return;
    };
    if let Err(e) = world.drag_to(entity, particle, target, drag.falloff) {
        warn!("dragging soft body {entity}: {e}");
    }
}

fn let_go<D: BevyDim>(
    up: On<Pointer<DragEnd>>,
    mut drag: ResMut<SoftBodyDrag>,
    mut world: ResMut<SoftBodyWorld<D>>,
) {
    if drag.held.is_some_and(|h| h.entity == up.entity) {
        world.let_go(up.entity);
        drag.held = None;
    }
}

/// Where the ray through `pixel` (viewport coordinates) of `camera` meets the plane through `at`:
/// the `xy` plane at `at`'s depth in 2D, the plane facing the camera in 3D.
pub fn pointer_target<D: BevyDim>(
    camera: &Camera,
    eye: &GlobalTransform,
    pixel: Vec2,
    at: Vec3,
) -> Option<Vec3> {
    let ray = camera.viewport_to_world(eye, pixel).ok()?;
    let normal = if D::N == 2 {
        Vec3::Z
    } else {
        eye.forward().as_vec3()
    };
    let t = ray.intersect_plane(at, InfinitePlane3d::new(normal))?;
    Some(ray.get_point(t))
}
