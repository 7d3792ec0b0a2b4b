//! Drawing a body's particles one by one, with gizmos.

use bevy::gizmos::config::GizmoConfigStore;
use bevy::prelude::*;

use crate::{BevyDim, SoftBody, SoftBodyParticles};

/// Draws a soft body's particles as gizmo circles (2D) or spheres (3D) every frame: the thesis's
/// own view, and the way to see a point set or a thin 3D body, which have no surface mesh. Needs
/// Bevy's gizmos drawn (`bevy_gizmos_render`); without gizmos nothing is drawn.
///
/// See also [`SoftBodyMesh`](crate::SoftBodyMesh).
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct SoftBodyPoints {
    /// Radius, world units.
    pub radius: f32,
    /// Colour.
    pub color: Color,
}

impl Default for SoftBodyPoints {
    fn default() -> Self {
        Self {
            radius: 1.0,
            color: Color::srgb(0.95, 0.35, 0.2),
        }
    }
}

pub(crate) fn build<D: BevyDim>(app: &mut App) {
    app.add_systems(
        PostUpdate,
        draw_points::<D>.run_if(resource_exists::<GizmoConfigStore>),
    );
}

fn draw_points<D: BevyDim>(
    mut gizmos: Gizmos,
    bodies: Query<(&SoftBodyParticles, &SoftBodyPoints), With<SoftBody<D>>>,
) {
    for (particles, points) in &bodies {
        for &p in &particles.positions {
            if D::N == 2 {
                gizmos.circle_2d(
                    Isometry2d::from_translation(p.truncate()),
                    points.radius,
                    points.color,
                );
            } else {
                gizmos.sphere(Isometry3d::from_translation(p), points.radius, points.color);
            }
        }
    }
}
