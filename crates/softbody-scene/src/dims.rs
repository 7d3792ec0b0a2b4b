//! What differs between a 2D and a 3D scene: how a body's blueprint is read.

use std::path::PathBuf;

use softbody::body::{MAX_BLUEPRINT_SIDE, VoxelBlueprint};
use softbody::{Blueprint, BodyBuilder, Builtin, Dim, Dim2, Dim3, Error};

use crate::convert::{core, to_points};
use crate::error::SceneError;
use crate::files::Folder;
use crate::read::{read_blueprint_file, read_text};
use crate::spec::BlueprintSpec;

/// A dimension a scene can be in: [`Dim2`] or [`Dim3`].
pub trait SceneDim: Dim {
    /// The builder of a body from its `blueprint` field.
    ///
    /// # Errors
    /// A [`SceneError`] naming the field at fault.
    fn blueprint_builder(
        spec: &BlueprintSpec,
        base: Folder<'_>,
        at: &str,
    ) -> Result<BodyBuilder<Self>, SceneError>;

    /// The coupling of this dimension's soft world with Rapier's rigid bodies.
    #[cfg(not(target_arch = "wasm32"))]
    type Coupling: softbody_rapier::CouplingOf<Self>;
}

impl SceneDim for Dim2 {
    #[cfg(not(target_arch = "wasm32"))]
    type Coupling = softbody_rapier::dim2::Coupling;

    fn blueprint_builder(
        spec: &BlueprintSpec,
        base: Folder<'_>,
        at: &str,
    ) -> Result<BodyBuilder<Dim2>, SceneError> {
        flat_builder(spec, base, at)
    }
}

impl SceneDim for Dim3 {
    #[cfg(not(target_arch = "wasm32"))]
    type Coupling = softbody_rapier::dim3::Coupling;

    fn blueprint_builder(
        spec: &BlueprintSpec,
        base: Folder<'_>,
        at: &str,
    ) -> Result<BodyBuilder<Dim3>, SceneError> {
        deep_builder(spec, base, at)
    }
}

/// The largest `radius` of a 3D `sphere`, in cells: about 1.4 × 10^7 particles, within a body's
/// limit of 2^24.
pub const MAX_SPHERE_RADIUS: f64 = 150.0;

/// The 3D built-ins' names.
pub const BUILTINS_3D: [&str; 6] = [
    "box",
    "sphere",
    "rectangle",
    "human",
    "glass",
    "glass_hollow",
];

fn one_source(spec: &BlueprintSpec, at: &str) -> Result<(), SceneError> {
    let given = [
        spec.builtin.is_some(),
        spec.grid.is_some(),
        spec.file.is_some(),
        spec.points.is_some(),
    ]
    .iter()
    .filter(|&&b| b)
    .count();
    if given == 1 {
        Ok(())
    } else {
        Err(SceneError::at(
            at,
            "give exactly one of `builtin`, `grid`, `file` or `points`",
        ))
    }
}

/// A grid size from the file, checked against [`MAX_BLUEPRINT_SIDE`] as written (before it is
/// narrowed to `usize`, which is 32 bits in the browser).
fn size(v: Option<u64>, field: &str, at: &str, default: Option<u64>) -> Result<usize, SceneError> {
    let v = v.or(default).ok_or_else(|| {
        SceneError::at(
            format!("{at}.{field}"),
            format!("this body needs `{field}`"),
        )
    })?;
    side(v, field, at)
}

fn side(v: u64, field: &str, at: &str) -> Result<usize, SceneError> {
    match usize::try_from(v) {
        Ok(n) if n <= MAX_BLUEPRINT_SIDE => Ok(n),
        _ => Err(SceneError::at(
            format!("{at}.{field}"),
            format!("{v} cells, over the limit of {MAX_BLUEPRINT_SIDE}"),
        )),
    }
}

/// A 3D body's builder: voxel built-ins (`box`, `sphere`), 2D built-ins extruded (`rectangle`,
/// `human`) or turned (`glass`, `glass_hollow`), voxel grids and files (layers split by `---`; a
/// single layer is extruded to `depth`), or points `[x, y, z]`.
fn deep_builder(
    spec: &BlueprintSpec,
    base: Folder<'_>,
    at: &str,
) -> Result<BodyBuilder<Dim3>, SceneError> {
    one_source(spec, at)?;
    let depth = || size(spec.depth, "depth", at, Some(1));
    let voxels = if let Some(name) = &spec.builtin {
        let sized = matches!(name.as_str(), "box" | "rectangle");
        if !sized && (spec.width.is_some() || spec.height.is_some()) {
            return Err(SceneError::at(
                format!("{at}.width"),
                "`width` and `height` belong to `box` and `rectangle`",
            ));
        }
        if name != "sphere" && spec.radius.is_some() {
            return Err(SceneError::at(
                format!("{at}.radius"),
                "`radius` belongs to `sphere`",
            ));
        }
        let v = match name.as_str() {
            "box" => VoxelBlueprint::cuboid(
                size(spec.width, "width", at, None)?,
                size(spec.height, "height", at, None)?,
                size(spec.depth, "depth", at, None)?,
            ),
            "sphere" => {
                let r = spec.radius.ok_or_else(|| {
                    SceneError::at(format!("{at}.radius"), "a sphere needs `radius`")
                })?;
                if !(0.5..=MAX_SPHERE_RADIUS).contains(&r) {
                    return Err(SceneError::at(
                        format!("{at}.radius"),
                        format!(
                            "{r} is not a radius in [0.5, {MAX_SPHERE_RADIUS}] cells (a ball of radius {MAX_SPHERE_RADIUS} has about 14 M particles; a body may have {})",
                            softbody::body::MAX_PARTICLES
                        ),
                    ));
                }
                VoxelBlueprint::sphere(r as f32)
            }
            "rectangle" => {
                let d = depth()?.max(1);
                Blueprint::rectangle(
                    size(spec.width, "width", at, None)?,
                    size(spec.height, "height", at, None)?,
                )
                .and_then(|bp| VoxelBlueprint::extrude(&bp, d))
            }
            "human" => {
                let d = size(spec.depth, "depth", at, Some(3))?;
                Builtin::Human
                    .blueprint()
                    .and_then(|bp| VoxelBlueprint::extrude(&bp, d))
            }
            "glass" | "glass_hollow" => {
                if spec.depth.is_some() {
                    return Err(SceneError::at(
                        format!("{at}.depth"),
                        "the glass is turned about its axis: it takes no `depth`",
                    ));
                }
                let b = if name == "glass" {
                    Builtin::Glass
                } else {
                    Builtin::GlassHollow
                };
                b.blueprint().and_then(|bp| VoxelBlueprint::revolve(&bp))
            }
            other => {
                return Err(SceneError::at(
                    format!("{at}.builtin"),
                    format!(
                        "unknown 3D built-in {other:?} (known: {})",
                        BUILTINS_3D.join(", ")
                    ),
                ));
            }
        };
        v.map_err(|e| core(at, e))?
    } else if let Some(rows) = &spec.grid {
        voxel_text(&rows.join("\n"), depth()?).map_err(|e| match e {
            Error::Blueprint {
                line: Some(line),
                message,
            } => SceneError::at(format!("{at}.grid[{}]", line - 1), message),
            other => core(format!("{at}.grid"), other),
        })?
    } else if let Some(file) = &spec.file {
        let path: PathBuf = base.join(file);
        let shown = path.display().to_string();
        let text = read_text(&path, base.files)
            .map_err(|m| SceneError::at(format!("{at}.file"), format!("{shown}: {m}")))?;
        voxel_text(&text, depth()?)
            .map_err(|e| SceneError::at(format!("{at}.file"), format!("{shown}: {e}")))?
    } else {
        if spec.depth.is_some() || spec.width.is_some() || spec.height.is_some() {
            return Err(SceneError::at(
                at,
                "points take no `width`, `height` or `depth`",
            ));
        }
        let points = spec.points.as_deref().unwrap_or_default();
        check_points(points, at)?;
        return Ok(BodyBuilder::points(to_points::<Dim3>(
            points,
            &format!("{at}.points"),
        )?));
    };
    Ok(BodyBuilder::from_voxels(voxels))
}

/// Voxel text: several layers as they are, or one layer extruded to `depth`.
fn voxel_text(text: &str, depth: usize) -> Result<VoxelBlueprint, Error> {
    // One layer (no `---` line) is a 2D blueprint extruded; the text is parsed once either way.
    if depth > 1 && !text.lines().any(|l| l.trim() == "---") {
        let bp = Blueprint::parse(text)?;
        VoxelBlueprint::extrude(&bp, depth)
    } else {
        VoxelBlueprint::parse(text)
    }
}

/// An error unless there is at least one point and no more than a body may have.
fn check_points(points: &[crate::spec::Coords], at: &str) -> Result<(), SceneError> {
    if points.is_empty() {
        return Err(SceneError::at(
            format!("{at}.points"),
            "no points: a body needs at least one",
        ));
    }
    if points.len() > softbody::body::MAX_PARTICLES {
        return Err(SceneError::at(
            format!("{at}.points"),
            format!(
                "{} points, over the limit of {}",
                points.len(),
                softbody::body::MAX_PARTICLES
            ),
        ));
    }
    Ok(())
}

/// A 2D body's builder from its `blueprint`.
fn flat_builder(
    spec: &BlueprintSpec,
    base: Folder<'_>,
    at: &str,
) -> Result<BodyBuilder<Dim2>, SceneError> {
    if spec.depth.is_some() || spec.radius.is_some() {
        let field = if spec.depth.is_some() {
            "depth"
        } else {
            "radius"
        };
        return Err(SceneError::at(
            format!("{at}.{field}"),
            "`depth` and `radius` are for 3D scenes (\"dimensions\": 3)",
        ));
    }
    one_source(spec, at)?;
    let is_rectangle = spec.builtin.as_deref() == Some("rectangle");
    if !is_rectangle && (spec.width.is_some() || spec.height.is_some()) {
        return Err(SceneError::at(
            format!("{at}.width"),
            "`width` and `height` belong to `\"builtin\": \"rectangle\"` only",
        ));
    }
    if let Some(name) = &spec.builtin {
        let (w, h) = if is_rectangle {
            let w = spec.width.ok_or_else(|| {
                SceneError::at(format!("{at}.width"), "a rectangle needs `width`")
            })?;
            let h = spec.height.ok_or_else(|| {
                SceneError::at(format!("{at}.height"), "a rectangle needs `height`")
            })?;
            (side(w, "width", at)?, side(h, "height", at)?)
        } else {
            (0, 0)
        };
        let builtin =
            Builtin::from_name(name, w, h).map_err(|e| core(format!("{at}.builtin"), e))?;
        return BodyBuilder::builtin(builtin).map_err(|e| core(at, e));
    }
    if let Some(rows) = &spec.grid {
        let bp = Blueprint::parse_lines(rows.iter().map(String::as_str)).map_err(|e| match e {
            Error::Blueprint {
                line: Some(line),
                message,
            } => SceneError::at(format!("{at}.grid[{}]", line - 1), message),
            other => core(format!("{at}.grid"), other),
        })?;
        return Ok(BodyBuilder::from_blueprint(bp));
    }
    if let Some(file) = &spec.file {
        let path: PathBuf = base.join(file);
        let shown = path.display().to_string();
        let bp = read_blueprint_file(&path, base.files)
            .map_err(|m| SceneError::at(format!("{at}.file"), format!("{shown}: {m}")))?;
        return Ok(BodyBuilder::from_blueprint(bp));
    }
    let points = spec.points.as_deref().unwrap_or_default();
    check_points(points, at)?;
    Ok(BodyBuilder::points(to_points::<Dim2>(
        points,
        &format!("{at}.points"),
    )?))
}
