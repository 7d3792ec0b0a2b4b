//! The app's state and what happens in a frame, apart from drawing.

use glam::Vec2;
use softbody::world::Bounds;
use softbody::{BodyState, Builtin, Dim2, Falloff, FixedClock, Mode, World};
use softbody_render::{Canvas, View};
use softbody_scene::files::MemoryFiles;

use super::body_choice::BodyChoice;
use super::frame_stats::FrameStats;
use super::obstacle_tool::{HeldObstacle, ObstacleKind};
use super::settings::Settings;
use super::space3d::Space3;

/// Runs `$e` with `$w` bound to the world on screen, mutably: the 3D one while the 3D view is
/// shown, else the 2D one. The expression is written once and compiled for both.
macro_rules! on_world {
    ($app:expr, |$w:ident| $e:expr) => {
        match $app.three.as_mut() {
            Some(space) => {
                let $w = &mut space.world;
                $e
            }
            None => {
                let $w = &mut $app.world;
                $e
            }
        }
    };
}

/// As [`on_world!`], with `$w` bound to the world on screen for reading.
macro_rules! on_world_ref {
    ($app:expr, |$w:ident| $e:expr) => {
        match $app.three.as_ref() {
            Some(space) => {
                let $w = &space.world;
                $e
            }
            None => {
                let $w = &$app.world;
                $e
            }
        }
    };
}
pub(super) use on_world_ref;

/// What the user sees the body doing.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Being deformed (release mode, before `s`).
    Deforming,
    /// Settling back after `s`, or moving in the live mode.
    Settling,
    /// At rest.
    AtRest,
    /// Paused.
    Paused,
}

/// A particle held by the pointer.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(super) struct Grab {
    pub body: usize,
    pub particle: usize,
    /// Where the pointer was, in world units, at the last drag event.
    pub last: Vec2,
}

/// A message shown on screen.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Status {
    pub text: String,
    pub error: bool,
}

/// The whole app: the world on screen, the settings, and the interaction state. One call of
/// [`SoftbodyApp::ui`] is one frame.
pub struct SoftbodyApp {
    /// The 2D bodies (on screen unless the 3D view is shown).
    pub world: World<Dim2>,
    /// The 3D view and its world, while a 3D body or scene is on screen.
    pub(super) three: Option<Space3>,
    /// Where files are read from: the disk with files opened by bytes laid over it, or the web
    /// page's files.
    pub(super) files: MemoryFiles,
    /// Every parameter.
    pub settings: Settings,
    /// The body (or scene) on screen.
    pub choice: BodyChoice,
    /// Paused: no steps run until resumed (`space`) or stepped (`.`).
    pub paused: bool,
    /// The key help overlay (`h`, F1).
    pub show_help: bool,
    /// The side panel of parameters (`p`).
    pub show_panel: bool,
    /// Lines the app printed to standard output (the at-rest reports), kept for tests.
    pub printed: Vec<String>,
    /// World point shown at the centre of the view.
    pub(super) focus: Vec2,
    pub(super) clock: FixedClock,
    pub(super) grab: Option<Grab>,
    pub(super) undo: Vec<Vec<Vec<Vec2>>>,
    pub(super) status: Option<Status>,
    /// Step count at the last `s`, while the settle it started is running.
    pub(super) settling_since: Option<u64>,
    pub(super) canvas: Option<Canvas>,
    pub(super) texture: Option<egui::TextureHandle>,
    pub(super) view: Option<View>,
    pub(super) area: Option<egui::Rect>,
    /// Rest-shape outlines of the bodies, computed when the overlay is first shown.
    pub(super) outlines: Option<Vec<Vec<(u32, u32)>>>,
    pub(super) frames: FrameStats,
    pub(super) last_frame: Option<web_time::Instant>,
    pub(super) file_field: String,
    pub(super) rect_size: (usize, usize),
    /// `--measure-frames`: stop after this many seconds and print the frame statistics.
    pub(super) measure: Option<(f64, f64)>,
    pub(super) quit: bool,
    /// The example scenes for the panel's picker, found once.
    pub(super) scenes: Vec<std::path::PathBuf>,
    /// Which of them are 3D.
    pub(super) scenes_3d: Vec<bool>,
    /// The walls a scene brought (kept when the walls are toggled).
    pub(super) scene_bounds: Option<Bounds<Dim2>>,
    /// The window's edges in world units, the walls when no scene brought its own.
    pub(super) window_bounds: Option<Bounds<Dim2>>,
    /// What the pointer does: grab particles, draw an outline, or place obstacles.
    pub tool: Tool,
    /// What the obstacle tool places.
    pub obstacle_kind: ObstacleKind,
    /// Its size, world units.
    pub obstacle_size: f32,
    pub(super) held_obstacle: Option<HeldObstacle>,
    /// Each body's mesh, made when first drawn as a mesh or a texture.
    pub(super) meshes: Option<Vec<softbody_render::Mesh>>,
    /// Each body's texture, made when first drawn textured.
    pub(super) textures: Option<Vec<softbody_render::Texture>>,
    /// A scene's textures, by body.
    pub(super) scene_textures: Vec<Option<softbody_scene::TextureSource>>,
    pub(super) drawing: super::draw_tool::Drawing,
    /// Where the panel's Save buttons write.
    pub save_field: String,
    /// Save scenes with the current deformed positions.
    pub save_deformed: bool,
    /// The image worn as a texture, when the texture choice is an image.
    pub(super) texture_image: Option<std::path::PathBuf>,
    /// Saves queued as downloads, when saves are downloads (the web page).
    pub(super) downloads: Option<Vec<(String, Vec<u8>)>>,
    /// Files are opened with the host's file picker (the web page) rather than a typed path.
    pub(super) file_picker: bool,
    /// The panel's Open button was pressed while `file_picker` is on.
    pub(super) file_request: bool,
}

/// The default world point bodies are built around: the middle of a 512 × 512 window at zoom 1.
pub const CENTRE: Vec2 = Vec2::new(256.0, 256.0);

/// At most this many drags can be undone.
pub(super) const UNDO_DEPTH: usize = 64;

/// What the pointer does in the drawing area; one at a time.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum Tool {
    /// Grab and drag particles (the thesis's interaction).
    #[default]
    Grab,
    /// Draw an outline that becomes a body (`d`).
    Draw,
    /// Place, move and delete obstacles (`t`).
    Obstacle,
}

impl SoftbodyApp {
    /// The app on `choice` with `settings`.
    ///
    /// # Errors
    /// A message when the body cannot be built (a bad blueprint or scene file).
    pub fn new(choice: BodyChoice, settings: Settings) -> Result<Self, String> {
        Self::new_in(choice, settings, MemoryFiles::over_disk())
    }

    /// The app on `choice` with `settings`, reading its files from `files` (and keeping them:
    /// files opened later by bytes are laid there too).
    ///
    /// # Errors
    /// A message when the body cannot be built (a bad blueprint or scene file).
    pub fn new_in(
        choice: BodyChoice,
        settings: Settings,
        files: MemoryFiles,
    ) -> Result<Self, String> {
        let (world, settings, three, scene_textures) = if choice.is_3d(&files) {
            let (space, settings) = Space3::build(&choice, &settings, &files)?;
            let flat = BodyChoice::default().build(&settings, CENTRE, &files)?;
            (flat.world, settings, Some(space), Vec::new())
        } else {
            let built = choice.build(&settings, CENTRE, &files)?;
            (built.world, built.settings, None, built.textures)
        };
        let focus = focus_of(&world);
        let rect_size = match choice {
            BodyChoice::Builtin(Builtin::Rectangle { width, height }) => (width, height),
            _ => (30, 20),
        };
        let clock = FixedClock::new(
            three.as_ref().map_or(world.dt(), |s| s.world.dt()),
            softbody::params::MAX_STEPS_PER_FRAME.default as u32,
        )
        .map_err(|e| e.to_string())?;
        let file_field = match &choice {
            BodyChoice::File { path, .. }
            | BodyChoice::Scene(path)
            | BodyChoice::Image { path, .. } => path.display().to_string(),
            _ => String::new(),
        };
        // A scene's bodies are already released: their settle is running.
        let settling_since = matches!(choice, BodyChoice::Scene(_)).then_some(0);
        let text = if three.is_some() {
            "3D: right-drag orbits · wheel zooms · f resets the view"
        } else if world.is_physical() {
            "drag a body to throw it around · t: obstacle tool · p: parameters"
        } else {
            "drag any particle with the mouse, then press s to release it"
        };
        let status = Some(Status {
            text: text.into(),
            error: false,
        });
        Ok(Self {
            world,
            three,
            settings,
            choice,
            paused: false,
            show_help: false,
            show_panel: false,
            printed: Vec::new(),
            focus,
            clock,
            grab: None,
            undo: Vec::new(),
            status,
            settling_since,
            canvas: None,
            texture: None,
            view: None,
            area: None,
            outlines: None,
            frames: FrameStats::default(),
            last_frame: None,
            file_field,
            rect_size,
            measure: None,
            quit: false,
            scenes_3d: Vec::new(),
            scenes: super::body_choice::example_scenes(&files),
            files,
            scene_bounds: None,
            window_bounds: None,
            tool: Tool::Grab,
            obstacle_kind: ObstacleKind::Circle,
            obstacle_size: 30.0,
            held_obstacle: None,
            meshes: None,
            textures: None,
            scene_textures,
            drawing: super::draw_tool::Drawing::default(),
            save_field: "saved.json".into(),
            save_deformed: true,
            texture_image: None,
            downloads: None,
            file_picker: false,
            file_request: false,
        })
        .map(|mut app: Self| {
            app.scenes_3d = app
                .scenes
                .iter()
                .map(|p| softbody_scene::scene_dimensions(p, &app.files).is_ok_and(|d| d == 3))
                .collect();
            app.after_new_world();
            app
        })
    }

    /// Runs for `seconds` of wall time, then prints frame statistics and closes (`--measure-frames`).
    pub fn measure_frames(&mut self, seconds: f64) {
        self.measure = Some((seconds, 0.0));
        self.frames.reset();
    }

    /// Frame timing.
    pub fn frame_stats(&self) -> &FrameStats {
        &self.frames
    }

    /// The example scenes the panel offers.
    pub fn scenes(&self) -> &[std::path::PathBuf] {
        &self.scenes
    }

    /// The message on screen, if any.
    pub fn status(&self) -> Option<&str> {
        self.status.as_ref().map(|s| s.text.as_str())
    }

    /// The view of the last frame (world ↔ physical pixels of the drawing area), once drawn.
    pub fn view(&self) -> Option<View> {
        self.view
    }

    /// The picture of the last frame (what the window shows, before egui's HUD text).
    pub fn canvas(&self) -> Option<&Canvas> {
        self.canvas.as_ref()
    }

    /// The drawing area of the last frame, in egui points.
    pub fn area(&self) -> Option<egui::Rect> {
        self.area
    }

    /// Where world point `p` was on screen in the last frame, in egui points.
    pub fn screen_of(&self, p: Vec2, pixels_per_point: f32) -> Option<egui::Pos2> {
        let (view, area) = (self.view?, self.area?);
        let q = view.to_pixel(p) / pixels_per_point;
        Some(area.min + egui::vec2(q.x, q.y))
    }

    /// What the body is doing, as the HUD says it.
    pub fn phase(&self) -> Phase {
        if self.paused {
            return Phase::Paused;
        }
        let states: Vec<BodyState> =
            on_world_ref!(self, |w| w.bodies().iter().map(|b| b.state()).collect());
        if states.iter().all(|s| matches!(s, BodyState::AtRest { .. })) {
            Phase::AtRest
        } else if states.contains(&BodyState::Moving) {
            Phase::Settling
        } else {
            Phase::Deforming
        }
    }

    /// Shows `text` on the status line.
    pub fn say(&mut self, text: impl Into<String>) {
        self.status = Some(Status {
            text: text.into(),
            error: false,
        });
    }

    pub(super) fn complain(&mut self, text: impl Into<String>) {
        self.status = Some(Status {
            text: text.into(),
            error: true,
        });
    }

    /// Prints a line to standard output and keeps it in [`SoftbodyApp::printed`].
    fn print(&mut self, line: String) {
        println!("{line}");
        self.printed.push(line);
    }

    /// Rebuilds the bodies from the current choice and settings (reset, new body, new spacing). On
    /// failure the current bodies stay and the error is shown.
    pub fn rebuild(&mut self) {
        if self.three.is_some() {
            match Space3::build(&self.choice, &self.settings, &self.files) {
                Ok((mut space, settings)) => {
                    if let Some(old) = &self.three {
                        // A reset keeps the view.
                        space.camera = old.camera;
                        space.size = old.size;
                    }
                    self.three = Some(space);
                    self.settings = settings;
                    self.after_new_world();
                }
                Err(e) => self.complain(e),
            }
            return;
        }
        match self.choice.build(&self.settings, CENTRE, &self.files) {
            Ok(built) => {
                self.world = built.world;
                self.settings = built.settings;
                self.scene_textures = built.textures;
                self.focus = focus_of(&self.world);
                self.after_new_world();
            }
            Err(e) => self.complain(e),
        }
    }

    /// Shows `choice` instead of the current body; on failure the current body stays.
    pub fn choose(&mut self, choice: BodyChoice) {
        let what = choice.label();
        let files = &self.files;
        if choice.is_3d(files) {
            let settings = &self.settings;
            match super::guard::guarded(&what, || Space3::build(&choice, settings, files)) {
                Ok((space, settings)) => {
                    self.three = Some(space);
                    self.settings = settings;
                    let label = choice.label();
                    self.choice = choice;
                    self.after_new_world();
                    self.say(format!("{label} in 3D: right-drag orbits, f resets"));
                }
                Err(e) => self.complain(e),
            }
            return;
        }
        let settings = &self.settings;
        match super::guard::guarded(&what, || choice.build(settings, CENTRE, files)) {
            Ok(built) => {
                self.three = None;
                self.world = built.world;
                self.settings = built.settings;
                self.scene_textures = built.textures;
                self.focus = focus_of(&self.world);
                if let BodyChoice::Builtin(Builtin::Rectangle { width, height }) = choice {
                    self.rect_size = (width, height);
                }
                let label = choice.label();
                self.choice = choice;
                self.after_new_world();
                self.say(format!("showing {label}"));
            }
            Err(e) => self.complain(e),
        }
    }

    /// Files are picked with the host's file picker (the web page): the panel's Open button asks
    /// for one ([`SoftbodyApp::take_file_request`]) instead of reading a typed path.
    pub fn use_file_picker(&mut self) {
        self.file_picker = true;
    }

    /// ctrl+O, or the panel's Open button: with a file picker (the web page), asks for it; else
    /// opens the panel, where a path is typed beside Open….
    pub fn ask_for_file(&mut self) {
        if self.file_picker {
            self.file_request = true;
        } else {
            self.show_panel = true;
            self.say("type a path beside Open… (or drop a file on the window)");
        }
    }

    /// Whether the Open button was pressed since the last call (with [`SoftbodyApp::use_file_picker`]).
    pub fn take_file_request(&mut self) -> bool {
        std::mem::take(&mut self.file_request)
    }

    /// Opens a file given by its name and bytes (dropped on the web page, or picked there): it is
    /// laid in memory as `dropped/NAME` ([`softbody_scene::files`]) and opened as
    /// [`SoftbodyApp::open_path`] opens a file.
    pub fn open_bytes(&mut self, name: &str, bytes: &[u8]) {
        let name = std::path::Path::new(name)
            .file_name()
            .map_or_else(|| "file".into(), |n| n.to_string_lossy().into_owned());
        let path = std::path::Path::new("dropped").join(name);
        self.files.add(path.clone(), bytes.to_vec());
        self.open_path(&path);
    }

    /// Opens a blueprint file (`.txt`) or a scene (`.json`); errors name the file and line and keep
    /// the current body.
    pub fn open_path(&mut self, path: &std::path::Path) {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        if ext == "json" {
            self.choose(BodyChoice::Scene(path.to_path_buf()));
            return;
        }
        if matches!(ext.as_str(), "png" | "jpg" | "jpeg") {
            let columns = self.settings.image_columns.round().max(1.0) as usize;
            let threshold = self.settings.image_threshold;
            let shown = path.display().to_string();
            let files = &self.files;
            match super::guard::guarded(&shown, || {
                BodyChoice::from_image(path, columns, threshold, files)
            }) {
                Ok(choice) => self.choose(choice),
                Err(e) => self.complain(e),
            }
            return;
        }
        let shown = path.display().to_string();
        let files = &self.files;
        match super::guard::guarded(&shown, || BodyChoice::from_file(path, files)) {
            Ok(choice) => self.choose(choice),
            Err(e) => self.complain(e),
        }
    }

    fn after_new_world(&mut self) {
        self.outlines = None;
        self.forget_looks();
        if self.three.is_some() {
            // The 3D view draws spheres: a scene's textures belong to the 2D one.
            self.scene_textures.clear();
        }
        if self.scene_textures.iter().any(Option::is_some)
            || matches!(self.choice, BodyChoice::Image { .. })
        {
            self.settings.look = softbody_render::Look::Texture;
        }
        self.grab = None;
        self.held_obstacle = None;
        if self.three.is_some() {
            self.settings.look = softbody_render::Look::Points;
            self.tool = Tool::Grab;
        }
        self.scene_bounds = match self.choice {
            BodyChoice::Scene(_) if self.three.is_none() => self.world.settings().bounds,
            _ => None,
        };
        if !matches!(self.choice, BodyChoice::Scene(_)) {
            // A built-in or file body enters the world the panel describes.
            self.apply_physics();
        }
        self.undo.clear();
        self.settling_since = matches!(self.choice, BodyChoice::Scene(_)).then_some(0);
        self.clock.reset();
        let dt = on_world_ref!(self, |w| w.dt());
        let _ = self.clock.set_dt(dt);
    }

    /// Puts the settings into every body and the clock (after a slider moved).
    pub fn apply_settings(&mut self) {
        let mut error = None;
        let settings = &self.settings;
        on_world!(self, |w| for body in w.bodies_mut() {
            if let Err(e) = settings.apply_basic(body) {
                error = Some(e.to_string());
            }
        });
        let dt = f64::from(self.settings.dt);
        if let Err(e) = self.clock.set_dt(dt) {
            error = Some(e.to_string());
        } else if let Err(e) = on_world!(self, |w| w.clock_mut().set_dt(dt)) {
            error = Some(e.to_string());
        }
        if let Some(e) = error {
            self.complain(e);
        }
    }

    /// Switches between the thesis's deform-then-release mode and the live mode.
    pub fn set_live(&mut self, live: bool) {
        self.settings.live = live;
        let mode = self.settings.mode();
        on_world!(self, |w| for body in w.bodies_mut() {
            body.unpin();
            body.set_mode(mode);
        });
        self.grab = None;
        if let Some(space) = &mut self.three {
            space.grab = None;
        }
        self.settling_since = None;
        self.say(if live {
            "live mode: the body is simulated continuously; drag it around"
        } else {
            "deform mode: drag particles, then press s to release"
        });
    }

    /// The thesis's `q`: toggles moving a single particle.
    pub fn toggle_single(&mut self) {
        self.settings.single = !self.settings.single;
        self.say(if self.settings.single {
            "single-particle mode (q): only the grabbed particle moves"
        } else {
            "falloff mode (q): nearby particles follow"
        });
    }

    /// The thesis's `s`: fits the pose, fixes the goals, and lets the bodies settle back.
    pub fn release(&mut self) {
        if self.settings.live {
            return;
        }
        let steps = on_world!(self, |w| {
            for body in w.bodies_mut() {
                body.release();
            }
            w.steps()
        });
        self.grab = None;
        if let Some(space) = &mut self.three {
            space.grab = None;
        }
        self.settling_since = Some(steps);
        self.say("released: settling back");
    }

    /// Undoes the last drag (ctrl+z).
    pub fn undo(&mut self) {
        if let Some(space) = &mut self.three {
            let Some(positions) = space.undo.pop() else {
                self.say("nothing to undo");
                return;
            };
            for (body, p) in space.world.bodies_mut().iter_mut().zip(&positions) {
                let _ = body.set_positions(p);
            }
            space.grab = None;
            self.settling_since = None;
            self.say("undid the last drag");
            return;
        }
        let Some(positions) = self.undo.pop() else {
            self.say("nothing to undo");
            return;
        };
        for (body, p) in self.world.bodies_mut().iter_mut().zip(&positions) {
            if body.set_positions(p).is_err() {
                continue;
            }
        }
        self.grab = None;
        self.settling_since = None;
        self.say("undid the last drag");
    }

    /// One step now, paused or not (`.`).
    pub fn step_once(&mut self) {
        if let Err(e) = on_world!(self, |w| w.step()) {
            self.complain(e.to_string());
        }
        self.check_rest();
    }

    /// Advances the clock by `elapsed` seconds of wall time and runs the steps that are due.
    pub fn advance(&mut self, elapsed: f64) {
        if self.paused {
            return;
        }
        let n = self.clock.advance(elapsed);
        if n > 0
            && let Err(e) = on_world!(self, |w| w.step_many(u64::from(n)))
        {
            self.complain(e.to_string());
        }
        self.check_rest();
    }

    fn check_rest(&mut self) {
        let (at_rest, now, dt) = on_world_ref!(self, |w| (w.is_at_rest(), w.steps(), w.dt()));
        if let Some(since) = self.settling_since
            && at_rest
        {
            self.settling_since = None;
            let steps = now - since;
            let seconds = steps as f64 * dt;
            self.print(format!("at rest: {steps} steps, {seconds:.2} s simulated"));
            self.say(format!(
                "at rest after {steps} steps ({seconds:.1} s simulated)"
            ));
        }
    }

    /// The particle nearest `world` within the pick radius (screen pixels at `scale` pixels per
    /// world unit), as (body, particle).
    pub fn pick(&self, world: Vec2, scale: f32) -> Option<(usize, usize)> {
        let radius = self.settings.pick_radius / scale.max(1e-6);
        let mut best: Option<(usize, usize, f32)> = None;
        for (b, body) in self.world.bodies().iter().enumerate() {
            if let Some(i) = body.pick(world, radius) {
                let d = body.positions()[i].distance(world);
                if best.is_none_or(|(_, _, bd)| d < bd) {
                    best = Some((b, i, d));
                }
            }
        }
        best.map(|(b, i, _)| (b, i))
    }

    /// Pointer pressed at world point `at`: grabs the nearest particle within the pick radius.
    /// Returns whether something was grabbed.
    pub fn press(&mut self, at: Vec2, scale: f32) -> bool {
        let Some((b, particle)) = self.pick(at, scale) else {
            return false;
        };
        if !self.settings.live {
            if self.undo.len() == UNDO_DEPTH {
                self.undo.remove(0);
            }
            self.undo.push(
                self.world
                    .bodies()
                    .iter()
                    .map(|b| b.positions().to_vec())
                    .collect(),
            );
            // Grabbing while a body settles stops the settle: a new deformation starts from here.
            let body = &mut self.world.bodies_mut()[b];
            if body.state() == BodyState::Moving {
                let _ = body.drag(particle, Vec2::ZERO, Falloff::Individual);
            }
            self.settling_since = None;
        } else {
            let _ = self.world.bodies_mut()[b].pin(particle, at);
        }
        self.grab = Some(Grab {
            body: b,
            particle,
            last: at,
        });
        true
    }

    /// Pointer moved to world point `at` while pressed: drags the grabbed particle.
    pub fn drag_to(&mut self, at: Vec2) {
        let Some(grab) = self.grab else { return };
        let falloff = self.settings.falloff();
        let live = self.settings.live;
        let body = &mut self.world.bodies_mut()[grab.body];
        let result = if live {
            body.pin(grab.particle, at)
        } else {
            body.drag(grab.particle, at - grab.last, falloff)
        };
        if let Err(e) = result {
            self.complain(e.to_string());
        }
        self.grab = Some(Grab { last: at, ..grab });
    }

    /// Pointer released: lets go.
    pub fn let_go(&mut self) {
        if let Some(grab) = self.grab.take() {
            self.world.bodies_mut()[grab.body].unpin();
        }
        if let Some(space) = &mut self.three
            && let Some(grab) = space.grab.take()
        {
            space.world.bodies_mut()[grab.body].unpin();
        }
    }

    /// The grabbed particle, as (body, particle).
    pub fn grabbed(&self) -> Option<(usize, usize)> {
        self.grab.map(|g| (g.body, g.particle))
    }

    /// Whether the body's mode is the live (continuous) one.
    pub fn is_live(&self) -> bool {
        on_world_ref!(self, |w| w
            .bodies()
            .first()
            .is_some_and(|b| b.mode() == Mode::Continuous))
    }

    /// The stage timers of the last step of the world on screen.
    pub fn step_stats(&self) -> softbody::StepStats {
        on_world_ref!(self, |w| w.stats())
    }

    /// How many particles are on screen.
    pub fn particle_count(&self) -> usize {
        on_world_ref!(self, |w| w.bodies().iter().map(|b| b.len()).sum())
    }

    /// Whether every body on screen is at rest.
    pub fn is_at_rest(&self) -> bool {
        on_world_ref!(self, |w| w.is_at_rest())
    }
}

/// The middle of the walls, or of the bodies' rest shapes.
fn focus_of(world: &World<Dim2>) -> Vec2 {
    if let Some(b) = world.settings().bounds {
        return (b.min + b.max) * 0.5;
    }
    let n = world.bodies().len().max(1) as f32;
    world
        .bodies()
        .iter()
        .map(|b| b.rest().centre().as_vec2())
        .sum::<Vec2>()
        / n
}
