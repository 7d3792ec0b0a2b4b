//! The 3D view: a `World<Dim3>` seen through an orbit camera, picked and dragged by rays.
//!
//! # Design
//!
//! The same app shows 2D and 3D bodies: a [`super::Space3`] is the 3D [`super::Shown`], its view an
//! [`Orbit`]. The keys, the panel, the clock, the settings and the HUD are shared; grabbing, undo
//! and stepping are [`super::space::SpaceOf`]'s, the same code as in 2D.
//!
//! The camera is [`softbody_render::Camera`], the model `softbody render` draws 3D scenes with, so
//! a picture rendered headless matches what the window shows. Particles are drawn by
//! [`softbody_render::draw_world3d`], the overlays by [`softbody_render::draw_overlays`]: shaded spheres far to near (plain squares for very large
//! bodies), a ground grid, walls and obstacles as wireframes.
//!
//! - **Orbit:** drag with the right button, or with alt and the left button. **Pan:** the middle
//!   button. **Zoom:** the wheel. **Reset the view:** `f` (or Home).
//! - **Picking** is [`softbody_render::pick`] through the camera's [`Perspective`]: of the
//!   particles within the pick radius on screen, the front-most one whose drawn sphere is under the
//!   pointer, else the one nearest it. A press on a body grabs its visible surface, not a particle
//!   behind it.
//! - **Dragging** moves the grabbed particle in the plane through it that faces the camera (the
//!   thesis's suggestion for 3D), so it stays under the pointer; with shift held the pointer's
//!   vertical motion pushes it along the view axis instead (up: away from the camera).
//!   Release mode drags with the falloff (`q`: one particle alone), the live mode pins.

use glam::{Vec2, Vec3};
use softbody::body::VoxelBlueprint;
use softbody::fracture::Cut;
use softbody::world::Bounds;
use softbody::{BodyBuilder, BodyState, Dim3, World};
use softbody_render::{
    Camera, Canvas, Overlays, Perspective, Polyline, Rgba, Style, draw_outline_3d, draw_overlays,
    draw_world3d, world_bounds3d,
};

use super::body_choice::BodyChoice;
use super::settings::Settings;
use super::space::{Area, Frame, Pointer, SpaceOf, SpaceView};

/// How the 3D world is seen: an orbit camera.
#[derive(Clone, Debug)]
pub struct Orbit {
    /// The camera of the view.
    pub camera: Camera,
    /// The camera `f` returns to: the whole world from a three-quarter view.
    pub home: Camera,
    /// The walls the physical world (`w`) uses: the scene's own, or a room around the body.
    pub room: Bounds<Dim3>,
    /// The drawing area of the last frame, in physical pixels.
    pub size: (u32, u32),
}

/// Radians of orbit per point of pointer motion.
const ORBIT_PER_POINT: f32 = 0.008;

impl SpaceOf<Dim3, Orbit> {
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
        let (world, shown, rigid) = match choice {
            BodyChoice::Scene(path) => {
                let scene =
                    softbody_scene::Scene3::load_in(path, files).map_err(|e| e.to_string())?;
                let rigid = crate::rigid::Rigid::of(&scene)?;
                let shown = Settings::of_scene(&scene.world, settings);
                (scene.world, shown, rigid)
            }
            BodyChoice::Solid(solid) => {
                let voxels = solid.voxels().map_err(|e| e.to_string())?;
                let world = voxel_world(&voxels, settings)?;
                (world, settings.clone(), crate::rigid::Rigid::default())
            }
            BodyChoice::Voxels { voxels, .. } => (
                voxel_world(voxels, settings)?,
                settings.clone(),
                crate::rigid::Rigid::default(),
            ),
            other => return Err(format!("{} is not a 3D body", other.label())),
        };
        let (lo, hi) = world_bounds3d(&world);
        let room = match world.settings().bounds {
            Some(b) => b,
            None => room_around(lo, hi)?,
        };
        let home = Camera::looking_at(lo, hi);
        let view = Orbit {
            camera: home,
            home,
            room,
            size: (1, 1),
        };
        Ok((SpaceOf::with_rigid(world, view, rigid), shown))
    }

    /// The particle under pixel `pixel` of the last frame within `radius` pixels, as (body,
    /// particle) (see [`softbody_render::pick`]).
    pub fn pick(&self, pixel: Vec2, radius: f32) -> Option<(usize, usize)> {
        softbody_render::pick(
            &self.view.perspective(),
            self.world.bodies(),
            pixel,
            radius,
            &Style::default(),
        )
    }
}

impl Orbit {
    /// The camera over the last frame's drawing area.
    pub fn perspective(&self) -> Perspective {
        Perspective::new(self.camera, self.size.0, self.size.1)
    }

    /// Where the ray through `pixel` meets the plane through `point` that faces the camera.
    pub fn on_facing_plane(&self, pixel: Vec2, point: Vec3) -> Vec3 {
        let (origin, dir) = self.perspective().ray(pixel);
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

impl SpaceView<Dim3> for Orbit {
    fn walls(&mut self) -> Option<Bounds<Dim3>> {
        Some(self.room)
    }

    fn input(
        &mut self,
        _world: &mut World<Dim3>,
        ui: &egui::Ui,
        response: &egui::Response,
        area: &Area,
        _cx: &mut Frame,
    ) -> Pointer {
        self.size = (area.width, area.height);
        let (alt, motion, scroll) =
            ui.input(|i| (i.modifiers.alt, i.pointer.delta(), i.smooth_scroll_delta.y));
        let motion = Vec2::new(motion.x, motion.y);
        // The camera: right button (or alt + left) orbits, the middle button pans, the wheel zooms.
        if response.dragged_by(egui::PointerButton::Secondary)
            || (alt && response.dragged_by(egui::PointerButton::Primary))
        {
            self.orbit(motion);
        } else if response.dragged_by(egui::PointerButton::Middle) {
            self.pan(motion * area.ppp);
        }
        if response.hovered() && scroll != 0.0 {
            self.camera.zoom((-scroll * 0.002).exp());
        }
        if alt { Pointer::Taken } else { Pointer::Free }
    }

    fn pick(
        &self,
        world: &World<Dim3>,
        pixel: Vec2,
        radius: f32,
        style: &Style,
    ) -> Option<(usize, usize)> {
        softbody_render::pick(&self.perspective(), world.bodies(), pixel, radius, style)
    }

    fn grab_point(&self, _pixel: Vec2, at: Vec3) -> Vec3 {
        at
    }

    fn drag_target(&self, pixel: Vec2, last: Vec3, push: Option<f32>) -> Vec3 {
        match push {
            Some(dy) => {
                let scale = self.scale_at(last).max(1e-6);
                last - self.camera.forward() * (dy / scale)
            }
            None => self.on_facing_plane(pixel, last),
        }
    }

    fn ray(&self, pixel: Vec2) -> (Vec3, Vec3) {
        self.perspective().ray(pixel)
    }

    fn place(&self, pixel: Vec2, near: Vec3) -> Vec3 {
        self.on_facing_plane(pixel, near)
    }

    fn paint(
        &mut self,
        world: &World<Dim3>,
        canvas: &mut Canvas,
        style: &Style,
        hovered: Option<(usize, usize)>,
        outlines: &[(Vec<Polyline>, Rgba)],
        cx: &mut Frame,
    ) {
        draw_world3d(canvas, &self.camera, world, style, hovered);
        for (lines, color) in outlines {
            draw_outline_3d(canvas, &self.camera, lines, *color, 1.5);
        }
        // Goals (`g`, once released), the rest shape at the fitted pose (`o`) and the centres of
        // mass (`c`), over the spheres.
        let perspective = Perspective::of_canvas(self.camera, canvas);
        for body in world.bodies() {
            let overlays = Overlays {
                goals: cx.settings.show_goals && body.state() != BodyState::Deforming,
                rest: cx.settings.show_rest,
                centre: cx.settings.show_centre,
                highlight: None,
            };
            draw_overlays(canvas, &perspective, body, style, &overlays);
        }
    }

    fn decorate(
        &self,
        _world: &World<Dim3>,
        ui: &egui::Ui,
        _area: &Area,
        _pointer: Option<egui::Pos2>,
        _cx: &Frame,
    ) -> Option<egui::CursorIcon> {
        let (alt, secondary, primary) = ui.input(|i| {
            (
                i.modifiers.alt,
                i.pointer.secondary_down(),
                i.pointer.primary_down(),
            )
        });
        (secondary || (alt && primary)).then_some(egui::CursorIcon::AllScroll)
    }

    fn key(&mut self, world: &mut World<Dim3>, key: egui::Key, cx: &mut Frame) -> bool {
        match key {
            egui::Key::F | egui::Key::Home => {
                self.reset_view();
                if world.settings().bounds.is_some() {
                    // With the walls up, the view frames the room as well as the bodies.
                    let (lo, hi) = world_bounds3d(world);
                    self.camera = Camera::looking_at(lo, hi);
                }
                cx.say("view reset (f)");
                true
            }
            _ => false,
        }
    }

    fn is_holding(&self) -> bool {
        false
    }

    fn forget_looks(&mut self) {}

    fn new_world(&mut self) {}

    fn knife(&self, world: &World<Dim3>, from: Vec2, to: Vec2) -> Option<Cut<Dim3>> {
        // The blade holds both rays: it runs along the line on the screen and along the view,
        // through the bodies' depth and well past it.
        let perspective = self.perspective();
        let (eye, a) = perspective.ray(from);
        let (_, b) = perspective.ray(to);
        let normal = a.cross(b);
        let (lo, hi) = world_bounds3d(world);
        let depth = (self.camera.target - eye).length().max(1e-3);
        let (pa, pb) = (eye + a * depth, eye + b * depth);
        let reach = (hi - lo).length() + (self.camera.target - eye).length();
        let centre = (pa + pb) * 0.5;
        let half = [0.5 * (pb - pa).length(), reach];
        Cut::blade_along(centre, normal, pb - pa, half).ok()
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
