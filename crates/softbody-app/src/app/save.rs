//! Saving from the app: the body's blueprint (the text format) and the whole scene (the JSON of
//! `softbody simulate`), with the current deformed state when asked. Every write is atomic: a save
//! that fails leaves the file that was there untouched and says why.

use std::path::Path;

use softbody::{Builtin, Deformation, Dim, Mode, World};
use softbody_scene::{
    BlueprintSpec, BodySpec, Coords, RigidBodySpec, RigidShapeSpec, SceneSpec, Spin, put_bodies,
    put_world, write_atomic,
};

use super::body_choice::BodyChoice;
use softbody_scene::shortest;

use super::rigid_tool::DropShape;
use super::shown::Shown;
use super::state::{CENTRE, SoftbodyApp};
use crate::rigid::SavedRigid;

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
            put_rigid(&mut spec, &self.saved_rigid(), deformed);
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
            let mut spec = world_spec(spec, &space.world, mode, deformed);
            put_rigid(&mut spec, &self.saved_rigid(), deformed);
            return Ok(spec);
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
        let mut spec = world_spec(spec, world, mode, deformed);
        put_rigid(&mut spec, &self.saved_rigid(), deformed);
        Ok(spec)
    }

    /// What a save needs of the rigid bodies on screen.
    fn saved_rigid(&self) -> SavedRigid {
        match self.shown() {
            Shown::Flat(s) => s.rigid.saved(),
            Shown::Solid(s) => s.rigid.saved(),
        }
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

/// Numbers as a scene's coordinates (2 or 3 of them), each the shortest decimal of its f32.
fn coords(v: &[f32]) -> Coords {
    match v {
        [x, y] => [shortest(*x), shortest(*y)].into(),
        [x, y, z, ..] => [shortest(*x), shortest(*y), shortest(*z)].into(),
        _ => [0.0, 0.0].into(),
    }
}

/// The rigid bodies into `spec`: the scene's own that are still there (the file's entries), then
/// those dropped since, with the panel's density and friction if it set them; with `now`, each
/// where it is and as it moves now, else where it started.
fn put_rigid(spec: &mut SceneSpec, saved: &SavedRigid, now: bool) {
    if spec.rigid_bodies.len() > saved.scene_bodies {
        // Removed in the app: so are the attachments to them.
        spec.rigid_bodies.truncate(saved.scene_bodies);
        let n = saved.scene_bodies;
        spec.attachments
            .retain(|a| a.rigid_body.is_none_or(|j| j < n));
    }
    for (dropped, at) in &saved.dropped {
        let size = shortest(dropped.size);
        let shape = match dropped.shape {
            DropShape::Box => RigidShapeSpec {
                kind: "box".into(),
                half_extents: Some(coords(&vec![dropped.size; at.len()])),
                ..RigidShapeSpec::default()
            },
            DropShape::Ball => RigidShapeSpec {
                kind: "circle".into(),
                radius: Some(size),
                ..RigidShapeSpec::default()
            },
        };
        spec.rigid_bodies.push(RigidBodySpec {
            shape,
            position: Some(coords(at)),
            density: Some(shortest(dropped.density)),
            friction: Some(shortest(dropped.friction)),
            ..RigidBodySpec::default()
        });
    }
    for (i, body) in spec.rigid_bodies.iter_mut().enumerate() {
        let dynamic = body.kind.as_deref().is_none_or(|k| k == "dynamic");
        if let (true, Some(d)) = (dynamic, saved.material.0) {
            body.density = Some(shortest(d));
            body.mass = None;
        }
        if let Some(f) = saved.material.1 {
            body.friction = Some(shortest(f));
        }
        let Some([position, rotation, velocity, spin]) = saved.now.get(i).filter(|_| now) else {
            continue;
        };
        body.position = Some(coords(position));
        body.velocity = Some(coords(velocity));
        match (rotation.as_slice(), spin.as_slice()) {
            ([angle], [w]) => {
                body.angle = Some(shortest(*angle));
                body.angular_velocity = Some(Spin::About(shortest(*w)));
            }
            ([x, y, z, w], [a, b, c]) => {
                body.rotation = Some([shortest(*x), shortest(*y), shortest(*z), shortest(*w)]);
                body.angular_velocity =
                    Some(Spin::Axis([shortest(*a), shortest(*b), shortest(*c)]));
            }
            _ => {}
        }
    }
}
