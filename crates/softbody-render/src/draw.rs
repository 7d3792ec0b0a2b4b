//! Drawing a body.

use softbody::{Body, Dim2};

use crate::canvas::Canvas;
use crate::style::Style;
use crate::view::View;

/// Optional layers over the particles.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct Overlays {
    /// The goal position of every particle (where it is pulled).
    pub goals: bool,
    /// The rest shape placed at the fitted pose: where a rigid body comes to rest.
    pub rest: bool,
    /// The centre of mass.
    pub centre: bool,
    /// A particle to highlight (under the cursor, or grabbed).
    pub highlight: Option<usize>,
}

/// Draws `body` as seen through `view`: overlays below, particles, then the centre and highlight
/// on top.
pub fn draw_body(
    canvas: &mut Canvas,
    view: &View,
    body: &Body<Dim2>,
    style: &Style,
    overlays: &Overlays,
) {
    let size = (style.point_size * view.scale.sqrt().clamp(0.25, 4.0)).max(1.0);
    let pose = body.pose();
    if overlays.rest {
        let rest = body.rest();
        let r = glam::Mat2::from_angle(pose.rotation);
        let c = pose.centre.as_vec2();
        for &q in rest.offsets() {
            canvas.disc(
                view.to_pixel(r * q + c),
                size * 0.55,
                style.rest.with_alpha(170),
            );
        }
    }
    if overlays.goals {
        for &g in body.goals() {
            canvas.disc(view.to_pixel(g), size * 0.45, style.goal);
        }
    }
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
    if overlays.centre {
        let c = view.to_pixel(body.centre_of_mass().as_vec2());
        canvas.cross(c, 7.0, 2.0, style.centre);
    }
    if let Some(i) = overlays.highlight
        && let Some(&p) = body.positions().get(i)
    {
        let c = view.to_pixel(p);
        canvas.disc(c, size * 1.8, style.highlight.with_alpha(90));
        canvas.disc(c, size * 1.15, style.highlight);
    }
}
