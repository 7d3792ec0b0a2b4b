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
mod dims;
mod error;
pub mod files;
mod physics;
pub use physics::{coords, obstacle_spec, put_world};
mod result;
mod run;
mod scene;
mod spec;

pub use atomic::write_atomic;
pub use dims::{BUILTINS_3D, SceneDim};
pub use error::SceneError;
pub use result::{BodyResult, BodyTrace, ObstacleResult, RunResult};
pub use run::RunOptions;
pub use scene::{
    AnyBlueprint, BUILTIN_TEXTURES, Drag, Scene, Scene3, SceneOf, Stop, TextureSource,
    parse_any_blueprint, read_any_blueprint_file, read_blueprint_file, scene_dimensions,
};
pub use spec::{
    BlueprintSpec, BodySpec, BoundsSpec, Coords, DragSpec, FalloffSpec, KeySpec, MotionSpec,
    ObstacleSpec, PlasticitySpec, RegionsSpec, SceneSpec, ShapeSpec,
};

/// The most steps one run may take (`steps` or `max_steps`).
pub const MAX_STEPS: u64 = 100_000_000;

/// The largest scene file accepted, in bytes (256 MiB: room for `positions` of a million particles).
pub const MAX_SCENE_BYTES: u64 = 256 << 20;
