//! The last session, kept for the next start: the body on screen (a drawn one included) and the
//! settings, in one JSON file written atomically.
//!
//! The file is `$SOFTBODY_STATE` when set, else `$XDG_CONFIG_HOME/softbody/state.json`, else
//! `~/.config/softbody/state.json`. The window writes it when it closes and whenever a body is
//! drawn; `softbody` with no arguments reads it. A file that cannot be read or makes no sense is
//! reported and the default body is shown; the file is left as it is.

use softbody_scene::files::{FileSource, MemoryFiles};
use std::path::{Path, PathBuf};

use glam::Vec2;
use serde_json::{Map, Value, json};
use softbody::params::{
    AIR_DRAG, BETA, DAMPING, DT, FALLOFF_LENGTH, FRACTURE_MAX_BREAKS, FRACTURE_MIN_PIECE,
    FRACTURE_ROTATION, FRACTURE_STRAIN, FRICTION, GAUSSIAN_RADIUS, PICK_RADIUS, PLASTIC_CREEP,
    PLASTIC_MAX, PLASTIC_YIELD, ParamSpec, REGION_WIDTH, RESTITUTION, SPACING, STIFFNESS, SUBSTEPS,
};
use softbody::{Blueprint, Builtin, RotationEstimator};
use softbody_render::Look;

use super::body_choice::{BodyChoice, Solid};
use super::settings::{
    DeformationKind, FalloffKind, IMAGE_COLUMNS, IMAGE_THRESHOLD, SUBDIVISIONS, Settings,
};
use super::state::SoftbodyApp;

/// The version of the state file's layout.
const VERSION: u64 = 1;

/// Where the last session is kept.
pub fn state_path() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("SOFTBODY_STATE") {
        return Some(PathBuf::from(p));
    }
    let base = std::env::var_os("XDG_CONFIG_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".config")))?;
    Some(base.join("softbody").join("state.json"))
}

fn choice_json(choice: &BodyChoice) -> Value {
    match choice {
        BodyChoice::Builtin(Builtin::Rectangle { width, height }) => {
            json!({"kind": "builtin", "name": "rectangle", "width": width, "height": height})
        }
        BodyChoice::Builtin(b) => json!({"kind": "builtin", "name": b.name()}),
        // A voxel file is read back as one: `from_file` tells them apart. The cells are kept too,
        // for a file that is gone by the next start (one dropped on the web page lives in memory).
        BodyChoice::File { path, blueprint } => json!({
            "kind": "file",
            "path": path,
            "grid": blueprint.to_text().lines().collect::<Vec<_>>(),
        }),
        BodyChoice::Voxels { path, voxels } => json!({
            "kind": "file",
            "path": path,
            "grid": voxels.to_text().lines().collect::<Vec<_>>(),
        }),
        BodyChoice::Scene(path) => json!({"kind": "scene", "path": path}),
        BodyChoice::Drawn { blueprint, centre } => json!({
            "kind": "drawn",
            "grid": blueprint.to_text().lines().collect::<Vec<_>>(),
            "centre": [centre.x, centre.y],
        }),
        BodyChoice::Image { path, .. } => json!({"kind": "image", "path": path}),
        BodyChoice::Solid(solid) => {
            let mut v = json!({"kind": "solid", "name": solid.name()});
            match *solid {
                Solid::Box {
                    width,
                    height,
                    depth,
                } => {
                    v["width"] = json!(width);
                    v["height"] = json!(height);
                    v["depth"] = json!(depth);
                }
                Solid::Sphere { radius } => v["radius"] = json!(radius),
                Solid::Human { depth } => v["depth"] = json!(depth),
                Solid::Glass | Solid::GlassHollow => {}
            }
            v
        }
    }
}

fn choice_from(
    v: &Value,
    settings: &Settings,
    files: &dyn FileSource,
) -> Result<BodyChoice, String> {
    let text = |k: &str| {
        v.get(k)
            .and_then(Value::as_str)
            .ok_or(format!("body.{k} is missing"))
    };
    let path = |k: &str| text(k).map(PathBuf::from);
    match text("kind")? {
        "builtin" => {
            let size = |k: &str| v.get(k).and_then(Value::as_u64).unwrap_or(16) as usize;
            Builtin::from_name(text("name")?, size("width"), size("height"))
                .map(BodyChoice::Builtin)
                .map_err(|e| format!("body.name: {e}"))
        }
        "solid" => {
            let cells = |k: &str| -> Result<usize, String> {
                match v.get(k) {
                    None => Ok(12),
                    Some(n) => n
                        .as_u64()
                        .filter(|n| (1..=4096).contains(n))
                        .map(|n| n as usize)
                        .ok_or(format!("body.{k}: not a size of 1 to 4096 cells")),
                }
            };
            let radius = match v.get("radius") {
                None => 6.5,
                Some(r) => r
                    .as_f64()
                    .filter(|r| (0.5..=1000.0).contains(r))
                    .ok_or("body.radius: not a radius of 0.5 to 1000 cells")?
                    as f32,
            };
            let depth = if text("name")? == "human" && v.get("depth").is_none() {
                3
            } else {
                cells("depth")?
            };
            Solid::from_name(
                text("name")?,
                cells("width")?,
                cells("height")?,
                depth,
                radius,
            )
            .map(BodyChoice::Solid)
            .map_err(|e| format!("body.name: {e}"))
        }
        "file" => {
            let path = path("path")?;
            match (
                BodyChoice::from_file(&path, files),
                v.get("grid").and_then(Value::as_array),
            ) {
                (Ok(choice), _) => Ok(choice),
                // The file is gone: its cells as they were kept.
                (Err(e), Some(rows)) => {
                    let text: Vec<&str> = rows
                        .iter()
                        .map(|r| r.as_str().unwrap_or_default())
                        .collect();
                    let text = text.join("\n");
                    match softbody_scene::parse_any_blueprint(&text) {
                        Ok(softbody_scene::AnyBlueprint::Flat(blueprint)) => {
                            Ok(BodyChoice::File { path, blueprint })
                        }
                        Ok(softbody_scene::AnyBlueprint::Voxels(voxels)) => {
                            Ok(BodyChoice::Voxels { path, voxels })
                        }
                        Err(g) => Err(format!("{e}; body.grid: {g}")),
                    }
                }
                (Err(e), None) => Err(e),
            }
        }
        "scene" => Ok(BodyChoice::Scene(path("path")?)),
        "image" => BodyChoice::from_image(
            &path("path")?,
            settings.image_columns,
            settings.image_threshold,
            files,
        ),
        "drawn" => {
            let rows: Vec<&str> = v
                .get("grid")
                .and_then(Value::as_array)
                .ok_or("body.grid is missing")?
                .iter()
                .map(|r| r.as_str().unwrap_or_default())
                .collect();
            let blueprint = Blueprint::parse_lines(rows).map_err(|e| format!("body.grid: {e}"))?;
            let c = v
                .get("centre")
                .and_then(Value::as_array)
                .ok_or("body.centre is missing")?;
            let coord = |i: usize| {
                c.get(i)
                    .and_then(Value::as_f64)
                    .filter(|x| x.is_finite())
                    .ok_or(format!("body.centre[{i}] is not a number"))
            };
            Ok(BodyChoice::Drawn {
                blueprint,
                centre: Vec2::new(coord(0)? as f32, coord(1)? as f32),
            })
        }
        other => Err(format!("body.kind: unknown {other:?}")),
    }
}

/// The numbers of the settings, each with the parameter that checks it.
fn numbers(s: &mut Settings) -> Vec<(&'static str, &mut f32, Option<&'static ParamSpec>)> {
    vec![
        ("stiffness", &mut s.stiffness, Some(&STIFFNESS)),
        ("damping", &mut s.damping, Some(&DAMPING)),
        ("air_drag", &mut s.air_drag, Some(&AIR_DRAG)),
        ("dt", &mut s.dt, Some(&DT)),
        ("beta", &mut s.beta, Some(&BETA)),
        (
            "falloff_length",
            &mut s.falloff_length,
            Some(&FALLOFF_LENGTH),
        ),
        (
            "gaussian_radius",
            &mut s.gaussian_radius,
            Some(&GAUSSIAN_RADIUS),
        ),
        ("pick_radius", &mut s.pick_radius, Some(&PICK_RADIUS)),
        ("point_size", &mut s.point_size, None),
        ("spacing", &mut s.spacing, Some(&SPACING)),
        ("gravity", &mut s.gravity, None),
        ("restitution", &mut s.restitution, Some(&RESTITUTION)),
        ("friction", &mut s.friction, Some(&FRICTION)),
        ("plastic_yield", &mut s.plastic_yield, Some(&PLASTIC_YIELD)),
        ("plastic_creep", &mut s.plastic_creep, Some(&PLASTIC_CREEP)),
        ("plastic_max", &mut s.plastic_max, Some(&PLASTIC_MAX)),
        (
            "fracture_strain",
            &mut s.fracture_strain,
            Some(&FRACTURE_STRAIN),
        ),
        (
            "fracture_rotation",
            &mut s.fracture_rotation,
            Some(&FRACTURE_ROTATION),
        ),
        (
            "image_threshold",
            &mut s.image_threshold,
            Some(&IMAGE_THRESHOLD),
        ),
    ]
}

/// The settings that are whole numbers, with their ranges.
fn counts(s: &Settings) -> [(&'static str, u64, &'static ParamSpec); 6] {
    [
        ("substeps", u64::from(s.substeps), &SUBSTEPS),
        (
            "fracture_max_breaks",
            u64::from(s.fracture_max_breaks),
            &FRACTURE_MAX_BREAKS,
        ),
        (
            "fracture_min_piece",
            u64::from(s.fracture_min_piece),
            &FRACTURE_MIN_PIECE,
        ),
        ("region_width", s.region_width as u64, &REGION_WIDTH),
        ("subdivisions", u64::from(s.subdivisions), &SUBDIVISIONS),
        ("image_columns", s.image_columns as u64, &IMAGE_COLUMNS),
    ]
}

/// Puts the whole number `k` read from a state file into `s`.
fn set_count(s: &mut Settings, k: &str, n: u64) {
    match k {
        "substeps" => s.substeps = n as u32,
        "region_width" => s.region_width = n as usize,
        "fracture_max_breaks" => s.fracture_max_breaks = n as u32,
        "fracture_min_piece" => s.fracture_min_piece = n as u32,
        "subdivisions" => s.subdivisions = n as u32,
        _ => s.image_columns = n as usize,
    }
}

fn flags(s: &mut Settings) -> Vec<(&'static str, &mut bool)> {
    vec![
        ("single", &mut s.single),
        ("live", &mut s.live),
        ("show_goals", &mut s.show_goals),
        ("show_rest", &mut s.show_rest),
        ("show_centre", &mut s.show_centre),
        ("gravity_on", &mut s.gravity_on),
        ("walls", &mut s.walls),
        ("particle_collisions", &mut s.particle_collisions),
        ("plastic", &mut s.plastic),
        ("regions", &mut s.regions),
        ("fracture", &mut s.fracture),
        ("draw_filled", &mut s.draw_filled),
    ]
}

fn settings_json(settings: &Settings) -> Value {
    let mut s = settings.clone();
    let mut m = Map::new();
    for (k, v, _) in numbers(&mut s) {
        m.insert(k.into(), json!(*v));
    }
    for (k, n, _) in counts(&s) {
        m.insert(k.into(), json!(n));
    }
    for (k, v) in flags(&mut s) {
        m.insert(k.into(), json!(*v));
    }
    let deformation = match s.deformation {
        DeformationKind::Rigid => "rigid",
        DeformationKind::Linear => "linear",
        DeformationKind::Quadratic => "quadratic",
    };
    m.insert("deformation".into(), json!(deformation));
    m.insert("rotation".into(), json!(s.rotation.name()));
    let falloff = match s.falloff {
        FalloffKind::InverseDistance => "inverse_distance",
        FalloffKind::Gaussian => "gaussian",
    };
    m.insert("falloff".into(), json!(falloff));
    m.insert("look".into(), json!(s.look.name()));
    Value::Object(m)
}

fn settings_from(v: &Value) -> Result<Settings, String> {
    let mut s = Settings::default();
    for (k, slot, spec) in numbers(&mut s) {
        if let Some(x) = v.get(k) {
            let x = x.as_f64().ok_or(format!("settings.{k} is not a number"))?;
            let ok = x.is_finite() && spec.is_none_or(|p| p.contains(x)) && x.abs() < 1e7;
            if !ok {
                return Err(format!("settings.{k}: {x} is out of range"));
            }
            *slot = x as f32;
        }
    }
    for (k, _, spec) in counts(&Settings::default()) {
        if let Some(x) = v.get(k) {
            // A whole number (state files of earlier versions wrote them as 2.0).
            let n = x
                .as_u64()
                .or_else(|| {
                    x.as_f64()
                        .filter(|f| f.fract() == 0.0 && (0.0..1e7).contains(f))
                        .map(|f| f as u64)
                })
                .ok_or(format!("settings.{k} is not a whole number"))?;
            if !spec.contains(n as f64) {
                return Err(format!(
                    "settings.{k}: {n} is out of range {}",
                    spec.range_text()
                ));
            }
            set_count(&mut s, k, n);
        }
    }
    for (k, slot) in flags(&mut s) {
        if let Some(x) = v.get(k) {
            *slot = x
                .as_bool()
                .ok_or(format!("settings.{k} is not true or false"))?;
        }
    }
    let name = |k: &str| v.get(k).and_then(Value::as_str);
    if let Some(d) = name("deformation") {
        s.deformation = match d {
            "rigid" => DeformationKind::Rigid,
            "linear" => DeformationKind::Linear,
            "quadratic" => DeformationKind::Quadratic,
            other => return Err(format!("settings.deformation: unknown {other:?}")),
        };
    }
    if let Some(r) = name("rotation") {
        s.rotation =
            RotationEstimator::from_name(r).ok_or(format!("settings.rotation: unknown {r:?}"))?;
    }
    if let Some(f) = name("falloff") {
        s.falloff = match f {
            "inverse_distance" => FalloffKind::InverseDistance,
            "gaussian" => FalloffKind::Gaussian,
            other => return Err(format!("settings.falloff: unknown {other:?}")),
        };
    }
    if let Some(l) = name("look") {
        s.look = Look::from_name(l).ok_or(format!("settings.look: unknown {l:?}"))?;
    }
    Ok(s)
}

impl SoftbodyApp {
    /// The session as the state file keeps it.
    pub fn state_json(&self) -> String {
        let mut v = json!({
            "version": VERSION,
            "body": choice_json(&self.choice),
            "settings": settings_json(&self.settings),
        });
        if let Some((w, h)) = self.window_size {
            v["window"] = json!([w.round(), h.round()]);
        }
        serde_json::to_string_pretty(&v).expect("a state always serialises") + "\n"
    }

    /// Writes the session to `path` (atomically; the folder is made when missing).
    ///
    /// # Errors
    /// A message naming the path when it cannot be written; an earlier file stays as it was.
    pub fn save_state(&self, path: &Path) -> Result<(), String> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)
                .map_err(|e| format!("{}: cannot make the folder: {e}", dir.display()))?;
        }
        softbody_scene::write_atomic(path, self.state_json().as_bytes())
    }

    /// Writes the session to [`state_path`], saying so on screen only when it fails.
    pub fn save_state_quietly(&mut self) {
        if let Some(path) = state_path()
            && let Err(e) = self.save_state(&path)
        {
            self.complain(format!("could not keep the session: {e}"));
        }
    }

    /// The app as a state file left it.
    ///
    /// # Errors
    /// A message naming the file and the field at fault.
    pub fn restore(path: &Path) -> Result<Self, String> {
        Self::restore_in(path, MemoryFiles::over_disk())
    }

    /// The app as a state file in `files` left it, reading its files from there.
    ///
    /// # Errors
    /// A message naming the file and the field at fault.
    pub fn restore_in(path: &Path, files: MemoryFiles) -> Result<Self, String> {
        let shown = path.display();
        let len = files
            .len(path)
            .map_err(|e| format!("{shown}: cannot read: {e}"))?;
        if len > 64 << 20 {
            return Err(format!(
                "{shown}: {len} bytes, too large for a state file (the limit is 64 MiB)"
            ));
        }
        let text = files
            .read_to_string(path)
            .map_err(|e| format!("{shown}: cannot read: {e}"))?;
        let v: Value = serde_json::from_str(&text).map_err(|e| format!("{shown}: {e}"))?;
        if v.get("version").and_then(Value::as_u64) != Some(VERSION) {
            return Err(format!(
                "{shown}: not a softbody state file of version {VERSION}"
            ));
        }
        let settings = settings_from(v.get("settings").unwrap_or(&Value::Null))
            .map_err(|e| format!("{shown}: {e}"))?;
        let choice = choice_from(
            v.get("body").ok_or(format!("{shown}: body is missing"))?,
            &settings,
            &files,
        )
        .map_err(|e| format!("{shown}: {e}"));
        // A body that cannot be had again (a file gone since) still leaves the settings restored.
        let (choice, lost) = match choice {
            Ok(c) => (c, None),
            Err(e) => (BodyChoice::default(), Some(e)),
        };
        let what = shown.to_string();
        let mut app = super::guard::guarded(&what, || Self::new_in(choice, settings, files))
            .map_err(|e| format!("{shown}: {e}"))?;
        app.apply_settings();
        // The window's size, in points, when it is one a screen can show.
        if let Some([w, h]) = v
            .get("window")
            .and_then(|w| serde_json::from_value::<[f32; 2]>(w.clone()).ok())
            && (100.0..=16384.0).contains(&w)
            && (100.0..=16384.0).contains(&h)
        {
            app.window_size = Some((w, h));
        }
        if let Some(e) = lost {
            app.complain(format!("the last body could not be restored: {e}"));
        }
        Ok(app)
    }
}
