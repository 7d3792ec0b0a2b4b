//! A checked, ready-to-run scene.

use std::path::{Path, PathBuf};

use softbody::params::{DT, PICK_RADIUS, SPACING};
use softbody::{
    Body, BodyBuilder, Deformation, Dim, Dim2, Dim3, Error, Falloff, Mode, RestTolerance,
    RotationEstimator, World,
};

use crate::convert::{core, to_point, to_points};
use crate::dims::SceneDim;
use crate::error::SceneError;
use crate::files::{Disk, FileSource, Folder};
use crate::read::read_scene_text;
use crate::spec::{BodySpec, DragSpec, FalloffSpec, SceneSpec};
use crate::{MAX_PARTICLE_STEPS, MAX_SCENE_BYTES, MAX_SCENE_CELLS, MAX_SCENE_PARTICLES, MAX_STEPS};

/// When a run ends.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Stop {
    /// After exactly this many steps.
    Steps(u64),
    /// When every body is at rest, or after `max_steps`.
    UntilRest {
        /// The cap.
        max_steps: u64,
    },
}

/// A drag as applied: which particle was grabbed.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Drag<D: Dim = Dim2> {
    /// Body index.
    pub body: usize,
    /// The grabbed particle.
    pub particle: usize,
    /// The delta.
    pub by: D::Vector,
    /// The falloff.
    pub falloff: Falloff,
}

/// A scene, checked and built: bodies deformed by their `positions` and `drags` and, in the
/// release mode, released; ready to [`run`](SceneOf::run). [`Scene`] is a 2D scene, [`Scene3`] a
/// 3D one (`"dimensions": 3`).
#[derive(Clone, Debug)]
pub struct SceneOf<D: SceneDim> {
    /// The bodies on their clock.
    pub world: World<D>,
    /// The simulation mode of every body.
    pub mode: Mode,
    /// When the run ends.
    pub stop: Stop,
    /// The drags that were applied, in order.
    pub drags: Vec<Drag<D>>,
    /// Each body's positions before its drags (its rest positions, or `positions` when given): with
    /// `drags`, what a picture of the deformation starts from.
    pub start: Vec<Vec<D::Vector>>,
    /// The scene's description, if any.
    pub description: Option<String>,
    /// Each body's texture, if it has one.
    pub textures: Vec<Option<TextureSource>>,
    /// Each body's key in the world ([`Body::key`]): a body that broke is found again as the
    /// bodies that share its key.
    pub keys: Vec<u64>,
    /// The rigid bodies and attachments (Rapier's, coupled to `world` for a run:
    /// [`SceneOf::coupling`]).
    pub rigid: crate::rigid::SceneRigid<D>,
}

/// A 2D scene.
pub type Scene = SceneOf<Dim2>;

/// A 3D scene.
pub type Scene3 = SceneOf<Dim3>;

/// Where a body's texture comes from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TextureSource {
    /// A built-in texture by name (`checker`, `face`).
    Builtin(String),
    /// An image file.
    File(PathBuf),
}

/// The built-in textures a scene may name.
pub const BUILTIN_TEXTURES: [&str; 2] = ["checker", "face"];

fn texture_source(name: &str, base: Folder<'_>, at: &str) -> Result<TextureSource, SceneError> {
    if BUILTIN_TEXTURES.contains(&name) {
        return Ok(TextureSource::Builtin(name.to_string()));
    }
    let path = base.join(name);
    if !base.files.is_file(&path) {
        return Err(SceneError::at(
            at,
            format!(
                "{name:?} is neither a built-in texture ({}) nor a file beside the scene",
                BUILTIN_TEXTURES.join(", ")
            ),
        ));
    }
    Ok(TextureSource::File(path))
}

/// A scene of either dimension, as a file says (`dimensions`), with its bodies' textures.
#[derive(Clone, Debug)]
pub enum AnyScene {
    /// A 2D scene.
    Two(Scene),
    /// A 3D scene.
    Three(Scene3),
}

impl AnyScene {
    /// 2 or 3.
    pub fn dimensions(&self) -> usize {
        match self {
            AnyScene::Two(_) => 2,
            AnyScene::Three(_) => 3,
        }
    }

    /// Builds a scene of either dimension from JSON text, parsed once. `file` is where the text
    /// came from (for messages, and as the folder its relative file names are found in, in
    /// `files`).
    ///
    /// # Errors
    /// A [`SceneError`] naming the file and the field or line at fault.
    pub fn from_json(
        text: &str,
        file: Option<&Path>,
        files: &dyn FileSource,
    ) -> Result<Self, SceneError> {
        let spec = parse_spec(text, file)?;
        match spec.dimensions {
            Some(3) => build_in(&spec, file, files).map(AnyScene::Three),
            _ => build_in(&spec, file, files).map(AnyScene::Two),
        }
    }
}

/// Reads and builds the scene file at `path` from `files`: read once, parsed once, built as the
/// 2D or 3D scene its `dimensions` field asks for.
///
/// ```
/// use std::path::Path;
/// use softbody_scene::files::MemoryFiles;
/// use softbody_scene::{AnyScene, load};
/// let mut files = MemoryFiles::default();
/// files.add("drop.json", br#"{
///     "dimensions": 3, "steps": 10,
///     "bodies": [{ "blueprint": { "builtin": "box", "width": 3, "height": 3, "depth": 3 } }]
/// }"#.to_vec());
/// let AnyScene::Three(scene) = load(Path::new("drop.json"), &files).unwrap() else { panic!() };
/// assert_eq!(scene.bodies()[0].len(), 27);
/// ```
///
/// # Errors
/// A [`SceneError`] naming the file and the field or line at fault.
pub fn load(path: &Path, files: &dyn FileSource) -> Result<AnyScene, SceneError> {
    let text = read_scene_text(path, files)?;
    AnyScene::from_json(&text, Some(path), files)
}

/// Builds the scene `spec` read from `file`: its relative names are found in the file's folder
/// (the current folder without a file) in `files`, and errors name the file.
fn build_in<D: SceneDim>(
    spec: &SceneSpec,
    file: Option<&Path>,
    files: &dyn FileSource,
) -> Result<SceneOf<D>, SceneError> {
    let dir = file
        .and_then(Path::parent)
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let shown = file.map(|p| p.display().to_string());
    SceneOf::from_spec(spec, Folder::new(&dir, files)).map_err(|e| e.in_file(shown.as_deref()))
}

/// Parses scene JSON, refused past [`MAX_SCENE_BYTES`]; errors name `file`.
fn parse_spec(text: &str, file: Option<&Path>) -> Result<SceneSpec, SceneError> {
    let shown = file.map(|p| p.display().to_string());
    if text.len() as u64 > MAX_SCENE_BYTES {
        return Err(SceneError::at(
            "",
            format!(
                "the scene is {} bytes, over the limit of {MAX_SCENE_BYTES}",
                text.len()
            ),
        )
        .in_file(shown.as_deref()));
    }
    serde_json::from_str(text).map_err(|e| {
        let message = e.to_string();
        // serde_json ends its messages with " at line L column C"; put the place first.
        let (what, place) = match message.rfind(" at line ") {
            Some(i) => (message[..i].to_string(), message[i + 4..].to_string()),
            None => (message.clone(), String::new()),
        };
        SceneError::at(place, plain_words(&what)).in_file(shown.as_deref())
    })
}

/// serde's names of the scene's parts ("expected struct BlueprintSpec") in the words of the scene
/// format.
fn plain_words(message: &str) -> String {
    const NAMES: [(&str, &str); 12] = [
        ("struct SceneSpec", "a scene object"),
        (
            "struct BoundsSpec",
            "a bounds object {\"min\": [...], \"max\": [...]}",
        ),
        ("struct ObstacleSpec", "an obstacle object"),
        (
            "struct ShapeSpec",
            "a shape object (for example {\"type\": \"ball\", \"radius\": 10})",
        ),
        ("struct MotionSpec", "a motion object"),
        (
            "struct KeySpec",
            "a key object {\"time\": ..., \"position\": [...]}",
        ),
        ("struct PlasticitySpec", "a plasticity object"),
        ("struct RegionsSpec", "a regions object {\"width\": ...}"),
        ("struct BodySpec", "a body object"),
        (
            "struct BlueprintSpec",
            "a blueprint object (for example {\"builtin\": \"human\"} or {\"file\": \"body.txt\"})",
        ),
        (
            "struct DragSpec",
            "a drag object {\"at\": [...], \"by\": [...]}",
        ),
        ("enum FalloffSpec", "a falloff"),
    ];
    let mut out = message.to_string();
    for (internal, words) in NAMES {
        out = out.replace(internal, words);
    }
    out
}

impl<D: SceneDim> SceneOf<D> {
    /// Reads and builds a scene file from the file system (see [`load`] for a scene of either
    /// dimension, from any [`FileSource`]). Blueprint `file`s are found relative to the scene's
    /// folder.
    ///
    /// # Errors
    /// A [`SceneError`] naming the file and the field or line at fault.
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        Self::load_in(path, &Disk)
    }

    /// Reads and builds a scene file from `files`.
    ///
    /// # Errors
    /// A [`SceneError`] naming the file and the field or line at fault.
    pub fn load_in(path: &Path, files: &dyn FileSource) -> Result<Self, SceneError> {
        let text = read_scene_text(path, files)?;
        Self::from_json_in(&text, Some(path), files)
    }

    /// Builds a scene from JSON text, its relative file names read from the file system. `file`
    /// is where the text came from (for messages, and as the folder blueprint `file`s are relative
    /// to; the current folder when `None`).
    ///
    /// # Errors
    /// A [`SceneError`] naming the field or line at fault.
    pub fn from_json(text: &str, file: Option<&Path>) -> Result<Self, SceneError> {
        Self::from_json_in(text, file, &Disk)
    }

    /// Builds a scene from JSON text, its relative file names read from `files`.
    ///
    /// # Errors
    /// A [`SceneError`] naming the field or line at fault.
    pub fn from_json_in(
        text: &str,
        file: Option<&Path>,
        files: &dyn FileSource,
    ) -> Result<Self, SceneError> {
        build_in(&parse_spec(text, file)?, file, files)
    }

    /// Builds a scene from its parsed form. Relative file names are found in `base`.
    ///
    /// # Errors
    /// A [`SceneError`] naming the field at fault.
    pub fn from_spec(spec: &SceneSpec, base: Folder<'_>) -> Result<Self, SceneError> {
        let dims = spec.dimensions.unwrap_or(2);
        if dims != D::N as u64 {
            return Err(SceneError::at(
                "dimensions",
                match dims {
                    2 | 3 => format!(
                        "a {dims}D scene, read here as a {}D one (softbody simulate picks the reader by this field)",
                        D::N
                    ),
                    _ => format!("{dims}: a scene is 2 or 3 dimensional"),
                },
            ));
        }
        let mode = match spec.mode.as_deref() {
            None => Mode::Release,
            Some(name) => Mode::from_name(name).ok_or_else(|| {
                SceneError::at(
                    "mode",
                    format!("unknown mode {name:?} (known: {})", Mode::NAMES.join(", ")),
                )
            })?,
        };
        let dt = spec.dt.unwrap_or(DT.default);
        DT.check(dt).map_err(|e| core("dt", e))?;
        let stop = match (spec.steps, spec.until_rest) {
            (Some(_), Some(true)) => {
                return Err(SceneError::at(
                    "steps",
                    "give either `steps` or `until_rest`, not both",
                ));
            }
            (Some(steps), _) => {
                if spec.max_steps.is_some() {
                    return Err(SceneError::at("max_steps", "only used with `until_rest`"));
                }
                check_steps("steps", steps)?;
                Stop::Steps(steps)
            }
            (None, Some(true)) => {
                let max_steps = spec.max_steps.unwrap_or(100_000);
                check_steps("max_steps", max_steps)?;
                Stop::UntilRest { max_steps }
            }
            (None, _) => {
                return Err(SceneError::at(
                    "",
                    "say how long to run: `\"steps\": N` or `\"until_rest\": true` (with optional `max_steps`)",
                ));
            }
        };
        let pick_radius = PICK_RADIUS
            .check(spec.pick_radius.unwrap_or(PICK_RADIUS.default))
            .map_err(|e| core("pick_radius", e))?;
        if spec.bodies.is_empty() {
            return Err(SceneError::at("bodies", "a scene needs at least one body"));
        }
        if mode == Mode::Release
            && let Some(field) = crate::physics::physical_field(spec)
        {
            return Err(SceneError::at(
                field,
                "acts only in the continuous mode: add `\"mode\": \"continuous\"` to the scene",
            ));
        }
        let rigid = crate::rigid::rigid_of::<D>(spec)?;
        #[cfg(target_arch = "wasm32")]
        if !rigid.is_empty() {
            return Err(SceneError::at(
                "rigid_bodies",
                "rigid bodies and attachments run in `softbody simulate` and `softbody render`, not yet in the web page",
            ));
        }
        let mut world = empty_world::<D>(spec, dt)?;
        // Every body's particles are counted from its blueprint before any body is built, so a
        // scene past its limits is refused at once.
        let mut builders = Vec::with_capacity(spec.bodies.len());
        let mut textures = Vec::with_capacity(spec.bodies.len());
        let (mut particles, mut cells, mut drag_work) = (0usize, 0usize, 0u64);
        for (index, body_spec) in spec.bodies.iter().enumerate() {
            let body_at = format!("bodies[{index}]");
            crate::physics::check_body_physics::<D>(body_spec, &body_at)?;
            textures.push(
                body_spec
                    .texture
                    .as_deref()
                    .map(|t| texture_source(t, base, &format!("{body_at}.texture")))
                    .transpose()?,
            );
            let at = format!("{body_at}.blueprint");
            let builder = D::blueprint_builder(&body_spec.blueprint, base, &at)?;
            let n = builder.particle_count();
            if let Some(positions) = &body_spec.positions
                && positions.len() != n
            {
                return Err(SceneError::at(
                    format!("{body_at}.positions"),
                    format!(
                        "has {} entries but the body has {n} particles: give one position per particle",
                        positions.len()
                    ),
                ));
            }
            // Each drag visits every particle of its body once; each cut every link (up to 13 per
            // particle in 3D).
            let visits = (body_spec.drags.len() as u64)
                .saturating_add((body_spec.cuts.len() as u64).saturating_mul(13));
            drag_work = drag_work.saturating_add(visits.saturating_mul(n as u64));
            if drag_work > MAX_DRAG_WORK {
                return Err(SceneError::at(
                    format!("{body_at}.drags"),
                    format!(
                        "the drags and cuts of bodies[0] … bodies[{index}] would visit {drag_work} particles, over the limit of {MAX_DRAG_WORK} ((drags + 13 × cuts) × particles)"
                    ),
                ));
            }
            particles = particles.saturating_add(n);
            cells = cells.saturating_add(builder.grid_cells());
            if particles > MAX_SCENE_PARTICLES {
                return Err(SceneError::at(
                    at,
                    format!(
                        "bodies[0] … bodies[{index}] have {particles} particles in all, over a scene's limit of {MAX_SCENE_PARTICLES}"
                    ),
                ));
            }
            if cells > MAX_SCENE_CELLS {
                return Err(SceneError::at(
                    at,
                    format!(
                        "the blueprints of bodies[0] … bodies[{index}] have {cells} cells in all, over a scene's limit of {MAX_SCENE_CELLS}"
                    ),
                ));
            }
            builders.push(builder);
        }
        let substeps = spec.substeps.unwrap_or(1).max(1);
        let stop = bound_work(stop, particles, substeps, spec.max_steps.is_some())?;
        let mut drags = Vec::new();
        let mut start = Vec::new();
        let mut keys = Vec::new();
        for ((index, body_spec), builder) in spec.bodies.iter().enumerate().zip(builders) {
            let at = format!("bodies[{index}]");
            let mut body = build_body::<D>(builder, body_spec, mode, &at)?;
            if let Some(positions) = &body_spec.positions {
                let points = to_points::<D>(positions, &format!("{at}.positions"))?;
                body.set_positions(&points)
                    .map_err(|e| core(format!("{at}.positions"), e))?;
            }
            start.push(body.positions().to_vec());
            for (k, drag) in body_spec.drags.iter().enumerate() {
                let where_ = format!("{at}.drags[{k}]");
                let applied = apply_drag(&mut body, drag, pick_radius, &where_)?;
                drags.push(Drag {
                    body: index,
                    ..applied
                });
            }
            body.release();
            crate::physics::body_physics(&mut body, body_spec, &at)?;
            let cuts = body_spec
                .cuts
                .iter()
                .enumerate()
                .map(|(k, c)| crate::physics::cut::<D>(c, &format!("{at}.cuts[{k}]")))
                .collect::<Result<Vec<_>, _>>()?;
            let added = world.add(body);
            keys.push(world.bodies()[added].key());
            for c in &cuts {
                world.cut_body(added, c);
            }
        }
        let scene = Self {
            world,
            mode,
            stop,
            drags,
            start,
            description: spec.description.clone(),
            textures,
            keys,
            rigid,
        };
        // Every rigid body and attachment is made once now, so that a run cannot meet one that
        // cannot be made (a degenerate hull, a mesh index past its vertices, no particle near an
        // attachment's point).
        #[cfg(not(target_arch = "wasm32"))]
        if !scene.rigid.is_empty() {
            scene.coupling()?;
        }
        Ok(scene)
    }

    /// The bodies.
    pub fn bodies(&self) -> &[Body<D>] {
        self.world.bodies()
    }

    /// Which of the scene's bodies the world's body `index` is, or broke off from.
    pub fn input_of(&self, index: usize) -> Option<usize> {
        let key = self.world.bodies().get(index)?.key();
        self.keys.iter().position(|&k| k == key)
    }

    /// Whether a traced run ([`RunOptions::trace`](crate::RunOptions)) fits: a trace keeps two
    /// numbers per body per step, at most [`MAX_TRACE_ENTRIES`] bodies × steps in all.
    ///
    /// # Errors
    /// A [`SceneError`] at `steps` (or `max_steps`) saying how many steps a trace may have.
    pub fn check_trace(&self) -> Result<(), SceneError> {
        let (field, steps) = match self.stop {
            Stop::Steps(n) => ("steps", n),
            Stop::UntilRest { max_steps } => ("max_steps", max_steps),
        };
        let bodies = self.bodies().len().max(1) as u64;
        if steps.saturating_mul(bodies) > MAX_TRACE_ENTRIES {
            return Err(SceneError::at(
                field,
                format!(
                    "a trace of {steps} steps of {bodies} bodies keeps {} entries, over the limit of {MAX_TRACE_ENTRIES}: at most {} steps with --trace",
                    u128::from(steps) * u128::from(bodies),
                    MAX_TRACE_ENTRIES / bodies
                ),
            ));
        }
        Ok(())
    }
}

/// The most entries a traced run keeps: bodies × steps (each a kinetic energy and a distance).
pub const MAX_TRACE_ENTRIES: u64 = 10_000_000;

/// The most particle visits the drags of a scene may take: drags × the particles of their body,
/// 10^9 (about a second).
pub const MAX_DRAG_WORK: u64 = 1_000_000_000;

/// The shortest period of a scripted motion, in steps: the world samples an obstacle's path once
/// a step (its substeps between), so a motion faster than two steps a period would alias into a
/// slower, wrong one (Nyquist).
pub const MIN_PERIOD_STEPS: f64 = 2.0;

fn check_period<D: Dim>(
    motion: &softbody::world::Motion<D>,
    dt: f64,
    i: usize,
) -> Result<(), SceneError> {
    use softbody::world::Motion;
    let period = match motion {
        Motion::Line { period, .. } | Motion::Circle { period, .. } => f64::from(period.abs()),
        _ => return Ok(()),
    };
    if period < MIN_PERIOD_STEPS * dt {
        return Err(SceneError::at(
            format!("obstacles[{i}].motion.period"),
            format!(
                "a period of {period} s is shorter than {MIN_PERIOD_STEPS} steps of `dt` {dt} s: the motion would alias; lengthen the period to at least {} s or shorten `dt`",
                MIN_PERIOD_STEPS * dt
            ),
        ));
    }
    Ok(())
}

/// Keeps a run within [`MAX_PARTICLE_STEPS`] (particles × substeps × steps): `steps` or an
/// explicit `max_steps` past it is an error; the default `max_steps` of `until_rest` shrinks to fit.
fn bound_work(
    stop: Stop,
    particles: usize,
    substeps: u64,
    explicit_max: bool,
) -> Result<Stop, SceneError> {
    let particles = (particles as u64).max(1);
    let most = MAX_PARTICLE_STEPS / particles.saturating_mul(substeps);
    let (field, steps) = match stop {
        Stop::Steps(n) => ("steps", n),
        Stop::UntilRest { max_steps } if !explicit_max => {
            return Ok(Stop::UntilRest {
                max_steps: max_steps.min(most),
            });
        }
        Stop::UntilRest { max_steps } => ("max_steps", max_steps),
    };
    if steps > most {
        return Err(SceneError::at(
            field,
            format!(
                "{steps} steps of {particles} particles{} is {} particle-steps, over the limit of {MAX_PARTICLE_STEPS}: at most {most} steps for this scene",
                if substeps > 1 {
                    format!(" × {substeps} substeps")
                } else {
                    String::new()
                },
                u128::from(steps) * u128::from(particles) * u128::from(substeps)
            ),
        ));
    }
    Ok(stop)
}

fn check_steps(field: &str, steps: u64) -> Result<(), SceneError> {
    if steps > MAX_STEPS {
        Err(SceneError::at(
            field,
            format!("{steps} is over the limit of {MAX_STEPS} steps"),
        ))
    } else {
        Ok(())
    }
}

/// The largest ratio of the heaviest to the lightest particle of one body.
pub const MAX_MASS_RATIO: f32 = 1e6;

fn build_body<D: SceneDim>(
    mut builder: BodyBuilder<D>,
    spec: &BodySpec,
    mode: Mode,
    at: &str,
) -> Result<Body<D>, SceneError> {
    let spacing = SPACING
        .check(spec.spacing.unwrap_or(SPACING.default))
        .map_err(|e| core(format!("{at}.spacing"), e))?;
    builder = builder.spacing(spacing).mode(mode);
    if let Some(o) = &spec.origin {
        builder = builder.origin(to_point::<D>(o, &format!("{at}.origin"))?);
    }
    if let Some(masses) = &spec.masses {
        let mut m = Vec::with_capacity(masses.len());
        for (i, &w) in masses.iter().enumerate() {
            if !(w.is_finite() && w > 0.0 && w < 1e30) {
                return Err(SceneError::at(
                    format!("{at}.masses[{i}]"),
                    format!("{w} is not a positive finite mass"),
                ));
            }
            m.push(w as f32);
        }
        // Sums and contacts are taken in floating point: a particle a million times lighter than
        // another of its body is below the rounding of their sums and would not count at all.
        let (lo, hi) = m.iter().fold((f32::INFINITY, 0.0f32), |(lo, hi), &w| {
            (lo.min(w), hi.max(w))
        });
        if hi > MAX_MASS_RATIO * lo {
            return Err(SceneError::at(
                format!("{at}.masses"),
                format!(
                    "the masses span {lo} … {hi}, a ratio of {:e}, over the limit of {MAX_MASS_RATIO:e} within a body",
                    f64::from(hi) / f64::from(lo)
                ),
            ));
        }
        builder = builder.masses(m);
    }
    let stiffness = softbody::params::STIFFNESS
        .check(
            spec.stiffness
                .unwrap_or(softbody::params::STIFFNESS.default),
        )
        .map_err(|e| core(format!("{at}.stiffness"), e))?;
    let damping = softbody::params::DAMPING
        .check(spec.damping.unwrap_or(softbody::params::DAMPING.default))
        .map_err(|e| core(format!("{at}.damping"), e))?;
    let air_drag = softbody::params::AIR_DRAG
        .check(spec.air_drag.unwrap_or(softbody::params::AIR_DRAG.default))
        .map_err(|e| core(format!("{at}.air_drag"), e))?;
    let beta = spec.beta.unwrap_or(softbody::params::BETA.default);
    let deformation = match spec.deformation.as_deref() {
        None => {
            if spec.beta.is_some() {
                return Err(SceneError::at(
                    format!("{at}.beta"),
                    "`beta` needs `deformation` linear or quadratic",
                ));
            }
            Deformation::Rigid
        }
        Some(name) => Deformation::from_name(name, beta).map_err(|e| match e {
            Error::InvalidParameter { .. } => core(format!("{at}.beta"), e),
            other => core(format!("{at}.deformation"), other),
        })?,
    };
    let rotation = match spec.rotation.as_deref() {
        None => RotationEstimator::Optimal,
        Some(name) => RotationEstimator::from_name(name).ok_or_else(|| {
            SceneError::at(
                format!("{at}.rotation"),
                format!(
                    "unknown estimator {name:?} (known: {})",
                    RotationEstimator::NAMES.join(", ")
                ),
            )
        })?,
    };
    let tolerance = RestTolerance::relative(
        spacing,
        spec.rest_position_tolerance
            .unwrap_or(softbody::params::REST_POSITION_TOLERANCE.default),
        spec.rest_velocity_tolerance
            .unwrap_or(softbody::params::REST_VELOCITY_TOLERANCE.default),
    )
    .map_err(|e| match &e {
        Error::InvalidParameter { name, .. } => core(format!("{at}.{name}"), e.clone()),
        _ => core(at, e),
    })?;
    builder
        .stiffness(stiffness)
        .damping(damping)
        .air_drag(air_drag)
        .deformation(deformation)
        .rotation(rotation)
        .rest_tolerance(tolerance)
        .build()
        .map_err(|e| match e {
            Error::LengthMismatch { .. } | Error::InvalidValue { .. } if spec.masses.is_some() => {
                core(format!("{at}.masses"), e)
            }
            other => core(at, other),
        })
}

/// The world a scene's world fields describe (`dt`, `gravity`, `bounds`, `obstacles`,
/// `particle_collisions`, `restitution`, `friction`, `substeps`, `collision_iterations`), with
/// no bodies: what a program that adds its own bodies starts from (the Python package's `World`).
/// The scene's bodies, stop and rigid bodies are not read.
///
/// # Errors
/// A [`SceneError`] naming the field at fault, as [`SceneOf::from_spec`] would.
pub fn world_of<D: SceneDim>(spec: &SceneSpec) -> Result<World<D>, SceneError> {
    let dt = spec.dt.unwrap_or(DT.default);
    DT.check(dt).map_err(|e| core("dt", e))?;
    empty_world(spec, dt)
}

/// The scene's world without its bodies: settings and obstacles.
fn empty_world<D: SceneDim>(spec: &SceneSpec, dt: f64) -> Result<World<D>, SceneError> {
    let mut world = World::new(dt).map_err(|e| core("dt", e))?;
    world
        .set_settings(crate::physics::world_settings::<D>(spec)?)
        .map_err(|e| core("", e))?;
    for (i, o) in spec.obstacles.iter().enumerate() {
        let obstacle = crate::physics::obstacle::<D>(o, &format!("obstacles[{i}]"))?;
        check_period(obstacle.motion(), dt, i)?;
        world.add_obstacle(obstacle);
    }
    Ok(world)
}

/// A drag's falloff as a scene writes it (`"gaussian"`, `{"gaussian": {"radius": 20}}`; the
/// default `inverse_distance` when absent), checked; errors are placed at `at`.
///
/// # Errors
/// A [`SceneError`] at `at` for an unknown name or a parameter out of range.
pub fn falloff_of(spec: Option<&FalloffSpec>, at: &str) -> Result<Falloff, SceneError> {
    falloff(spec, at)
}

fn falloff(spec: Option<&FalloffSpec>, at: &str) -> Result<Falloff, SceneError> {
    let unknown = |name: &str| {
        SceneError::at(
            at,
            format!(
                "unknown falloff {name:?} (known: {})",
                Falloff::NAMES.join(", ")
            ),
        )
    };
    let f = match spec {
        None => Falloff::default(),
        Some(FalloffSpec::Name(name)) => match name.as_str() {
            "individual" => Falloff::Individual,
            "inverse_distance" => Falloff::default(),
            "gaussian" => Falloff::gaussian(),
            other => return Err(unknown(other)),
        },
        Some(FalloffSpec::WithParams(map)) => {
            if map.len() != 1 {
                return Err(SceneError::at(
                    at,
                    "name exactly one falloff, e.g. {\"gaussian\": {\"radius\": 20}}",
                ));
            }
            let (name, params) = map.iter().next().expect("one entry");
            let inner = format!("{at}.{name}");
            match name.as_str() {
                "individual" => {
                    if params.length.is_some() || params.radius.is_some() {
                        return Err(SceneError::at(inner, "`individual` takes no parameters"));
                    }
                    Falloff::Individual
                }
                "inverse_distance" => {
                    if params.radius.is_some() {
                        return Err(SceneError::at(
                            format!("{inner}.radius"),
                            "`inverse_distance` takes `length`",
                        ));
                    }
                    let length = softbody::params::FALLOFF_LENGTH
                        .check(
                            params
                                .length
                                .unwrap_or(softbody::params::FALLOFF_LENGTH.default),
                        )
                        .map_err(|e| core(format!("{inner}.length"), e))?;
                    Falloff::InverseDistance { length }
                }
                "gaussian" => {
                    if params.length.is_some() {
                        return Err(SceneError::at(
                            format!("{inner}.length"),
                            "`gaussian` takes `radius`",
                        ));
                    }
                    let radius = softbody::params::GAUSSIAN_RADIUS
                        .check(
                            params
                                .radius
                                .unwrap_or(softbody::params::GAUSSIAN_RADIUS.default),
                        )
                        .map_err(|e| core(format!("{inner}.radius"), e))?;
                    Falloff::Gaussian { radius }
                }
                other => return Err(unknown(other)),
            }
        }
    };
    Ok(f)
}

fn apply_drag<D: Dim>(
    body: &mut Body<D>,
    drag: &DragSpec,
    pick_radius: f32,
    at: &str,
) -> Result<Drag<D>, SceneError> {
    let point = to_point::<D>(&drag.at, &format!("{at}.at"))?;
    let by = to_point::<D>(&drag.by, &format!("{at}.by"))?;
    let falloff = falloff(drag.falloff.as_ref(), &format!("{at}.falloff"))?;
    let particle = body.pick(point, pick_radius).ok_or_else(|| {
        let nearest = body
            .positions()
            .iter()
            .map(|&p| D::length_squared(p - point).sqrt())
            .fold(f32::INFINITY, f32::min);
        SceneError::at(
            format!("{at}.at"),
            format!(
                "no particle within the pick radius {pick_radius} of {:?} (the nearest is {nearest} away)",
                drag.at.components()
            ),
        )
    })?;
    body.drag(particle, by, falloff).map_err(|e| core(at, e))?;
    Ok(Drag {
        body: 0,
        particle,
        by,
        falloff,
    })
}
