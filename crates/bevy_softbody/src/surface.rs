//! The render mesh over a body's particles: which particle each vertex follows, texture
//! coordinates from the rest shape, and triangles.
//!
//! # Design
//!
//! A 2D body reuses the CPU renderer's mesh ([`softbody_render::Mesh`]): every lattice square with
//! four particles is a quad, one with three a triangle, a point set is triangulated, and a torn
//! link splits the squares it crossed. Each particle is one vertex, so the mesh bends smoothly.
//!
//! A 3D voxel body is drawn by its surface: every lattice cube whose eight corners are particles
//! is *full*, and a side of a full cube that no other full cube shares is a face of the surface.
//! Each face has its own four vertices, so its normal is flat and its texture coordinates can be
//! projected along its own axis (a box mapping: `x` and `y` on the front and back, `z` and `y` on
//! the sides, `x` and `z` on top and bottom, each the right way round seen from outside). The surface is closed and wound counter-clockwise
//! seen from outside. A body one particle thin has no full cube and no surface; so has a 3D point
//! set. Draw those with the points view ([`SoftBodyPoints`](crate::SoftBodyPoints)).
//!
//! Positions and normals are recomputed from the particles every frame; the topology only when
//! the body tears.

use bevy::math::Vec3;
use softbody::{Body, Dim2, Dim3};

/// The render mesh of a body: vertices that follow particles, texture coordinates and triangles.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Surface {
    /// The particle each vertex follows.
    pub vertex_particle: Vec<u32>,
    /// Each vertex's texture coordinates `(u, v)`, `v` down, from the rest shape.
    pub uv: Vec<[f32; 2]>,
    /// Triangles as vertex index triples, counter-clockwise seen from the front (2D: from `+z`;
    /// 3D: from outside).
    pub indices: Vec<u32>,
    /// Whether the vertices come in fours, one quad face each, with a flat normal (3D). Otherwise
    /// every normal is `+z` (2D).
    pub quad_faces: bool,
}

impl Surface {
    /// The mesh of a 2D body (see the [module docs](self)).
    pub fn flat(body: &Body<Dim2>) -> Self {
        let mesh = softbody_render::Mesh::of(body);
        let mut indices = Vec::with_capacity(3 * mesh.triangles.len() + 6 * mesh.quads.len());
        for t in &mesh.triangles {
            indices.extend_from_slice(t);
        }
        for &[a, b, c, d] in &mesh.quads {
            indices.extend_from_slice(&[a, b, c, a, c, d]);
        }
        Self {
            vertex_particle: (0..body.len() as u32).collect(),
            uv: mesh.uv,
            indices,
            quad_faces: false,
        }
    }

    /// The surface of a 3D voxel body (see the [module docs](self)); empty for a point set or a
    /// body with no full lattice cube.
    pub fn voxel(body: &Body<Dim3>) -> Self {
        let mut surface = Self {
            quad_faces: true,
            ..Self::default()
        };
        let Some(lattice) = body.lattice() else {
            return surface;
        };
        let [nx, ny, nz] = lattice.dims();
        let mut at = vec![u32::MAX; lattice.cell_count()];
        for (i, &c) in lattice.cells().iter().enumerate() {
            at[c as usize] = i as u32;
        }
        let particle = |x: usize, y: usize, z: usize| at[x + nx * (y + ny * z)];
        let cubes = [nx, ny, nz].map(|n| n.saturating_sub(1));
        let full = |c: [usize; 3]| {
            (0..8).all(|k| {
                particle(c[0] + (k & 1), c[1] + ((k >> 1) & 1), c[2] + (k >> 2)) != u32::MAX
            })
        };
        let is_full: Vec<bool> = (0..cubes.iter().product())
            .map(|i| {
                full([
                    i % cubes[0],
                    (i / cubes[0]) % cubes[1],
                    i / (cubes[0] * cubes[1]),
                ])
            })
            .collect();
        let full_at = |c: [isize; 3]| {
            (0..3).all(|a| c[a] >= 0 && (c[a] as usize) < cubes[a])
                && is_full[c[0] as usize + cubes[0] * (c[1] as usize + cubes[1] * c[2] as usize)]
        };
        let rest = body.rest();
        let s = body.spacing();
        let [lo, hi] = body.rest_bounds();
        let (lo, size) = (
            [lo.x, lo.y, lo.z],
            [hi.x - lo.x + s, hi.y - lo.y + s, hi.z - lo.z + s].map(|v| v.max(1e-6)),
        );
        let uv_of = |i: u32, axis: usize, side: usize| {
            let q = rest.position(i as usize);
            let t = |k: usize| ([q.x, q.y, q.z][k] - lo[k] + 0.5 * s) / size[k];
            // The texture's (u, v) on a face across `axis`, as seen from outside the face: u to
            // the right, v down (a box mapping; nothing is mirrored).
            match (axis, side) {
                (0, 1) => [1.0 - t(2), 1.0 - t(1)],
                (0, _) => [t(2), 1.0 - t(1)],
                (1, 1) => [t(0), t(2)],
                (1, _) => [t(0), 1.0 - t(2)],
                (_, 1) => [t(0), 1.0 - t(1)],
                _ => [1.0 - t(0), 1.0 - t(1)],
            }
        };
        for z in 0..cubes[2] {
            for y in 0..cubes[1] {
                for x in 0..cubes[0] {
                    let c = [x, y, z];
                    if !is_full[x + cubes[0] * (y + cubes[1] * z)] {
                        continue;
                    }
                    for axis in 0..3 {
                        for side in [0usize, 1] {
                            let mut n = c.map(|v| v as isize);
                            n[axis] += if side == 1 { 1 } else { -1 };
                            if full_at(n) {
                                continue;
                            }
                            // Corners in (u, v) = the next two axes; counter-clockwise seen from
                            // outside, since e_u × e_v = e_axis.
                            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                            let order: [(usize, usize); 4] = if side == 1 {
                                [(0, 0), (1, 0), (1, 1), (0, 1)]
                            } else {
                                [(0, 0), (0, 1), (1, 1), (1, 0)]
                            };
                            let base = surface.vertex_particle.len() as u32;
                            for (du, dv) in order {
                                let mut p = c;
                                p[axis] += side;
                                p[u] += du;
                                p[v] += dv;
                                let i = particle(p[0], p[1], p[2]);
                                surface.vertex_particle.push(i);
                                surface.uv.push(uv_of(i, axis, side));
                            }
                            surface.indices.extend_from_slice(&[
                                base,
                                base + 1,
                                base + 2,
                                base,
                                base + 2,
                                base + 3,
                            ]);
                        }
                    }
                }
            }
        }
        surface
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.vertex_particle.len()
    }

    /// Every vertex's position: its particle's, from `particles` (in the frame the mesh is drawn
    /// in), or the origin for a particle past the end.
    pub fn positions(&self, particles: &[Vec3]) -> Vec<[f32; 3]> {
        self.vertex_particle
            .iter()
            .map(|&i| {
                particles
                    .get(i as usize)
                    .copied()
                    .unwrap_or(Vec3::ZERO)
                    .to_array()
            })
            .collect()
    }

    /// Every vertex's normal for `positions` (from [`Surface::positions`]): flat per quad face in
    /// 3D (from its diagonals, so a bent face gets their mean direction), `+z` in 2D.
    pub fn normals(&self, positions: &[[f32; 3]]) -> Vec<[f32; 3]> {
        if !self.quad_faces {
            return vec![[0.0, 0.0, 1.0]; positions.len()];
        }
        let mut normals = Vec::with_capacity(positions.len());
        for face in positions.chunks_exact(4) {
            let [a, b, c, d] = [face[0], face[1], face[2], face[3]].map(Vec3::from_array);
            let n = (c - a).cross(d - b).normalize_or(Vec3::Y).to_array();
            normals.extend_from_slice(&[n; 4]);
        }
        normals
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use softbody::BodyBuilder;
    use softbody::body::VoxelBlueprint;

    fn block(nx: usize, ny: usize, nz: usize) -> Body<Dim3> {
        BodyBuilder::voxels(&VoxelBlueprint::cuboid(nx, ny, nz).unwrap())
            .spacing(2.0)
            .build()
            .unwrap()
    }

    fn points(body: &Body<Dim3>) -> Vec<Vec3> {
        body.positions()
            .iter()
            .map(|p| Vec3::new(p.x, p.y, p.z))
            .collect()
    }

    /// The volume the surface encloses, by the divergence theorem: positive when every triangle
    /// is wound counter-clockwise seen from outside.
    fn enclosed_volume(surface: &Surface, p: &[[f32; 3]]) -> f32 {
        surface
            .indices
            .chunks_exact(3)
            .map(|t| {
                let [a, b, c] = [t[0], t[1], t[2]].map(|i| Vec3::from_array(p[i as usize]));
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    #[test]
    fn a_block_s_surface_is_closed_outward_and_encloses_its_lattice() {
        let body = block(4, 3, 5);
        let surface = Surface::voxel(&body);
        // The box spans 3 × 2 × 4 cubes: 2 (3·2 + 2·4 + 3·4) = 52 faces.
        assert_eq!(surface.indices.len(), 52 * 6);
        assert_eq!(surface.vertex_count(), 52 * 4);
        let p = surface.positions(&points(&body));
        let volume = enclosed_volume(&surface, &p);
        let expected = (3.0 * 2.0) * (2.0 * 2.0) * (4.0 * 2.0);
        assert!(
            (volume - expected).abs() < 1e-3 * expected,
            "{volume} against {expected}"
        );
        // Closed: every edge is used once in each direction.
        let mut edges = std::collections::HashMap::new();
        for t in surface.indices.chunks_exact(3) {
            for k in 0..3 {
                let key = |v: u32| surface.vertex_particle[v as usize];
                let (a, b) = (key(t[k]), key(t[(k + 1) % 3]));
                *edges.entry((a, b)).or_insert(0i32) += 1;
                *edges.entry((b, a)).or_insert(0i32) -= 1;
            }
        }
        assert!(edges.values().all(|&n| n == 0), "an edge without its twin");
        // Normals point away from the centre.
        let centre = points(&body).iter().copied().sum::<Vec3>() / body.len() as f32;
        let normals = surface.normals(&p);
        for (q, n) in p.iter().zip(&normals) {
            assert!((Vec3::from_array(*q) - centre).dot(Vec3::from_array(*n)) > 0.0);
        }
        assert!(
            surface
                .uv
                .iter()
                .flatten()
                .all(|&t| (0.0..=1.0).contains(&t))
        );
        // Seen from outside, no face's texture is mirrored: with v down, a triangle that is
        // counter-clockwise seen from outside is clockwise in (u, v).
        for uv in surface.uv.chunks_exact(4) {
            let (d1, d2) = (
                [uv[1][0] - uv[0][0], uv[1][1] - uv[0][1]],
                [uv[2][0] - uv[0][0], uv[2][1] - uv[0][1]],
            );
            assert!(
                d1[0] * d2[1] - d1[1] * d2[0] < 0.0,
                "a mirrored face: {uv:?}"
            );
        }
    }

    #[test]
    fn a_thin_body_has_no_surface_and_a_hollow_one_has_an_inside() {
        assert!(Surface::voxel(&block(4, 1, 4)).indices.is_empty());
        // A 5³ block without its centre particle: the 8 cubes around it are not full.
        let mut cells = vec![true; 125];
        cells[2 + 5 * (2 + 5 * 2)] = false;
        let hollow = VoxelBlueprint::from_cells(5, 5, 5, cells).unwrap();
        let body = BodyBuilder::voxels(&hollow).spacing(2.0).build().unwrap();
        let surface = Surface::voxel(&body);
        let solid = Surface::voxel(&block(5, 5, 5));
        // The 8 cubes around the hole are gone, and the 24 faces of their neighbours facing it show.
        assert_eq!(solid.indices.len() / 6, 6 * 16);
        assert_eq!(surface.indices.len() / 6, 6 * 16 + 24);
        let p = surface.positions(&points(&body));
        let volume = enclosed_volume(&surface, &p);
        assert!((volume - (512.0 - 64.0)).abs() < 1e-2, "{volume}");
    }

    #[test]
    fn a_2d_body_s_mesh_covers_its_lattice_counter_clockwise() {
        let body = BodyBuilder::builtin(softbody::Builtin::Rectangle {
            width: 4,
            height: 3,
        })
        .unwrap()
        .spacing(2.0)
        .build()
        .unwrap();
        let surface = Surface::flat(&body);
        assert_eq!(surface.indices.len(), 3 * 2 * 6);
        let p: Vec<Vec3> = body
            .positions()
            .iter()
            .map(|q| Vec3::new(q.x, q.y, 0.0))
            .collect();
        let area: f32 = surface
            .indices
            .chunks_exact(3)
            .map(|t| {
                let [a, b, c] = [t[0], t[1], t[2]].map(|i| p[i as usize]);
                0.5 * (b - a).cross(c - a).z
            })
            .sum();
        // 3 × 2 squares of side 2.
        assert!((area - 6.0 * 4.0).abs() < 1e-3, "{area}");
    }
}
