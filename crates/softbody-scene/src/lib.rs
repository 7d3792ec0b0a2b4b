//! # softbody-scene
//!
//! Scenes: bodies, their deformations and a run, described in a JSON file (`docs/scene-format.md`),
//! loaded with every value checked, run headless, and written out as a JSON result. The app, the
//! command line, the tests and the benchmarks all read scenes through this crate, and the example
//! scenes live in one folder, `scenes/` at the top of the repository.
//!
//! ```
//! use softbody_scene::{Scene, RunOptions};
//! let json = r#"{
//!     "bodies": [{ "blueprint": { "builtin": "rectangle", "width": 6, "height": 4 },
//!                  "origin": [256, 256],
//!                  "drags": [{ "at": [271, 265], "by": [20, 10] }] }],
//!     "until_rest": true
//! }"#;
//! let mut scene = Scene::from_json(json, None).unwrap();
//! let result = scene.run(&RunOptions::default());
//! assert!(result.bodies[0].at_rest);
//! ```

mod atomic;
mod bounded;
pub use bounded::{MAX_CUTS, MAX_DRAGS};
mod convert;
mod dims;
mod error;
pub mod files;
mod limits;
pub use limits::{Limit, PAIRS, limits, limits_markdown};
mod outline_file;
pub use outline_file::{MAX_OUTLINE_BYTES, parse_outline, read_outline_file};
mod physics;
mod pieces;
pub use convert::shortest;
pub use physics::{coords, obstacle_spec, put_world};
pub use pieces::put_bodies;
mod read;
pub use read::{
    AnyBlueprint, parse_any_blueprint, read_any_blueprint_file, read_blueprint_file,
    scene_dimensions,
};
mod result;
mod rigid;
mod run;
mod scene;
mod spec;

pub use atomic::write_atomic;
pub use dims::{BUILTINS_3D, MAX_SPHERE_RADIUS, SceneDim};
pub use error::SceneError;
pub use result::{
    BodyResult, BodyTrace, ClippedResult, ObstacleResult, RigidBodyResult, RunResult,
};
pub use rigid::{AttachmentDesc, MAX_RIGID_BODIES, SceneRigid};
pub use run::RunOptions;
pub use scene::{
    AnyScene, BUILTIN_TEXTURES, Drag, MAX_DRAG_WORK, MAX_MASS_RATIO, MAX_TRACE_ENTRIES,
    MIN_PERIOD_STEPS, Scene, Scene3, SceneOf, Stop, TextureSource, falloff_of, load, world_of,
};
pub use spec::{
    AttachmentSpec, BlueprintSpec, BodySpec, BoundsSpec, Coords, CutSpec, DragSpec, FalloffSpec,
    FractureSpec, Heights, KeySpec, MotionSpec, ObstacleSpec, PlasticitySpec, RegionsSpec,
    RigidBodySpec, RigidShapeSpec, SceneSpec, ShapeSpec, Spin,
};

/// The most steps one run may take (`steps` or `max_steps`).
pub const MAX_STEPS: u64 = 100_000_000;

/// The largest scene file accepted, in bytes (64 MiB: room for `positions` of a million 3D
/// particles written as the app writes them). Reading a file takes memory in proportion to its
/// length (about three bytes per byte of a list of points), so this also bounds what a file costs
/// before a refusal.
pub const MAX_SCENE_BYTES: u64 = 64 << 20;

/// The most bodies a scene may have.
pub const MAX_BODIES: usize = 4096;

/// The most obstacles a scene may have.
pub const MAX_OBSTACLES: usize = 4096;

/// The most keys of one keyframe motion (the core's [`softbody::world::MAX_KEYFRAMES`]).
pub const MAX_KEYS: usize = softbody::world::MAX_KEYFRAMES;

/// The most particles a scene may have over all its bodies (2^24, one body's limit). Counted from
/// the blueprints before any body is built, so a refusal takes no time.
pub const MAX_SCENE_PARTICLES: usize = softbody::body::MAX_PARTICLES;

/// The most cells a scene's blueprint grids may have together (2^26, one grid's limit): what the
/// scene holds while it counts its particles.
pub const MAX_SCENE_CELLS: usize = softbody::body::MAX_CELLS;

/// The most particle-steps one run may take: particles × `substeps` × `steps` (or × `max_steps`),
/// 10^12 — about half an hour on two cores at the bench's speed.
pub const MAX_PARTICLE_STEPS: u64 = 1_000_000_000_000;
