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
    mut world: ResMut<SoftBodyWorld<D>>,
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
        // One particle is held at a time: a second pointer's grab lets the first go.
        if let Some(before) = drag.held {
            world.let_go(before.entity);
        }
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
    if !drag.enabled || moved.entity != entity || moved.event.button != drag.button {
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
    // The 2D and 3D plugins share the drag: each lets go of its own bodies only.
    if up.event.button == drag.button
        && drag.held.is_some_and(|h| h.entity == up.entity)
        && world.body(up.entity).is_some()
    {
        world.let_go(up.entity);
        drag.held = None;
    }
}

/// Where the ray through `pixel` (viewport coordinates) of `camera` meets the plane through `at`
/// (see [`drag_plane_hit`]).
pub fn pointer_target<D: BevyDim>(
    camera: &Camera,
    eye: &GlobalTransform,
    pixel: Vec2,
    at: Vec3,
) -> Option<Vec3> {
    let ray = camera.viewport_to_world(eye, pixel).ok()?;
    drag_plane_hit::<D>(ray, eye.forward(), at)
}

/// Where `ray` meets the plane a dragged particle at `at` moves in: the `xy` plane at `at`'s depth
/// in 2D, the plane facing the camera (whose view direction is `forward`) in 3D. `None` for a
/// ray along the plane or pointing away from it.
pub fn drag_plane_hit<D: BevyDim>(ray: Ray3d, forward: Dir3, at: Vec3) -> Option<Vec3> {
    let normal = if D::N == 2 { Dir3::Z } else { forward };
    let t = ray.intersect_plane(at, InfinitePlane3d { normal })?;
    Some(ray.get_point(t))
}

#[cfg(test)]
mod tests {
    use super::*;
    use softbody::{Dim2, Dim3};

    #[test]
    fn a_drag_ray_meets_the_body_s_plane() {
        // 2D: the xy plane at the particle's depth, whatever the camera looks along.
        let ray = Ray3d::new(Vec3::new(3.0, 4.0, 100.0), Dir3::NEG_Z);
        let hit = drag_plane_hit::<Dim2>(ray, Dir3::NEG_Z, Vec3::new(0.0, 0.0, 2.0)).unwrap();
        assert!(hit.distance(Vec3::new(3.0, 4.0, 2.0)) < 1e-5);
        // 3D: the plane through the particle facing the camera.
        let eye = Vec3::new(0.0, 0.0, 50.0);
        let forward = Dir3::NEG_Z;
        let ray = Ray3d::new(eye, Dir3::new(Vec3::new(0.1, 0.0, -1.0)).unwrap());
        let at = Vec3::new(0.0, 5.0, 10.0);
        let hit = drag_plane_hit::<Dim3>(ray, forward, at).unwrap();
        assert!(
            (hit.z - 10.0).abs() < 1e-4 && (hit.x - 4.0).abs() < 1e-4,
            "{hit}"
        );
        // A ray along the plane, or away from it, meets nothing.
        let along = Ray3d::new(eye, Dir3::X);
        assert!(drag_plane_hit::<Dim3>(along, forward, at).is_none());
        let away = Ray3d::new(eye, Dir3::Z);
        assert!(drag_plane_hit::<Dim3>(away, forward, at).is_none());
    }
}
