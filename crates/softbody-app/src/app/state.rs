//! The app's state and what happens in a frame, apart from drawing.
//!
//! [`SoftbodyApp`] is built from parts, each with its own state: the space on screen
//! ([`Shown`]: the world, the hands on it and its view, 2D or 3D behind one interface,
//! [`super::space::Space`]), the settings, the picture ([`Screen`]), the frame timing. The parts
//! report to the app through [`Event`]s; the app alone decides what the status line says and
//! when a settle is over.

use glam::Vec2;
use softbody::{BodyState, Builtin, Dim2, FixedClock, World};
use softbody_render::View;
use softbody_scene::files::MemoryFiles;

use super::body_choice::BodyChoice;
use super::flat::Flat;
use super::frame_stats::FrameStats;
use super::look::Looks;
use super::obstacle_tool::ObstacleKind;
use super::screen::Screen;
use super::settings::Settings;
use super::shown::{Shown, Space2, Space3};
use super::space::{Event, Frame, Space, SpaceOf, Tool};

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

/// A message shown on screen.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Status {
    pub text: String,
    pub error: bool,
}

/// The whole app: the space on screen, the settings, and the interaction state. One call of
/// [`SoftbodyApp::ui`] is one frame.
pub struct SoftbodyApp {
    /// The space on screen: a 2D or a 3D world, the hands on it, and its view.
    pub(super) space: Shown,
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
    pub(super) clock: FixedClock,
    pub(super) status: Option<Status>,
    /// Step count at the last `s`, while the settle it started is running.
    pub(super) settling_since: Option<u64>,
    /// The picture of the last frame.
    pub(super) screen: Screen,
    pub(super) frames: FrameStats,
    pub(super) last_frame: Option<web_time::Instant>,
    pub(super) file_field: String,
    pub(super) rect_size: (usize, usize),
    /// The window's size in points, as the last frame had it (kept for the next start).
    pub(super) window_size: Option<(f32, f32)>,
    /// Set by SIGTERM: the window closes as by its close button (the session is kept).
    pub(super) terminate: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
    /// A rectangle too large to build at once, waiting for "build it anyway".
    pub(super) large_request: Option<(usize, usize)>,
    /// `--measure-frames`: stop after this many seconds and print the frame statistics.
    pub(super) measure: Option<(f64, f64)>,
    pub(super) quit: bool,
    /// The example scenes for the panel's picker, found once.
    pub(super) scenes: Vec<std::path::PathBuf>,
    /// Which of them are 3D.
    pub(super) scenes_3d: Vec<bool>,
    /// What the pointer does: grab particles, draw an outline, or place obstacles.
    pub tool: Tool,
    /// What the obstacle tool places.
    pub obstacle_kind: ObstacleKind,
    /// Its size, world units.
    pub obstacle_size: f32,
    /// What `b` drops, and the rigid bodies' density and friction.
    pub rigid_tool: super::rigid_tool::RigidTool,
    /// Where the panel's Save buttons write.
    pub save_field: String,
    /// Save scenes with the current deformed positions.
    pub save_deformed: bool,
    /// Saves queued as downloads, when saves are downloads (the web page).
    pub(super) downloads: Option<Vec<(String, Vec<u8>)>>,
    /// Files are opened with the host's file picker (the web page) rather than a typed path.
    pub(super) file_picker: bool,
    /// The panel's Open button was pressed while `file_picker` is on.
    pub(super) file_request: bool,
    /// A body being built off the UI thread.
    pub(super) building: Option<Building>,
    /// The desktop's file dialog (ctrl+o, Open… with no path typed), where it has one.
    pub(super) dialog: super::file_dialog::FileDialog,
    /// The GPU the world steps on (`--backend gpu`), if it was asked for and found.
    pub(super) gpu: Option<crate::gpu_step::GpuHandle>,
    /// Why the GPU asked for could not be had: the app runs on the CPU.
    pub(super) gpu_missing: Option<String>,
}

/// The app's parts that a frame of the space uses, borrowed apart.
pub(super) struct Parts<'a> {
    pub space: &'a mut Shown,
    pub screen: &'a mut Screen,
    pub clock: &'a mut FixedClock,
    pub paused: bool,
    pub cx: Frame<'a>,
}

/// Rectangles of more particles than this are built off the UI thread.
pub const BACKGROUND_BUILD: usize = 200_000;

/// A body being built on a thread of its own.
pub(super) struct Building {
    answer: std::sync::mpsc::Receiver<Result<super::body_choice::Built, String>>,
    choice: BodyChoice,
    particles: usize,
    since: web_time::Instant,
}

/// The default world point bodies are built around: the middle of a 512 × 512 window at zoom 1.
pub const CENTRE: Vec2 = Vec2::new(256.0, 256.0);

/// The 2D space of a freshly built world.
fn flat_space(built: super::body_choice::Built, choice: &BodyChoice) -> Space2 {
    let world = built.world;
    let scene_bounds = match choice {
        BodyChoice::Scene(_) => world.settings().bounds,
        _ => None,
    };
    let view = Flat::new(&world, scene_bounds, Looks::new(built.textures, built.keys));
    SpaceOf::with_rigid(world, view, built.rigid)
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
        let (space, settings) = if choice.is_3d(&files) {
            let (space, settings) = Space3::build(&choice, &settings, &files)?;
            (Shown::Solid(space), settings)
        } else {
            let built = choice.build(&settings, CENTRE, &files)?;
            let settings = built.settings.clone();
            (Shown::Flat(flat_space(built, &choice)), settings)
        };
        let rect_size = match choice {
            BodyChoice::Builtin(Builtin::Rectangle { width, height }) => (width, height),
            _ => (30, 20),
        };
        let clock = FixedClock::new(
            space.get().dt(),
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
        let text = if space.get().dimensions() == 3 {
            "3D: right-drag orbits · wheel zooms · f resets the view"
        } else if space.get().is_physical() {
            "drag a body to throw it around · t: obstacle tool · p: parameters"
        } else {
            "drag any particle with the mouse, then press s to release it"
        };
        let status = Some(Status {
            text: text.into(),
            error: false,
        });
        Ok(Self {
            space,
            settings,
            choice,
            paused: false,
            show_help: false,
            show_panel: false,
            printed: Vec::new(),
            clock,
            status,
            screen: Screen::default(),
            settling_since,
            frames: FrameStats::default(),
            last_frame: None,
            file_field,
            rect_size,
            large_request: None,
            window_size: None,
            terminate: None,
            measure: None,
            quit: false,
            scenes_3d: Vec::new(),
            scenes: super::body_choice::example_scenes(&files),
            files,
            tool: Tool::Grab,
            obstacle_kind: ObstacleKind::Circle,
            obstacle_size: 30.0,
            rigid_tool: super::rigid_tool::RigidTool::default(),
            save_field: "saved.json".into(),
            save_deformed: true,
            downloads: None,
            file_picker: false,
            file_request: false,
            dialog: super::file_dialog::FileDialog::default(),
            building: None,
            gpu: None,
            gpu_missing: None,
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

    /// The window's size in points, as the last frame had it or the last session left it.
    pub fn window_size(&self) -> Option<(f32, f32)> {
        self.window_size
    }

    /// The space on screen, whatever its dimension.
    pub fn space(&self) -> &dyn Space {
        self.space.get()
    }

    /// The space on screen, 2D or 3D.
    pub fn shown(&self) -> &Shown {
        &self.space
    }

    /// The 2D space, while a 2D body or scene is on screen.
    pub fn flat(&self) -> Option<&Space2> {
        match &self.space {
            Shown::Flat(s) => Some(s),
            Shown::Solid(_) => None,
        }
    }

    /// The 2D space, mutable.
    pub fn flat_mut(&mut self) -> Option<&mut Space2> {
        match &mut self.space {
            Shown::Flat(s) => Some(s),
            Shown::Solid(_) => None,
        }
    }

    /// The 2D world, while a 2D body or scene is on screen.
    pub fn world2(&self) -> Option<&World<Dim2>> {
        self.flat().map(|s| &s.world)
    }

    /// The 3D space, while a 3D body or scene is on screen.
    pub fn space3(&self) -> Option<&Space3> {
        match &self.space {
            Shown::Solid(s) => Some(s),
            Shown::Flat(_) => None,
        }
    }

    /// The 3D space, mutable (to move its camera, say).
    pub fn space3_mut(&mut self) -> Option<&mut Space3> {
        match &mut self.space {
            Shown::Solid(s) => Some(s),
            Shown::Flat(_) => None,
        }
    }

    /// The space, the picture and the clock, and what the space may read of the app, for one
    /// call.
    pub(super) fn parts(&mut self) -> Parts<'_> {
        Parts {
            space: &mut self.space,
            screen: &mut self.screen,
            clock: &mut self.clock,
            paused: self.paused,
            cx: Frame::new(
                &self.settings,
                self.tool,
                (self.obstacle_kind, self.obstacle_size),
                &self.choice,
                &self.files,
            ),
        }
    }

    /// Runs `f` on the space on screen, 2D or 3D, then acts on what it reported.
    fn with_shown<R>(&mut self, f: impl FnOnce(&mut Shown, &mut Frame) -> R) -> R {
        let Parts { space, mut cx, .. } = self.parts();
        let r = f(space, &mut cx);
        let events = cx.events;
        self.handle(events);
        r
    }

    /// Runs `f` on the space on screen, then acts on what it reported.
    pub(super) fn with_space<R>(&mut self, f: impl FnOnce(&mut dyn Space, &mut Frame) -> R) -> R {
        self.with_shown(|s, cx| f(s.get_mut(), cx))
    }

    /// Runs `f` on the 2D space, if it is on screen, then acts on what it reported.
    pub(super) fn with_flat<R>(
        &mut self,
        f: impl FnOnce(&mut Space2, &mut Frame) -> R,
    ) -> Option<R> {
        self.with_shown(|s, cx| match s {
            Shown::Flat(flat) => Some(f(flat, cx)),
            Shown::Solid(_) => None,
        })
    }

    /// Runs `f` on the 3D space, if it is on screen, then acts on what it reported.
    pub(super) fn with_solid<R>(
        &mut self,
        f: impl FnOnce(&mut Space3, &mut Frame) -> R,
    ) -> Option<R> {
        self.with_shown(|s, cx| match s {
            Shown::Solid(solid) => Some(f(solid, cx)),
            Shown::Flat(_) => None,
        })
    }

    /// Acts on what a part reported.
    pub(super) fn handle(&mut self, events: Vec<Event>) {
        for event in events {
            match event {
                Event::Say(text) => self.say(text),
                Event::Complain(text) => self.complain(text),
                Event::DeformStarted => self.settling_since = None,
                Event::ObstaclesChanged => self.apply_physics(),
                Event::Drawn(choice) => self.show_drawn(choice),
            }
        }
    }

    /// Shows a body made with the drawing tool where it was drawn, and keeps it for the next start.
    pub(super) fn show_drawn(&mut self, choice: BodyChoice) {
        let focus = self.flat().map(|s| s.view.focus);
        self.choose(choice);
        if matches!(self.choice, BodyChoice::Drawn { .. }) {
            if let (Some(flat), Some(focus)) = (self.flat_mut(), focus) {
                // The view stays put: the body appears where it was drawn.
                flat.view.focus = focus;
                flat.view.drawing = super::draw_tool::Drawing::default();
            }
            self.tool = Tool::Grab;
            self.save_state_quietly();
        }
    }

    /// The 2D view of the last frame (world ↔ physical pixels of the drawing area), once drawn.
    pub fn view(&self) -> Option<View> {
        self.flat().and_then(|s| s.view.view)
    }

    /// The picture of the last frame (what the window shows, before egui's HUD text).
    pub fn canvas(&self) -> Option<&softbody_render::Canvas> {
        self.screen.last()
    }

    /// The drawing area of the last frame, in egui points.
    pub fn area(&self) -> Option<egui::Rect> {
        self.screen.area()
    }

    /// Where 2D world point `p` was on screen in the last frame, in egui points.
    pub fn screen_of(&self, p: Vec2, pixels_per_point: f32) -> Option<egui::Pos2> {
        let (view, area) = (self.view()?, self.area()?);
        let q = view.to_pixel(p) / pixels_per_point;
        Some(area.min + egui::vec2(q.x, q.y))
    }

    /// What the body is doing, as the HUD says it.
    pub fn phase(&self) -> Phase {
        if self.paused {
            return Phase::Paused;
        }
        let states = self.space().body_states();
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
        if let Some(old) = self.space3() {
            let view = (old.view.camera, old.view.size);
            match Space3::build(&self.choice, &self.settings, &self.files) {
                Ok((mut space, settings)) => {
                    // A reset keeps the view.
                    (space.view.camera, space.view.size) = view;
                    self.space = Shown::Solid(space);
                    self.settings = settings;
                    self.after_new_world();
                }
                Err(e) => self.complain(e),
            }
            return;
        }
        match self.choice.build(&self.settings, CENTRE, &self.files) {
            Ok(built) => {
                let settings = built.settings.clone();
                let space = flat_space(built, &self.choice);
                let scene = matches!(self.choice, BodyChoice::Scene(_));
                self.show_flat(space, scene);
                self.settings = settings;
                self.after_new_world();
            }
            Err(e) => self.complain(e),
        }
    }

    /// Puts `space` on screen. From a 2D space before it, it keeps what belongs to the window
    /// rather than the bodies: the window's walls, the last frame's view and an outline being
    /// drawn.
    ///
    /// A body that is not a scene (a built-in, a file, a drawing) also keeps the obstacles placed
    /// around the one before: a new body is dropped into the same world.
    fn show_flat(&mut self, mut space: Space2, scene: bool) {
        if let Shown::Flat(old) = &mut self.space {
            if !scene && space.world.obstacles().is_empty() {
                for o in old.world.obstacles() {
                    space.world.add_obstacle(o.clone());
                }
            }
            space.view.window_bounds = old.view.window_bounds;
            space.view.visible = old.view.visible;
            space.view.view = old.view.view;
            space.view.drawing = std::mem::take(&mut old.view.drawing);
        }
        self.space = Shown::Flat(space);
    }

    /// Shows `choice` instead of the current body; on failure the current body stays.
    pub fn choose(&mut self, choice: BodyChoice) {
        let what = choice.label();
        let files = &self.files;
        let settings = &self.settings;
        if choice.is_3d(files) {
            match super::guard::guarded(&what, || Space3::build(&choice, settings, files)) {
                Ok((space, settings)) => {
                    self.space = Shown::Solid(space);
                    self.settings = settings;
                    self.choice = choice;
                    self.after_new_world();
                    let note = rigid_note(self.space().rigid_count());
                    self.say(format!("{what} in 3D: right-drag orbits, f resets{note}"));
                }
                Err(e) => self.complain(e),
            }
            return;
        }
        if let BodyChoice::Builtin(Builtin::Rectangle { width, height }) = choice
            && width * height > BACKGROUND_BUILD
            && !cfg!(target_arch = "wasm32")
        {
            self.build_in_background(choice, width * height);
            return;
        }
        match super::guard::guarded(&what, || choice.build(settings, CENTRE, files)) {
            Ok(built) => self.show_built(choice, built),
            Err(e) => self.complain(e),
        }
    }

    /// Puts a built 2D world on screen.
    fn show_built(&mut self, choice: BodyChoice, built: super::body_choice::Built) {
        let what = choice.label();
        let settings = built.settings.clone();
        let space = flat_space(built, &choice);
        self.show_flat(space, matches!(choice, BodyChoice::Scene(_)));
        self.settings = settings;
        if let BodyChoice::Builtin(Builtin::Rectangle { width, height }) = choice {
            self.rect_size = (width, height);
        }
        self.choice = choice;
        self.after_new_world();
        let note = rigid_note(self.space().rigid_count());
        self.say(format!("showing {what}{note}"));
    }

    /// Builds `choice` (of `particles` particles) on a thread of its own: the body on screen goes
    /// on moving and the window drawing until it is done ([`SoftbodyApp::building`]).
    fn build_in_background(&mut self, choice: BodyChoice, particles: usize) {
        let (settings, files) = (self.settings.clone(), self.files.clone());
        let (tx, rx) = std::sync::mpsc::channel();
        let what = choice.label();
        let job = choice.clone();
        std::thread::spawn(move || {
            let built = super::guard::guarded(&what, || job.build(&settings, CENTRE, &files));
            let _ = tx.send(built);
        });
        self.building = Some(Building {
            answer: rx,
            choice,
            particles,
            since: web_time::Instant::now(),
        });
        self.say(format!("building {particles} particles…"));
    }

    /// The body being built off the UI thread, as (particles, seconds so far), if any.
    pub fn building(&self) -> Option<(usize, f64)> {
        self.building
            .as_ref()
            .map(|b| (b.particles, b.since.elapsed().as_secs_f64()))
    }

    /// Puts the body built off the UI thread on screen once it is done; called every frame.
    pub(super) fn poll_building(&mut self) {
        let Some(b) = &self.building else { return };
        let answer = match b.answer.try_recv() {
            Ok(answer) => answer,
            Err(std::sync::mpsc::TryRecvError::Empty) => return,
            Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                Err("the build stopped without a body".to_string())
            }
        };
        let Some(b) = self.building.take() else {
            return;
        };
        let seconds = b.since.elapsed().as_secs_f64();
        match answer {
            Ok(built) => {
                self.show_built(b.choice, built);
                self.say(format!("built {} particles in {seconds:.1} s", b.particles));
            }
            Err(e) => self.complain(e),
        }
    }

    fn after_new_world(&mut self) {
        self.space.get_mut().new_world();
        let textured = self
            .flat()
            .is_some_and(|s| s.view.looks.has_scene_textures())
            || matches!(self.choice, BodyChoice::Image { .. });
        if self.space3().is_some() {
            // The 3D view draws spheres, and its tools are the grab and the camera.
            self.settings.look = softbody_render::Look::Points;
            self.tool = Tool::Grab;
        } else if textured {
            self.settings.look = softbody_render::Look::Texture;
        }
        if !matches!(self.choice, BodyChoice::Scene(_)) {
            // A built-in or file body enters the world the panel describes.
            self.apply_physics();
        }
        self.settling_since = matches!(self.choice, BodyChoice::Scene(_)).then_some(0);
        self.clock.reset();
        let _ = self.clock.set_dt(self.space().dt());
    }

    /// Puts the settings into every body and the clock (after a slider moved).
    pub fn apply_settings(&mut self) {
        let mut error = self.space.get_mut().apply_settings(&self.settings).err();
        if let Err(e) = self.clock.set_dt(f64::from(self.settings.dt)) {
            error = Some(e.to_string());
        }
        if let Some(e) = error {
            self.complain(e);
        }
    }

    /// Switches between the thesis's deform-then-release mode and the live mode.
    ///
    /// The physical world (gravity, walls, collisions, plasticity, regions) acts in the live mode
    /// only: leaving it turns those off, so the thesis's deform-and-release works on the body
    /// where it is (a body left in gravity would fall without its shape to hold it).
    pub fn set_live(&mut self, live: bool) {
        self.settings.live = live;
        let mode = self.settings.mode();
        self.space.get_mut().set_mode(mode);
        self.settling_since = None;
        let physical = self.settings.is_physical();
        if !live && physical {
            self.settings.leave_physical();
            if let Err(e) = self.space.get_mut().apply_physics(&self.settings) {
                self.complain(e);
                return;
            }
        }
        self.say(if live {
            "live mode: the body is simulated continuously; drag it around"
        } else if physical {
            "deform mode: the physical world is off (it acts in the live mode); drag particles, then press s"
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
        self.space.get_mut().release();
        self.settling_since = Some(self.space().steps());
        self.say("released: settling back");
    }

    /// Undoes the last drag (ctrl+z).
    pub fn undo(&mut self) {
        if self.space.get_mut().undo() {
            self.settling_since = None;
            if !self.space().can_undo() && !self.settings.live {
                // Every drag undone: the body is back in its first shape, nothing to release.
                self.space.get_mut().release();
                self.say("undid every drag");
            } else {
                self.say("undid the last drag");
            }
        } else {
            self.say("nothing to undo");
        }
    }

    /// Steps the world on `gpu` from now on (`softbody --backend gpu`); where it could not be
    /// had (`Err`, its message), the app stays on the CPU and the HUD says why.
    pub fn use_gpu(&mut self, gpu: Result<crate::gpu_step::GpuHandle, String>) {
        match gpu {
            Ok(gpu) => {
                self.gpu = Some(gpu);
                self.gpu_missing = None;
            }
            Err(why) => {
                self.print(format!("on the CPU: {why}"));
                self.gpu = None;
                self.gpu_missing = Some(why);
            }
        }
    }

    /// What the world steps on, for the HUD: `None` on the CPU as asked; else the GPU's line,
    /// or why the CPU runs instead.
    pub fn backend_line(&self) -> Option<String> {
        if let Some(why) = &self.gpu_missing {
            return Some(format!("CPU — {why}"));
        }
        self.space().backend_line()
    }

    /// One step now, paused or not (`.`).
    pub fn step_once(&mut self) {
        self.space.get_mut().set_gpu(self.gpu.as_ref());
        if let Err(e) = self.space.get_mut().step(1) {
            self.complain(e);
        }
        self.check_rest();
    }

    /// Advances the clock by `elapsed` seconds of wall time and runs the steps that are due.
    pub fn advance(&mut self, elapsed: f64) {
        if self.paused {
            return;
        }
        let n = self.clock.advance(elapsed);
        self.space.get_mut().set_gpu(self.gpu.as_ref());
        if n > 0
            && let Err(e) = self.space.get_mut().step(u64::from(n))
        {
            self.complain(e);
        }
        self.check_rest();
    }

    /// Reports the end of a settle started by `s`, once: on the status line and standard output.
    pub(super) fn check_rest(&mut self) {
        let space = self.space();
        let (at_rest, now, dt) = (space.is_at_rest(), space.steps(), space.dt());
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

    /// The particle of the 2D world nearest world point `world` within the pick radius (screen
    /// pixels at `scale` pixels per world unit), as (body, particle).
    pub fn pick(&self, world: Vec2, scale: f32) -> Option<(usize, usize)> {
        let flat = self.flat()?;
        let view = View {
            origin: Vec2::ZERO,
            scale,
            height: 0,
        };
        softbody_render::pick(
            &view,
            flat.world.bodies(),
            view.to_pixel(world),
            self.settings.pick_radius,
            &softbody_render::Style::default(),
        )
    }

    /// Pointer pressed at 2D world point `at`: grabs the nearest particle within the pick radius
    /// (`scale` pixels per world unit). Returns whether something was grabbed.
    pub fn press(&mut self, at: Vec2, scale: f32) -> bool {
        let Some(found) = self.pick(at, scale) else {
            return false;
        };
        self.with_flat(|s, cx| s.press_at(found, at, cx))
            .unwrap_or(false)
    }

    /// Pointer moved to 2D world point `at` while pressed: drags the grabbed particle.
    pub fn drag_to(&mut self, at: Vec2) {
        self.with_flat(|s, cx| s.drag_to(at, cx));
    }

    /// Pointer released: lets go.
    pub fn let_go(&mut self) {
        self.space.get_mut().let_go();
    }

    /// The grabbed particle, as (body, particle).
    pub fn grabbed(&self) -> Option<(usize, usize)> {
        self.space().held()
    }

    /// Whether the body's mode is the live (continuous) one.
    pub fn is_live(&self) -> bool {
        self.space().is_live()
    }

    /// The stage timers of the last step of the world on screen.
    pub fn step_stats(&self) -> softbody::StepStats {
        self.space().stats()
    }

    /// How many particles are on screen.
    pub fn particle_count(&self) -> usize {
        self.space().particle_count()
    }

    /// Whether every body on screen is at rest.
    pub fn is_at_rest(&self) -> bool {
        self.space().is_at_rest()
    }

    /// After a release has run two simulated seconds without the bodies coming to rest: what
    /// keeps them from it, and what would settle them.
    pub fn why_not_at_rest(&self) -> Option<String> {
        let since = self.settling_since?;
        let space = self.space();
        if (space.steps().saturating_sub(since)) as f64 * space.dt() < 2.0 {
            return None;
        }
        let u = space.unrest()?;
        let mut why = String::from("not at rest yet: ");
        if u.goal_distance > u.position_tolerance {
            why += &format!(
                "a particle {:.3} from its goal (rest: below {:.3})",
                u.goal_distance, u.position_tolerance
            );
        }
        if u.speed > u.velocity_tolerance {
            if u.goal_distance > u.position_tolerance {
                why += ", ";
            }
            why += &format!(
                "one moving at {:.3}/s (rest: below {:.3})",
                u.speed, u.velocity_tolerance
            );
        }
        why += if u.damping <= 0.0 {
            " · with damping 0 it swings for ever: raise damping"
        } else if u.damping < 0.05 {
            " · more damping settles it sooner"
        } else {
            ""
        };
        Some(why)
    }

    /// Whether the bodies step through the physical world (the live mode with something physical).
    pub fn is_physical(&self) -> bool {
        self.space().is_physical()
    }
}

/// What the status line adds for a world with `n` rigid bodies.
fn rigid_note(n: usize) -> String {
    match n {
        0 => String::new(),
        1 => " — with a rigid body: drag it, b drops more".to_string(),
        n => format!(" — with {n} rigid bodies: drag them, b drops more"),
    }
}
