//! The result of a headless run, as written to JSON.

use serde::{Deserialize, Serialize};

/// What `softbody simulate` writes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// Steps run.
    pub steps: u64,
    /// `steps × dt`.
    pub simulated_seconds: f64,
    /// Whether every body is at rest at the end.
    pub at_rest: bool,
    /// One entry per body, in scene order (a body that broke is one entry, its particles in
    /// their order in the scene).
    pub bodies: Vec<BodyResult>,
    /// Where each obstacle ended, in scene order (absent when there are none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<ObstacleResult>,
    /// Where each rigid body ended and how it moves, in scene order (absent when there are none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rigid_bodies: Vec<RigidBodyResult>,
    /// What the travel limit took over the run, when it took anything (absent otherwise): the
    /// world needed more than its most substeps and capped particle speeds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clipped: Option<ClippedResult>,
}

/// Speeds capped by the travel limit over a run (see `World::clipped`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClippedResult {
    /// Steps in which some speed was capped.
    pub steps: u64,
    /// Particle speeds capped, counted over every substep.
    pub particles: u64,
    /// The momentum removed, mass × world units/s.
    pub momentum: f64,
}

/// A rigid body at the end of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RigidBodyResult {
    /// Its centre (the body's origin).
    pub position: Vec<f32>,
    /// 2D: its turn, radians.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle: Option<f32>,
    /// 3D: its orientation, a unit quaternion `[x, y, z, w]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<[f32; 4]>,
    /// The velocity of its centre of mass.
    pub velocity: Vec<f32>,
    /// Radians/s: one number in 2D, three in 3D.
    pub angular_velocity: Vec<f32>,
}

/// An obstacle at the end of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObstacleResult {
    /// Its centre.
    pub position: Vec<f32>,
    /// Its turn, radians.
    pub angle: f32,
}

/// One body's result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BodyResult {
    /// Particle count.
    pub particles: usize,
    /// Final positions `[x, y]` (`[x, y, z]` in 3D), in particle order (the blueprint read row by
    /// row from the top, layer by layer in 3D, or the order of `points`).
    pub positions: Vec<Vec<f32>>,
    /// Final velocities, world units/s, in particle order.
    pub velocities: Vec<Vec<f32>>,
    /// Whether the body is at rest at the end.
    pub at_rest: bool,
    /// The step at which it came to rest (counted from 1 at the first step of the run), or null.
    pub rest_step: Option<u64>,
    /// Translation of the pose fitted to the final positions: centre of mass − rest centre of mass.
    pub translation: Vec<f64>,
    /// Rotation of that pose, radians: in 2D counter-clockwise, in (−π, π]; in 3D the angle of the
    /// rotation about its axis, in [0, π].
    pub rotation: f64,
    /// 3D only: the rotation as a unit quaternion `[w, x, y, z]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quaternion: Option<[f64; 4]>,
    /// The final centre of mass.
    pub centre_of_mass: Vec<f64>,
    /// The plastic state `Sp` (column-major, 4 numbers in 2D, 9 in 3D: the rest shape is `Sp q`),
    /// for plastic bodies.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plastic: Option<Vec<f64>>,
    /// The particle indices of each connected piece at the end (each ascending, pieces in the
    /// order of their first particle), for a body that can break (`fracture`, `cuts`, or a blade
    /// in the scene); absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pieces: Option<Vec<Vec<usize>>>,
    /// How many of its links broke, for a body that can break; absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub broken_links: Option<u64>,
    /// Per-step trace, with `--trace` (over all its pieces: kinetic energy summed, the largest
    /// distance to a goal).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trace: Option<BodyTrace>,
}

/// Per-step values of one body.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BodyTrace {
    /// `½ Σ m |v|²` after each step.
    pub kinetic_energy: Vec<f64>,
    /// The largest particle distance to its goal after each step.
    pub max_goal_distance: Vec<f32>,
}

impl RunResult {
    /// The result as compact JSON on one line (with a final newline).
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string(self).expect("results always serialise");
        s.push('\n');
        s
    }

    /// The result as indented JSON.
    pub fn to_json_pretty(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("results always serialise");
        s.push('\n');
        s
    }
}
