//! The space on screen: a world of bodies in 2D or 3D, the user's hands on it and how it is seen.
//!
//! # Design
//!
//! The app shows one space at a time, [`Shown::Flat`](super::Shown::Flat) (2D) or
//! [`Shown::Solid`](super::Shown::Solid) (3D), and talks to
//! it through [`Space`], one interface whatever the dimension: step it, put the settings in,
//! release, undo, and draw it with the pointer on it ([`Space::ui`]). Each space owns its state:
//! the world, the hands (the held particle and the undo history, [`Hands`]) and its view
//! ([`Flat`](super::Flat): the 2D view, its tools and looks; [`Orbit`](super::Orbit): the 3D
//! camera).
//!
//! [`SpaceOf`] is written once for both dimensions; what differs — how the pointer maps into the
//! world, what the tools do, how bodies are drawn — is its view's [`SpaceView`]. Picking, particle
//! sizes and overlays come from `softbody-render`'s projection ([`softbody_render::Projection`]),
//! so what is drawn under the pointer is what a press takes.
//!
//! A space reports what the app must know (a message, a settle stopped by a grab, a drawn body to
//! show) as [`Event`]s in its [`Frame`], and never reaches into the app.

use glam::Vec2;
use softbody::fracture::Cut;
use softbody::world::{Bounds, WorldSettings};
use softbody::{BodyState, Dim, FixedClock, Mode, StepStats, World};
use softbody_render::{Canvas, Polyline, Rgba, Style};
use softbody_scene::SceneDim;
use softbody_scene::files::MemoryFiles;

use super::body_choice::BodyChoice;
use super::hands::{Hands, Pressed};
use super::obstacle_tool::ObstacleKind;
use super::rigid_tool::RigidTool;
use super::screen::Screen;
use super::settings::Settings;

/// What the pointer does in the drawing area; one at a time.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum Tool {
    /// Grab and drag particles (the thesis's interaction).
    #[default]
    Grab,
    /// Draw an outline that becomes a body (`d`, 2D).
    Draw,
    /// Place, move and delete obstacles (`t`, 2D).
    Obstacle,
    /// Drag a line across bodies to cut them (`k`; 3D: the line and the view direction make the
    /// blade).
    Knife,
}

/// A world of dimension `D`, the hands on it, and its view `V`.
#[derive(Debug)]
pub struct SpaceOf<D: SceneDim, V> {
    /// The bodies, obstacles and walls.
    pub world: World<D>,
    /// How the world is seen, and what the pointer does in it.
    pub view: V,
    /// The rigid bodies among the soft ones (Rapier's world, coupled to `world`).
    pub(crate) rigid: crate::rigid::Rigid<D>,
    /// Stepping on the GPU, when the app runs there (`--backend gpu`).
    pub(crate) gpu: crate::gpu_step::GpuStep<D>,
    pub(super) hands: Hands<D>,
    /// The knife's line while it is dragged: from, to (pixels of the drawing area).
    knife: Option<(Vec2, Vec2)>,
    /// Where the pointer was over the drawing area in the last frame, pixels.
    pointer: Option<Vec2>,
}

impl<D: SceneDim, V> SpaceOf<D, V> {
    /// `world` seen through `view`, nothing held, no rigid bodies.
    pub fn new(world: World<D>, view: V) -> Self {
        Self::with_rigid(world, view, crate::rigid::Rigid::default())
    }

    /// `world` and its rigid bodies `rigid` seen through `view`, nothing held.
    pub(crate) fn with_rigid(world: World<D>, view: V, rigid: crate::rigid::Rigid<D>) -> Self {
        Self {
            world,
            view,
            rigid,
            gpu: crate::gpu_step::GpuStep::default(),
            hands: Hands::default(),
            knife: None,
            pointer: None,
        }
    }

    /// The held particle, as (body, particle).
    pub fn grabbed(&self) -> Option<(usize, usize)> {
        self.hands.grab().map(|g| (g.body, g.particle))
    }

    /// The rigid body held by the pointer, if any, and the point held, where it is now.
    pub fn held_rigid(&self) -> Option<(usize, D::Vector)> {
        self.rigid.held().map(|h| (h.0, h.1))
    }

    /// Each rigid body's state, in the order added (the scene's, then those dropped).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn rigid_states(&self) -> Vec<softbody_rapier::RigidState> {
        self.rigid.states()
    }
}

/// The drawing area of a frame.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Area {
    /// Where, in egui points.
    pub rect: egui::Rect,
    /// Physical pixels per point.
    pub ppp: f32,
    /// Size in physical pixels (capped at [`softbody_render::MAX_SIDE`]).
    pub width: u32,
    /// Size in physical pixels.
    pub height: u32,
}

impl Area {
    /// The area of `rect` at `ppp` physical pixels per point.
    pub fn new(rect: egui::Rect, ppp: f32) -> Self {
        let side =
            |points: f32| ((points * ppp).round() as u32).clamp(1, softbody_render::MAX_SIDE);
        Self {
            rect,
            ppp,
            width: side(rect.width()),
            height: side(rect.height()),
        }
    }

    /// A position in egui points as physical pixels inside the area.
    pub fn to_pixel(&self, pos: egui::Pos2) -> Vec2 {
        Vec2::new(
            (pos.x - self.rect.min.x) * self.ppp,
            (pos.y - self.rect.min.y) * self.ppp,
        )
    }

    /// Physical pixels inside the area as a position in egui points.
    pub fn to_pos(&self, pixel: Vec2) -> egui::Pos2 {
        self.rect.min + egui::vec2(pixel.x, pixel.y) / self.ppp
    }
}

/// Something a space tells the app.
#[derive(Clone, Debug, PartialEq)]
pub enum Event {
    /// A message for the status line.
    Say(String),
    /// An error for the status line.
    Complain(String),
    /// A drag started in the release mode: the settle that was running (if any) is over.
    DeformStarted,
    /// The world's obstacles changed: the physical settings must be put in again.
    ObstaclesChanged,
    /// A body drawn with the drawing tool, to be shown.
    Drawn(BodyChoice),
}

/// What a space may read of the app in a frame, and the events it reports back.
pub struct Frame<'a> {
    /// Every parameter.
    pub settings: &'a Settings,
    /// What the pointer does.
    pub tool: Tool,
    /// What the obstacle tool places, and its size (world units).
    pub obstacle: (ObstacleKind, f32),
    /// The body (or scene) on screen.
    pub choice: &'a BodyChoice,
    /// Where files are read from.
    pub files: &'a MemoryFiles,
    /// What the space reported.
    pub events: Vec<Event>,
}

impl<'a> Frame<'a> {
    /// A frame with nothing reported yet.
    pub fn new(
        settings: &'a Settings,
        tool: Tool,
        obstacle: (ObstacleKind, f32),
        choice: &'a BodyChoice,
        files: &'a MemoryFiles,
    ) -> Self {
        Self {
            settings,
            tool,
            obstacle,
            choice,
            files,
            events: Vec::new(),
        }
    }

    /// Reports a message.
    pub fn say(&mut self, text: impl Into<String>) {
        self.events.push(Event::Say(text.into()));
    }

    /// Reports an error.
    pub fn complain(&mut self, text: impl Into<String>) {
        self.events.push(Event::Complain(text.into()));
    }

    /// The style of the drawing, sized for `ppp` physical pixels per point.
    pub fn style(&self, ppp: f32) -> Style {
        Style {
            point_size: self.settings.point_size * ppp,
            ..Style::default()
        }
    }
}

/// Why the bodies are not at rest yet: the particle farthest from its goal and the fastest one,
/// against the rest tolerances.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Unrest {
    /// The largest distance of a particle to its goal, world units (release mode; 0 otherwise).
    pub goal_distance: f32,
    /// The position tolerance of that body's rest test, world units.
    pub position_tolerance: f32,
    /// The largest particle speed, world units/s.
    pub speed: f32,
    /// The velocity tolerance of that body's rest test, world units/s.
    pub velocity_tolerance: f32,
    /// The smallest damping of the bodies not at rest.
    pub damping: f32,
}

/// What the pointer did in a space's view this frame, before the hands see it.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Pointer {
    /// Free for grabbing particles.
    Free,
    /// Taken by the view (a tool, or the camera).
    Taken,
}

/// What differs between the 2D and the 3D space: how the pointer maps into the world, the tools,
/// and the drawing. [`SpaceOf`] does the rest once.
pub trait SpaceView<D: Dim> {
    /// The walls the physical world uses when `settings.walls` is on (the 2D view fixes them
    /// where the window shows the world, the first time).
    fn walls(&mut self) -> Option<Bounds<D>>;

    /// Lays out the frame in `area` and handles the pointer's uses other than grabbing (the
    /// camera, the tools), before the hands see it.
    fn input(
        &mut self,
        world: &mut World<D>,
        ui: &egui::Ui,
        response: &egui::Response,
        area: &Area,
        cx: &mut Frame,
    ) -> Pointer;

    /// The particle drawn under `pixel` within `radius` pixels, as (body, particle).
    fn pick(
        &self,
        world: &World<D>,
        pixel: Vec2,
        radius: f32,
        style: &Style,
    ) -> Option<(usize, usize)>;

    /// Where a press at `pixel` on particle `at` takes hold, world units.
    fn grab_point(&self, pixel: Vec2, at: D::Vector) -> D::Vector;

    /// Where the pointer at `pixel` drags a particle held at `last`; `push` (3D, shift held)
    /// moves it along the view axis by that many pixels of vertical motion instead.
    fn drag_target(&self, pixel: Vec2, last: D::Vector, push: Option<f32>) -> D::Vector;

    /// The ray the pointer at `pixel` casts into the world: (origin, direction). In 2D the
    /// point under the pointer and no direction.
    fn ray(&self, pixel: Vec2) -> (D::Vector, D::Vector);

    /// The world point under the pointer at `pixel` (3D: on the plane through `near` that faces
    /// the camera).
    fn place(&self, pixel: Vec2, near: D::Vector) -> D::Vector;

    /// Draws the world into `canvas`, `hovered` highlighted, and the rigid bodies' `outlines`.
    fn paint(
        &mut self,
        world: &World<D>,
        canvas: &mut Canvas,
        style: &Style,
        hovered: Option<(usize, usize)>,
        outlines: &[(Vec<Polyline>, Rgba)],
        cx: &mut Frame,
    );

    /// Draws over the picture with egui (the outline being drawn), and says which cursor the
    /// pointer shows, if the view decides it.
    fn decorate(
        &self,
        world: &World<D>,
        ui: &egui::Ui,
        area: &Area,
        pointer: Option<egui::Pos2>,
        cx: &Frame,
    ) -> Option<egui::CursorIcon>;

    /// A key for the view (the tools' keys, the camera's). Returns whether it was used.
    fn key(&mut self, world: &mut World<D>, key: egui::Key, cx: &mut Frame) -> bool;

    /// Whether the view holds something (an obstacle being moved): the app keeps animating.
    fn is_holding(&self) -> bool;

    /// Forgets what was made from the bodies (meshes, textures): they changed.
    fn forget_looks(&mut self);

    /// The world changed whole (new bodies): drop what referred to the old one.
    fn new_world(&mut self);

    /// The cut a knife dragged from pixel `from` to pixel `to` makes (2D: the segment under it; 3D:
    /// the blade the line and the view direction span, through the bodies), or `None` for a line
    /// too short to cut.
    fn knife(&self, world: &World<D>, from: Vec2, to: Vec2) -> Option<Cut<D>>;
}

/// The app's interface to the space on screen, the same in 2D and 3D.
pub trait Space {
    /// 2 or 3.
    fn dimensions(&self) -> usize;
    /// Every body's state.
    fn body_states(&self) -> Vec<BodyState>;
    /// Whether every body is at rest.
    fn is_at_rest(&self) -> bool;
    /// Steps taken.
    fn steps(&self) -> u64;
    /// The world's step, seconds.
    fn dt(&self) -> f64;
    /// The stage timers of the last step.
    fn stats(&self) -> StepStats;
    /// Particles in every body.
    fn particle_count(&self) -> usize;
    /// The substeps of the last step, and what the travel limit took in it (see
    /// [`World::clipped`](softbody::World::clipped)).
    fn substeps(&self) -> (u32, softbody::world::Clipped);
    /// Whether the bodies step through the physical world (the live mode with something physical).
    fn is_physical(&self) -> bool;
    /// Whether the first body runs in the live (continuous) mode.
    fn is_live(&self) -> bool;
    /// Whether there are obstacles, and whether any moves by a script.
    fn obstacles(&self) -> (bool, bool);
    /// Why the bodies are not at rest, or `None` when they are.
    fn unrest(&self) -> Option<Unrest>;
    /// Runs `n` steps.
    ///
    /// # Errors
    /// The world's message.
    fn step(&mut self, n: u64) -> Result<(), String>;
    /// Puts the basic settings (stiffness, damping, deformation, …) into every body and the step
    /// into the world's clock.
    ///
    /// # Errors
    /// The first value a body refused.
    fn apply_settings(&mut self, settings: &Settings) -> Result<(), String>;
    /// Puts the physical settings into the world and its bodies: gravity, walls, restitution,
    /// friction, collisions, substeps, plasticity, regions.
    ///
    /// # Errors
    /// The first value refused.
    fn apply_physics(&mut self, settings: &Settings) -> Result<(), String>;
    /// Every body to `mode`, unpinned; nothing held.
    fn set_mode(&mut self, mode: Mode);
    /// The thesis's `s`: every body fits its pose, fixes its goals and settles. Nothing held.
    fn release(&mut self);
    /// Undoes the last drag. Returns whether there was one.
    fn undo(&mut self) -> bool;
    /// Whether a drag can be undone.
    fn can_undo(&self) -> bool;
    /// Lets go of the held particle.
    fn let_go(&mut self);
    /// The held particle, as (body, particle).
    fn held(&self) -> Option<(usize, usize)>;
    /// Whether anything is held (a particle, an obstacle).
    fn is_holding(&self) -> bool;
    /// How many bodies there are and how many links broke in all.
    fn breaks(&self) -> (usize, u64);
    /// Cuts along the knife's line from pixel `from` to pixel `to` of the drawing area.
    fn cut(&mut self, from: Vec2, to: Vec2, cx: &mut Frame);
    /// Forgets the meshes and textures made from the bodies.
    fn forget_looks(&mut self);
    /// How many rigid bodies there are.
    fn rigid_count(&self) -> usize;

    /// Steps on `gpu` from now on (`None`: on the CPU).
    fn set_gpu(&mut self, gpu: Option<&crate::gpu_step::GpuHandle>);

    /// What the last steps ran on, for the HUD, when the app runs on the GPU.
    fn backend_line(&self) -> Option<String>;
    /// Drops a dynamic rigid body made as `tool` says at the pointer (above the bodies when the
    /// pointer is not over the world).
    fn drop_rigid(&mut self, tool: &RigidTool, cx: &mut Frame);
    /// Gives the dynamic rigid bodies `density`'s density and every rigid body `friction`
    /// (`None` keeps them).
    ///
    /// # Errors
    /// The value the coupling refused.
    fn set_rigid_material(
        &mut self,
        density: Option<&RigidTool>,
        friction: Option<f32>,
    ) -> Result<(), String>;
    /// Removes every rigid body; returns how many there were.
    fn clear_rigid(&mut self) -> usize;
    /// The last step's Rapier and coupling seconds and particle–collider contacts, when there
    /// are rigid bodies.
    fn rigid_times(&self) -> Option<(f64, f64, u64)>;
    /// The world is new: nothing held, no undo, no looks.
    fn new_world(&mut self);
    /// A key for the space's view. Returns whether it was used.
    fn key(&mut self, key: egui::Key, cx: &mut Frame) -> bool;
    /// One frame in the space left in `ui`: the pointer (tools, camera, grabbing), the steps the
    /// `clock` says are due (none while `paused`), and the picture into `screen`. Returns the
    /// drawing area.
    fn ui(
        &mut self,
        ui: &mut egui::Ui,
        screen: &mut Screen,
        clock: &mut FixedClock,
        paused: bool,
        cx: &mut Frame,
    ) -> egui::Rect;
}

impl<D: SceneDim, V: SpaceView<D>> SpaceOf<D, V> {
    /// Pointer pressed at `pixel`: takes hold of what is drawn under it, the particle or the
    /// rigid body nearer to the pointer (in 3D, to the eye). Returns whether it did.
    pub(super) fn press_pixel(&mut self, pixel: Vec2, style: &Style, cx: &mut Frame) -> bool {
        let radius = cx.settings.pick_radius;
        let particle = self.view.pick(&self.world, pixel, radius, style);
        if let Some((rigid, at)) = self.rigid_under(pixel, radius) {
            let (origin, _) = self.view.ray(pixel);
            let nearer = particle.is_none_or(|(b, i)| {
                let p = self.world.bodies()[b].positions()[i];
                D::length_squared(at - origin) <= D::length_squared(p - origin)
            });
            if nearer {
                match self.rigid.hold(rigid, at) {
                    Ok(()) => return true,
                    Err(e) => cx.say(e),
                }
            }
        }
        let Some(found) = particle else {
            return false;
        };
        let at = self.world.bodies()[found.0].positions()[found.1];
        let at = self.view.grab_point(pixel, at);
        self.press_at(found, at, cx)
    }

    /// The rigid body under the pointer at `pixel` (2D: within `radius` pixels of it), and where
    /// the pointer meets it.
    fn rigid_under(&self, pixel: Vec2, radius: f32) -> Option<(usize, D::Vector)> {
        if self.rigid.count() == 0 {
            return None;
        }
        let (origin, dir) = self.view.ray(pixel);
        let beside = self.view.place(pixel + Vec2::new(radius, 0.0), origin);
        let reach = D::length_squared(beside - origin).sqrt();
        self.rigid.pick(origin, dir, reach)
    }

    /// A point above the bodies (or the world's origin): where `b` drops with no pointer.
    fn above_bodies(&self, height: f32) -> D::Vector {
        let bodies = self.world.bodies();
        if bodies.is_empty() {
            return D::zero();
        }
        let mut top = f32::MIN;
        let mut sum = D::widen(D::zero());
        for b in bodies {
            sum += b.centre_of_mass();
            top = top.max(
                b.positions()
                    .iter()
                    .map(|&p| D::component(p, 1))
                    .fold(f32::MIN, f32::max),
            );
        }
        let centre = D::narrow(sum * (1.0 / bodies.len() as f64));
        let lift = top - D::component(centre, 1) + height;
        let mut up = [0.0f32; 3];
        up[1] = lift;
        centre + D::from_slice(&up[..D::N])
    }

    /// Takes hold of `found` = (body, particle) with the pointer at world point `at`.
    pub(super) fn press_at(
        &mut self,
        found: (usize, usize),
        at: D::Vector,
        cx: &mut Frame,
    ) -> bool {
        match self
            .hands
            .press(&mut self.world, found, at, cx.settings.live)
        {
            Some(Pressed::Deforming) => {
                cx.events.push(Event::DeformStarted);
                true
            }
            Some(Pressed::Pinned) => true,
            None => false,
        }
    }

    /// Drags the held particle to world point `target`.
    pub(super) fn drag_to(&mut self, target: D::Vector, cx: &mut Frame) {
        let (falloff, live) = (cx.settings.falloff(), cx.settings.live);
        if let Err(e) = self.hands.drag_to(&mut self.world, target, falloff, live) {
            cx.complain(e);
        }
    }

    /// Drags the held particle to where the pointer at `pixel` asks (see
    /// [`SpaceView::drag_target`]).
    pub(super) fn drag_pixel(&mut self, pixel: Vec2, push: Option<f32>, cx: &mut Frame) {
        if let Some((_, _, last)) = self.rigid.held() {
            let target = self.view.drag_target(pixel, last, push);
            self.rigid.drag(target);
            return;
        }
        let Some(grab) = self.hands.grab() else {
            return;
        };
        let target = self.view.drag_target(pixel, grab.last, push);
        self.drag_to(target, cx);
    }

    /// The knife: a press starts a line, a drag draws it, the release cuts along it.
    fn knife_input(
        &mut self,
        ui: &egui::Ui,
        response: &egui::Response,
        area: &Area,
        cx: &mut Frame,
    ) {
        if response.drag_started_by(egui::PointerButton::Primary)
            && let Some(p) = response.interact_pointer_pos()
        {
            let press = ui.input(|i| i.pointer.press_origin()).unwrap_or(p);
            self.knife = Some((area.to_pixel(press), area.to_pixel(p)));
        } else if response.dragged_by(egui::PointerButton::Primary)
            && let (Some(p), Some(line)) = (response.interact_pointer_pos(), self.knife.as_mut())
        {
            line.1 = area.to_pixel(p);
        }
        if response.drag_stopped()
            && let Some((from, mut to)) = self.knife.take()
        {
            if let Some(p) = ui.input(|i| i.pointer.latest_pos()) {
                to = area.to_pixel(p);
            }
            self.cut_pixels(from, to, cx);
        }
    }

    /// Cuts the bodies along the knife's line from pixel `from` to pixel `to`.
    pub(super) fn cut_pixels(&mut self, from: Vec2, to: Vec2, cx: &mut Frame) {
        let Some(cut) = self.view.knife(&self.world, from, to) else {
            return;
        };
        let before = self.world.bodies().len();
        let held = self.hands.holding(&self.world);
        let broke = self.world.cut(&cut);
        self.after_breaks(held, before);
        let pieces = self.world.bodies().len() - before;
        cx.say(match (broke, pieces) {
            (0, _) => "the knife crossed no link".to_string(),
            (n, 0) => format!("cut {n} links: the body holds together"),
            (n, 1) => format!("cut {n} links: 1 piece fell off"),
            (n, p) => format!("cut {n} links: {p} pieces fell off"),
        });
    }

    /// After links broke: the hands follow the held particle into its piece, and the undo
    /// history (positions per body) is dropped when the bodies changed.
    fn after_breaks(&mut self, held: Option<(u64, usize)>, bodies_before: usize) {
        if self.world.bodies().len() != bodies_before {
            self.hands.forget_undo();
            self.hands.follow(&self.world, held);
        }
    }

    /// Draws the knife's line while it is dragged.
    fn show_knife(&self, ui: &egui::Ui, area: &Area) {
        if let Some((a, b)) = self.knife {
            let stroke = egui::Stroke::new(2.0, egui::Color32::from_rgb(255, 90, 70));
            ui.painter()
                .line_segment([area.to_pos(a), area.to_pos(b)], stroke);
        }
    }

    /// The grab tool: presses take hold, drags drag, the release lets go.
    fn grab_input(
        &mut self,
        ui: &egui::Ui,
        response: &egui::Response,
        area: &Area,
        style: &Style,
        cx: &mut Frame,
    ) {
        let shift = ui.input(|i| i.modifiers.shift);
        let motion = ui.input(|i| i.pointer.delta().y) * area.ppp;
        if response.drag_started_by(egui::PointerButton::Primary)
            && let Some(p) = response.interact_pointer_pos()
        {
            // The press position, not where the pointer is once the drag threshold is passed.
            let press = ui.input(|i| i.pointer.press_origin()).unwrap_or(p);
            if self.press_pixel(area.to_pixel(press), style, cx) {
                self.drag_pixel(area.to_pixel(p), None, cx);
            }
        } else if response.dragged_by(egui::PointerButton::Primary)
            && let Some(p) = response.interact_pointer_pos()
        {
            self.drag_pixel(area.to_pixel(p), shift.then_some(motion), cx);
        }
        if response.drag_stopped() {
            // The pointer may have moved in the frame it was released in (fast drags, a browser
            // that batches events): the particle goes there before it is let go.
            if (self.hands.grab().is_some() || self.rigid.held().is_some())
                && !shift
                && let Some(p) = ui.input(|i| i.pointer.latest_pos())
            {
                self.drag_pixel(area.to_pixel(p), None, cx);
            }
            self.hands.let_go(&mut self.world);
            self.rigid.let_go();
        }
    }
}

impl<D: SceneDim, V: SpaceView<D>> Space for SpaceOf<D, V> {
    fn dimensions(&self) -> usize {
        D::N
    }

    fn body_states(&self) -> Vec<BodyState> {
        self.world.bodies().iter().map(|b| b.state()).collect()
    }

    fn is_at_rest(&self) -> bool {
        self.world.is_at_rest() && !self.rigid.is_moving()
    }

    fn steps(&self) -> u64 {
        self.world.steps()
    }

    fn dt(&self) -> f64 {
        self.world.dt()
    }

    fn stats(&self) -> StepStats {
        self.world.stats()
    }

    fn particle_count(&self) -> usize {
        self.world.bodies().iter().map(|b| b.len()).sum()
    }

    fn substeps(&self) -> (u32, softbody::world::Clipped) {
        (self.world.last_substeps(), self.world.clipped())
    }

    fn is_physical(&self) -> bool {
        self.world.is_physical()
            && self
                .world
                .bodies()
                .iter()
                .any(|b| b.mode() == Mode::Continuous)
    }

    fn is_live(&self) -> bool {
        self.world
            .bodies()
            .first()
            .is_some_and(|b| b.mode() == Mode::Continuous)
    }

    fn obstacles(&self) -> (bool, bool) {
        let o = self.world.obstacles();
        (!o.is_empty(), o.iter().any(|o| o.is_scripted()))
    }

    fn unrest(&self) -> Option<Unrest> {
        let mut out: Option<Unrest> = None;
        for body in self.world.bodies().iter().filter(|b| !b.is_at_rest()) {
            let tolerance = body.rest_tolerance();
            let release = body.mode() == Mode::Release;
            let far = if release {
                body.farthest_from_goal()
            } else {
                0.0
            };
            let fast = body.max_speed();
            let u = out.get_or_insert(Unrest {
                goal_distance: 0.0,
                position_tolerance: tolerance.position,
                speed: 0.0,
                velocity_tolerance: tolerance.velocity,
                damping: body.damping(),
            });
            if far / tolerance.position.max(1e-12)
                > u.goal_distance / u.position_tolerance.max(1e-12)
            {
                (u.goal_distance, u.position_tolerance) = (far, tolerance.position);
            }
            if fast / tolerance.velocity.max(1e-12) > u.speed / u.velocity_tolerance.max(1e-12) {
                (u.speed, u.velocity_tolerance) = (fast, tolerance.velocity);
            }
            u.damping = u.damping.min(body.damping());
        }
        out
    }

    fn step(&mut self, n: u64) -> Result<(), String> {
        if self.gpu.step(&mut self.world, n, self.rigid.is_coupled()) {
            return Ok(());
        }
        let before = self.world.bodies().len();
        let held = self.hands.holding(&self.world);
        let stepped = self.rigid.step(&mut self.world, n);
        self.after_breaks(held, before);
        stepped
    }

    fn apply_settings(&mut self, settings: &Settings) -> Result<(), String> {
        let mut error = None;
        for body in self.world.bodies_mut() {
            if let Err(e) = settings.apply_basic(body) {
                error = Some(e.to_string());
            }
        }
        if let Err(e) = self.world.clock_mut().set_dt(f64::from(settings.dt)) {
            error = Some(e.to_string());
        }
        error.map_or(Ok(()), Err)
    }

    fn apply_physics(&mut self, settings: &Settings) -> Result<(), String> {
        let bounds = if settings.walls {
            self.view.walls()
        } else {
            None
        };
        let physical = physical_settings(settings, bounds, self.world.settings());
        let mut error = self
            .world
            .set_settings(physical)
            .err()
            .map(|e| e.to_string());
        for body in self.world.bodies_mut() {
            if let Err(e) = settings.apply_body_physics(body) {
                error = Some(e.to_string());
            }
        }
        error.map_or(Ok(()), Err)
    }

    fn set_mode(&mut self, mode: Mode) {
        for body in self.world.bodies_mut() {
            body.unpin();
            body.set_mode(mode);
        }
        self.hands.drop_grab();
    }

    fn release(&mut self) {
        for body in self.world.bodies_mut() {
            body.release();
        }
        self.hands.drop_grab();
    }

    fn undo(&mut self) -> bool {
        self.hands.undo(&mut self.world)
    }

    fn can_undo(&self) -> bool {
        self.hands.can_undo()
    }

    fn let_go(&mut self) {
        self.hands.let_go(&mut self.world);
        self.rigid.let_go();
    }

    fn held(&self) -> Option<(usize, usize)> {
        self.grabbed()
    }

    fn is_holding(&self) -> bool {
        self.hands.grab().is_some() || self.rigid.held().is_some() || self.view.is_holding()
    }

    fn breaks(&self) -> (usize, u64) {
        let bodies = self.world.bodies();
        (bodies.len(), bodies.iter().map(|b| b.broken_links()).sum())
    }

    fn cut(&mut self, from: Vec2, to: Vec2, cx: &mut Frame) {
        self.cut_pixels(from, to, cx);
    }

    fn forget_looks(&mut self) {
        self.view.forget_looks();
    }

    fn rigid_count(&self) -> usize {
        self.rigid.count()
    }

    fn set_gpu(&mut self, gpu: Option<&crate::gpu_step::GpuHandle>) {
        self.gpu.set(gpu);
    }

    fn backend_line(&self) -> Option<String> {
        self.gpu.line()
    }

    fn drop_rigid(&mut self, tool: &RigidTool, cx: &mut Frame) {
        let spec = tool.spec(&self.world);
        let centre = self.above_bodies(3.0 * spec.size);
        let at = match self.pointer {
            Some(pixel) => self.view.place(pixel, centre),
            None => centre,
        };
        match self.rigid.drop_at(&self.world, &spec, at) {
            Ok(_) => cx.say(format!(
                "dropped a {} ({} rigid bodies): drag it with the mouse; the panel sets its size, density and friction",
                spec.shape.name(),
                self.rigid.count()
            )),
            Err(e) => cx.complain(e),
        }
    }

    fn set_rigid_material(
        &mut self,
        density: Option<&RigidTool>,
        friction: Option<f32>,
    ) -> Result<(), String> {
        let density = density.map(|t| t.density_in(&self.world));
        self.rigid.set_material(density, friction)
    }

    fn clear_rigid(&mut self) -> usize {
        let n = self.rigid.count();
        self.rigid.clear();
        n
    }

    fn rigid_times(&self) -> Option<(f64, f64, u64)> {
        self.rigid.times()
    }

    fn new_world(&mut self) {
        self.hands.clear();
        self.rigid.let_go();
        self.view.new_world();
    }

    fn key(&mut self, key: egui::Key, cx: &mut Frame) -> bool {
        self.view.key(&mut self.world, key, cx)
    }

    fn ui(
        &mut self,
        ui: &mut egui::Ui,
        screen: &mut Screen,
        clock: &mut FixedClock,
        paused: bool,
        cx: &mut Frame,
    ) -> egui::Rect {
        let rect = ui.available_rect_before_wrap();
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        let area = Area::new(rect, ui.ctx().pixels_per_point());
        let style = cx.style(area.ppp);
        self.pointer = response.hover_pos().map(|p| area.to_pixel(p));
        let free = self.view.input(&mut self.world, ui, &response, &area, cx) == Pointer::Free;
        if free && cx.tool == Tool::Grab {
            self.grab_input(ui, &response, &area, &style, cx);
        } else if free && cx.tool == Tool::Knife {
            self.knife_input(ui, &response, &area, cx);
        } else if response.drag_stopped() {
            // Let go however the drag ended (alt pressed during it, say).
            self.hands.let_go(&mut self.world);
            self.rigid.let_go();
        }

        // Simulation time: the frame's wall time through the fixed-step clock.
        if !paused {
            let elapsed = f64::from(ui.input(|i| i.unstable_dt)).clamp(0.0, 0.5);
            let n = clock.advance(elapsed);
            if n > 0
                && let Err(e) = self.step(u64::from(n))
            {
                cx.complain(e);
            }
        }

        // Draw on the CPU, upload as one texture.
        let pointer = response.interact_pointer_pos().or(response.hover_pos());
        let hovered = if cx.tool != Tool::Grab || self.rigid.held().is_some() {
            None
        } else if let Some(held) = self.grabbed() {
            Some(held)
        } else {
            pointer.and_then(|p| {
                self.view.pick(
                    &self.world,
                    area.to_pixel(p),
                    cx.settings.pick_radius,
                    &style,
                )
            })
        };
        // The rigid body held, or the one under the pointer when no particle is.
        let hovered_rigid = self.held_rigid().map(|h| h.0).or_else(|| {
            let p = pointer.filter(|_| cx.tool == Tool::Grab && hovered.is_none())?;
            self.rigid_under(area.to_pixel(p), cx.settings.pick_radius)
                .map(|r| r.0)
        });
        let outlines = self.rigid.outlines(&style, hovered_rigid);
        let canvas = screen.canvas(area.width, area.height);
        canvas.clear(style.background);
        self.view
            .paint(&self.world, canvas, &style, hovered, &outlines, cx);
        screen.present(ui, rect);
        let cursor = self
            .view
            .decorate(&self.world, ui, &area, pointer, cx)
            .or(hovered.or(hovered_rigid.map(|r| (r, 0))).map(|_| {
                if self.grabbed().is_some() || self.rigid.held().is_some() {
                    egui::CursorIcon::Grabbing
                } else {
                    egui::CursorIcon::Grab
                }
            }));
        let cursor = if cx.tool == Tool::Knife {
            self.show_knife(ui, &area);
            cursor.or(Some(egui::CursorIcon::Crosshair))
        } else {
            cursor
        };
        if let Some(cursor) = cursor {
            ui.ctx().set_cursor_icon(cursor);
        }
        rect
    }
}

/// The physical settings for a world of dimension `D`: gravity down (−y), the given walls, and
/// the panel's restitution, friction, collisions and substeps over `base`.
pub(super) fn physical_settings<D: Dim>(
    s: &Settings,
    bounds: Option<Bounds<D>>,
    base: WorldSettings<D>,
) -> WorldSettings<D> {
    let g = if s.gravity_on { -s.gravity } else { 0.0 };
    WorldSettings {
        gravity: D::from_slice(&[0.0, g, 0.0][..D::N]),
        bounds,
        restitution: s.restitution,
        friction: s.friction,
        particle_collisions: s.particle_collisions,
        substeps: s.substeps.clamp(1, 64),
        ..base
    }
}
