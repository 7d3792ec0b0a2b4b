//! The 3D view: a `World<Dim3>` seen through an orbit camera, picked and dragged by rays.
//!
//! # Design
//!
//! The same app shows 2D and 3D bodies. [`SoftbodyApp::three`] holds a [`Space3`] while a 3D body
//! or scene is on screen; the keys, the panel, the clock, the settings and the HUD are shared, and
//! the few operations that touch the world go to whichever world is shown.
//!
//! The camera is [`softbody_render::Camera`], the model `softbody render` draws 3D scenes with, so
//! a picture rendered headless matches what the window shows. Particles are drawn by
//! [`softbody_render::draw_world3d`]: shaded spheres far to near (plain squares for very large
//! bodies), a ground grid, walls and obstacles as wireframes.
//!
//! - **Orbit:** drag with the right button, or with alt and the left button. **Pan:** the middle
//!   button. **Zoom:** the wheel. **Reset the view:** `f` (or Home).
//! - **Picking** is by the pointer's ray: of the particles within the pick radius on screen, the
//!   front-most one whose drawn sphere is under the pointer, else the one nearest the ray. This is
//!   what the user sees: a press on a body grabs its visible surface, not a particle behind it.
//! - **Dragging** moves the grabbed particle in the plane through it that faces the camera (the
//!   thesis's suggestion for 3D), so it stays under the pointer; with shift held the pointer's
//!   vertical motion pushes it along the view axis instead (up: away from the camera).
//!   Release mode drags with the falloff (`q`: one particle alone), the live mode pins.

use glam::{Vec2, Vec3};
use softbody::body::VoxelBlueprint;
use softbody::world::{Bounds, WorldSettings};
use softbody::{BodyBuilder, BodyState, Dim3, Falloff, World};
use softbody_render::{Camera, Canvas, Style, draw_world3d, world_bounds3d};

use super::body_choice::BodyChoice;
use super::hud;
use super::settings::Settings;
use super::state::SoftbodyApp;

/// A 3D world on screen and how it is looked at.
#[derive(Clone, Debug)]
pub struct Space3 {
    /// The bodies.
    pub world: World<Dim3>,
    /// The camera of the view.
    pub camera: Camera,
    /// The camera `f` returns to: the whole world from a three-quarter view.
    pub home: Camera,
    /// The walls the physical world (`w`) uses: the scene's own, or a room around the body.
    pub room: Bounds<Dim3>,
    /// The drawing area of the last frame, in physical pixels.
    pub size: (u32, u32),
    pub(super) grab: Option<Grab3>,
    pub(super) undo: Vec<Vec<Vec<Vec3>>>,
}

/// A particle held by the pointer in 3D.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(super) struct Grab3 {
    pub body: usize,
    pub particle: usize,
    /// The point the particle is being dragged to, world units.
    pub last: Vec3,
}

/// Radians of orbit per point of pointer motion.
const ORBIT_PER_POINT: f32 = 0.008;

/// Drawn spheres are this many spacings across (as [`draw_world3d`] draws them).
const SPHERE_SPACINGS: f32 = 0.9;

impl Space3 {
    /// The 3D world `choice` shows, built with `settings` (a scene brings its own parameters),
    /// and the settings to show.
    ///
    /// # Errors
    /// A message for a scene or body that cannot be built, or a 2D choice.
    pub fn build(
        choice: &BodyChoice,
        settings: &Settings,
        files: &dyn softbody_scene::files::FileSource,
    ) -> Result<(Self, Settings), String> {
        let (world, shown) = match choice {
            BodyChoice::Scene(path) => {
                let world = softbody_scene::Scene3::load_in(path, files)
                    .map_err(|e| e.to_string())?
                    .world;
                let shown = Settings::of_scene(&world, settings);
                (world, shown)
            }
            BodyChoice::Solid(solid) => {
                let voxels = solid.voxels().map_err(|e| e.to_string())?;
                (voxel_world(&voxels, settings)?, settings.clone())
            }
            BodyChoice::Voxels { voxels, .. } => (voxel_world(voxels, settings)?, settings.clone()),
            other => return Err(format!("{} is not a 3D body", other.label())),
        };
        let (lo, hi) = world_bounds3d(&world);
        let room = match world.settings().bounds {
            Some(b) => b,
            None => room_around(lo, hi)?,
        };
        let home = Camera::looking_at(lo, hi);
        Ok((
            Self {
                world,
                camera: home,
                home,
                room,
                size: (1, 1),
                grab: None,
                undo: Vec::new(),
            },
            shown,
        ))
    }

    /// The particle under pixel `pixel` of the last frame, as (body, particle): of those within
    /// `radius` pixels, the front-most whose drawn sphere covers the pixel, else the one nearest
    /// the pointer's ray (the nearer to the camera on a tie).
    pub fn pick(&self, pixel: Vec2, radius: f32) -> Option<(usize, usize)> {
        let (w, h) = self.size;
        // (covered, distance on screen or depth, body, particle)
        let mut best: Option<(bool, f32, usize, usize)> = None;
        for (b, body) in self.world.bodies().iter().enumerate() {
            let drawn = body.spacing() * SPHERE_SPACINGS * 0.5;
            for (i, &p) in body.positions().iter().enumerate() {
                let Some(pr) = self.camera.project(p, w, h) else {
                    continue;
                };
                let d = pr.pixel.distance(pixel);
                if d > radius {
                    continue;
                }
                let covered = d <= (drawn * pr.scale).max(1.0);
                let key = if covered { pr.depth } else { d };
                let better = match best {
                    None => true,
                    Some((bc, bk, ..)) => (covered && !bc) || (covered == bc && key < bk),
                };
                if better {
                    best = Some((covered, key, b, i));
                }
            }
        }
        best.map(|(_, _, b, i)| (b, i))
    }

    /// Where the ray through `pixel` meets the plane through `point` that faces the camera.
    pub fn on_facing_plane(&self, pixel: Vec2, point: Vec3) -> Vec3 {
        let (w, h) = self.size;
        let (origin, dir) = self.camera.ray(pixel, w, h);
        let f = self.camera.forward();
        let denom = dir.dot(f);
        if denom.abs() < 1e-6 {
            return point;
        }
        origin + dir * ((point - origin).dot(f) / denom)
    }

    /// Pixels per world unit at `point` (its depth from the camera).
    pub fn scale_at(&self, point: Vec3) -> f32 {
        let (w, h) = self.size;
        self.camera.project(point, w, h).map_or(1.0, |p| p.scale)
    }

    /// Turns the camera by a pointer motion of `delta` points.
    pub fn orbit(&mut self, delta: Vec2) {
        self.camera
            .orbit(-delta.x * ORBIT_PER_POINT, delta.y * ORBIT_PER_POINT);
    }

    /// Moves the camera's target by a pointer motion of `delta` pixels, so the point looked at
    /// follows the pointer.
    pub fn pan(&mut self, delta: Vec2) {
        let (right, up) = self.camera.right_up();
        let scale = self.scale_at(self.camera.target).max(1e-6);
        self.camera.target += (-right * delta.x + up * delta.y) / scale;
    }

    /// Back to the home view.
    pub fn reset_view(&mut self) {
        self.camera = self.home;
    }
}

/// The world of one voxel body at the origin, with the settings' parameters.
fn voxel_world(voxels: &VoxelBlueprint, settings: &Settings) -> Result<World<Dim3>, String> {
    let mut body = BodyBuilder::voxels(voxels)
        .spacing(settings.spacing)
        .origin(Vec3::ZERO)
        .build()
        .map_err(|e| e.to_string())?;
    settings.apply(&mut body).map_err(|e| e.to_string())?;
    let mut world = World::new(f64::from(settings.dt)).map_err(|e| e.to_string())?;
    world.add(body);
    Ok(world)
}

/// A room for a body spanning `lo..hi`: a floor half its size below it, and room to throw it
/// about on every side.
fn room_around(lo: Vec3, hi: Vec3) -> Result<Bounds<Dim3>, String> {
    let extent = (hi - lo).max_element().max(1.0);
    let centre = (lo + hi) * 0.5;
    let min = Vec3::new(
        centre.x - 1.5 * extent,
        lo.y - 0.5 * extent,
        centre.z - 1.5 * extent,
    );
    let max = Vec3::new(
        centre.x + 1.5 * extent,
        hi.y + 2.0 * extent,
        centre.z + 1.5 * extent,
    );
    Bounds::new(min, max).map_err(|e| e.to_string())
}

/// The physical settings for a world of dimension `D`: gravity down (−y), the given walls, and
/// the panel's restitution, friction, collisions and substeps over `base`.
pub(super) fn physical_settings<D: softbody::Dim>(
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
        substeps: s.substeps.round().clamp(1.0, 64.0) as u32,
        ..base
    }
}

impl SoftbodyApp {
    /// The 3D view, while a 3D body or scene is on screen.
    pub fn space3(&self) -> Option<&Space3> {
        self.three.as_ref()
    }

    /// The 3D view, mutable (to move its camera, say).
    pub fn space3_mut(&mut self) -> Option<&mut Space3> {
        self.three.as_mut()
    }

    /// Pointer pressed at pixel `pixel` of the 3D view: grabs the particle under it (see
    /// [`Space3::pick`]). Returns whether something was grabbed.
    pub fn press3(&mut self, pixel: Vec2) -> bool {
        let radius = self.settings.pick_radius;
        let live = self.settings.live;
        let Some(space) = self.three.as_mut() else {
            return false;
        };
        let Some((b, particle)) = space.pick(pixel, radius) else {
            return false;
        };
        let at = space.world.bodies()[b].positions()[particle];
        if !live {
            if space.undo.len() == super::state::UNDO_DEPTH {
                space.undo.remove(0);
            }
            let snapshot = space
                .world
                .bodies()
                .iter()
                .map(|b| b.positions().to_vec())
                .collect();
            space.undo.push(snapshot);
            let body = &mut space.world.bodies_mut()[b];
            if body.state() == BodyState::Moving {
                // Grabbing while the body settles stops the settle: a new deformation starts.
                let _ = body.drag(particle, Vec3::ZERO, Falloff::Individual);
            }
            self.settling_since = None;
        } else {
            let _ = space.world.bodies_mut()[b].pin(particle, at);
        }
        space.grab = Some(Grab3 {
            body: b,
            particle,
            last: at,
        });
        true
    }

    /// Pointer moved to pixel `pixel` while pressed: drags the grabbed particle in the plane
    /// facing the camera; with `push` (shift), by `push` pixels of vertical motion along the view
    /// axis instead (negative, the pointer moving up: away from the camera).
    pub fn drag3_to(&mut self, pixel: Vec2, push: Option<f32>) {
        let falloff = self.settings.falloff();
        let live = self.settings.live;
        let Some(space) = self.three.as_mut() else {
            return;
        };
        let Some(grab) = space.grab else { return };
        let target = match push {
            Some(dy) => {
                let scale = space.scale_at(grab.last).max(1e-6);
                grab.last - space.camera.forward() * (dy / scale)
            }
            None => space.on_facing_plane(pixel, grab.last),
        };
        if !target.is_finite() {
            return;
        }
        let body = &mut space.world.bodies_mut()[grab.body];
        let result = if live {
            body.pin(grab.particle, target)
        } else {
            body.drag(grab.particle, target - grab.last, falloff)
        };
        space.grab = Some(Grab3 {
            last: target,
            ..grab
        });
        if let Err(e) = result {
            self.complain(e.to_string());
        }
    }

    /// The grabbed particle in the 3D view, as (body, particle).
    pub fn grabbed3(&self) -> Option<(usize, usize)> {
        self.three
            .as_ref()
            .and_then(|s| s.grab.map(|g| (g.body, g.particle)))
    }

    /// `f`: the 3D view back to its home camera.
    pub fn reset_view(&mut self) {
        if let Some(space) = self.three.as_mut() {
            space.reset_view();
            self.say("view reset (f)");
        }
    }

    /// Where world point `p` of the 3D view was on screen in the last frame, in egui points.
    pub fn screen_of3(&self, p: Vec3, pixels_per_point: f32) -> Option<egui::Pos2> {
        let (space, area) = (self.three.as_ref()?, self.area?);
        let (w, h) = space.size;
        let q = space.camera.project(p, w, h)?.pixel / pixels_per_point;
        Some(area.min + egui::vec2(q.x, q.y))
    }
}

/// Shows the 3D world in the space left in `ui`: the camera and the pointer, the simulation by
/// the frame's time, the drawing and the HUD.
pub(super) fn show(app: &mut SoftbodyApp, ui: &mut egui::Ui) {
    let rect = ui.available_rect_before_wrap();
    let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
    let ppp = ui.ctx().pixels_per_point();
    let width = ((rect.width() * ppp).round() as u32).clamp(1, softbody_render::MAX_SIDE);
    let height = ((rect.height() * ppp).round() as u32).clamp(1, softbody_render::MAX_SIDE);
    app.area = Some(rect);
    app.view = None;
    let to_pixel = |p: egui::Pos2| Vec2::new((p.x - rect.min.x) * ppp, (p.y - rect.min.y) * ppp);
    let (alt, shift, motion, scroll) = ui.input(|i| {
        (
            i.modifiers.alt,
            i.modifiers.shift,
            i.pointer.delta(),
            i.smooth_scroll_delta.y,
        )
    });
    let motion = Vec2::new(motion.x, motion.y);
    if let Some(space) = app.three.as_mut() {
        space.size = (width, height);
        // The camera: right button (or alt + left) orbits, the middle button pans, the wheel zooms.
        if response.dragged_by(egui::PointerButton::Secondary)
            || (alt && response.dragged_by(egui::PointerButton::Primary))
        {
            space.orbit(motion);
        } else if response.dragged_by(egui::PointerButton::Middle) {
            space.pan(motion * ppp);
        }
        if response.hovered() && scroll != 0.0 {
            space.camera.zoom((-scroll * 0.002).exp());
        }
    }
    let pointer = response.interact_pointer_pos().or(response.hover_pos());
    if !alt {
        if response.drag_started_by(egui::PointerButton::Primary)
            && let Some(p) = response.interact_pointer_pos()
        {
            // The press position, not where the pointer is once the drag threshold is passed.
            let press = ui.input(|i| i.pointer.press_origin()).unwrap_or(p);
            if app.press3(to_pixel(press)) {
                app.drag3_to(to_pixel(p), None);
            }
        } else if response.dragged_by(egui::PointerButton::Primary)
            && let Some(p) = response.interact_pointer_pos()
        {
            app.drag3_to(to_pixel(p), shift.then_some(motion.y * ppp));
        }
    }
    if response.drag_stopped() {
        // The pointer may have moved in the frame it was released in: follow it first.
        if app.grabbed3().is_some()
            && !shift
            && let Some(p) = ui.input(|i| i.pointer.latest_pos())
        {
            app.drag3_to(to_pixel(p), None);
        }
        app.let_go();
    }

    let elapsed = f64::from(ui.input(|i| i.unstable_dt)).clamp(0.0, 0.5);
    app.advance(elapsed);

    let radius = app.settings.pick_radius;
    let hovered = match (app.grabbed3(), &app.three) {
        (Some(g), _) => Some(g),
        (None, Some(space)) => pointer.and_then(|p| space.pick(to_pixel(p), radius)),
        _ => None,
    };
    let style = Style {
        point_size: app.settings.point_size * ppp,
        ..Style::default()
    };
    let canvas = super::viewport::frame_canvas(&mut app.canvas, width, height);
    canvas.clear(style.background);
    if let Some(space) = &app.three {
        draw_world3d(canvas, &space.camera, &space.world, &style, hovered);
        overlays(canvas, space, &app.settings, &style);
    }
    super::viewport::present(app, ui, rect);
    if hovered.is_some() {
        ui.ctx().set_cursor_icon(if app.grabbed3().is_some() {
            egui::CursorIcon::Grabbing
        } else {
            egui::CursorIcon::Grab
        });
    } else if response.dragged_by(egui::PointerButton::Secondary) || (alt && response.dragged()) {
        ui.ctx().set_cursor_icon(egui::CursorIcon::AllScroll);
    }
    hud::show(app, ui, rect);
}

/// The goal positions (`g`) as small squares and the centres of mass (`c`) as crosses.
fn overlays(canvas: &mut Canvas, space: &Space3, settings: &Settings, style: &Style) {
    let (w, h) = (canvas.width(), canvas.height());
    for body in space.world.bodies() {
        if settings.show_goals && body.state() != BodyState::Deforming {
            for &g in body.goals() {
                if let Some(p) = space.camera.project(g, w, h) {
                    canvas.square(p.pixel, 2, style.goal);
                }
            }
        }
        if settings.show_centre {
            let c = body.centre_of_mass().as_vec3();
            if let Some(p) = space.camera.project(c, w, h) {
                let r = 6.0;
                canvas.line(
                    p.pixel - Vec2::X * r,
                    p.pixel + Vec2::X * r,
                    2.0,
                    style.centre,
                );
                canvas.line(
                    p.pixel - Vec2::Y * r,
                    p.pixel + Vec2::Y * r,
                    2.0,
                    style.centre,
                );
            }
        }
    }
}
