//! The outline of a body's rest shape, for the "rest shape at the fitted pose" overlay.

use std::collections::HashMap;

use softbody::{Body, Dim2};

use crate::canvas::Canvas;
use crate::style::Style;
use crate::view::View;

/// The edges (pairs of particle indices) that outline a body's rest shape.
///
/// Rest positions are snapped to the lattice of the body's spacing; a particle with an empty
/// 4-neighbour cell is on the boundary, and boundary particles next to each other (along an axis, or
/// diagonally where the diagonal runs along the edge rather than across a filled corner) are joined.
/// For a blueprint body this is the blueprint's outline; for a scattered point set it is a rough
/// sketch. Compute it once per body: it costs a hash map over the particles.
pub fn rest_outline(body: &Body<Dim2>) -> Vec<(u32, u32)> {
    let s = body.spacing();
    let rest = body.rest();
    // Snapped relative to the first particle, so that a lattice of even width (offsets ±½ spacing)
    // lands on whole cells.
    let origin = rest.offsets()[0];
    let cell = |i: usize| {
        let q = (rest.offsets()[i] - origin) / s;
        (q.x.round() as i64, q.y.round() as i64)
    };
    let mut grid: HashMap<(i64, i64), u32> = HashMap::with_capacity(body.len());
    for i in 0..body.len() {
        grid.entry(cell(i)).or_insert(i as u32);
    }
    let has = |c: (i64, i64)| grid.contains_key(&c);
    let on_boundary = |c: (i64, i64)| {
        !(has((c.0 + 1, c.1)) && has((c.0 - 1, c.1)) && has((c.0, c.1 + 1)) && has((c.0, c.1 - 1)))
    };
    let mut edges = Vec::new();
    for (&c, &i) in &grid {
        if !on_boundary(c) {
            continue;
        }
        for (dx, dy) in [(1, 0), (0, 1), (1, 1), (1, -1)] {
            let n = (c.0 + dx, c.1 + dy);
            let Some(&j) = grid.get(&n) else { continue };
            if !on_boundary(n) {
                continue;
            }
            let diagonal = dx != 0 && dy != 0;
            if diagonal && has((c.0 + dx, c.1)) && has((c.0, c.1 + dy)) {
                continue;
            }
            if !diagonal {
                // An axis edge lies on the outline when a cell beside it, on one side, is empty.
                let (px, py) = (-dy, dx);
                let side_a = has((c.0 + px, c.1 + py)) && has((n.0 + px, n.1 + py));
                let side_b = has((c.0 - px, c.1 - py)) && has((n.0 - px, n.1 - py));
                if side_a && side_b {
                    continue;
                }
            }
            edges.push((i.min(j), i.max(j)));
        }
    }
    edges.sort_unstable();
    edges
}

/// Draws the rest-shape outline `edges` of `body` placed at its fitted rigid pose.
pub fn draw_rest_outline(
    canvas: &mut Canvas,
    view: &View,
    body: &Body<Dim2>,
    edges: &[(u32, u32)],
    style: &Style,
) {
    let pose = body.pose();
    let r = glam::Mat2::from_angle(pose.rotation);
    let c = pose.centre.as_vec2();
    let q = body.rest().offsets();
    let at = |i: u32| view.to_pixel(r * q[i as usize] + c);
    for &(a, b) in edges {
        canvas.line(at(a), at(b), 1.5, style.rest);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use softbody::{BodyBuilder, Builtin};

    #[test]
    fn the_outline_of_a_rectangle_is_its_border() {
        let body = BodyBuilder::builtin(Builtin::Rectangle {
            width: 6,
            height: 4,
        })
        .unwrap()
        .build()
        .unwrap();
        let edges = rest_outline(&body);
        // The border of a 6 × 4 grid has 2·5 + 2·3 unit edges.
        assert_eq!(edges.len(), 16, "{edges:?}");
        let interior = 6 + 2; // row 1, column 2: not on the border
        assert!(edges.iter().all(|&(a, b)| a != interior && b != interior));
    }
}
