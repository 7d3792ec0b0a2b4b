//! Saving from the app: the body's blueprint (the text format) and the whole scene (the JSON of
//! `softbody simulate`), with the current deformed state when asked. Every write is atomic: a save
//! that fails leaves the file that was there untouched and says why.

use std::path::Path;

use softbody::{Builtin, Deformation, Mode};
use softbody_scene::{BlueprintSpec, BodySpec, SceneSpec, put_world, write_atomic};

use super::body_choice::BodyChoice;
use super::state::{CENTRE, SoftbodyApp};

impl SoftbodyApp {
    /// Saves the body's blueprint to `path` in the text format.
    ///
    /// # Errors
    /// A message for a scene (which has no single blueprint) or a path that cannot be written.
    pub fn save_blueprint(&mut self, path: &Path) -> Result<(), String> {
        let result = (|| {
            let bp = self.choice.blueprint().ok_or(
                "a scene's bodies have no single blueprint: save the scene instead (.json)",
            )?;
            crate::cli::check_writable(path)?;
            let text = format!(
                "; {} ({} × {}, {} particles)\n{}",
                self.choice.label(),
                bp.width(),
                bp.height(),
                bp.particle_count(),
                bp.to_text()
            );
            write_atomic(path, text.as_bytes())
        })();
        self.report_save(path, result)
    }

    /// The scene on screen as a scene file: the bodies and their parameters, the world, and — with
    /// `deformed` — every particle's current position.
    ///
    /// # Errors
    /// A message when a scene's own file cannot be read back.
    pub fn scene_spec(&self, deformed: bool) -> Result<SceneSpec, String> {
        let mut spec = match &self.choice {
            BodyChoice::Scene(path) => {
                let text = std::fs::read_to_string(path)
                    .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
                serde_json::from_str::<SceneSpec>(&text)
                    .map_err(|e| format!("{}: {e}", path.display()))?
            }
            choice => {
                let body = &self.world.bodies()[0];
                let blueprint = match choice {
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
                let origin = match choice {
                    BodyChoice::Drawn { centre, .. } => *centre,
                    _ => CENTRE,
                };
                let (deformation, beta) = match body.deformation() {
                    Deformation::Rigid => (None, None),
                    Deformation::Linear { beta } => (Some("linear"), Some(beta)),
                    Deformation::Quadratic { beta } => (Some("quadratic"), Some(beta)),
                };
                SceneSpec {
                    bodies: vec![BodySpec {
                        blueprint,
                        spacing: Some(f64::from(body.spacing())),
                        origin: Some([f64::from(origin.x), f64::from(origin.y)].into()),
                        stiffness: Some(f64::from(body.stiffness())),
                        damping: Some(f64::from(body.damping())),
                        deformation: deformation.map(String::from),
                        beta: beta.map(f64::from),
                        rotation: Some(body.rotation_estimator().name().into()),
                        texture: match choice {
                            BodyChoice::Image { path, .. } => Some(path.display().to_string()),
                            _ => None,
                        },
                        ..BodySpec::default()
                    }],
                    mode: Some(self.settings.mode().name().into()),
                    dt: Some(self.world.dt()),
                    ..SceneSpec::default()
                }
            }
        };
        if !matches!(self.choice, BodyChoice::Scene(_)) {
            put_world(&mut spec, &self.world);
            let physical = self.world.is_physical();
            let live = self.settings.mode() == Mode::Continuous;
            spec.steps = (live || physical).then_some(600);
            spec.until_rest = (!live && !physical).then_some(true);
            if let (Some(b), Some(body)) = (spec.bodies.first_mut(), self.world.bodies().first()) {
                b.plasticity = body.plasticity().map(|p| softbody_scene::PlasticitySpec {
                    yield_strain: Some(f64::from(p.yield_strain)),
                    creep: Some(f64::from(p.creep)),
                    max: Some(f64::from(p.max)),
                });
                b.regions = body
                    .region_width()
                    .map(|w| softbody_scene::RegionsSpec { width: w as u64 });
            }
        }
        if deformed {
            for (b, body) in spec.bodies.iter_mut().zip(self.world.bodies()) {
                b.positions = Some(
                    body.positions()
                        .iter()
                        .map(|p| [f64::from(p.x), f64::from(p.y)].into())
                        .collect(),
                );
                // The positions already hold the drags.
                b.drags.clear();
            }
        }
        Ok(spec)
    }

    /// Saves the scene on screen to `path` (see [`SoftbodyApp::scene_spec`]).
    ///
    /// # Errors
    /// A message when the scene cannot be made or the path cannot be written.
    pub fn save_scene(&mut self, path: &Path, deformed: bool) -> Result<(), String> {
        let result = (|| {
            crate::cli::check_writable(path)?;
            let spec = self.scene_spec(deformed)?;
            let json = serde_json::to_string_pretty(&spec).map_err(|e| e.to_string())? + "\n";
            write_atomic(path, json.as_bytes())
        })();
        self.report_save(path, result)
    }

    fn report_save(&mut self, path: &Path, result: Result<(), String>) -> Result<(), String> {
        match &result {
            Ok(()) => self.say(format!("saved {}", path.display())),
            Err(e) => self.complain(format!("not saved: {e}")),
        }
        result
    }
}
