//! Links: which particles of a body hold on to which.
//!
//! # Design
//!
//! A link joins two neighbouring particles of the rest shape. On a lattice they are the
//! particles of neighbouring cells, corners included: 8-connected in 2D, 26-connected in 3D (every
//! cell of the 3ᴺ box around a cell). Corners count so that a crack must cut a body cleanly — two
//! pieces that still touch at one corner are not yet apart — and so that a diagonal link sees
//! shear. A point set has a link between every two particles closer at rest than
//! [`POINT_REACH`] spacings (√2 and √3 spacings take a lattice's diagonals).
//!
//! Links are only what fracture tests and what holds a body together; they exert no force (the
//! shape matching does). Unbroken links are kept in one sorted array, so the strain test is one
//! branch-free pass; broken ones move to a second sorted array, which the mesh of a torn body
//! looks its cracks up in.

use crate::body::Lattice;
use crate::dim::Dim;

/// Point sets link particles closer than this many spacings at rest (2D, 3D).
pub const POINT_REACH: [f32; 2] = [1.5, 1.8];

/// A body's links: unbroken and broken, each a sorted list of particle pairs `[i, j]`, `i < j`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Links {
    pairs: Vec<[u32; 2]>,
    broken: Vec<[u32; 2]>,
    /// Links broke since the body last looked for its pieces.
    pub(crate) fresh: bool,
    /// Links broken over the body's life.
    total: u64,
}

impl Links {
    /// The links of the particles on `lattice`, in `n` dimensions.
    pub(crate) fn on_lattice(lattice: &Lattice, n: usize) -> Self {
        let dims = lattice.dims();
        let mut at = vec![u32::MAX; lattice.cell_count()];
        for (i, &c) in lattice.cells().iter().enumerate() {
            at[c as usize] = i as u32;
        }
        // The offsets of the 3ᴺ box that come after the centre in cell order: each neighbour
        // pair is met once.
        let reach: [i64; 3] = [1, 1, if n == 3 { 1 } else { 0 }];
        let mut offsets = Vec::new();
        for dz in -reach[2]..=reach[2] {
            for dy in -reach[1]..=reach[1] {
                for dx in -reach[0]..=reach[0] {
                    if (dz, dy, dx) > (0, 0, 0) {
                        offsets.push([dx, dy, dz]);
                    }
                }
            }
        }
        let mut pairs = Vec::with_capacity(lattice.cells().len() * offsets.len());
        for (i, &c) in lattice.cells().iter().enumerate() {
            let p = lattice.coords(c);
            for o in &offsets {
                let q = [p[0] as i64 + o[0], p[1] as i64 + o[1], p[2] as i64 + o[2]];
                if (0..3).any(|a| q[a] < 0 || q[a] >= dims[a] as i64) {
                    continue;
                }
                let cell = q[0] as usize + dims[0] * (q[1] as usize + dims[1] * q[2] as usize);
                let j = at[cell];
                if j != u32::MAX {
                    let i = i as u32;
                    pairs.push([i.min(j), i.max(j)]);
                }
            }
        }
        pairs.sort_unstable();
        pairs.dedup();
        Self {
            pairs,
            ..Self::default()
        }
    }

    /// The links of a point set: every two particles closer than `reach` at rest (see
    /// [`Body::link_reach`](crate::Body::link_reach)).
    pub fn near<D: Dim>(offsets: &[D::Vector], reach: f32) -> Self {
        use std::collections::HashMap;
        let cell = |q: D::Vector| {
            let mut k = [0i64; 3];
            for (a, c) in k.iter_mut().enumerate().take(D::N) {
                *c = (D::component(q, a) / reach).floor() as i64;
            }
            k
        };
        let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
        for (i, &q) in offsets.iter().enumerate() {
            grid.entry(cell(q)).or_default().push(i as u32);
        }
        let r2 = reach * reach;
        let z = if D::N == 3 { 1 } else { 0 };
        let mut pairs = Vec::new();
        for (i, &q) in offsets.iter().enumerate() {
            let k = cell(q);
            for dz in -z..=z {
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        let Some(list) = grid.get(&[k[0] + dx, k[1] + dy, k[2] + dz]) else {
                            continue;
                        };
                        for &j in list {
                            if j as usize > i && D::length_squared(offsets[j as usize] - q) < r2 {
                                pairs.push([i as u32, j]);
                            }
                        }
                    }
                }
            }
        }
        pairs.sort_unstable();
        Self {
            pairs,
            ..Self::default()
        }
    }

    /// The unbroken links, sorted.
    pub fn pairs(&self) -> &[[u32; 2]] {
        &self.pairs
    }

    /// The broken links between particles of this body, sorted (links to particles now in other
    /// pieces are not kept).
    pub fn broken(&self) -> &[[u32; 2]] {
        &self.broken
    }

    /// Whether particles `a` and `b` have a link and it is broken.
    pub fn is_broken(&self, a: u32, b: u32) -> bool {
        self.broken.binary_search(&[a.min(b), a.max(b)]).is_ok()
    }

    /// Whether particles `a` and `b` are linked by an unbroken link.
    pub fn is_linked(&self, a: u32, b: u32) -> bool {
        self.pairs.binary_search(&[a.min(b), a.max(b)]).is_ok()
    }

    /// Links broken over the body's life (a body that fell apart leaves the count with the piece
    /// that kept its place).
    pub fn broken_total(&self) -> u64 {
        self.total
    }

    /// Breaks the unbroken links at `indices` (into [`Links::pairs`], ascending, no repeats);
    /// returns how many broke.
    pub(crate) fn break_at(&mut self, indices: &[u32]) -> usize {
        if indices.is_empty() {
            return 0;
        }
        let mut next = indices.iter().peekable();
        let mut k = 0u32;
        let broken = &mut self.broken;
        self.pairs.retain(|&p| {
            let hit = next.peek() == Some(&&k);
            if hit {
                next.next();
                broken.push(p);
            }
            k += 1;
            !hit
        });
        self.broken.sort_unstable();
        self.total += indices.len() as u64;
        self.fresh = true;
        indices.len()
    }

    /// Breaks every unbroken link for which `crosses` is true; returns how many broke.
    pub(crate) fn break_where(&mut self, mut crosses: impl FnMut([u32; 2]) -> bool) -> usize {
        let hits: Vec<u32> = self
            .pairs
            .iter()
            .enumerate()
            .filter(|&(_, &p)| crosses(p))
            .map(|(k, _)| k as u32)
            .collect();
        self.break_at(&hits)
    }

    /// The connected pieces of `n` particles: each particle's piece, numbered in order of the
    /// pieces' first particles, and the number of pieces.
    pub(crate) fn pieces(&self, n: usize) -> (Vec<u32>, usize) {
        let mut parent: Vec<u32> = (0..n as u32).collect();
        fn root(parent: &mut [u32], mut i: u32) -> u32 {
            while parent[i as usize] != i {
                let up = parent[parent[i as usize] as usize];
                parent[i as usize] = up;
                i = up;
            }
            i
        }
        for &[a, b] in &self.pairs {
            let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
            if ra != rb {
                // The smaller index is the root, so every piece's root is its first particle.
                let (lo, hi) = (ra.min(rb), ra.max(rb));
                parent[hi as usize] = lo;
            }
        }
        let mut label = vec![u32::MAX; n];
        let mut count = 0u32;
        for i in 0..n as u32 {
            let r = root(&mut parent, i);
            if label[r as usize] == u32::MAX {
                label[r as usize] = count;
                count += 1;
            }
            label[i as usize] = label[r as usize];
        }
        (label, count as usize)
    }

    /// The links among the particles that `map` keeps (`map[i]` the new index of particle `i`, or
    /// `u32::MAX`), renumbered; the life count starts at `total`.
    pub(crate) fn subset(&self, map: &[u32], total: u64) -> Self {
        let keep = |list: &[[u32; 2]]| {
            let mut out: Vec<[u32; 2]> = list
                .iter()
                .filter_map(|&[a, b]| {
                    let (a, b) = (map[a as usize], map[b as usize]);
                    (a != u32::MAX && b != u32::MAX).then(|| [a.min(b), a.max(b)])
                })
                .collect();
            out.sort_unstable();
            out
        };
        Self {
            pairs: keep(&self.pairs),
            broken: keep(&self.broken),
            fresh: false,
            total,
        }
    }

    /// Each particle's neighbours by unbroken links, compressed (`starts` has `n + 1` entries).
    pub(crate) fn adjacency(&self, n: usize) -> (Vec<u32>, Vec<u32>) {
        let mut starts = vec![0u32; n + 1];
        for &[a, b] in &self.pairs {
            starts[a as usize + 1] += 1;
            starts[b as usize + 1] += 1;
        }
        for i in 0..n {
            starts[i + 1] += starts[i];
        }
        let mut fill = starts.clone();
        let mut next = vec![0u32; self.pairs.len() * 2];
        for &[a, b] in &self.pairs {
            next[fill[a as usize] as usize] = b;
            fill[a as usize] += 1;
            next[fill[b as usize] as usize] = a;
            fill[b as usize] += 1;
        }
        (starts, next)
    }

    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        (self.pairs.capacity() + self.broken.capacity()) * 8
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Blueprint, BodyBuilder};

    #[test]
    fn a_lattice_links_every_neighbouring_cell_once() {
        let bp = Blueprint::parse("###\n###\n").unwrap();
        let body = BodyBuilder::blueprint(&bp).build().unwrap();
        let links = Links::on_lattice(body.lattice().unwrap(), 2);
        // 2 × 3 cells: 4 horizontal, 3 vertical, 4 diagonal.
        assert_eq!(links.pairs().len(), 11);
        let (labels, count) = links.pieces(6);
        assert_eq!(count, 1);
        assert!(labels.iter().all(|&l| l == 0));
    }

    #[test]
    fn breaking_the_links_across_a_column_leaves_two_pieces() {
        let bp = Blueprint::parse("####\n####\n").unwrap();
        let body = BodyBuilder::blueprint(&bp).build().unwrap();
        let lattice = body.lattice().unwrap();
        let mut links = Links::on_lattice(lattice, 2);
        let column = |i: u32| lattice.coords(lattice.cells()[i as usize])[0];
        let broke =
            links.break_where(|[a, b]| column(a).min(column(b)) == 1 && column(a) != column(b));
        // Between columns 1 and 2: 2 straight, 2 diagonal.
        assert_eq!(broke, 4);
        assert_eq!(links.broken_total(), 4);
        let (labels, count) = links.pieces(8);
        assert_eq!(count, 2);
        for i in 0..8 {
            assert_eq!(
                labels[i as usize],
                u32::from(column(i) >= 2),
                "particle {i}"
            );
        }
        assert!(links.is_broken(1, 2) || links.is_broken(5, 6));
    }
}
