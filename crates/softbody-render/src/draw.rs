//! Drawing a body.

use softbody::{Body, Dim2};

use crate::canvas::Canvas;
use crate::projection::{Overlays, draw_pose_marks, draw_top_marks};
use crate::style::Style;
use crate::view::View;

/// Draws `body` as seen through `view`: overlays below, particles, then the centre and highlight
/// on top.
pub fn draw_body(
    canvas: &mut Canvas,
    view: &View,
    body: &Body<Dim2>,
    style: &Style,
    overlays: &Overlays,
) {
    let size = view.point_diameter(style);
    draw_pose_marks(canvas, view, body, style, overlays);
    if body.len() > style.fast_points_above {
        let side = size.round().max(1.0) as u32;
        for &p in body.positions() {
            canvas.square(view.to_pixel(p), side, style.particle);
        }
    } else {
        for &p in body.positions() {
            canvas.disc(view.to_pixel(p), size, style.particle);
        }
    }
    draw_top_marks(canvas, view, body, style, overlays);
}
