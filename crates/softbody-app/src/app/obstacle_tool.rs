//! The obstacle tool (`t`): place, move and delete rigid obstacles with the mouse.

use glam::Vec2;
use softbody::world::{Obstacle, Shape};

use super::state::{SoftbodyApp, Tool};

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

impl SoftbodyApp {
    /// Turns the obstacle tool on or off (`t`).
    pub fn toggle_obstacle_tool(&mut self) {
        self.tool = if self.tool == Tool::Obstacle {
            Tool::Grab
        } else {
            Tool::Obstacle
        };
        self.held_obstacle = None;
        self.say(if self.tool == Tool::Obstacle {
            "obstacle tool (t): click to place, drag to move, right-click or Delete to remove"
        } else {
            "obstacle tool off (t): drag particles again"
        });
    }

    /// The obstacle under world point `at` (within `slack` world units of its surface), the most
    /// recently placed first.
    pub fn obstacle_at(&self, at: Vec2, slack: f32) -> Option<usize> {
        self.world
            .obstacles()
            .iter()
            .enumerate()
            .rev()
            .find(|(_, o)| o.distance(at).0 <= slack)
            .map(|(i, _)| i)
    }

    /// A press with the tool at world point `at`: grabs the obstacle there, or places a new one.
    pub fn tool_press(&mut self, at: Vec2, scale: f32) {
        if let Some(index) = self.obstacle_at(at, 3.0 / scale.max(1e-6)) {
            let offset = at - self.world.obstacles()[index].position();
            self.held_obstacle = Some(HeldObstacle { index, offset });
            return;
        }
        match self.settings_obstacle().build(self.obstacle_size, at) {
            Ok(o) => {
                let index = self.world.add_obstacle(o);
                self.held_obstacle = Some(HeldObstacle {
                    index,
                    offset: Vec2::ZERO,
                });
                self.apply_physics();
                self.say(format!(
                    "placed a {}; {} obstacles",
                    self.obstacle_kind.name(),
                    self.world.obstacles().len()
                ));
            }
            Err(e) => self.complain(e),
        }
    }

    fn settings_obstacle(&self) -> ObstacleKind {
        self.obstacle_kind
    }

    /// The pointer moved to `at` with an obstacle held: it travels there over the next step,
    /// pushing bodies out of its way.
    pub fn tool_drag(&mut self, at: Vec2) {
        let Some(held) = self.held_obstacle else {
            return;
        };
        if let Some(o) = self.world.obstacles_mut().get_mut(held.index)
            && let Err(e) = o.move_to(at - held.offset)
        {
            self.complain(e.to_string());
        }
    }

    /// The pointer let go of the held obstacle.
    pub fn tool_release(&mut self) {
        self.held_obstacle = None;
    }

    /// Removes the obstacle under `at`, if any; returns whether one was removed.
    pub fn delete_obstacle_at(&mut self, at: Vec2, scale: f32) -> bool {
        let Some(index) = self.obstacle_at(at, 3.0 / scale.max(1e-6)) else {
            return false;
        };
        self.world.remove_obstacle(index);
        self.held_obstacle = None;
        self.say(format!(
            "removed an obstacle; {} left",
            self.world.obstacles().len()
        ));
        true
    }

    /// Removes every obstacle.
    pub fn clear_obstacles(&mut self) {
        while self.world.remove_obstacle(0).is_some() {}
        self.held_obstacle = None;
    }
}
