//! Drawing rigid bodies from their outlines: polylines in world coordinates (2 or 3 numbers a
//! point), which is all the renderer needs to know of them (the Rapier coupling makes them).

use glam::{Vec2, Vec3};

use crate::camera::Camera;
use crate::canvas::Canvas;
use crate::style::Rgba;
use crate::view::View;

/// One polyline of an outline: its points, and whether the last joins the first.
pub type Polyline = (Vec<Vec<f32>>, bool);

/// The segments of a polyline, as pairs of points.
fn segments(line: &Polyline) -> impl Iterator<Item = (&[f32], &[f32])> {
    let (points, closed) = line;
    let n = points.len();
    let count = if *closed && n > 2 {
        n
    } else {
        n.saturating_sub(1)
    };
    (0..count).map(move |k| (points[k].as_slice(), points[(k + 1) % n].as_slice()))
}

/// A 2D point from its numbers (missing ones 0).
fn flat(p: &[f32]) -> Vec2 {
    Vec2::new(
        p.first().copied().unwrap_or(0.0),
        p.get(1).copied().unwrap_or(0.0),
    )
}

/// A 3D point from its numbers (missing ones 0).
fn deep(p: &[f32]) -> Vec3 {
    Vec3::new(
        p.first().copied().unwrap_or(0.0),
        p.get(1).copied().unwrap_or(0.0),
        p.get(2).copied().unwrap_or(0.0),
    )
}

/// Draws a 2D rigid body's outline through `view`, `width` pixels wide.
pub fn draw_outline_2d(
    canvas: &mut Canvas,
    view: &View,
    lines: &[Polyline],
    color: Rgba,
    width: f32,
) {
    for line in lines {
        for (a, b) in segments(line) {
            canvas.line(view.to_pixel(flat(a)), view.to_pixel(flat(b)), width, color);
        }
    }
}

/// Draws a 3D rigid body's outline through `camera` as a wireframe, `width` pixels wide
/// (segments with an end behind the camera are left out).
pub fn draw_outline_3d(
    canvas: &mut Canvas,
    camera: &Camera,
    lines: &[Polyline],
    color: Rgba,
    width: f32,
) {
    let (w, h) = (canvas.width(), canvas.height());
    for line in lines {
        for (a, b) in segments(line) {
            if let (Some(pa), Some(pb)) =
                (camera.project(deep(a), w, h), camera.project(deep(b), w, h))
            {
                canvas.line(pa.pixel, pb.pixel, width, color);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn a_closed_square_is_drawn_on_its_edges_and_not_inside() {
        let mut canvas = Canvas::new(64, 64).unwrap();
        canvas.clear(Rgba::rgb(0, 0, 0));
        let view = View::pixels(64, 64);
        let square = (
            vec![
                vec![10.0, 10.0],
                vec![50.0, 10.0],
                vec![50.0, 50.0],
                vec![10.0, 50.0],
            ],
            true,
        );
        draw_outline_2d(&mut canvas, &view, &[square], Rgba::rgb(255, 255, 255), 2.0);
        // The closing edge (x = 10) is drawn; the middle is not.
        let on = |x: f32, y: f32| {
            let q = view.to_pixel(Vec2::new(x, y));
            canvas.get(q.x as u32, q.y as u32).unwrap().0[0]
        };
        assert!(on(10.0, 30.0) > 100, "the closing edge");
        assert!(on(30.0, 10.0) > 100, "the bottom edge");
        assert_eq!(on(30.0, 30.0), 0, "nothing inside");
    }
}
