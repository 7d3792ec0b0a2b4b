//! The app's commands for the tools, the looks and the 3D view, as the keys, the panel and the
//! tests call them. Each hands the work to the part that owns the state.

use glam::{Vec2, Vec3};
use softbody_render::{Look, Texture};

use super::draw_tool::Drawing;
use super::settings::TextureChoice;
use super::space::Tool;
use super::state::SoftbodyApp;

/// Bodies of more particles than this are built only when asked twice.
pub const LARGE_BODY: usize = 500_000;

impl SoftbodyApp {
    /// The rectangle at `width × height`: built at once up to [`LARGE_BODY`] particles; a larger
    /// one waits for [`SoftbodyApp::build_requested`] (the panel warns and asks). Returns whether
    /// it was built (or, past [`super::BACKGROUND_BUILD`] particles, is being built off the UI
    /// thread).
    pub fn request_rectangle(&mut self, width: usize, height: usize) -> bool {
        self.rect_size = (width, height);
        if width.saturating_mul(height) > LARGE_BODY {
            self.large_request = Some((width, height));
            self.say(format!(
                "{width} × {height}: a large body, slow to build and to step; build it anyway?"
            ));
            return false;
        }
        self.large_request = None;
        self.choose(super::body_choice::BodyChoice::Builtin(
            softbody::Builtin::Rectangle { width, height },
        ));
        true
    }

    /// The large rectangle waiting to be built, if any.
    pub fn large_request(&self) -> Option<(usize, usize)> {
        self.large_request
    }

    /// Builds the large rectangle asked for.
    pub fn build_requested(&mut self) {
        if let Some((width, height)) = self.large_request.take() {
            self.choose(super::body_choice::BodyChoice::Builtin(
                softbody::Builtin::Rectangle { width, height },
            ));
        }
    }

    /// Forgets the large rectangle asked for; the size fields show the body on screen again.
    pub fn cancel_request(&mut self) {
        self.large_request = None;
        if let super::body_choice::BodyChoice::Builtin(softbody::Builtin::Rectangle {
            width,
            height,
        }) = self.choice
        {
            self.rect_size = (width, height);
        }
    }

    /// The next look: points → mesh → texture → points (`v`).
    pub fn cycle_look(&mut self) {
        let all = Look::ALL;
        let i = all
            .iter()
            .position(|&l| l == self.settings.look)
            .unwrap_or(0);
        self.set_look(all[(i + 1) % all.len()]);
    }

    /// Draws bodies as `look`.
    pub fn set_look(&mut self, look: Look) {
        self.settings.look = look;
        self.say(format!("look (v): {}", look.name()));
    }

    /// Forgets the meshes and textures made from the bodies (a new texture choice).
    pub fn forget_looks(&mut self) {
        self.space.get_mut().forget_looks();
    }

    /// Wears the image at `path` as every body's texture.
    ///
    /// # Errors
    /// A message naming the file when it cannot be read as an image; the texture stays.
    pub fn use_texture_image(&mut self, path: &std::path::Path) -> Result<(), String> {
        match super::body_choice::read_image(path, &self.files) {
            Ok(image) => {
                let texture = Texture::from_image(image);
                if let Some(flat) = self.flat_mut() {
                    let n = flat.world.bodies().len();
                    flat.view.looks.textures = Some(vec![texture; n]);
                    flat.view.looks.texture_image = Some(path.to_path_buf());
                }
                self.settings.texture = TextureChoice::Image;
                self.settings.look = Look::Texture;
                self.say(format!("texture: {}", path.display()));
                Ok(())
            }
            Err(e) => {
                let e = format!("{}: {e}", path.display());
                self.complain(e.clone());
                Err(e)
            }
        }
    }

    /// Turns the obstacle tool on or off (`t`).
    pub fn toggle_obstacle_tool(&mut self) {
        self.tool = if self.tool == Tool::Obstacle {
            Tool::Grab
        } else {
            Tool::Obstacle
        };
        if let Some(flat) = self.flat_mut() {
            flat.obstacle_release();
        }
        self.say(if self.tool == Tool::Obstacle {
            "obstacle tool (t): click to place, drag to move, right-click or Delete to remove"
        } else {
            "obstacle tool off (t): drag particles again"
        });
    }

    /// The obstacle tool's press at 2D world point `at` (`scale` pixels per world unit): takes
    /// hold of the obstacle there, or places a new one.
    pub fn tool_press(&mut self, at: Vec2, scale: f32) {
        self.with_flat(|s, cx| s.obstacle_press(at, scale, cx));
    }

    /// The obstacle tool's drag to 2D world point `at`: moves the held obstacle.
    pub fn tool_drag(&mut self, at: Vec2) {
        self.with_flat(|s, cx| s.obstacle_drag(at, cx));
    }

    /// The obstacle tool's release: lets go of the held obstacle.
    pub fn tool_release(&mut self) {
        if let Some(flat) = self.flat_mut() {
            flat.obstacle_release();
        }
    }

    /// Removes the obstacle at 2D world point `at`; returns whether there was one.
    pub fn delete_obstacle_at(&mut self, at: Vec2, scale: f32) -> bool {
        self.with_flat(|s, cx| s.delete_obstacle_at(at, scale, cx))
            .unwrap_or(false)
    }

    /// Removes every obstacle.
    pub fn clear_obstacles(&mut self) {
        if let Some(flat) = self.flat_mut() {
            flat.clear_obstacles();
        }
    }

    /// Turns the knife on or off (`k`).
    pub fn toggle_knife(&mut self) {
        self.tool = if self.tool == Tool::Knife {
            Tool::Grab
        } else {
            Tool::Knife
        };
        if let Some(flat) = self.flat_mut() {
            flat.obstacle_release();
        }
        self.say(if self.tool != Tool::Knife {
            "knife off (k): drag particles again"
        } else if self.space3().is_some() {
            "knife (k): drag a line across a body; the line and the view direction make the blade"
        } else {
            "knife (k): drag a line across a body to cut it"
        });
    }

    /// Cuts along the knife's line from pixel `from` to pixel `to` of the drawing area (what a
    /// drag with the knife does).
    pub fn cut_pixels(&mut self, from: Vec2, to: Vec2) {
        self.with_space(|s, cx| s.cut(from, to, cx));
    }

    /// Turns the drawing tool on or off (`d`).
    pub fn toggle_draw_tool(&mut self) {
        self.tool = if self.tool == Tool::Draw {
            Tool::Grab
        } else {
            Tool::Draw
        };
        if self.tool == Tool::Draw {
            self.say("drawing (d): drag to draw a loop, or click corners; Enter makes the body, Escape cancels");
        } else {
            self.say("drawing tool off (d)");
        }
    }

    /// The outline being drawn (2D).
    pub fn drawing(&self) -> Option<&Drawing> {
        self.flat().map(|s| &s.view.drawing)
    }

    fn on_drawing(&mut self, f: impl FnOnce(&mut Drawing) -> Option<String>) {
        let said = self.flat_mut().and_then(|s| f(&mut s.view.drawing));
        if let Some(text) = said {
            self.say(text);
        }
    }

    /// A freehand stroke starts at 2D world point `at`.
    pub fn draw_start(&mut self, at: Vec2) {
        self.on_drawing(|d| {
            d.start(at);
            None
        });
    }

    /// The stroke goes on to `at` (`scale` pixels per world unit).
    pub fn draw_move(&mut self, at: Vec2, scale: f32) {
        self.on_drawing(|d| {
            d.extend(at, scale);
            None
        });
    }

    /// The stroke ends and closes.
    pub fn draw_end(&mut self) {
        self.on_drawing(Drawing::end);
    }

    /// A click at `at`: a corner, or the loop closes on its first corner.
    pub fn draw_click(&mut self, at: Vec2, scale: f32) {
        self.on_drawing(|d| d.click(at, scale));
    }

    /// Takes the last corner back (Backspace).
    pub fn draw_undo(&mut self) {
        self.on_drawing(|d| {
            d.undo();
            None
        });
    }

    /// Throws the drawing away (Escape).
    pub fn draw_cancel(&mut self) {
        self.on_drawing(|d| {
            *d = Drawing::default();
            None
        });
    }

    /// Enter: the drawn outline becomes the body on screen, at the current spacing, where it was
    /// drawn. A drawing that gives no body says why and stays.
    pub fn make_drawn_body(&mut self) {
        let settings = &self.settings;
        let made = match &mut self.space {
            super::shown::Shown::Flat(s) => s.view.drawing.make_body(settings),
            super::shown::Shown::Solid(_) => return,
        };
        match made {
            Ok(choice) => self.show_drawn(choice),
            Err(e) => self.complain(e),
        }
    }

    /// Pointer pressed at pixel `pixel` of the 3D view: grabs the particle drawn under it.
    /// Returns whether something was grabbed.
    pub fn press3(&mut self, pixel: Vec2) -> bool {
        let style = softbody_render::Style::default();
        self.with_solid(|s, cx| s.press_pixel(pixel, &style, cx))
            .unwrap_or(false)
    }

    /// Pointer moved to pixel `pixel` while pressed: drags the grabbed particle in the plane
    /// facing the camera; with `push` (shift), by `push` pixels of vertical motion along the view
    /// axis instead (negative, the pointer moving up: away from the camera).
    pub fn drag3_to(&mut self, pixel: Vec2, push: Option<f32>) {
        self.with_solid(|s, cx| s.drag_pixel(pixel, push, cx));
    }

    /// The grabbed particle in the 3D view, as (body, particle).
    pub fn grabbed3(&self) -> Option<(usize, usize)> {
        self.space3().and_then(|s| s.grabbed())
    }

    /// `f`: the 3D view back to its home camera.
    pub fn reset_view(&mut self) {
        self.with_space(|s, cx| s.key(egui::Key::F, cx));
    }

    /// Where world point `p` of the 3D view was on screen in the last frame, in egui points.
    pub fn screen_of3(&self, p: Vec3, pixels_per_point: f32) -> Option<egui::Pos2> {
        let (space, area) = (self.space3()?, self.area()?);
        let (w, h) = space.view.size;
        let q = space.view.camera.project(p, w, h)?.pixel / pixels_per_point;
        Some(area.min + egui::vec2(q.x, q.y))
    }
}
