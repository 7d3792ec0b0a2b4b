//! Drawing the world around the bodies: walls and obstacles.

use glam::Vec2;
use softbody::{Dim2, World};

use crate::canvas::Canvas;
use crate::style::Style;
use crate::view::View;

/// Draws the space outside the walls and every obstacle, filled, anti-aliased: call it after
/// clearing and before drawing the bodies.
pub fn draw_world(canvas: &mut Canvas, view: &View, world: &World<Dim2>, style: &Style) {
    let (w, h) = (i64::from(canvas.width()), i64::from(canvas.height()));
    if let Some(b) = world.settings().bounds {
        // Pixels outside the box: the distance to it, in pixels.
        let (lo, hi) = (view.to_pixel(b.min), view.to_pixel(b.max));
        let (min, max) = (lo.min(hi), lo.max(hi));
        canvas.fill_sdf((0, 0, w, h), style.outside, |x, y| {
            let inside_x = (min.x - x).max(x - max.x);
            let inside_y = (min.y - y).max(y - max.y);
            -inside_x.max(inside_y)
        });
    }
    let scale = view.scale;
    for o in world.obstacles() {
        let c = view.to_pixel(o.position());
        let r = o.shape().bounding_radius() * scale + 2.0;
        let bbox = (
            (c.x - r).floor() as i64,
            (c.y - r).floor() as i64,
            (c.x + r).ceil() as i64,
            (c.y + r).ceil() as i64,
        );
        canvas.fill_sdf(bbox, style.obstacle, |x, y| {
            o.distance(view.to_world(Vec2::new(x, y))).0 * scale
        });
    }
}
