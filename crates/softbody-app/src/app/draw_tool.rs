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
use softbody_render::View;

use super::settings::Settings;
use super::space::Area;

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

/// Corners of a freehand stroke are at least this many screen pixels apart.
const STROKE_STEP: f32 = 3.0;
/// A click this close (screen pixels) to a loop's first corner closes it.
const CLOSE_RADIUS: f32 = 8.0;

impl Drawing {
    /// Nothing drawn.
    pub fn is_empty(&self) -> bool {
        self.loops.is_empty() && self.current.is_empty()
    }

    /// A drag starts at world point `at`: a freehand stroke begins there (or, while clicking
    /// corners, a corner is added).
    pub fn start(&mut self, at: Vec2) {
        if !self.current.is_empty() && !self.stroke {
            self.current.push(at);
            return;
        }
        self.current = vec![at];
        self.stroke = true;
    }

    /// The stroke goes on to `at` (`scale` pixels per world unit): a corner every
    /// three pixels.
    pub fn extend(&mut self, at: Vec2, scale: f32) {
        if !self.stroke {
            return;
        }
        let far = self
            .current
            .last()
            .is_none_or(|&p| p.distance(at) * scale >= STROKE_STEP);
        if far {
            self.current.push(at);
        }
    }

    /// The drag ends: a freehand stroke closes. Returns the message to show, if any.
    pub fn end(&mut self) -> Option<String> {
        if self.stroke {
            self.stroke = false;
            return self.close_loop();
        }
        None
    }

    /// A click at `at`: a corner, or — near the first corner of a loop of three or more — the
    /// loop closes. Returns the message to show, if any.
    pub fn click(&mut self, at: Vec2, scale: f32) -> Option<String> {
        if let Some(&first) = self.current.first()
            && self.current.len() >= 3
            && first.distance(at) * scale <= CLOSE_RADIUS
        {
            return self.close_loop();
        }
        self.stroke = false;
        self.current.push(at);
        None
    }

    /// Closes the current loop (of three corners or more). Returns the message to show, if any.
    pub fn close_loop(&mut self) -> Option<String> {
        let current = std::mem::take(&mut self.current);
        if current.len() < 3 {
            return None;
        }
        self.loops.push(current);
        let n = self.loops.len();
        Some(if n == 1 {
            "a loop: Enter makes the body; draw another inside it for a hole".to_string()
        } else {
            format!("{n} loops: Enter makes the body")
        })
    }

    /// Takes the last corner back (Backspace), or reopens the last loop.
    pub fn undo(&mut self) {
        if self.current.pop().is_none() {
            self.current = self.loops.pop().unwrap_or_default();
        }
    }

    /// The body the drawing outlines, at the settings' spacing, filled or hollow as they say (an
    /// open loop of three corners or more is closed first).
    ///
    /// # Errors
    /// Why the drawing gives no body; the drawing stays.
    pub fn make_body(&mut self, settings: &Settings) -> Result<BodyChoice, String> {
        if self.current.len() >= 3 {
            self.close_loop();
        }
        if self.loops.is_empty() {
            return Err("draw a loop of at least 3 corners first".into());
        }
        let loops = self
            .loops
            .iter()
            .map(|l| l.iter().map(|p| [p.x, p.y]).collect())
            .collect();
        let drawn = Outline::new(loops)
            .and_then(|o| o.to_blueprint(settings.spacing, settings.draw_filled))
            .map_err(|e| format!("no body from this drawing: {e}"))?;
        Ok(BodyChoice::Drawn {
            blueprint: drawn.blueprint,
            centre: Vec2::from(drawn.centre),
        })
    }

    /// Draws the outline over the picture: closed loops white, the open one yellow, with a line
    /// to the pointer and a ring on the first corner where a click closes it.
    pub fn show(&self, ui: &egui::Ui, view: &View, area: &Area, pointer: Option<egui::Pos2>) {
        let painter = ui.painter();
        let screen = |p: Vec2| area.to_pos(view.to_pixel(p));
        let closed = egui::Stroke::new(2.0, egui::Color32::WHITE);
        for lp in &self.loops {
            let mut pts: Vec<egui::Pos2> = lp.iter().map(|&p| screen(p)).collect();
            if let Some(&first) = pts.first() {
                pts.push(first);
            }
            painter.add(egui::Shape::line(pts, closed));
        }
        let open = egui::Stroke::new(2.0, egui::Color32::from_rgb(255, 220, 90));
        let mut pts: Vec<egui::Pos2> = self.current.iter().map(|&p| screen(p)).collect();
        if let (Some(&p), false) = (pointer.as_ref(), self.stroke)
            && !pts.is_empty()
        {
            pts.push(p);
        }
        if pts.len() >= 2 {
            painter.add(egui::Shape::line(pts, open));
        }
        for &p in &self.current {
            painter.circle_filled(screen(p), 2.5, open.color);
        }
        if let Some(&first) = self.current.first()
            && self.current.len() >= 3
            && !self.stroke
        {
            painter.circle_stroke(screen(first), 8.0, open);
        }
    }
}
