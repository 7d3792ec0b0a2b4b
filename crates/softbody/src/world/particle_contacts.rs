//! Particle–particle collisions: a spatial hash grid rebuilt every substep, and position-based
//! projection of the contacts it finds.
//!
//! # Design
//!
//! Only particles that could touch another body are looked at: each body's box (its particles'
//! bounds, grown by the contact reach) is intersected with every other body's, and a particle takes
//! part when it lies in one of its body's overlaps — or always, for a body with self-collision. For
//! two bodies resting on each other that is a thin band along the contact, not the bodies.
//!
//! The chosen particles are copied into flat arrays, hashed into a uniform grid of cells as wide as
//! the largest contact distance, and sorted by cell (a counting sort, stable in particle order).
//! Each particle then looks at its own cell (for partners of a higher index) and at half of the
//! cells around it (5 of 9 in 2D, 14 of 27 in 3D), so that every pair is found once; the list of
//! pairs is built in chunks, possibly in parallel, and joined in chunk order, so it is the same list
//! on any number of threads. Contacts are then projected Gauss–Seidel style, pair by pair in list
//! order: the two particles are pushed apart along their axis in inverse proportion to their masses.
//! Each pair's two pushes are equal and opposite, so momentum is conserved. Every push between two
//! bodies is recorded in that pair of bodies' [`PatchSum`], from which the contact response
//! (`world::contact_response`) applies friction and restitution to the two bodies as wholes; the
//! first pass also records how fast the pair came together. Pairs within one body (self-collision)
//! have no whole to act on: their sliding is cut where they touch, by Coulomb friction of the push.
//!
//! Within one body, pairs that are close in the rest shape are never contacts (they are the body's
//! own lattice, held by shape matching); self-collision is for parts of a body folding onto others.

use std::collections::HashMap;

use crate::body::Body;
use crate::dim::Dim;
use crate::dynamics::Mode;
use crate::parallel::{PARALLEL_MIN, each_slot, fill_chunks};

use super::contact_patch::{PatchSum, part, parts};

/// Extra reach of the pair search beyond touching, as a fraction of the largest radius: pairs that
/// come into contact during the projection passes are still found.
const SEARCH_MARGIN: f32 = 0.25;

/// How strongly the stacking weights favour the higher particle of a pair between two bodies: a
/// particle a whole contact distance above its partner takes `e^κ` times its share.
const STACKING: f32 = 2.0;

/// Within a body, pairs closer than this many contact distances at rest never collide.
const SELF_EXCLUSION: f32 = 1.5;

/// The working arrays of the particle collision stage, kept between steps.
#[derive(Clone, Debug, Default)]
pub(crate) struct ParticleContacts<D: Dim> {
    pos: Vec<D::Vector>,
    prev: Vec<D::Vector>,
    rest: Vec<D::Vector>,
    weight: Vec<f32>,
    radius: Vec<f32>,
    body: Vec<u32>,
    /// `(member, particle)` of each gathered particle.
    origin: Vec<(u32, u32)>,
    cells: Vec<[i32; 3]>,
    keys: Vec<u32>,
    starts: Vec<u32>,
    /// The counting sort's write cursors, one per hash cell.
    fill: Vec<u32>,
    sorted: Vec<u32>,
    /// Each gathered body's box, grown by the contact reach.
    boxes: Vec<Aabb>,
    /// The grid of the boxes, for many bodies.
    box_grid: BoxGrid,
    /// Per member: the overlaps of its box with the others', and the particles it gives.
    choices: Vec<Choice>,
    chunk_pairs: Vec<Vec<(u32, u32)>>,
    pairs: Vec<(u32, u32)>,
    /// Indices of the bodies that take part (those in the continuous mode), in body order.
    members: Vec<u32>,
    /// The patches between pairs of bodies touched this substep, in the order first touched:
    /// `(lower body, higher body, sums)`, the normal pointing into the lower body; each pair of
    /// bodies has up to [`parts`] of them.
    patches: Vec<(u32, u32, PatchSum<D>)>,
    /// Where each pair of member indices, and part, has its patch.
    patch_of: HashMap<(u32, u32, u32), u32>,
    /// Each member's centre (its last pose's), the parts of its patches are taken about.
    centres: Vec<D::Vector>,
}

/// What a projection pass needs besides the pairs.
#[derive(Copy, Clone, Debug)]
pub(crate) struct PairPass {
    /// The substep, seconds.
    pub h: f32,
    /// Coulomb friction of pairs within one body.
    pub friction: f32,
    /// With `Some(threshold)`, pairs coming together faster than it (world units/s) record their
    /// approach speed for restitution: the first pass of a substep.
    pub approach: Option<f32>,
    /// The unit vector against gravity (zero without gravity), for the stacking weights.
    pub up: [f32; 3],
}

type Aabb = ([f32; 3], [f32; 3]);

/// From this many bodies on, the boxes that may overlap are found through a [`BoxGrid`].
const BOX_GRID_MIN: usize = 64;

/// A uniform grid of the bodies' boxes, cells the size of a typical box: each box is in the cells
/// it covers, except boxes over [`BoxGrid::LARGE`] cells, which every box is tested against.
#[derive(Clone, Debug, Default)]
struct BoxGrid {
    /// The dimensions, the grid's lowest corner and its cell size.
    n: usize,
    origin: [f32; 3],
    cell: f32,
    dims: [usize; 3],
    /// Cell → boxes (compressed: `starts` has one entry more than there are cells).
    starts: Vec<u32>,
    boxes: Vec<u32>,
    large: Vec<u32>,
    /// Each box's cell range, or `None` for a large one.
    ranges: Vec<Option<([usize; 3], [usize; 3])>>,
    /// Working space: the fill cursor per cell, the boxes' sizes.
    fill: Vec<u32>,
    sizes: Vec<f32>,
}

impl BoxGrid {
    /// A box covering more cells than this is large.
    const LARGE: usize = 64;

    /// Fills the grid with `boxes` in `n` dimensions (the axes past `n` are one cell), keeping
    /// its allocations.
    fn fill(&mut self, boxes: &[Aabb], n: usize) {
        let mut lo = [0.0f32; 3];
        let mut hi = [0.0f32; 3];
        for k in 0..n {
            lo[k] = f32::INFINITY;
            hi[k] = f32::NEG_INFINITY;
        }
        let mut sizes = std::mem::take(&mut self.sizes);
        sizes.clear();
        for b in boxes {
            let mut size = 0.0f32;
            for k in 0..n {
                lo[k] = lo[k].min(b.0[k]);
                hi[k] = hi[k].max(b.1[k]);
                size = size.max(b.1[k] - b.0[k]);
            }
            sizes.push(size);
        }
        sizes.sort_unstable_by(f32::total_cmp);
        let median = sizes[sizes.len() / 2];
        self.sizes = sizes;
        // Enough cells for the boxes, not for the empty room between them: at most 4 per box.
        let extent = (0..3).map(|k| hi[k] - lo[k]).fold(0.0f32, f32::max);
        let mut cell = median
            .max(extent / (4.0 * boxes.len() as f32).sqrt())
            .max(1e-3);
        let dims = loop {
            let d = [0, 1, 2].map(|k| (((hi[k] - lo[k]) / cell) as usize).saturating_add(1));
            if d.iter()
                .try_fold(1usize, |a, &n| a.checked_mul(n))
                .is_some_and(|n| n <= 4 * boxes.len() + 64)
            {
                break d;
            }
            cell *= 2.0;
        };
        let cell_of = |x: f32, k: usize| {
            if k < n {
                (((x - lo[k]) / cell) as usize).min(dims[k] - 1)
            } else {
                0
            }
        };
        let mut ranges = std::mem::take(&mut self.ranges);
        let mut large = std::mem::take(&mut self.large);
        let mut counts = std::mem::take(&mut self.starts);
        let mut fill = std::mem::take(&mut self.fill);
        let mut members = std::mem::take(&mut self.boxes);
        ranges.clear();
        large.clear();
        counts.clear();
        counts.resize(dims[0] * dims[1] * dims[2] + 1, 0);
        for (i, b) in boxes.iter().enumerate() {
            let from = [0, 1, 2].map(|k| cell_of(b.0[k], k));
            let to = [0, 1, 2].map(|k| cell_of(b.1[k], k));
            let covered: usize = (0..3).map(|k| to[k] - from[k] + 1).product();
            if covered > Self::LARGE {
                large.push(i as u32);
                ranges.push(None);
                continue;
            }
            ranges.push(Some((from, to)));
            for z in from[2]..=to[2] {
                for y in from[1]..=to[1] {
                    for x in from[0]..=to[0] {
                        counts[x + dims[0] * (y + dims[1] * z) + 1] += 1;
                    }
                }
            }
        }
        for c in 1..counts.len() {
            counts[c] += counts[c - 1];
        }
        fill.clear();
        fill.extend_from_slice(&counts);
        members.clear();
        members.resize(counts[counts.len() - 1] as usize, 0);
        for (i, r) in ranges.iter().enumerate() {
            let Some((from, to)) = r else { continue };
            for z in from[2]..=to[2] {
                for y in from[1]..=to[1] {
                    for x in from[0]..=to[0] {
                        let c = x + dims[0] * (y + dims[1] * z);
                        members[fill[c] as usize] = i as u32;
                        fill[c] += 1;
                    }
                }
            }
        }
        *self = Self {
            n,
            origin: lo,
            cell,
            dims,
            starts: counts,
            boxes: members,
            large,
            ranges,
            fill,
            sizes: std::mem::take(&mut self.sizes),
        };
    }

    /// Whether the point `p` lies in one of `boxes` (the boxes the grid was filled with).
    fn covers(&self, p: [f32; 3], boxes: &[Aabb]) -> bool {
        let inside = |b: u32| {
            let (lo, hi) = &boxes[b as usize];
            (0..self.n).all(|k| p[k] >= lo[k] && p[k] <= hi[k])
        };
        let mut c = 0;
        for k in (0..self.n).rev() {
            let i = (((p[k] - self.origin[k]) / self.cell) as usize).min(self.dims[k] - 1);
            c = c * self.dims[k] + i;
        }
        self.boxes[self.starts[c] as usize..self.starts[c + 1] as usize]
            .iter()
            .chain(&self.large)
            .any(|&b| inside(b))
    }

    /// The boxes that may overlap box `i`, ascending, into `out`: those sharing a cell with it,
    /// and the large ones (every box, for a large box).
    fn near(&self, i: usize, boxes: &[Aabb], out: &mut Vec<u32>) {
        out.clear();
        match self.ranges[i] {
            None => out.extend(0..boxes.len() as u32),
            Some((from, to)) => {
                for z in from[2]..=to[2] {
                    for y in from[1]..=to[1] {
                        for x in from[0]..=to[0] {
                            let c = x + self.dims[0] * (y + self.dims[1] * z);
                            out.extend_from_slice(
                                &self.boxes[self.starts[c] as usize..self.starts[c + 1] as usize],
                            );
                        }
                    }
                }
                out.extend_from_slice(&self.large);
                out.sort_unstable();
                out.dedup();
            }
        }
    }
}

/// One member's part of the gathering, worked out on its own (in parallel with the others).
#[derive(Clone, Debug)]
struct Choice {
    /// The member's box.
    bounds: Aabb,
    overlaps: Vec<Aabb>,
    /// Indices of the particles that may touch.
    taken: Vec<u32>,
    /// The boxes that may overlap this one, from the grid (many bodies only).
    near: Vec<u32>,
    /// A grid of `overlaps`, when there are many.
    grid: BoxGrid,
}

impl Default for Choice {
    fn default() -> Self {
        Self {
            bounds: ([0.0; 3], [0.0; 3]),
            overlaps: Vec::new(),
            taken: Vec::new(),
            near: Vec::new(),
            grid: BoxGrid::default(),
        }
    }
}

impl<D: Dim> ParticleContacts<D> {
    /// The patches between bodies of the last substep: `(body, body, sums)` with body indices of
    /// the world, the first the lower, the normal pointing into it.
    pub(crate) fn patches(&self) -> &[(u32, u32, PatchSum<D>)] {
        &self.patches
    }

    /// Number of contact pairs found in the last substep.
    pub(crate) fn pair_count(&self) -> usize {
        self.pairs.len()
    }

    /// Particles looked at in the last substep.
    pub(crate) fn candidate_count(&self) -> usize {
        self.pos.len()
    }

    /// Heap bytes held.
    pub(crate) fn heap_bytes(&self) -> usize {
        let v = std::mem::size_of::<D::Vector>();
        (self.pos.capacity() + self.prev.capacity() + self.rest.capacity()) * v
            + (self.weight.capacity() + self.radius.capacity() + self.body.capacity()) * 4
            + self.origin.capacity() * 8
            + self.cells.capacity() * 12
            + (self.keys.capacity()
                + self.starts.capacity()
                + self.fill.capacity()
                + self.sorted.capacity())
                * 4
            + self.boxes.capacity() * std::mem::size_of::<Aabb>()
            + self
                .choices
                .iter()
                .map(|c| {
                    c.overlaps.capacity() * std::mem::size_of::<Aabb>() + c.taken.capacity() * 4
                })
                .sum::<usize>()
            + self.pairs.capacity() * 8
            + self.members.capacity() * 4
            + self.patches.capacity() * std::mem::size_of::<(u32, u32, PatchSum<D>)>()
            + self.patch_of.capacity() * 16
            + self.centres.capacity() * std::mem::size_of::<D::Vector>()
            + self
                .chunk_pairs
                .iter()
                .map(|c| c.capacity() * 8)
                .sum::<usize>()
    }

    /// The collision stage's particle contacts: the continuous-mode bodies' particles that may
    /// touch are gathered, their pairs found and projected `iterations` times, and the positions
    /// written back.
    pub(crate) fn collide(&mut self, bodies: &mut [Body<D>], iterations: u32, pass: PairPass) {
        self.members.clear();
        self.members.extend(
            bodies
                .iter()
                .enumerate()
                .filter(|(_, b)| b.mode() == Mode::Continuous)
                .map(|(i, _)| i as u32),
        );
        self.patches.clear();
        self.patch_of.clear();
        // Room for every pair of bodies at once, up to a few thousand, so that bodies coming
        // into contact one by one do not grow the arrays step after step.
        let pairs = (self.members.len() * self.members.len().saturating_sub(1) / 2 * parts::<D>())
            .min(MAX_RESERVED);
        self.patches.reserve(pairs);
        self.patch_of.reserve(pairs);
        if !self.gather(bodies) {
            return;
        }
        self.find_pairs();
        for k in 0..iterations.max(1) {
            let pass = PairPass {
                approach: pass.approach.filter(|_| k == 0),
                ..pass
            };
            self.project(pass);
        }
        self.scatter(bodies);
    }

    /// Projects the pairs found this substep again, from the bodies' current positions.
    pub(crate) fn reproject(&mut self, bodies: &mut [Body<D>], pass: PairPass) {
        for (p, &(b, i)) in self.pos.iter_mut().zip(&self.origin) {
            *p = bodies[self.members[b as usize] as usize]
                .particles
                .positions[i as usize];
        }
        self.project(PairPass {
            approach: None,
            ..pass
        });
        self.scatter(bodies);
    }

    /// Writes the gathered particles' positions back to their bodies.
    fn scatter(&self, bodies: &mut [Body<D>]) {
        for (&(b, i), &p) in self.origin.iter().zip(&self.pos) {
            bodies[self.members[b as usize] as usize]
                .particles
                .positions[i as usize] = p;
        }
    }

    /// Gathers the particles that may touch another body (or their own, with self-collision) from
    /// the member bodies. Returns whether there is anything to do.
    fn gather(&mut self, all: &[Body<D>]) -> bool {
        let members = std::mem::take(&mut self.members);
        let any = self.gather_from(all, &members);
        self.members = members;
        any
    }

    fn gather_from(&mut self, all: &[Body<D>], members: &[u32]) -> bool {
        let bodies = || members.iter().map(|&k| &all[k as usize]);
        self.centres.clear();
        self.centres
            .extend(bodies().map(|b| D::narrow(b.pose().centre)));
        self.pairs.clear();
        self.pos.clear();
        self.prev.clear();
        self.rest.clear();
        self.weight.clear();
        self.radius.clear();
        self.body.clear();
        self.origin.clear();
        // A particle can touch another body when it is within the largest contact distance of
        // that body's box: grow every box by it, and a particle inside its own box lies in an
        // overlap exactly when it is that close to the other box.
        let r_max = bodies().map(Body::collision_radius).fold(0.0f32, f32::max);
        let reach = r_max * (2.0 + SEARCH_MARGIN);
        let parallel = bodies().map(Body::len).sum::<usize>() >= PARALLEL_MIN;
        let count = members.len();
        let mut choices = std::mem::take(&mut self.choices);
        // Each member's box, on its own.
        each_slot(count, &mut choices, parallel, |bi, c| {
            let b = &all[members[bi] as usize];
            let mut lo = [f32::INFINITY; 3];
            let mut hi = [f32::NEG_INFINITY; 3];
            for &p in b.positions() {
                for k in 0..D::N {
                    let c = D::component(p, k);
                    lo[k] = lo[k].min(c);
                    hi[k] = hi[k].max(c);
                }
            }
            for k in 0..D::N {
                lo[k] -= reach;
                hi[k] += reach;
            }
            c.bounds = (lo, hi);
        });
        let mut boxes = std::mem::take(&mut self.boxes);
        boxes.clear();
        boxes.extend(choices[..count].iter().map(|c| c.bounds));
        // Which boxes may overlap which: all pairs for a few bodies; for many (a body that fell
        // apart into debris), a grid of the boxes, so the search is not quadratic. Either way a
        // member's overlaps are the same boxes, in the same order.
        let mut grid = std::mem::take(&mut self.box_grid);
        let near = (count > BOX_GRID_MIN).then(|| {
            grid.fill(&boxes, D::N);
            &grid
        });
        // Each member's particles that lie in an overlap of its box with another's, on its own.
        each_slot(count, &mut choices, parallel, |bi, c| {
            let b = &all[members[bi] as usize];
            c.overlaps.clear();
            c.taken.clear();
            let mut listed = std::mem::take(&mut c.near);
            let others: &mut dyn Iterator<Item = usize> = match near {
                Some(grid) => {
                    grid.near(bi, &boxes, &mut listed);
                    &mut listed.iter().map(|&k| k as usize)
                }
                None => &mut (0..count),
            };
            for ci in others {
                let other = &boxes[ci];
                if ci == bi {
                    continue;
                }
                let a = &boxes[bi];
                let mut lo = [0.0f32; 3];
                let mut hi = [0.0f32; 3];
                let mut empty = false;
                for k in 0..D::N {
                    lo[k] = a.0[k].max(other.0[k]);
                    hi[k] = a.1[k].min(other.1[k]);
                    empty |= lo[k] > hi[k];
                }
                if !empty {
                    c.overlaps.push((lo, hi));
                }
            }
            c.near = listed;
            let self_collision = b.self_collision();
            if c.overlaps.is_empty() && !self_collision {
                return;
            }
            let point = |p: D::Vector| {
                let mut x = [0.0f32; 3];
                for (k, v) in x.iter_mut().enumerate().take(D::N) {
                    *v = D::component(p, k);
                }
                x
            };
            if !self_collision && c.overlaps.len() > BOX_GRID_MIN {
                // Overlaps with many other bodies' boxes (a large piece among debris): each
                // particle is tested only against the boxes of its cell of a grid of them.
                c.grid.fill(&c.overlaps, D::N);
                for (i, &p) in b.positions().iter().enumerate() {
                    if c.grid.covers(point(p), &c.overlaps) {
                        c.taken.push(i as u32);
                    }
                }
                return;
            }
            for (i, &p) in b.positions().iter().enumerate() {
                let take = self_collision
                    || c.overlaps.iter().any(|(lo, hi)| {
                        (0..D::N).all(|k| {
                            let x = D::component(p, k);
                            x >= lo[k] && x <= hi[k]
                        })
                    });
                if take {
                    c.taken.push(i as u32);
                }
            }
        });
        // Joined in member order.
        for (bi, (b, c)) in bodies().zip(&choices[..count]).enumerate() {
            let self_collision = b.self_collision();
            let (radius, masses) = (b.collision_radius(), b.rest.masses());
            let (offsets, previous, positions) =
                (b.rest.offsets(), &b.particles.previous, b.positions());
            for &i in &c.taken {
                let i = i as usize;
                self.pos.push(positions[i]);
                self.prev.push(previous[i]);
                self.rest.push(offsets[i]);
                self.weight.push(1.0 / masses.map_or(1.0, |m| m[i]));
                self.radius.push(radius);
                self.body.push(bi as u32 * 2 + u32::from(self_collision));
                self.origin.push((bi as u32, i as u32));
            }
        }
        self.boxes = boxes;
        self.choices = choices;
        self.box_grid = grid;
        self.pos.len() >= 2
    }

    /// Builds the grid and the list of pairs within reach.
    fn find_pairs(&mut self) {
        let n = self.pos.len();
        let r_max = self.radius.iter().copied().fold(0.0f32, f32::max);
        let cell = 2.0 * r_max + r_max * SEARCH_MARGIN;
        let inv = 1.0 / cell;
        let table = (2 * n).next_power_of_two();
        let mask = (table - 1) as u32;
        self.cells.clear();
        self.keys.clear();
        for &p in &self.pos {
            let mut c = [0i32; 3];
            for (k, ck) in c.iter_mut().enumerate().take(D::N) {
                *ck = (D::component(p, k) * inv).floor() as i32;
            }
            self.cells.push(c);
            self.keys.push(hash(c) & mask);
        }
        self.starts.clear();
        self.starts.resize(table + 1, 0);
        for &k in &self.keys {
            self.starts[k as usize + 1] += 1;
        }
        for i in 0..table {
            self.starts[i + 1] += self.starts[i];
        }
        self.sorted.clear();
        self.sorted.resize(n, 0);
        self.fill.clear();
        self.fill.extend_from_slice(&self.starts);
        for (i, &k) in self.keys.iter().enumerate() {
            self.sorted[self.fill[k as usize] as usize] = i as u32;
            self.fill[k as usize] += 1;
        }

        let mut chunk_pairs = std::mem::take(&mut self.chunk_pairs);
        let this = &*self;
        fill_chunks(
            n,
            PAIR_CHUNK,
            PAIR_PARALLEL_MIN,
            &mut chunk_pairs,
            |s, e, out| {
                out.clear();
                let offsets: &[[i32; 3]] = if D::N == 2 {
                    &NEIGHBOURS_2D
                } else {
                    &NEIGHBOURS_3D
                };
                for i in s..e {
                    let ci = this.cells[i];
                    let (pi, ri, bi) = (this.pos[i], this.radius[i], this.body[i]);
                    // Particles piled on one spot (a body collapsed to a point, say) would make every
                    // pair of them a candidate: the candidates looked at per particle are capped, so
                    // the work stays in proportion to the particles. Spread-out particles see a few
                    // dozen.
                    let mut visits = 0usize;
                    'cells: for o in offsets {
                        let c = [
                            ci[0].wrapping_add(o[0]),
                            ci[1].wrapping_add(o[1]),
                            ci[2].wrapping_add(o[2]),
                        ];
                        let key = hash(c) & mask;
                        let (a, b) = (this.starts[key as usize], this.starts[key as usize + 1]);
                        let own = o == &[0, 0, 0];
                        for &j in &this.sorted[a as usize..b as usize] {
                            visits += 1;
                            if visits > MAX_CANDIDATES {
                                break 'cells;
                            }
                            let ju = j as usize;
                            // In its own cell a pair is taken once, from its lower index; a pair across
                            // two cells once, from the first of them.
                            if (own && ju <= i) || this.cells[ju] != c {
                                continue;
                            }
                            let bj = this.body[ju];
                            let reach = ri + this.radius[ju];
                            if bi == bj {
                                // The same body: only with self-collision, and never lattice neighbours.
                                if bi & 1 == 0 {
                                    continue;
                                }
                                let lim = reach * SELF_EXCLUSION;
                                if D::length_squared(this.rest[i] - this.rest[ju]) < lim * lim {
                                    continue;
                                }
                            }
                            let lim = reach + r_max * SEARCH_MARGIN;
                            if D::length_squared(pi - this.pos[ju]) < lim * lim {
                                out.push((i as u32, j));
                            }
                        }
                    }
                }
            },
        );
        self.pairs.clear();
        for c in &chunk_pairs {
            self.pairs.extend_from_slice(c);
        }
        self.chunk_pairs = chunk_pairs;
    }

    /// One projection pass over the pairs, in list order.
    fn project(&mut self, pass: PairPass) {
        let inv_h = 1.0 / pass.h;
        // Consecutive pairs mostly join the same two bodies: the last patch found is tried first.
        let mut last: Option<((u32, u32, u32), usize)> = None;
        for k in 0..self.pairs.len() {
            let (a, b) = self.pairs[k];
            let (a, b) = (a as usize, b as usize);
            let d = self.pos[a] - self.pos[b];
            let reach = self.radius[a] + self.radius[b];
            let l2 = D::length_squared(d);
            if l2 >= reach * reach || l2 <= 0.0 {
                continue;
            }
            let l = l2.sqrt();
            let n = d * (1.0 / l);
            let pen = reach - l;
            let (wa, wb) = (self.weight[a], self.weight[b]);
            let (ba0, bb0) = (self.body[a], self.body[b]);
            let (sa, sb) = if ba0 >> 1 != bb0 >> 1 && pass.up != [0.0; 3] {
                // Between two bodies under gravity, the higher particle takes more of the push:
                // its weight is scaled by e^(κ Δh / reach), Δh how much higher it is. A stack is
                // then pushed up from below rather than its lower bodies into the floor, and
                // what rests on a body is held up by it in one pass (shock propagation, as mass
                // scaling for stacking in position-based dynamics).
                let mut dh = 0.0f32;
                for (k, &u) in pass.up.iter().enumerate().take(D::N) {
                    dh += u * (D::component(self.pos[a], k) - D::component(self.pos[b], k));
                }
                let f = libm::expf((STACKING * dh / reach).clamp(-8.0, 8.0));
                let (wa, wb) = (wa * f, wb);
                (wa / (wa + wb), wb / (wa + wb))
            } else {
                (wa / (wa + wb), wb / (wa + wb))
            };
            let (ba, bb) = (self.body[a], self.body[b]);
            let approach = pass.approach.map(|threshold| {
                let rel = (self.pos[a] - self.prev[a]) - (self.pos[b] - self.prev[b]);
                (-D::dot(rel, n) * inv_h, threshold)
            });
            self.pos[a] += n * (pen * sa);
            self.pos[b] -= n * (pen * sb);
            if ba == bb {
                // Within one body: friction where the two touch.
                let rel = (self.pos[a] - self.prev[a]) - (self.pos[b] - self.prev[b]);
                let tangent = rel - n * D::dot(rel, n);
                let slide = D::length_squared(tangent).sqrt();
                if slide > 0.0 {
                    let cut = tangent * (pass.friction * pen / slide).min(1.0);
                    self.pos[a] -= cut * sa;
                    self.pos[b] += cut * sb;
                }
                continue;
            }
            // Between two bodies: the push, `pen / (wa + wb)` of mass × length, on the patch of the
            // two (the part about the mean of their centres), its normal into the lower body.
            let (ma, mb) = (ba >> 1, bb >> 1);
            let (lo, hi) = (ma.min(mb), ma.max(mb));
            let into_lower = if ma == lo { n } else { -n };
            let mid = (self.pos[a] + self.pos[b]) * 0.5;
            let reference = (self.centres[lo as usize] + self.centres[hi as usize]) * 0.5;
            let (q, reach) = part::<D>(mid - reference, into_lower);
            let key = (lo, hi, q as u32);
            let slot = match last {
                Some((k, slot)) if k == key => slot,
                _ => {
                    let next = self.patches.len() as u32;
                    let slot = *self.patch_of.entry(key).or_insert(next) as usize;
                    if slot == self.patches.len() {
                        self.patches.push((
                            self.members[key.0 as usize],
                            self.members[key.1 as usize],
                            PatchSum::default(),
                        ));
                    }
                    last = Some((key, slot));
                    slot
                }
            };
            let patch = &mut self.patches[slot].2;
            // The normal impulse (× h) the pair gave: with stacking weights the higher particle
            // takes more of the push than its mass would, and its share is the contact's weight
            // on it (what friction is bounded by).
            patch.add_push(
                f64::from((pen * sa / wa).max(pen * sb / wb)),
                mid,
                reach,
                into_lower,
                D::zero(),
            );
            if let Some((speed, threshold)) = approach
                && speed > threshold
            {
                patch.add_fast(f64::from(1.0 / (wa + wb)), f64::from(speed));
            }
        }
    }
}

/// The cell itself and the 4 cells "after" it in 2D: every pair of neighbouring cells is looked at
/// from exactly one side.
const NEIGHBOURS_2D: [[i32; 3]; 5] = [[0, 0, 0], [1, 0, 0], [-1, 1, 0], [0, 1, 0], [1, 1, 0]];

/// The cell itself and the 13 cells after it in 3D.
const NEIGHBOURS_3D: [[i32; 3]; 14] = {
    let mut out = [[0i32; 3]; 14];
    let mut i: i32 = 0;
    let mut k = 0;
    while i < 27 {
        let o = [i % 3 - 1, (i / 3) % 3 - 1, i / 9 - 1];
        let after = o[2] > 0 || (o[2] == 0 && (o[1] > 0 || (o[1] == 0 && o[0] >= 0)));
        if after {
            out[k] = o;
            k += 1;
        }
        i += 1;
    }
    out
};

/// Candidates per chunk of the pair search. Each looks at dozens of others, so even a few thousand
/// candidates are worth sharing out; the chunks' pairs are joined in order, so the list is the
/// same however they are spread.
const PAIR_CHUNK: usize = 512;

/// Candidates from which the pair search runs on the thread pool.
const PAIR_PARALLEL_MIN: usize = 2048;

/// The most body pairs the patch arrays make room for before they are needed.
const MAX_RESERVED: usize = 4096;

/// The most candidates looked at per particle and substep.
const MAX_CANDIDATES: usize = 512;

#[inline]
fn hash(c: [i32; 3]) -> u32 {
    (c[0] as u32).wrapping_mul(73_856_093)
        ^ (c[1] as u32).wrapping_mul(19_349_663)
        ^ (c[2] as u32).wrapping_mul(83_492_791)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

    use super::*;
    use crate::{BodyBuilder, Builtin, Dim2, Mode};

    /// Two wide blocks, one on the other, their facing rows half a spacing too close; with
    /// self-collision every particle is gathered.
    fn overlapping(width: usize, height: usize) -> Vec<Body<Dim2>> {
        let block = |y: f32| {
            let mut b = BodyBuilder::<Dim2>::builtin(Builtin::Rectangle { width, height })
                .unwrap()
                .origin([0.0, y])
                .mode(Mode::Continuous)
                .build()
                .unwrap();
            b.set_self_collision(true);
            b.particles.previous = b.particles.positions.clone();
            b
        };
        let low = block(0.0);
        let s = low.spacing();
        let top = low.positions().iter().map(|p| p.y).fold(f32::MIN, f32::max);
        let bottom = top + 0.5 * s;
        let high = block(0.0);
        let lowest = high
            .positions()
            .iter()
            .map(|p| p.y)
            .fold(f32::MAX, f32::min);
        let high = block(bottom - lowest);
        vec![low, high]
    }

    /// The largest overlap of any pair found.
    fn worst(c: &ParticleContacts<Dim2>) -> f32 {
        c.pairs
            .iter()
            .map(|&(a, b)| {
                let (a, b) = (a as usize, b as usize);
                c.radius[a] + c.radius[b] - (c.pos[a] - c.pos[b]).length()
            })
            .fold(0.0, f32::max)
    }

    #[test]
    fn projection_separates_and_keeps_momentum() {
        let mut bodies = overlapping(320, 60);
        let before: Vec<_> = bodies.iter().map(Body::centre_of_mass).collect();
        let mut c = ParticleContacts::<Dim2> {
            members: vec![0, 1],
            ..Default::default()
        };
        assert!(c.gather(&bodies));
        c.find_pairs();
        assert!(c.pos.len() >= 20_000, "{} gathered", c.pos.len());
        let start = worst(&c);
        for _ in 0..4 {
            c.project(PairPass {
                h: 0.01,
                friction: 0.3,
                approach: None,
                up: [0.0; 3],
            });
        }
        let end = worst(&c);
        assert!(start > 0.5 && end < 0.25 * start, "overlap {start} → {end}");
        c.scatter(&mut bodies);
        // Equal and opposite pushes of equal masses: the two bodies' centres of mass move by
        // equal and opposite amounts.
        let moved: Vec<_> = bodies
            .iter()
            .zip(&before)
            .map(|(b, &c0)| b.centre_of_mass() - c0)
            .collect();
        let total = moved[0] + moved[1];
        assert!(moved[0].length() > 1e-3, "the bodies were pushed apart");
        assert!(
            total.length() < 1e-4 * moved[0].length().max(1.0),
            "{total:?}"
        );
    }

    #[test]
    fn the_box_grid_finds_every_overlapping_box() {
        // Boxes of many sizes, a few very large, scattered: every pair that overlaps is among
        // each other's candidates.
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 40) as f32 / (1u64 << 24) as f32
        };
        for n in [2usize, 3] {
            let boxes: Vec<Aabb> = (0..300)
                .map(|i| {
                    let size = if i % 50 == 0 {
                        400.0
                    } else {
                        2.0 + 10.0 * next()
                    };
                    let mut lo = [0.0f32; 3];
                    let mut hi = [0.0f32; 3];
                    for k in 0..n {
                        lo[k] = 1000.0 * next();
                        hi[k] = lo[k] + size * (0.5 + next());
                    }
                    (lo, hi)
                })
                .collect();
            let mut grid = BoxGrid::default();
            grid.fill(&boxes, n);
            let mut near = Vec::new();
            for (i, a) in boxes.iter().enumerate() {
                grid.near(i, &boxes, &mut near);
                assert!(near.windows(2).all(|w| w[0] < w[1]), "ascending, once each");
                for (j, b) in boxes.iter().enumerate() {
                    let overlap = (0..n).all(|k| a.0[k] <= b.1[k] && b.0[k] <= a.1[k]);
                    if overlap {
                        assert!(near.contains(&(j as u32)), "{n}D: box {j} overlaps {i}");
                    }
                }
            }
            // A point is covered exactly when it lies in some box, inside the grid or past it.
            for _ in 0..2000 {
                let mut p = [0.0f32; 3];
                for v in p.iter_mut().take(n) {
                    *v = 1200.0 * next() - 100.0;
                }
                let inside = boxes
                    .iter()
                    .any(|b| (0..n).all(|k| p[k] >= b.0[k] && p[k] <= b.1[k]));
                assert_eq!(grid.covers(p, &boxes), inside, "{n}D: {p:?}");
            }
        }
    }
}
