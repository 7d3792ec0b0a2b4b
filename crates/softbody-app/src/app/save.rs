//! Saving from the app: the body's blueprint (the text format) and the whole scene (the JSON of
//! `softbody simulate`), with the current deformed state when asked. Every write is atomic: a save
//! that fails leaves the file that was there untouched and says why.

use std::path::Path;

use softbody::{Builtin, Deformation, Dim, Mode, World};
use softbody_scene::{
    BlueprintSpec, BodySpec, Coords, SceneSpec, put_bodies, put_world, write_atomic,
};

use super::body_choice::BodyChoice;
use softbody_scene::shortest;

use super::shown::Shown;
use super::state::{CENTRE, SoftbodyApp};

impl SoftbodyApp {
    /// Saves the body's blueprint to `path` in the text format (a 3D body's voxels as layers).
    ///
    /// # Errors
    /// A message for a scene (which has no single blueprint) or a path that cannot be written.
    pub fn save_blueprint(&mut self, path: &Path) -> Result<(), String> {
        let result = (|| {
            let voxels = match &self.choice {
                BodyChoice::Solid(solid) => Some(solid.voxels().map_err(|e| e.to_string())?),
                BodyChoice::Voxels { voxels, .. } => Some(voxels.clone()),
                _ => None,
            };
            if let Some(voxels) = voxels {
                let [w, h, d] = voxels.dims();
                let text = format!(
                    "; {} ({w} × {h} × {d} voxels, {} particles; layers split by ---)\n{}",
                    self.choice.label(),
                    voxels.particle_count(),
                    voxels.to_text()
                );
                return self.deliver(path, text.as_bytes());
            }
            let bp = self.choice.blueprint().ok_or(
                "a scene's bodies have no single blueprint: save the scene instead (.json)",
            )?;
            let text = format!(
                "; {} ({} × {}, {} particles)\n{}",
                self.choice.label(),
                bp.width(),
                bp.height(),
                bp.particle_count(),
                bp.to_text()
            );
            self.deliver(path, text.as_bytes())
        })();
        self.report_save(path, result)
    }

    /// The scene on screen as a scene file: the bodies and their parameters, the world, and — with
    /// `deformed` — every particle's current position. A 3D body gives a `"dimensions": 3` scene.
    ///
    /// # Errors
    /// A message when a scene's own file cannot be read back.
    pub fn scene_spec(&self, deformed: bool) -> Result<SceneSpec, String> {
        let mode = self.settings.mode();
        if let BodyChoice::Scene(path) = &self.choice {
            let text = softbody_scene::files::FileSource::read_to_string(&self.files, path)
                .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
            let mut spec = serde_json::from_str::<SceneSpec>(&text)
                .map_err(|e| format!("{}: {e}", path.display()))?;
            match self.shown() {
                Shown::Flat(s) => put_bodies(&mut spec, &s.world, deformed),
                Shown::Solid(s) => put_bodies(&mut spec, &s.world, deformed),
            }
            return Ok(spec);
        }
        if let Some(space) = self.space3() {
            let blueprint = match &self.choice {
                BodyChoice::Solid(solid) => solid.blueprint_spec(),
                BodyChoice::Voxels { voxels, .. } => BlueprintSpec {
                    grid: Some(voxels.to_text().lines().map(String::from).collect()),
                    ..BlueprintSpec::default()
                },
                other => return Err(format!("{} is not a 3D body", other.label())),
            };
            let spec = SceneSpec {
                dimensions: Some(3),
                bodies: vec![body_spec(&space.world, blueprint, [0.0; 3].into(), None)],
                ..SceneSpec::default()
            };
            return Ok(world_spec(spec, &space.world, mode, deformed));
        }
        let Some(world) = self.world2() else {
            return Err("nothing on screen to save".into());
        };
        let blueprint = match &self.choice {
            BodyChoice::Builtin(Builtin::Rectangle { width, height }) => BlueprintSpec {
                builtin: Some("rectangle".into()),
                width: Some(*width as u64),
                height: Some(*height as u64),
                ..BlueprintSpec::default()
            },
            BodyChoice::Builtin(b) => BlueprintSpec {
                builtin: Some(b.name().into()),
                ..BlueprintSpec::default()
            },
            other => BlueprintSpec {
                grid: other
                    .blueprint()
                    .map(|bp| bp.to_text().lines().map(String::from).collect()),
                ..BlueprintSpec::default()
            },
        };
        let origin = match &self.choice {
            BodyChoice::Drawn { centre, .. } => *centre,
            _ => CENTRE,
        };
        let texture = match &self.choice {
            BodyChoice::Image { path, .. } => Some(path.display().to_string()),
            _ => None,
        };
        let origin = [shortest(origin.x), shortest(origin.y)].into();
        let spec = SceneSpec {
            bodies: vec![body_spec(world, blueprint, origin, texture)],
            ..SceneSpec::default()
        };
        Ok(world_spec(spec, world, mode, deformed))
    }

    /// Saves the scene on screen to `path` (see [`SoftbodyApp::scene_spec`]).
    ///
    /// # Errors
    /// A message when the scene cannot be made or the path cannot be written.
    pub fn save_scene(&mut self, path: &Path, deformed: bool) -> Result<(), String> {
        let result = (|| {
            let spec = self.scene_spec(deformed)?;
            let json = serde_json::to_string_pretty(&spec).map_err(|e| e.to_string())? + "\n";
            self.deliver(path, json.as_bytes())
        })();
        self.report_save(path, result)
    }

    /// Saves become downloads (the web page, which has no file system to write to): each save is
    /// queued for [`SoftbodyApp::take_downloads`] under its file name instead of being written.
    pub fn save_as_downloads(&mut self) {
        self.downloads.get_or_insert_with(Vec::new);
    }

    /// The saves queued since the last call, as (file name, bytes), when saves are downloads.
    pub fn take_downloads(&mut self) -> Vec<(String, Vec<u8>)> {
        self.downloads
            .as_mut()
            .map(std::mem::take)
            .unwrap_or_default()
    }

    /// Where a save's bytes go: atomically to `path` on disk, or queued as a download named after
    /// it (see [`SoftbodyApp::save_as_downloads`]).
    fn deliver(&mut self, path: &Path, bytes: &[u8]) -> Result<(), String> {
        if let Some(queue) = &mut self.downloads {
            let name = path.file_name().map_or_else(
                || "softbody.txt".into(),
                |n| n.to_string_lossy().into_owned(),
            );
            queue.push((name, bytes.to_vec()));
            return Ok(());
        }
        crate::paths::check_writable(path)?;
        write_atomic(path, bytes)
    }

    fn report_save(&mut self, path: &Path, result: Result<(), String>) -> Result<(), String> {
        match &result {
            Ok(()) => self.say(format!("saved {}", path.display())),
            Err(e) => self.complain(format!("not saved: {e}")),
        }
        result
    }
}

/// The first body of `world` as a scene's body: `blueprint` at `origin`, with its parameters.
fn body_spec<D: Dim>(
    world: &World<D>,
    blueprint: BlueprintSpec,
    origin: Coords,
    texture: Option<String>,
) -> BodySpec {
    let Some(body) = world.bodies().first() else {
        return BodySpec {
            blueprint,
            ..BodySpec::default()
        };
    };
    let (deformation, beta) = match body.deformation() {
        Deformation::Rigid => (None, None),
        Deformation::Linear { beta } => (Some("linear"), Some(beta)),
        Deformation::Quadratic { beta } => (Some("quadratic"), Some(beta)),
    };
    BodySpec {
        blueprint,
        spacing: Some(shortest(body.spacing())),
        origin: Some(origin),
        stiffness: Some(shortest(body.stiffness())),
        damping: Some(shortest(body.damping())),
        air_drag: (body.air_drag() > 0.0).then(|| shortest(body.air_drag())),
        deformation: deformation.map(String::from),
        beta: beta.map(shortest),
        rotation: Some(body.rotation_estimator().name().into()),
        texture,
        plasticity: body.plasticity().map(|p| softbody_scene::PlasticitySpec {
            yield_strain: Some(shortest(p.yield_strain)),
            creep: Some(shortest(p.creep)),
            max: Some(shortest(p.max)),
        }),
        regions: body
            .region_width()
            .map(|w| softbody_scene::RegionsSpec { width: w as u64 }),
        fracture: body.fracture().map(|f| softbody_scene::FractureSpec {
            strain: Some(shortest(f.strain)),
            rotation: (f.rotation > 0.0).then(|| shortest(f.rotation)),
            max_breaks_per_step: Some(f64::from(f.max_breaks_per_step)),
            min_piece: Some(f64::from(f.min_piece)),
        }),
        ..BodySpec::default()
    }
}

/// `spec` completed from the world the app built: the mode and step, the world's physical settings
/// and obstacles, how long to run, and with `deformed` the current positions.
fn world_spec<D: Dim>(
    mut spec: SceneSpec,
    world: &World<D>,
    mode: Mode,
    deformed: bool,
) -> SceneSpec {
    spec.mode = Some(mode.name().into());
    spec.dt = Some(world.dt());
    put_world(&mut spec, world);
    let physical = world.is_physical();
    let live = mode == Mode::Continuous;
    spec.steps = (live || physical).then_some(600);
    spec.until_rest = (!live && !physical).then_some(true);
    put_bodies(&mut spec, world, deformed);
    spec
}
