//! The window: eframe around [`SoftbodyApp`], a frame's order of work, and starting up.

use softbody_scene::files::MemoryFiles;
use std::path::PathBuf;

use super::body_choice::BodyChoice;
use super::settings::Settings;
use super::space::Tool;
use super::state::SoftbodyApp;
use super::{controls, hud};

/// How the window opens (the command line's options).
#[derive(Clone, Debug, Default)]
pub struct WindowOptions {
    /// Open on this blueprint file.
    pub blueprint: Option<PathBuf>,
    /// Open on this scene file.
    pub scene: Option<PathBuf>,
    /// Run for this many seconds, print frame statistics, close.
    pub measure_frames: Option<f64>,
    /// With `measure_frames`: a rectangle of about this many particles, deformed and settling.
    pub particles: Option<usize>,
    /// Window size in points.
    pub size: Option<(f32, f32)>,
    /// Open on a 3D body: the default sphere, or with `particles` a box of about that many.
    pub three_d: bool,
    /// Step the world on the GPU (`--backend gpu`), falling back to the CPU with a note.
    pub gpu: bool,
}

impl SoftbodyApp {
    /// The app as the command line asks for it.
    ///
    /// # Errors
    /// A message for an unreadable or malformed blueprint or scene (naming the line).
    pub fn from_options(options: &WindowOptions) -> Result<Self, String> {
        Self::from_options_in(options, MemoryFiles::over_disk())
    }

    /// The app as the command line asks for it, reading its files from `files`.
    ///
    /// # Errors
    /// A message for an unreadable or malformed blueprint or scene (naming the line).
    pub fn from_options_in(options: &WindowOptions, files: MemoryFiles) -> Result<Self, String> {
        let mut settings = Settings::default();
        let choice = if let Some(path) = &options.scene {
            BodyChoice::Scene(path.clone())
        } else if let Some(path) = &options.blueprint {
            BodyChoice::from_file(path, &files)?
        } else if options.three_d {
            match options.particles {
                Some(n) => {
                    let side = ((n.max(1) as f64).cbrt().ceil() as usize).max(1);
                    BodyChoice::Solid(super::body_choice::Solid::Box {
                        width: side,
                        height: side,
                        depth: n.max(1).div_ceil(side * side),
                    })
                }
                None => BodyChoice::Solid(super::body_choice::Solid::default()),
            }
        } else if let Some(n) = options.particles {
            let side = ((n.max(1) as f64).sqrt().ceil() as usize).max(1);
            // Fit the body in about 420 points whatever its size.
            settings.spacing = (420.0 / side as f32).clamp(0.05, 32.0);
            settings.point_size = settings.spacing.clamp(1.0, 4.0);
            BodyChoice::Builtin(softbody::Builtin::Rectangle {
                width: side,
                height: n.max(1).div_ceil(side),
            })
        } else {
            // No arguments: the last session, when there is one.
            if let Some(path) = super::persist::state_path().filter(|p| p.is_file()) {
                match SoftbodyApp::restore_in(&path, files.clone()) {
                    Ok(app) => return Ok(app),
                    Err(e) => {
                        let mut app = SoftbodyApp::new_in(BodyChoice::default(), settings, files)?;
                        app.complain(format!("could not restore the last session: {e}"));
                        return Ok(app);
                    }
                }
            }
            BodyChoice::default()
        };
        let mut app = SoftbodyApp::new_in(choice, settings, files)?;
        if let Some(seconds) = options.measure_frames {
            if options.particles.is_some() && app.space3().is_some() {
                // Pull a corner out with a wide Gaussian drag and release: it settles meanwhile.
                app.settings.stiffness = 0.02;
                app.settings.damping = 0.01;
                app.apply_settings();
                if let Some(space) = app.space3_mut() {
                    let (lo, hi) = softbody_render::world_bounds3d(&space.world);
                    let size = (hi - lo).max_element();
                    let _ = space.world.bodies_mut()[0].drag(
                        0,
                        glam::Vec3::new(-0.3, 0.2, 0.25) * size,
                        softbody::Falloff::Gaussian { radius: size * 0.6 },
                    );
                }
                app.release();
            } else if options.particles.is_some() {
                // Deform the body with a wide drag and release it: it settles during the measurement.
                app.settings.falloff = super::settings::FalloffKind::Gaussian;
                app.settings.gaussian_radius = 150.0;
                app.settings.stiffness = 0.02;
                app.settings.damping = 0.01;
                app.apply_settings();
                let corner = app.world2().map(|w| w.bodies()[0].positions()[0]);
                if let Some(corner) = corner
                    && app.press(corner, 1.0)
                {
                    app.drag_to(corner + glam::Vec2::new(-60.0, 40.0));
                    app.let_go();
                }
                app.release();
            }
            app.measure_frames(seconds);
        }
        Ok(app)
    }

    /// One frame: keys, dropped files, the panel, the drawing area (pointer, simulation, drawing,
    /// HUD), the help overlay.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        let now = web_time::Instant::now();
        if let Some(last) = self.last_frame {
            self.frames.push((now - last).as_secs_f64());
        }
        self.last_frame = Some(now);
        let size = ctx.content_rect().size();
        self.window_size = Some((size.x, size.y));
        if self
            .terminate
            .as_ref()
            .is_some_and(|t| t.load(std::sync::atomic::Ordering::Relaxed))
            && !self.quit
        {
            self.quit = true;
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        self.poll_file_dialog();
        self.poll_building();
        self.keys(&ctx);
        // A dropped file, on the desktop. In the browser a dropped file is read asynchronously:
        // the page reads it and calls `open_bytes`.
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(file) = ctx.input(|i| i.raw.dropped_files.first().cloned()) {
            self.open_path(file.path());
        }
        if self.show_panel {
            // At most 45 % of the window: the body stays in sight beside it.
            let room = ui.available_width();
            egui::Panel::left("softbody-controls")
                .resizable(true)
                .default_size(250.0f32.min(0.45 * room))
                .max_size(0.45 * room)
                .show(ui, |ui| controls::show(self, ui));
        }
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| self.viewport(ui));
        if self.show_help {
            hud::help(self, &ctx);
        }
        if let Some((limit, elapsed)) = self.measure {
            let elapsed = elapsed + f64::from(ctx.input(|i| i.unstable_dt));
            self.measure = Some((limit, elapsed));
            if elapsed >= limit && !self.quit {
                let particles = self.particle_count();
                println!(
                    "measure-frames: {particles} particles, {}",
                    self.frames.summary()
                );
                self.quit = true;
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
        // Animate while anything moves; otherwise a slow tick keeps the HUD fresh.
        let (_, scripted) = self.space().obstacles();
        let holding = self.space().is_holding();
        if self.building.is_some() {
            ctx.request_repaint();
        } else if self.dialog.is_open() {
            // Look for the dialog's answer a few times a second.
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        } else if self.paused
            || (self.is_at_rest() && !holding && !scripted && self.measure.is_none())
        {
            ctx.request_repaint_after(std::time::Duration::from_millis(250));
        } else {
            ctx.request_repaint();
        }
    }

    fn keys(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        use egui::Key;
        // Presses as the key events carry them, each with the modifiers held at that moment: a
        // browser may deliver ctrl's release in the same frame as the key.
        let (pressed, (undo, open, save)) = ctx.input(|i| {
            let mut plain = Vec::new();
            let mut command = Vec::new();
            for e in &i.events {
                if let egui::Event::Key {
                    key,
                    pressed: true,
                    repeat: false,
                    modifiers,
                    ..
                } = e
                {
                    if modifiers.command {
                        command.push(*key);
                    } else {
                        plain.push(*key);
                    }
                }
            }
            let with = |k: Key| command.contains(&k);
            (plain, (with(Key::Z), with(Key::O), with(Key::S)))
        });
        if undo {
            self.undo();
        }
        if open {
            self.ask_for_file();
        }
        if save {
            let path = PathBuf::from(self.save_field.trim());
            let deformed = self.save_deformed;
            let _ = self.save_scene(&path, deformed);
        }
        for key in pressed {
            match key {
                Key::Q => self.toggle_single(),
                Key::S => self.release(),
                Key::L => self.set_live(!self.settings.live),
                Key::R => {
                    self.rebuild();
                    self.say("reset to the rest shape");
                }
                Key::Space => self.paused = !self.paused,
                Key::Period => self.step_once(),
                Key::P => self.show_panel = !self.show_panel,
                Key::G => self.settings.show_goals = !self.settings.show_goals,
                Key::O => self.settings.show_rest = !self.settings.show_rest,
                Key::C => self.settings.show_centre = !self.settings.show_centre,
                Key::H | Key::F1 => self.show_help = !self.show_help,
                Key::W => self.toggle_physics(),
                Key::B => self.drop_rigid(),
                Key::T | Key::D | Key::V if self.space3().is_some() => {
                    self.say(
                        "the obstacle tool, drawing and the mesh looks are 2D: 3D bodies are shaded spheres",
                    );
                }
                Key::T => {
                    if self.tool == Tool::Draw {
                        self.toggle_draw_tool();
                    }
                    self.toggle_obstacle_tool();
                }
                Key::D => self.toggle_draw_tool(),
                Key::K => self.toggle_knife(),
                Key::V => self.cycle_look(),
                Key::Escape => {
                    self.show_help = false;
                    self.with_space(|s, cx| s.key(key, cx));
                }
                _ => {
                    // Keys of the space's view: the drawing tool's, the 3D camera's.
                    self.with_space(|s, cx| s.key(key, cx));
                }
            }
        }
    }
}

#[cfg(not(target_arch = "wasm32"))]
struct EframeApp(SoftbodyApp);

#[cfg(not(target_arch = "wasm32"))]
impl eframe::App for EframeApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.0.ui(ui);
    }

    fn on_exit(&mut self, _gl: Option<&eframe::glow::Context>) {
        // The body on screen (a drawn one too) and the settings, for the next start.
        if self.0.measure.is_none() {
            self.0.save_state_quietly();
        }
    }
}

/// The message for a machine with no display.
#[cfg_attr(target_arch = "wasm32", allow(dead_code))]
pub const NO_DISPLAY: &str = "the window needs a display, and none was found (DISPLAY and WAYLAND_DISPLAY are unset).\n\
The headless commands work without one:\n\
  softbody simulate SCENE.json    run a scene, write the result as JSON\n\
  softbody render SCENE.json --out FILE.png|.gif|DIR/    draw a run\n\
  softbody bench                  the performance test\n\
  softbody params                 every parameter\n\
See softbody --help.";

/// In the browser there is no window to open: the page starts the app (`crates/softbody-web`).
///
/// # Errors
/// Always, saying so.
#[cfg(target_arch = "wasm32")]
pub fn run_window(_options: &WindowOptions) -> Result<(), String> {
    Err("in the browser the web page starts the app".into())
}

/// Opens the window and runs until it is closed.
///
/// # Errors
/// A message when the body cannot be built, when there is no display (naming the headless
/// subcommands), or when the window cannot be created.
#[cfg(not(target_arch = "wasm32"))]
pub fn run_window(options: &WindowOptions) -> Result<(), String> {
    if cfg!(target_os = "linux")
        && std::env::var_os("DISPLAY").is_none()
        && std::env::var_os("WAYLAND_DISPLAY").is_none()
    {
        return Err(NO_DISPLAY.into());
    }
    let mut app = SoftbodyApp::from_options(options)?;
    if options.gpu {
        app.use_gpu(softbody_gpu::Gpu::new().map_err(|e| e.to_string()));
    }
    #[cfg(unix)]
    {
        // The first SIGTERM asks the window to close (keeping the session); a second one, while
        // the first is pending, ends the process at once.
        use signal_hook::{consts::SIGTERM, flag};
        let asked = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        if flag::register_conditional_default(SIGTERM, asked.clone()).is_ok()
            && flag::register(SIGTERM, asked.clone()).is_ok()
        {
            app.terminate = Some(asked);
        }
    }
    // The size asked for, or the last session's, or 512 × 512.
    let (w, h) = options.size.or(app.window_size).unwrap_or((512.0, 512.0));
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("softbody")
            .with_inner_size([w, h])
            .with_drag_and_drop(true),
        ..Default::default()
    };
    eframe::run_native(
        "softbody",
        native,
        Box::new(move |_cc| Ok(Box::new(EframeApp(app)))),
    )
    .map_err(|e| {
        format!(
            "cannot open the window: {e}\n{}",
            NO_DISPLAY.lines().skip(1).collect::<Vec<_>>().join("\n")
        )
    })
}
