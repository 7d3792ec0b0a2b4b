//! A triangle mesh over a body's particles, for texturing.
//!
//! # Design
//!
//! A blueprint body has a lattice: every lattice square with all four corners set is a *quad*, and a
//! square with three is a triangle, so the mesh follows the blueprint's outline cell for cell. A
//! point-set body gets a Delaunay triangulation of its rest positions (spade), trimmed to its shape:
//! triangles with an edge longer than [`TRIM_EDGE`] spacings are dropped. Texture coordinates come
//! from the rest positions, over the rest shape's bounds grown by half a spacing (so an image body's
//! texture fits the image exactly).
//!
//! A body with broken links tears: no triangle or quad spans a broken link (a quad keeps the half
//! on the unbroken side of its diagonal where it can), so a texture opens along a crack. A piece
//! broken off a body keeps the texture coordinates its particles had in that body.
//!
//! Quads are drawn bilinearly: a quad is cut into `n × n` smaller quads whose corners follow the four
//! particles with bilinear weights — a render mesh finer than the lattice, embedded in it, so a coarse
//! body bends smoothly instead of showing its triangles.

use softbody::{Body, Dim2};
use spade::{DelaunayTriangulation, Point2, Triangulation};

/// Point-set triangles with an edge longer than this many spacings are trimmed away.
pub const TRIM_EDGE: f32 = 2.5;

/// The triangles and quads over a body's particles, and every particle's texture coordinates.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Particle triples, counter-clockwise at rest.
    pub triangles: Vec<[u32; 3]>,
    /// Particle quadruples of lattice squares, counter-clockwise at rest.
    pub quads: Vec<[u32; 4]>,
    /// `(u, v)` of every particle, `v` down.
    pub uv: Vec<[f32; 2]>,
}

impl Mesh {
    /// The mesh of `body`.
    pub fn of(body: &Body<Dim2>) -> Self {
        let rest = body.rest();
        let offsets = rest.offsets();
        let s = body.spacing();
        // The frame of the body as first built, so that a piece keeps its part of the picture.
        let [lo, hi] = body.rest_bounds();
        let (w, h) = ((hi.x - lo.x + s).max(1e-6), (hi.y - lo.y + s).max(1e-6));
        let uv = (0..body.len())
            .map(|i| {
                let q = rest.position(i);
                [(q.x - lo.x + 0.5 * s) / w, 1.0 - (q.y - lo.y + 0.5 * s) / h]
            })
            .collect();
        let broken = |a: u32, b: u32| body.links().is_some_and(|l| l.is_broken(a, b));
        let whole = |t: [u32; 3]| !(broken(t[0], t[1]) || broken(t[1], t[2]) || broken(t[2], t[0]));
        let mut mesh = Mesh {
            uv,
            ..Mesh::default()
        };
        match body.lattice() {
            Some(lattice) => {
                let [cw, ch, _] = lattice.dims();
                let mut at = vec![u32::MAX; lattice.cell_count()];
                for (i, &c) in lattice.cells().iter().enumerate() {
                    at[c as usize] = i as u32;
                }
                for y in 0..ch.saturating_sub(1) {
                    for x in 0..cw.saturating_sub(1) {
                        // Counter-clockwise with y up: (x, y), (x+1, y), (x+1, y+1), (x, y+1).
                        let corners = [
                            at[y * cw + x],
                            at[y * cw + x + 1],
                            at[(y + 1) * cw + x + 1],
                            at[(y + 1) * cw + x],
                        ];
                        let set: Vec<u32> =
                            corners.iter().copied().filter(|&c| c != u32::MAX).collect();
                        match set.len() {
                            4 => {
                                let [a, b, c, d] = corners;
                                let sides = [(a, b), (b, c), (c, d), (d, a), (a, c), (b, d)];
                                if !sides.iter().any(|&(p, q)| broken(p, q)) {
                                    mesh.quads.push(corners);
                                } else {
                                    // Torn: the halves of a diagonal that stay whole.
                                    let halves = if broken(a, c) {
                                        [[a, b, d], [b, c, d]]
                                    } else {
                                        [[a, b, c], [a, c, d]]
                                    };
                                    mesh.triangles
                                        .extend(halves.into_iter().filter(|&t| whole(t)));
                                }
                            }
                            3 if whole([set[0], set[1], set[2]]) => {
                                mesh.triangles.push([set[0], set[1], set[2]]);
                            }
                            _ => {}
                        }
                    }
                }
            }
            None => {
                let mut dt: DelaunayTriangulation<Point2<f64>> = DelaunayTriangulation::new();
                for q in offsets {
                    // Repeated points are inserted once; a point spade cannot take is left out.
                    let _ = dt.insert(Point2::new(f64::from(q.x), f64::from(q.y)));
                }
                // Map triangulation vertices back to particles by position.
                let index: std::collections::HashMap<(u32, u32), u32> = offsets
                    .iter()
                    .enumerate()
                    .rev()
                    .map(|(i, q)| ((q.x.to_bits(), q.y.to_bits()), i as u32))
                    .collect();
                let limit = TRIM_EDGE * s;
                for face in dt.inner_faces() {
                    let v = face.vertices();
                    let ids: Vec<u32> = v
                        .iter()
                        .map(|h| {
                            let p = h.position();
                            index[&((p.x as f32).to_bits(), (p.y as f32).to_bits())]
                        })
                        .collect();
                    let long = (0..3).any(|k| {
                        let (a, b) = (offsets[ids[k] as usize], offsets[ids[(k + 1) % 3] as usize]);
                        a.distance(b) > limit
                    });
                    if !long && whole([ids[0], ids[1], ids[2]]) {
                        mesh.triangles.push([ids[0], ids[1], ids[2]]);
                    }
                }
            }
        }
        mesh
    }

    /// What a body's mesh depends on that changes while it is simulated: its particle count and
    /// its broken links. A mesh made when this was different is stale.
    pub fn topology(body: &Body<Dim2>) -> (usize, u64) {
        (body.len(), body.broken_links())
    }

    /// Number of triangles drawn at `subdivisions` (each quad is `2 n²`).
    pub fn triangle_count(&self, subdivisions: u32) -> usize {
        self.triangles.len() + self.quads.len() * 2 * (subdivisions.max(1) as usize).pow(2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;
    use softbody::fracture::Cut;
    use softbody::{BodyBuilder, Builtin};

    fn spans_a_broken_link(mesh: &Mesh, body: &Body<Dim2>) -> bool {
        let Some(links) = body.links() else {
            return false;
        };
        let tri = mesh
            .triangles
            .iter()
            .any(|t| (0..3).any(|k| links.is_broken(t[k], t[(k + 1) % 3])));
        let quad = mesh
            .quads
            .iter()
            .any(|q| (0..4).any(|a| (a + 1..4).any(|b| links.is_broken(q[a], q[b]))));
        tri || quad
    }

    #[test]
    fn a_crack_opens_the_mesh_and_pieces_keep_their_texture_coordinates() {
        let mut body = BodyBuilder::<Dim2>::builtin(Builtin::Rectangle {
            width: 8,
            height: 6,
        })
        .unwrap()
        .build()
        .unwrap();
        let whole = Mesh::of(&body);
        assert_eq!(whole.quads.len(), 7 * 5);
        // A notch from the top, halfway down: the body holds, the mesh opens along it.
        let notch = Cut::segment(Vec2::new(0.4, 30.0), Vec2::new(0.4, -1.0)).unwrap();
        assert!(body.cut(&notch) > 0);
        assert!(body.split().is_empty());
        let torn = Mesh::of(&body);
        assert!(!spans_a_broken_link(&torn, &body));
        assert!(
            torn.triangle_count(1) < whole.triangle_count(1),
            "the crack has no triangles"
        );
        assert_ne!(Mesh::topology(&body), (48, 0));
        // Cut through: each piece's mesh gives its particles the coordinates they had.
        let through = Cut::segment(Vec2::new(0.4, -30.0), Vec2::new(0.4, 30.0)).unwrap();
        body.cut(&through);
        let other = body.split();
        assert_eq!(other.len(), 1);
        for piece in [&body, &other[0]] {
            let mesh = Mesh::of(piece);
            assert!(!spans_a_broken_link(&mesh, piece));
            for i in 0..piece.len() {
                let was = whole.uv[piece.original_index(i)];
                let now = mesh.uv[i];
                assert!(
                    (was[0] - now[0]).abs() < 1e-5 && (was[1] - now[1]).abs() < 1e-5,
                    "particle {i}: {now:?}, was {was:?}"
                );
            }
        }
    }
}
