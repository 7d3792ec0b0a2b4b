//! The obstacle tool (`t`): place, move and delete rigid obstacles with the mouse.

use glam::Vec2;
use softbody::world::{Obstacle, Shape};

use softbody::{Dim2, World};

/// The shape the tool places.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum ObstacleKind {
    /// A circle of radius `size`.
    Circle,
    /// A square of half-side `size`.
    Box,
    /// A flat box twice as wide as `size`, turned a little.
    Plank,
    /// A capsule of half-length `size`.
    Capsule,
    /// A triangle of circumradius `size`.
    Triangle,
}

impl ObstacleKind {
    /// Every kind, for the panel.
    pub const ALL: [ObstacleKind; 5] = [
        ObstacleKind::Circle,
        ObstacleKind::Box,
        ObstacleKind::Plank,
        ObstacleKind::Capsule,
        ObstacleKind::Triangle,
    ];

    /// A short name.
    pub fn name(&self) -> &'static str {
        match self {
            ObstacleKind::Circle => "circle",
            ObstacleKind::Box => "box",
            ObstacleKind::Plank => "plank",
            ObstacleKind::Capsule => "capsule",
            ObstacleKind::Triangle => "triangle",
        }
    }

    /// The obstacle of this kind and `size` (world units) at `at`.
    ///
    /// # Errors
    /// A message for a size that is not positive and finite.
    pub fn build(&self, size: f32, at: Vec2) -> Result<Obstacle<softbody::Dim2>, String> {
        let e = |e: softbody::Error| e.to_string();
        let (shape, angle) = match self {
            ObstacleKind::Circle => (Shape::ball(size).map_err(e)?, 0.0),
            ObstacleKind::Box => (Shape::cuboid(Vec2::splat(size)).map_err(e)?, 0.0),
            ObstacleKind::Plank => (
                Shape::cuboid(Vec2::new(2.0 * size, 0.2 * size)).map_err(e)?,
                -0.25,
            ),
            ObstacleKind::Capsule => (Shape::capsule(size, 0.3 * size).map_err(e)?, 0.3),
            ObstacleKind::Triangle => {
                let corner = |k: f32| {
                    let a = std::f32::consts::FRAC_PI_2 + k * std::f32::consts::TAU / 3.0;
                    Vec2::new(a.cos(), a.sin()) * size
                };
                (
                    Shape::convex_polygon(vec![corner(0.0), corner(1.0), corner(2.0)])
                        .map_err(e)?,
                    0.0,
                )
            }
        };
        Obstacle::new(shape, at)
            .and_then(|o| o.with_angle(angle))
            .map_err(e)
    }
}

/// An obstacle held by the pointer: which, and where it was grabbed relative to its centre.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(super) struct HeldObstacle {
    pub index: usize,
    pub offset: Vec2,
}

/// The obstacle of `world` at world point `at`, within `slack` world units: the last placed
/// of those there (the one drawn on top).
pub(super) fn obstacle_at(world: &World<Dim2>, at: Vec2, slack: f32) -> Option<usize> {
    world
        .obstacles()
        .iter()
        .enumerate()
        .rev()
        .find(|(_, o)| o.distance(at).0 <= slack)
        .map(|(i, _)| i)
}
