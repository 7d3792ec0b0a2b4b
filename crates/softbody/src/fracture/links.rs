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

/// Runs of links `[i + t, i + offset + t]`, `t < len`, all of one rest length: on a lattice the
/// links of one direction along a row. The strain test reads their two ends' positions as two
/// contiguous slices, which the compiler vectorises.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) struct Run {
    pub first: u32,
    pub len: u32,
    pub offset: u32,
    pub inv_rest2: f32,
}

/// Runs are at most this long, so that the strain test spreads them over threads.
const RUN_MAX: u32 = 1024;

/// A body's links: unbroken and broken, each a sorted list of particle pairs `[i, j]`, `i < j`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Links {
    pairs: Vec<[u32; 2]>,
    /// `1 / r²` of each unbroken link (`r` its length in the rest shape as built), beside `pairs`.
    inv_rest2: Vec<f32>,
    /// The shortest rest length² of any link.
    shortest2: f32,
    broken: Vec<[u32; 2]>,
    /// The unbroken links as runs (empty: not built, or too fragmented to be worth it).
    runs: Vec<Run>,
    /// Whether `runs` is up to date with `pairs`.
    runs_built: bool,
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

    /// These links with their rest lengths measured on `offsets` (the rest shape).
    pub(crate) fn measured<D: Dim>(mut self, offsets: &[D::Vector]) -> Self {
        self.inv_rest2 = self
            .pairs
            .iter()
            .map(|&[i, j]| 1.0 / D::length_squared(offsets[j as usize] - offsets[i as usize]))
            .collect();
        self.shortest2 = self
            .inv_rest2
            .iter()
            .map(|&v| 1.0 / v)
            .fold(f32::INFINITY, f32::min);
        self
    }

    /// The unbroken links, sorted.
    pub fn pairs(&self) -> &[[u32; 2]] {
        &self.pairs
    }

    /// The unbroken links as runs of one direction and rest length (see [`Run`]), as last built;
    /// `None` when the links are too scattered for runs to pay (fewer than 8 links a run: a
    /// point set) or changed since.
    pub(crate) fn runs(&self) -> Option<&[Run]> {
        (self.runs_built && !self.runs.is_empty()).then_some(&self.runs[..])
    }

    /// Builds the runs (see [`Links::runs`]) from the rest shape `offsets`, if the links changed
    /// since they were last built.
    pub(crate) fn build_runs<D: Dim>(&mut self, offsets: &[D::Vector]) {
        if !self.runs_built {
            self.runs_built = true;
            self.runs.clear();
            let mut keyed: Vec<(u32, u32, f32)> = self
                .pairs
                .iter()
                .map(|&[i, j]| {
                    let r2 = D::length_squared(offsets[j as usize] - offsets[i as usize]);
                    (j - i, i, r2)
                })
                .collect();
            keyed.sort_unstable_by_key(|k| (k.0, k.1));
            for &(offset, i, r2) in &keyed {
                match self.runs.last_mut() {
                    Some(run)
                        if run.offset == offset
                            && run.first + run.len == i
                            && run.inv_rest2 == 1.0 / r2
                            && run.len < RUN_MAX =>
                    {
                        run.len += 1;
                    }
                    _ => self.runs.push(Run {
                        first: i,
                        len: 1,
                        offset,
                        inv_rest2: 1.0 / r2,
                    }),
                }
            }
            if self.pairs.len() < 8 * self.runs.len() {
                self.runs.clear();
            }
        }
    }

    /// The index in [`Links::pairs`] of the unbroken link `[i, j]`.
    pub(crate) fn index_of(&self, i: u32, j: u32) -> Option<usize> {
        self.pairs.binary_search(&[i.min(j), i.max(j)]).ok()
    }

    /// `1 / r²` of each unbroken link, in the order of [`Links::pairs`].
    pub(crate) fn inv_rest2(&self) -> &[f32] {
        &self.inv_rest2
    }

    /// The shortest rest length² of any link (∞ for none).
    pub(crate) fn shortest2(&self) -> f32 {
        self.shortest2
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
        let mut write = 0;
        for k in 0..self.pairs.len() {
            if next.peek() == Some(&&(k as u32)) {
                next.next();
                self.broken.push(self.pairs[k]);
            } else {
                self.pairs[write] = self.pairs[k];
                if let Some(&v) = self.inv_rest2.get(k) {
                    self.inv_rest2[write] = v;
                }
                write += 1;
            }
        }
        self.pairs.truncate(write);
        self.inv_rest2.truncate(write);
        self.runs_built = false;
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
            ..Self::default()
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
            + self.inv_rest2.capacity() * 4
            + self.runs.capacity() * std::mem::size_of::<Run>()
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
