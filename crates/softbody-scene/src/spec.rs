//! The scene file as written: serde types, with every field documented in `docs/scene-format.md`.
//!
//! These mirror the JSON one to one and reject unknown fields. Values are checked when a
//! [`Scene`](crate::Scene) is built from them, so that errors can name the field.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// A point or vector: `[x, y]` in a 2D scene, `[x, y, z]` in a 3D one.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Coords {
    /// `[x, y]`.
    Two([f64; 2]),
    /// `[x, y, z]`.
    Three([f64; 3]),
}

/// Reads `[x, y]` or `[x, y, z]` straight from the list, refusing a fourth number at once (an
/// untagged enum would first buffer the whole value, however long).
impl<'de> Deserialize<'de> for Coords {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Point;
        impl<'de> serde::de::Visitor<'de> for Point {
            type Value = Coords;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a point: [x, y] (or [x, y, z] in a 3D scene, \"dimensions\": 3)")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<Coords, A::Error> {
                let mut c = [0.0f64; 3];
                let mut n = 0;
                while let Some(v) = seq.next_element::<f64>()? {
                    if n == 3 {
                        return Err(serde::de::Error::invalid_length(4, &self));
                    }
                    c[n] = v;
                    n += 1;
                }
                match n {
                    2 => Ok(Coords::Two([c[0], c[1]])),
                    3 => Ok(Coords::Three(c)),
                    _ => Err(serde::de::Error::invalid_length(n, &self)),
                }
            }
        }
        d.deserialize_seq(Point)
    }
}

impl Coords {
    /// The components.
    pub fn components(&self) -> &[f64] {
        match self {
            Coords::Two(c) => c,
            Coords::Three(c) => c,
        }
    }
}

impl Default for Coords {
    fn default() -> Self {
        Coords::Two([0.0, 0.0])
    }
}

impl From<[f64; 2]> for Coords {
    fn from(c: [f64; 2]) -> Self {
        Coords::Two(c)
    }
}

impl From<[f64; 3]> for Coords {
    fn from(c: [f64; 3]) -> Self {
        Coords::Three(c)
    }
}

/// A whole scene file.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
    /// The bodies, at least one, at most [`MAX_BODIES`](crate::MAX_BODIES).
    #[serde(deserialize_with = "crate::bounded::bodies")]
    pub bodies: Vec<BodySpec>,
    /// 2 (default) or 3: the space the scene lives in, and the length of every point in it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dimensions: Option<u64>,
    /// `release` (default) or `continuous`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mode: Option<String>,
    /// Step interval in seconds (default 0.1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt: Option<f64>,
    /// Run exactly this many steps.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps: Option<u64>,
    /// Run until every body is at rest (or `max_steps`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub until_rest: Option<bool>,
    /// Cap for `until_rest` (default 100 000).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_steps: Option<u64>,
    /// How far from a particle a drag's `at` may be (default 12 world units).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pick_radius: Option<f64>,
    /// A free-form description, ignored by the simulation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Gravity `[gx, gy]`, world units/s² (default `[0, 0]`; falling is −y).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity: Option<Coords>,
    /// The walls: an axis-aligned box particles stay inside.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bounds: Option<BoundsSpec>,
    /// Rigid obstacles, static or moving.
    #[serde(
        default,
        skip_serializing_if = "Vec::is_empty",
        deserialize_with = "crate::bounded::obstacles"
    )]
    pub obstacles: Vec<ObstacleSpec>,
    /// Whether particles of different bodies collide (default false).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub particle_collisions: Option<bool>,
    /// Restitution of walls and obstacles in [0, 1] (default 0.2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub restitution: Option<f64>,
    /// Friction of contacts in [0, 1] (default 0.3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<f64>,
    /// Substeps per step, 1 … 64 (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub substeps: Option<u64>,
    /// Rigid bodies (Rapier's), pushed by the soft bodies and pushing them.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rigid_bodies: Vec<RigidBodySpec>,
    /// Particles held to a rigid body or in place.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub attachments: Vec<AttachmentSpec>,
    /// Projection passes over particle contacts per substep, 1 … 32 (default 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub collision_iterations: Option<u64>,
}

/// The walls' box.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundsSpec {
    /// The lower-left corner, world units.
    pub min: Coords,
    /// The upper-right corner, world units.
    pub max: Coords,
}

/// One obstacle.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    /// Its shape.
    pub shape: ShapeSpec,
    /// Its centre (default `[0, 0]`); polygon vertices are relative to it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<Coords>,
    /// Its turn, radians counter-clockwise (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle: Option<f64>,
    /// How it moves (default: it does not).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motion: Option<MotionSpec>,
    /// A blade (default false): the links of bodies it passes through break.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cuts: Option<bool>,
}

/// A shape: `type` is `circle` (`radius`), `box` (`half_extents`), `capsule` (`half_length`,
/// `radius`) or `polygon` (`vertices`, convex).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShapeSpec {
    /// `circle`, `box`, `capsule` or `polygon`.
    #[serde(rename = "type")]
    pub kind: String,
    /// Circle and capsule radius.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// Box half-width and half-height.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub half_extents: Option<Coords>,
    /// Capsule: half the length of its core segment (along its own x axis).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub half_length: Option<f64>,
    /// Polygon corners relative to the position.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::bounded::vertices"
    )]
    pub vertices: Option<Vec<Coords>>,
}

/// A scripted motion: `type` is `line` (`to`, `period`), `circle` (`centre`, `period`) or
/// `keyframes` (`keys`, `repeat`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionSpec {
    /// `line`, `circle` or `keyframes`.
    #[serde(rename = "type")]
    pub kind: String,
    /// Line: the far end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to: Option<Coords>,
    /// Circle: its centre.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centre: Option<Coords>,
    /// Line: seconds per round trip; circle: seconds per turn (negative: clockwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub period: Option<f64>,
    /// Keyframes: the keys, times from 0 increasing.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::bounded::keys"
    )]
    pub keys: Option<Vec<KeySpec>>,
    /// Keyframes: start again after the last key.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub repeat: Option<bool>,
}

/// One key of a keyframe path.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KeySpec {
    /// Seconds from the start.
    pub time: f64,
    /// The obstacle's centre.
    pub position: Coords,
    /// Its turn, radians (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle: Option<f64>,
}

/// Müller et al. 2005's plasticity constants.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlasticitySpec {
    /// `c_yield` (default 0.05).
    #[serde(default, rename = "yield", skip_serializing_if = "Option::is_none")]
    pub yield_strain: Option<f64>,
    /// `c_creep`, 1/s (default 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub creep: Option<f64>,
    /// `c_max` (default 0.5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
}

/// When a body's links break.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FractureSpec {
    /// The stretch past which a link breaks, relative to its rest length (default 0.5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strain: Option<f64>,
    /// With regions, the bend (radians) past which a link breaks (default 0: off).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<f64>,
    /// At most this many links break per step (default 32).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_breaks_per_step: Option<f64>,
    /// Pieces of fewer particles become single-particle debris (default 3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_piece: Option<f64>,
}

/// A cut: in 2D `from` and `to`, the ends of a segment; in 3D a blade, `point`, `normal` and
/// `half_size` (the rectangle's half-extents within its plane).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CutSpec {
    /// 2D: one end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from: Option<Coords>,
    /// 2D: the other end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to: Option<Coords>,
    /// 3D: the blade's centre.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point: Option<Coords>,
    /// 3D: the blade's normal.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal: Option<Coords>,
    /// 3D: half-extents `[u, v]` within the blade's plane.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub half_size: Option<[f64; 2]>,
}

/// Lattice regions.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RegionsSpec {
    /// Half-width `w` in lattice cells, 1 … 5.
    pub width: u64,
}

/// One body.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Where the particles come from.
    pub blueprint: BlueprintSpec,
    /// Particle spacing in world units (default 6).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spacing: Option<f64>,
    /// Rest centre of mass (default `[0, 0]` for grids; points stay where they are).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<Coords>,
    /// Per-particle masses, in particle order.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::bounded::particles"
    )]
    pub masses: Option<Vec<f64>>,
    /// Stiffness α in (0, 1].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
    /// Damping in [0, 1): the wobble's velocity lost per step (of all velocity in the release
    /// mode).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<f64>,
    /// Air drag in 1/s (default 0): the body's whole motion decays as `e^(−air_drag · t)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub air_drag: Option<f64>,
    /// `rigid` (default), `linear` or `quadratic`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deformation: Option<String>,
    /// β in [0, 1] for the linear and quadratic modes (default 0.5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beta: Option<f64>,
    /// `optimal` (default) or `average_angle`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<String>,
    /// Current (deformed) positions, one per particle, overriding the rest positions.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::bounded::particles"
    )]
    pub positions: Option<Vec<Coords>>,
    /// Drags applied in order after `positions`.
    #[serde(
        default,
        skip_serializing_if = "Vec::is_empty",
        deserialize_with = "crate::bounded::drags"
    )]
    pub drags: Vec<DragSpec>,
    /// Rest position tolerance, × spacing (default 1e-3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rest_position_tolerance: Option<f64>,
    /// Rest velocity tolerance, × spacing per second (default 1e-3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rest_velocity_tolerance: Option<f64>,
    /// Initial velocity of every particle `[vx, vy]`, world units/s (default `[0, 0]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<Coords>,
    /// Collision radius, × spacing (default 0.5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub collision_radius: Option<f64>,
    /// Whether the body's particles collide with each other (default false).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub self_collision: Option<bool>,
    /// Plasticity, off when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plasticity: Option<PlasticitySpec>,
    /// Lattice regions (FastLSM), off when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub regions: Option<RegionsSpec>,
    /// Fracture limits, off when absent (the body never breaks by itself).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fracture: Option<FractureSpec>,
    /// Cuts applied after `drags`, in order.
    #[serde(
        default,
        skip_serializing_if = "Vec::is_empty",
        deserialize_with = "crate::bounded::cuts"
    )]
    pub cuts: Vec<CutSpec>,
    /// A texture over the body: `checker`, `face`, or a PNG / JPEG file relative to the scene.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub texture: Option<String>,
}

/// Where a body's particles come from: exactly one of `builtin`, `grid`, `file`, `points`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlueprintSpec {
    /// `rectangle` (with `width`, `height`), `human`, `glass`, `glass_hollow`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub builtin: Option<String>,
    /// Rectangle columns.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<u64>,
    /// Rectangle rows.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<u64>,
    /// 3D: the depth in cells of a box, or of a 2D blueprint extruded into 3D.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth: Option<u64>,
    /// 3D: the radius in cells of a `sphere`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// Rows of the text format, one string per row.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::bounded::rows"
    )]
    pub grid: Option<Vec<String>>,
    /// A blueprint file, relative to the scene file's folder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// Explicit rest positions.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::bounded::particles"
    )]
    pub points: Option<Vec<Coords>>,
}

/// One drag: grab the particle nearest `at`, move it by `by`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DragSpec {
    /// Where the grab happens, world units.
    pub at: Coords,
    /// How far the grabbed particle moves.
    pub by: Coords,
    /// How the others follow (default `inverse_distance` with L = 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub falloff: Option<FalloffSpec>,
}

/// A falloff: a name (`"individual"`, `"inverse_distance"`, `"gaussian"`) or an object naming one
/// with its parameter (`{"gaussian": {"radius": 20}}`, `{"inverse_distance": {"length": 2}}`).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum FalloffSpec {
    /// Just the name, default parameter.
    Name(String),
    /// Name → parameters.
    WithParams(BTreeMap<String, FalloffParams>),
}

/// Reads a name or a map of one entry directly (an untagged enum would first buffer the whole
/// value, however large).
impl<'de> Deserialize<'de> for FalloffSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Falloff;
        impl<'de> serde::de::Visitor<'de> for Falloff {
            type Value = FalloffSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(
                    "a falloff name (\"individual\", \"inverse_distance\", \"gaussian\") or an object like {\"gaussian\": {\"radius\": 20}}",
                )
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<FalloffSpec, E> {
                Ok(FalloffSpec::Name(v.to_string()))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<FalloffSpec, A::Error> {
                let mut out = BTreeMap::new();
                while let Some((k, v)) = map.next_entry::<String, FalloffParams>()? {
                    if !out.is_empty() {
                        return Err(serde::de::Error::custom(
                            "a falloff object names one falloff",
                        ));
                    }
                    out.insert(k, v);
                }
                Ok(FalloffSpec::WithParams(out))
            }
        }
        d.deserialize_any(Falloff)
    }
}

/// A falloff's parameter.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FalloffParams {
    /// `inverse_distance`: L, world units.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length: Option<f64>,
    /// `gaussian`: r, world units.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
}

/// One rigid body (`docs/scene-format.md`, "Rigid bodies").
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidBodySpec {
    /// `dynamic` (default), `fixed` or `kinematic`.
    #[serde(rename = "type", default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<String>,
    /// Its shape: an obstacle's forms, or `convex`, `trimesh`, `heightfield`.
    pub shape: RigidShapeSpec,
    /// Its centre (default the origin).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<Coords>,
    /// 2D: its turn, radians counter-clockwise (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle: Option<f64>,
    /// 3D: its orientation as a quaternion `[x, y, z, w]` (default `[0, 0, 0, 1]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<[f64; 4]>,
    /// Its velocity, world units/s (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<Coords>,
    /// Radians/s: a number in 2D, `[x, y, z]` in 3D (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angular_velocity: Option<Spin>,
    /// Mass per unit area (volume in 3D), default 1; or give `mass`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
    /// The whole body's mass.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// Coulomb friction, at least 0 (default 0.5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<f64>,
    /// Restitution in [0, 1] (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub restitution: Option<f64>,
}

/// An angular velocity: a number (2D) or `[x, y, z]` (3D).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Spin {
    /// 2D: radians/s counter-clockwise.
    About(f64),
    /// 3D: the axis times radians/s.
    Axis([f64; 3]),
}

/// A rigid body's shape: `circle`, `box`, `capsule`, `polygon` (as obstacles), `convex` (the hull
/// of `points`), `trimesh` (`vertices`, `triangles`) or `heightfield` (`heights`, `scale`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidShapeSpec {
    /// The kind of shape.
    #[serde(rename = "type")]
    pub kind: String,
    /// Circle and capsule radius.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// Box half-extents.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub half_extents: Option<Coords>,
    /// Capsule: half the length of its core segment, along its own x axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub half_length: Option<f64>,
    /// Polygon corners, mesh vertices, or the points of a convex hull, in the body's frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertices: Option<Vec<Coords>>,
    /// Mesh triangles: three indices into `vertices` each.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub triangles: Option<Vec<[u32; 3]>>,
    /// Heightfield: heights along x (2D), or rows (along z) of them (3D).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heights: Option<Heights>,
    /// Heightfield: its width along x (and depth along z) and the factor of its heights.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<Coords>,
}

/// A heightfield's heights: one row (2D) or rows (3D).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Heights {
    /// Heights along x.
    Row(Vec<f64>),
    /// Rows of heights.
    Grid(Vec<Vec<f64>>),
}

/// Particles held to a rigid body or in place.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AttachmentSpec {
    /// The soft body, an index into `bodies`.
    pub body: usize,
    /// Where: the particles within `radius` of this point are held.
    pub at: Coords,
    /// World units, positive.
    pub radius: f64,
    /// The rigid body, an index into `rigid_bodies`; absent: the particles are pinned in place.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rigid_body: Option<usize>,
    /// The fraction of the gap closed per reference step of 1/60 s, in (0, 1] (default 1: the
    /// whole gap in every substep).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
}
