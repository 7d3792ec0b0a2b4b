//! The 2D view: a `World<Dim2>` seen flat, one world unit per point, with the drawing and obstacle
//! tools and the looks (points, mesh, texture).

use glam::Vec2;
use softbody::fracture::Cut;
use softbody::world::Bounds;
use softbody::{Dim2, World};
use softbody_render::{Canvas, Polyline, Rgba, Style, View, draw_outline_2d, draw_world};

use super::draw_tool::Drawing;
use super::look::Looks;
use super::obstacle_tool::HeldObstacle;
use super::space::{Area, Event, Frame, Pointer, SpaceOf, SpaceView, Tool};

/// How the 2D world is seen, and the state of its tools.
#[derive(Clone, Debug)]
pub struct Flat {
    /// The world point shown at the centre of the view.
    pub focus: Vec2,
    /// The view of the last frame (world ↔ physical pixels of the drawing area).
    pub view: Option<View>,
    /// The walls a scene brought (kept when the walls are toggled).
    pub scene_bounds: Option<Bounds<Dim2>>,
    /// The walls when no scene brought its own: the visible world rectangle when they were first
    /// needed, and fixed from then on. They are the world's: opening the panel or resizing the
    /// window does not move them (the view zooms out to keep them in sight instead).
    pub window_bounds: Option<Bounds<Dim2>>,
    /// The world rectangle the last frame showed.
    pub visible: Option<Bounds<Dim2>>,
    /// The bodies' bounds when they were built: the view zooms to fit them when they would not
    /// fit the window at one world unit per point, or would be a speck in it.
    pub extent: Option<(Vec2, Vec2)>,
    /// The outline being drawn with the drawing tool.
    pub drawing: Drawing,
    /// The obstacle being moved with the obstacle tool.
    pub(super) held_obstacle: Option<HeldObstacle>,
    /// Meshes, textures and outlines made from the bodies.
    pub looks: Looks,
}

impl Flat {
    /// The view of `world`, centred on its walls or its bodies; `scene_bounds` are the walls its
    /// scene brought, `looks` what it wears.
    pub fn new(world: &World<Dim2>, scene_bounds: Option<Bounds<Dim2>>, looks: Looks) -> Self {
        Self {
            focus: focus_of(world),
            view: None,
            scene_bounds,
            window_bounds: None,
            visible: None,
            extent: extent_of(world),
            drawing: Drawing::default(),
            held_obstacle: None,
            looks,
        }
    }

    /// The view of the last frame, or one at zoom 1 before the first.
    pub fn last_view(&self) -> View {
        self.view.unwrap_or(View {
            origin: Vec2::ZERO,
            scale: 1.0,
            height: 0,
        })
    }

    /// Notes the world rectangle the frame shows; with the walls on and none yet (no scene's,
    /// none fixed before), they are set there.
    fn remember_visible(&mut self, world: &mut World<Dim2>, min: Vec2, max: Vec2, walls: bool) {
        let Ok(window) = Bounds::new(min, max) else {
            return;
        };
        self.visible = Some(window);
        if walls && self.scene_bounds.is_none() && self.window_bounds.is_none() {
            self.window_bounds = Some(window);
            let mut s = world.settings();
            s.bounds = Some(window);
            let _ = world.set_settings(s);
        }
    }

    /// The view of a `width × height` pixel area at `ppp` pixels per point: the focus at the
    /// centre, one world unit per point — zoomed out, centred on them, where the walls fixed from
    /// the window would not fit.
    fn view_for(&self, width: u32, height: u32, ppp: f32) -> View {
        let room = Vec2::new(width as f32, height as f32);
        let (mut scale, mut centre) = (ppp, self.focus);
        let fit =
            |size: Vec2, share: f32| (room * share / size.max(Vec2::splat(1e-6))).min_element();
        if let Some((lo, hi)) = self.extent.filter(|_| self.scene_bounds.is_none()) {
            // Bodies too large for the window at zoom 1 are shown whole; a speck is enlarged.
            let size = hi - lo;
            let whole = fit(size, 0.9);
            if whole.is_finite() && whole > 0.0 && whole < scale {
                scale = whole;
            } else if (size * scale).max_element() < 0.05 * room.min_element() {
                scale = fit(size, 0.5).min(1e4 * ppp);
            }
        }
        if let Some(w) = self.window_bounds.filter(|_| self.scene_bounds.is_none()) {
            let walls = fit(w.max - w.min, 1.0);
            if walls.is_finite() && walls > 0.0 && walls < scale {
                scale = walls;
                centre = (w.min + w.max) * 0.5;
            }
        }
        View {
            origin: centre - room * 0.5 / scale,
            scale,
            height,
        }
    }
}

/// The bounds of every particle of `world`, if it has any.
fn extent_of(world: &World<Dim2>) -> Option<(Vec2, Vec2)> {
    let mut lo = Vec2::splat(f32::INFINITY);
    let mut hi = Vec2::splat(f32::NEG_INFINITY);
    for b in world.bodies() {
        for &p in b.positions() {
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    (lo.is_finite() && hi.is_finite()).then_some((lo, hi))
}

/// The middle of the walls, or of the bodies' rest shapes.
pub(super) fn focus_of(world: &World<Dim2>) -> Vec2 {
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

impl SpaceView<Dim2> for Flat {
    fn walls(&mut self) -> Option<Bounds<Dim2>> {
        if self.scene_bounds.is_none() && self.window_bounds.is_none() {
            // The walls are fixed where the window shows the world now.
            self.window_bounds = self.visible;
        }
        self.scene_bounds.or(self.window_bounds)
    }

    fn input(
        &mut self,
        world: &mut World<Dim2>,
        ui: &egui::Ui,
        response: &egui::Response,
        area: &Area,
        cx: &mut Frame,
    ) -> Pointer {
        let view = self.view_for(area.width, area.height, area.ppp);
        let scale = view.scale;
        self.view = Some(view);
        let top_right = view.to_world(Vec2::new(area.width as f32, 0.0));
        self.remember_visible(world, view.origin, top_right, cx.settings.walls);

        let world_at = |p: egui::Pos2| view.to_world(area.to_pixel(p));
        let pressed = response.drag_started_by(egui::PointerButton::Primary);
        let press = || {
            response.interact_pointer_pos().map(|p| {
                let origin = ui.input(|i| i.pointer.press_origin()).unwrap_or(p);
                (world_at(origin), world_at(p))
            })
        };
        let dragged = response
            .dragged_by(egui::PointerButton::Primary)
            .then(|| response.interact_pointer_pos().map(world_at))
            .flatten();
        let clicked = response
            .clicked()
            .then(|| response.interact_pointer_pos().map(world_at))
            .flatten();
        match cx.tool {
            Tool::Grab | Tool::Knife => return Pointer::Free,
            Tool::Draw => {
                if pressed && let Some((origin, p)) = press() {
                    self.drawing.start(origin);
                    self.drawing.extend(p, scale);
                } else if let Some(p) = dragged {
                    self.drawing.extend(p, scale);
                } else if let Some(p) = clicked
                    && let Some(text) = self.drawing.click(p, scale)
                {
                    cx.say(text);
                }
                if response.drag_stopped()
                    && let Some(text) = self.drawing.end()
                {
                    cx.say(text);
                }
            }
            Tool::Obstacle => {
                if pressed && let Some((origin, p)) = press() {
                    obstacle_press(world, &mut self.held_obstacle, origin, scale, cx);
                    drag_obstacle(world, self.held_obstacle, p, cx);
                } else if let Some(p) = dragged {
                    drag_obstacle(world, self.held_obstacle, p, cx);
                } else if let Some(p) = clicked {
                    obstacle_press(world, &mut self.held_obstacle, p, scale, cx);
                    self.held_obstacle = None;
                }
                if response.drag_stopped() {
                    self.held_obstacle = None;
                }
                let pointer = response.interact_pointer_pos().or(response.hover_pos());
                let delete = ui.input(|i| {
                    i.key_pressed(egui::Key::Delete) || i.key_pressed(egui::Key::Backspace)
                });
                let at = if response.secondary_clicked() {
                    response.interact_pointer_pos()
                } else if delete {
                    pointer
                } else {
                    None
                };
                if let Some(p) = at {
                    delete_obstacle(world, &mut self.held_obstacle, world_at(p), scale, cx);
                }
            }
        }
        Pointer::Taken
    }

    fn pick(
        &self,
        world: &World<Dim2>,
        pixel: Vec2,
        radius: f32,
        style: &Style,
    ) -> Option<(usize, usize)> {
        softbody_render::pick(&self.last_view(), world.bodies(), pixel, radius, style)
    }

    fn grab_point(&self, pixel: Vec2, _at: Vec2) -> Vec2 {
        self.last_view().to_world(pixel)
    }

    fn drag_target(&self, pixel: Vec2, _last: Vec2, _push: Option<f32>) -> Vec2 {
        self.last_view().to_world(pixel)
    }

    fn ray(&self, pixel: Vec2) -> (Vec2, Vec2) {
        (self.last_view().to_world(pixel), Vec2::ZERO)
    }

    fn place(&self, pixel: Vec2, _near: Vec2) -> Vec2 {
        self.last_view().to_world(pixel)
    }

    fn paint(
        &mut self,
        world: &World<Dim2>,
        canvas: &mut Canvas,
        style: &Style,
        hovered: Option<(usize, usize)>,
        outlines: &[(Vec<Polyline>, Rgba)],
        cx: &mut Frame,
    ) {
        let view = self.last_view();
        draw_world(canvas, &view, world, style);
        for (lines, color) in outlines {
            draw_outline_2d(canvas, &view, lines, *color, 2.0);
        }
        let uncovered = self.looks.draw_bodies(
            world,
            canvas,
            &view,
            style,
            hovered,
            cx.settings,
            cx.choice,
            cx.files,
        );
        // Said once per look: a hollow body has no surface for the mesh to span.
        let look = (uncovered > 0).then_some(cx.settings.look);
        if look.is_some() && self.looks.told != look {
            cx.say(format!(
                "the {} look needs a filled body: {} drawn as points (hollow, one particle thick)",
                cx.settings.look.name(),
                if uncovered == 1 {
                    "this body is".to_string()
                } else {
                    format!("{uncovered} bodies are")
                }
            ));
        }
        self.looks.told = look;
    }

    fn decorate(
        &self,
        world: &World<Dim2>,
        ui: &egui::Ui,
        area: &Area,
        pointer: Option<egui::Pos2>,
        cx: &Frame,
    ) -> Option<egui::CursorIcon> {
        let view = self.last_view();
        let over_obstacle = || {
            pointer.and_then(|p| {
                let at = view.to_world(area.to_pixel(p));
                super::obstacle_tool::obstacle_at(world, at, 3.0 / view.scale.max(1e-6))
            })
        };
        match cx.tool {
            Tool::Grab | Tool::Knife => None,
            Tool::Draw => {
                self.drawing.show(ui, &view, area, pointer);
                Some(egui::CursorIcon::Crosshair)
            }
            Tool::Obstacle => Some(if self.held_obstacle.is_some() {
                egui::CursorIcon::Grabbing
            } else if over_obstacle().is_some() {
                egui::CursorIcon::Grab
            } else {
                egui::CursorIcon::Crosshair
            }),
        }
    }

    fn key(&mut self, _world: &mut World<Dim2>, key: egui::Key, cx: &mut Frame) -> bool {
        if cx.tool != Tool::Draw {
            return false;
        }
        match key {
            egui::Key::Enter => {
                match self.drawing.make_body(cx.settings) {
                    Ok(choice) => cx.events.push(Event::Drawn(choice)),
                    Err(e) => cx.complain(e),
                }
                true
            }
            egui::Key::Backspace => {
                self.drawing.undo();
                true
            }
            egui::Key::Escape => {
                self.drawing = Drawing::default();
                true
            }
            _ => false,
        }
    }

    fn is_holding(&self) -> bool {
        self.held_obstacle.is_some()
    }

    fn forget_looks(&mut self) {
        self.looks.forget();
    }

    fn new_world(&mut self) {
        self.held_obstacle = None;
        self.looks.forget();
    }

    fn knife(&self, _world: &World<Dim2>, from: Vec2, to: Vec2) -> Option<Cut<Dim2>> {
        let view = self.last_view();
        Cut::segment(view.to_world(from), view.to_world(to)).ok()
    }
}

/// "1 obstacle", "3 obstacles", "no obstacles".
fn obstacles(n: usize) -> String {
    match n {
        0 => "no obstacles".into(),
        1 => "1 obstacle".into(),
        n => format!("{n} obstacles"),
    }
}

/// The obstacle tool's press at world point `at`: takes hold of the obstacle there, or places a
/// new one.
fn obstacle_press(
    world: &mut World<Dim2>,
    held: &mut Option<HeldObstacle>,
    at: Vec2,
    scale: f32,
    cx: &mut Frame,
) {
    if let Some(index) = super::obstacle_tool::obstacle_at(world, at, 3.0 / scale.max(1e-6)) {
        let offset = at - world.obstacles()[index].position();
        *held = Some(HeldObstacle { index, offset });
        return;
    }
    let (kind, size) = cx.obstacle;
    match kind.build(size, at) {
        Ok(o) => {
            let index = world.add_obstacle(o);
            *held = Some(HeldObstacle {
                index,
                offset: Vec2::ZERO,
            });
            cx.events.push(Event::ObstaclesChanged);
            cx.say(format!(
                "placed a {}; {}",
                kind.name(),
                obstacles(world.obstacles().len())
            ));
        }
        Err(e) => cx.complain(e),
    }
}

/// Moves the held obstacle to follow the pointer at world point `at`.
fn drag_obstacle(world: &mut World<Dim2>, held: Option<HeldObstacle>, at: Vec2, cx: &mut Frame) {
    let Some(held) = held else { return };
    if let Some(o) = world.obstacles_mut().get_mut(held.index)
        && let Err(e) = o.move_to(at - held.offset)
    {
        cx.complain(e.to_string());
    }
}

/// Removes the obstacle at world point `at`, if any.
fn delete_obstacle(
    world: &mut World<Dim2>,
    held: &mut Option<HeldObstacle>,
    at: Vec2,
    scale: f32,
    cx: &mut Frame,
) -> bool {
    let Some(index) = super::obstacle_tool::obstacle_at(world, at, 3.0 / scale.max(1e-6)) else {
        return false;
    };
    world.remove_obstacle(index);
    *held = None;
    cx.say(format!(
        "removed an obstacle; {} left",
        obstacles(world.obstacles().len())
    ));
    true
}

impl SpaceOf<Dim2, Flat> {
    /// The obstacle tool's press at world point `at` (`scale` pixels per world unit): takes hold
    /// of the obstacle there, or places a new one.
    pub fn obstacle_press(&mut self, at: Vec2, scale: f32, cx: &mut Frame) {
        obstacle_press(&mut self.world, &mut self.view.held_obstacle, at, scale, cx);
    }

    /// Moves the held obstacle to follow the pointer at world point `at`.
    pub fn obstacle_drag(&mut self, at: Vec2, cx: &mut Frame) {
        drag_obstacle(&mut self.world, self.view.held_obstacle, at, cx);
    }

    /// Lets go of the held obstacle.
    pub fn obstacle_release(&mut self) {
        self.view.held_obstacle = None;
    }

    /// Removes the obstacle at world point `at`; returns whether there was one.
    pub fn delete_obstacle_at(&mut self, at: Vec2, scale: f32, cx: &mut Frame) -> bool {
        delete_obstacle(&mut self.world, &mut self.view.held_obstacle, at, scale, cx)
    }

    /// Removes every obstacle.
    pub fn clear_obstacles(&mut self) {
        while self.world.remove_obstacle(0).is_some() {}
        self.view.held_obstacle = None;
    }
}
