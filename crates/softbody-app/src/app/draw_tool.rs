//! The drawing tool (`d`): draw a body's outline, freehand or corner by corner, and get a body.
//!
//! Drag to draw a freehand loop (it closes when the button is let go); or click corners one by one
//! and close the loop by clicking its first corner or pressing Enter. A loop drawn inside another
//! cuts a hole. Enter makes the body — filled, or hollow with particles along the outline only, as
//! the panel says — at the current spacing; Backspace takes the last corner back, Escape throws the
//! drawing away.

use glam::Vec2;
use softbody::body::Outline;

use super::body_choice::BodyChoice;
use super::state::{SoftbodyApp, Tool};

/// An outline being drawn: closed loops, and the open one under the pointer.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Drawing {
    /// Closed loops, world units.
    pub loops: Vec<Vec<Vec2>>,
    /// The loop being drawn.
    pub current: Vec<Vec2>,
    /// The current loop is a freehand stroke (it closes on release).
    pub stroke: bool,
}

impl Drawing {
    /// Nothing drawn.
    pub fn is_empty(&self) -> bool {
        self.loops.is_empty() && self.current.is_empty()
    }
}

/// Corners of a freehand stroke are at least this many screen pixels apart.
const STROKE_STEP: f32 = 3.0;
/// A click this close (screen pixels) to a loop's first corner closes it.
const CLOSE_RADIUS: f32 = 8.0;

impl SoftbodyApp {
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

    /// The outline drawn so far.
    pub fn drawing(&self) -> &Drawing {
        &self.drawing
    }

    /// A freehand stroke starts at `at`.
    pub fn draw_start(&mut self, at: Vec2) {
        if !self.drawing.current.is_empty() && !self.drawing.stroke {
            // A drag while clicking corners adds a corner where it starts.
            self.drawing.current.push(at);
            return;
        }
        self.drawing.current = vec![at];
        self.drawing.stroke = true;
    }

    /// The pointer moved to `at` during a stroke (`scale` pixels per world unit).
    pub fn draw_move(&mut self, at: Vec2, scale: f32) {
        if !self.drawing.stroke {
            return;
        }
        let far = self
            .drawing
            .current
            .last()
            .is_none_or(|&p| p.distance(at) * scale >= STROKE_STEP);
        if far {
            self.drawing.current.push(at);
        }
    }

    /// The stroke ended: it closes into a loop (or is dropped when it has fewer than 3 corners).
    pub fn draw_end(&mut self) {
        if self.drawing.stroke {
            self.drawing.stroke = false;
            self.close_loop();
        }
    }

    /// A click at `at`: a corner, or — on the first corner — the loop's end.
    pub fn draw_click(&mut self, at: Vec2, scale: f32) {
        let first = self.drawing.current.first().copied();
        if let Some(first) = first
            && self.drawing.current.len() >= 3
            && first.distance(at) * scale <= CLOSE_RADIUS
        {
            self.close_loop();
            return;
        }
        self.drawing.stroke = false;
        self.drawing.current.push(at);
    }

    /// Closes the loop being drawn, if it has 3 corners or more.
    pub fn close_loop(&mut self) {
        let current = std::mem::take(&mut self.drawing.current);
        if current.len() >= 3 {
            self.drawing.loops.push(current);
            let n = self.drawing.loops.len();
            self.say(if n == 1 {
                "a loop: Enter makes the body; draw another inside it for a hole".to_string()
            } else {
                format!("{n} loops: Enter makes the body")
            });
        }
    }

    /// Takes the last corner back (Backspace).
    pub fn draw_undo(&mut self) {
        if self.drawing.current.pop().is_none() {
            self.drawing.current = self.drawing.loops.pop().unwrap_or_default();
        }
    }

    /// Throws the drawing away (Escape).
    pub fn draw_cancel(&mut self) {
        self.drawing = Drawing::default();
    }

    /// Enter: closes the open loop and makes the body from every loop: filled or hollow, at the
    /// current spacing, where it was drawn. A drawing that gives no body says why and stays.
    pub fn make_drawn_body(&mut self) {
        if self.drawing.current.len() >= 3 {
            self.close_loop();
        }
        if self.drawing.loops.is_empty() {
            self.complain("draw a loop of at least 3 corners first");
            return;
        }
        let loops = self
            .drawing
            .loops
            .iter()
            .map(|l| l.iter().map(|p| [p.x, p.y]).collect())
            .collect();
        let made = Outline::new(loops)
            .and_then(|o| o.to_blueprint(self.settings.spacing, self.settings.draw_filled));
        match made {
            Ok(drawn) => {
                let choice = BodyChoice::Drawn {
                    blueprint: drawn.blueprint,
                    centre: Vec2::from(drawn.centre),
                };
                // The view stays put: the body appears where it was drawn.
                let focus = self.focus;
                self.choose(choice);
                if matches!(self.choice, BodyChoice::Drawn { .. }) {
                    self.focus = focus;
                    self.drawing = Drawing::default();
                    self.tool = Tool::Grab;
                    // A drawn body is kept for the next start at once.
                    self.save_state_quietly();
                }
            }
            Err(e) => self.complain(format!("no body from this drawing: {e}")),
        }
    }
}
