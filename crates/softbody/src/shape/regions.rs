//! Lattice regions: shape matching of many small overlapping regions (Rivers & James 2007,
//! "FastLSM").
//!
//! # Design
//!
//! Every particle `r` of a lattice body owns a region: the particles within `w` lattice cells of
//! it along every axis, a box of `(2w + 1)ᴺ` cells cut to the body. Each region gets its own rigid
//! fit — centre `c_r`, rotation `R_r` — and each particle's goal is the mean of what the regions it
//! belongs to want for it: `g_i = (1/N_i) Σ_{r ∋ i} (R_r (q_i − q̄_r) + c_r)`. A body then bends
//! locally: a long tower sways, ears flop.
//!
//! Summed naively this costs `(2w + 1)ᴺ` per particle. Because the regions are boxes on a lattice,
//! every sum over a region is a box sum, and a box sum is separable: a sliding window along x,
//! then along y (then z), two additions per cell and axis whatever `w` is. Both sums of a step are
//! done this way — the regions' moments from the particles, and each particle's sum of its
//! regions' transforms (the regions containing `i` are the regions centred in the box around `i`,
//! since the boxes are symmetric) — so the cost per step does not grow with `w`.
//!
//! As in FastLSM, each particle counts in each of its `N_i` regions with mass `m_i / N_i`. Every
//! region's fit then leaves no net pull on its own particles, and so the goals leave none on the
//! body: momentum is conserved.
//!
//! Bodies not built on a lattice (point sets) use *clusters* instead: boxes of half-width
//! `(w + ½) × spacing` centred every `w × spacing`, so that each particle is in about 2ᴺ to 3ᴺ of
//! them; the sums are taken cluster by cluster, at a cost of a few per particle, again not growing
//! with `w`. Clusters of fewer than `N + 1` particles, which have no shape to fit, are dropped
//! where their particles are covered by others.
//!
//! Sums are f64 and sequential, relative to the body's centre, so they are deterministic.

use crate::body::{Lattice, RestShape};
use crate::dim::Dim;
use crate::error::Error;
use crate::fracture::Links;
use crate::params::REGION_WIDTH;

/// What another backend (the GPU's, `softbody-gpu`) needs to take a body's lattice regions as
/// [`Body::step`](crate::Body::step) does: the lattice, the half-width, and per particle (its
/// region's) the constants of the rest shape. See [`Body::region_layout`](crate::Body::region_layout).
#[derive(Copy, Clone, Debug)]
pub struct RegionLayout<'a, D: Dim> {
    /// The half-width `w`, lattice cells.
    pub width: usize,
    /// The lattice's cells along x, y, z (1 past the body's dimensions).
    pub dims: [usize; 3],
    /// Each particle's cell, `x + dims[0] (y + dims[1] z)`.
    pub cell_of: &'a [u32],
    /// `1 / N_i`: each particle is in `N_i` regions.
    pub inv_count: &'a [f64],
    /// Per region (the region of particle `i`): `Σ m̃`, `m̃ = m / N`.
    pub region_mass: &'a [f64],
    /// Per region: `Σ m̃ q`.
    pub region_sum_q: &'a [D::DVector],
}

/// Channels per cell: the larger of the moment pass (`N + N²`) and the transform pass (`N² + N`).
const MAX_CHANNELS: usize = 12;

#[derive(Clone, Debug)]
enum Kind {
    /// Regions are boxes of lattice cells, summed separably.
    Lattice { dims: [usize; 3], cell_of: Vec<u32> },
    /// Explicit overlapping clusters (CSR: `members[starts[c]..starts[c + 1]]`).
    Clusters { starts: Vec<u32>, members: Vec<u32> },
}

/// A body's regions and their working buffers.
#[derive(Clone, Debug)]
pub(crate) struct Regions<D: Dim> {
    width: usize,
    kind: Kind,
    /// `m_i / N_i`.
    weight: Vec<f64>,
    /// `1 / N_i`.
    inv_count: Vec<f64>,
    /// Per region: `Σ m̃` and `Σ m̃ q` over its particles.
    region_mass: Vec<f64>,
    region_sum_q: Vec<D::DVector>,
    /// Per region: the rotation of the last fit.
    rotations: Vec<D::Rotation>,
    /// Per particle, the region whose rotation is its own (fracture's bend test): its own region
    /// on a lattice, the first cluster that holds it in a point set. Empty: region `i`.
    home: Vec<u32>,
    grid: Vec<f64>,
    line: Vec<f64>,
    goal_sums: Vec<D::DVector>,
}

impl<D: Dim> Regions<D> {
    /// Lattice regions of half-width `width` over `lattice`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a width outside [`REGION_WIDTH`]; [`Error::InvalidValue`]
    /// when the width reaches across the whole lattice along every axis (every region would be the
    /// whole body).
    pub(crate) fn on_lattice(
        rest: &RestShape<D>,
        lattice: &Lattice,
        width: usize,
    ) -> Result<Self, Error> {
        REGION_WIDTH.check(width as f64)?;
        let dims = lattice.dims();
        let ndim = D::N;
        let widest = dims[..ndim].iter().copied().max().unwrap_or(1);
        if width >= widest {
            return Err(beyond(width, widest));
        }
        let n = rest.len();
        let cells = lattice.cell_count();
        let cell_of = lattice.cells().to_vec();
        let mut grid = vec![0.0; cells];
        let mut line = Vec::new();
        for &c in &cell_of {
            grid[c as usize] = 1.0;
        }
        box_sum(&mut grid, 1, dims, ndim, width, &mut line);
        let inv_count: Vec<f64> = cell_of.iter().map(|&c| 1.0 / grid[c as usize]).collect();
        let weight: Vec<f64> = (0..n)
            .map(|i| f64::from(rest.mass(i)) * inv_count[i])
            .collect();
        let k = 1 + D::N;
        let mut grid = vec![0.0; cells * k];
        for (i, &c) in cell_of.iter().enumerate() {
            let q = D::widen(rest.offsets()[i]);
            let cell = &mut grid[c as usize * k..(c as usize + 1) * k];
            cell[0] = weight[i];
            for a in 0..D::N {
                cell[1 + a] = weight[i] * D::dcomponent(q, a);
            }
        }
        box_sum(&mut grid, k, dims, ndim, width, &mut line);
        let region_mass = cell_of.iter().map(|&c| grid[c as usize * k]).collect();
        let region_sum_q = cell_of
            .iter()
            .map(|&c| D::dfrom_slice(&grid[c as usize * k + 1..c as usize * k + 1 + D::N]))
            .collect();
        Ok(Self {
            width,
            kind: Kind::Lattice { dims, cell_of },
            weight,
            inv_count,
            region_mass,
            region_sum_q,
            rotations: vec![D::Rotation::default(); n],
            home: Vec::new(),
            grid: Vec::new(),
            line,
            goal_sums: Vec::new(),
        })
    }

    /// Overlapping clusters of half-width `width × spacing` for a body of any shape.
    ///
    /// # Errors
    /// As [`Regions::on_lattice`]; the width is measured against the body's extent in spacings.
    pub(crate) fn clusters(rest: &RestShape<D>, spacing: f32, width: usize) -> Result<Self, Error> {
        REGION_WIDTH.check(width as f64)?;
        let offsets = rest.offsets();
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for &q in offsets {
            for a in 0..D::N {
                let c = f64::from(D::component(q, a));
                lo[a] = lo[a].min(c);
                hi[a] = hi[a].max(c);
            }
        }
        let pitch = width as f64 * f64::from(spacing);
        // Boxes reach half a spacing past the next centre, so neighbouring clusters share a band
        // of particles and every cluster has a shape to fit.
        let reach = 1.0 + 0.5 / width as f64;
        let extent = (0..D::N).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
        let widest = ((extent / f64::from(spacing)).round() as usize).saturating_add(1);
        if width >= widest {
            return Err(beyond(width, widest));
        }
        let mut counts = [1usize; 3];
        for a in 0..D::N {
            counts[a] = ((hi[a] - lo[a]) / pitch).floor() as usize + 1;
        }
        // A sparse point set (a few points far apart) would give a cluster grid far larger than
        // the body: refuse it before the grid is allocated.
        let limit = 4 * offsets.len() + 64;
        let clusters = counts
            .iter()
            .try_fold(1usize, |acc, &c| acc.checked_mul(c))
            .filter(|&c| c <= limit)
            .ok_or_else(|| Error::InvalidParameter {
                name: REGION_WIDTH.key.into(),
                value: width as f64,
                expected: format!(
                    "a wider region for this point set: at half-width {width} its {} particles, spread over {} spacings, would need {} clusters, over the limit of {limit} (4 per particle + 64)",
                    offsets.len(),
                    widest,
                    counts[..D::N].iter().map(usize::to_string).collect::<Vec<_>>().join(" × ")
                ),
            })?;
        // Particle i is in the clusters whose centres lo + k·pitch are within `pitch` of it
        // (per axis, with a little slack for rounding).
        let range = |q: D::Vector, a: usize| {
            let t = (f64::from(D::component(q, a)) - lo[a]) / pitch;
            let first = (t - reach - 1e-6).ceil().max(0.0) as usize;
            let last = ((t + reach + 1e-6).floor() as usize).min(counts[a] - 1);
            (first, last)
        };
        let mut lists: Vec<Vec<u32>> = vec![Vec::new(); clusters];
        for (i, &q) in offsets.iter().enumerate() {
            let r: Vec<(usize, usize)> = (0..3)
                .map(|a| if a < D::N { range(q, a) } else { (0, 0) })
                .collect();
            for z in r[2].0..=r[2].1 {
                for y in r[1].0..=r[1].1 {
                    for x in r[0].0..=r[0].1 {
                        lists[x + counts[0] * (y + counts[1] * z)].push(i as u32);
                    }
                }
            }
        }
        // Clusters too small to have a shape (fewer than N + 1 particles) go, where their
        // particles are in other clusters too.
        let mut count = vec![0u32; offsets.len()];
        for l in &lists {
            for &i in l {
                count[i as usize] += 1;
            }
        }
        lists.retain(|l| {
            let keep =
                !l.is_empty() && (l.len() > D::N || l.iter().any(|&i| count[i as usize] == 1));
            if !keep {
                for &i in l {
                    count[i as usize] -= 1;
                }
            }
            keep
        });
        Ok(Self::from_lists(rest, width, &lists, None))
    }

    /// Lattice regions of a body with broken links: FastLSM's rule, each particle's region is the
    /// particles of its box that it reaches through unbroken links without leaving the box. Summed
    /// cluster by cluster, `(2w + 1)ᴺ` per particle (a box sum cannot skip what a crack cut off).
    ///
    /// # Errors
    /// As [`Regions::on_lattice`].
    pub(crate) fn on_torn_lattice(
        rest: &RestShape<D>,
        lattice: &Lattice,
        width: usize,
        links: &Links,
    ) -> Result<Self, Error> {
        REGION_WIDTH.check(width as f64)?;
        let dims = lattice.dims();
        let widest = dims[..D::N].iter().copied().max().unwrap_or(1);
        if width >= widest {
            return Err(beyond(width, widest));
        }
        let n = rest.len();
        let (starts, next) = links.adjacency(n);
        let coords: Vec<[usize; 3]> = lattice.cells().iter().map(|&c| lattice.coords(c)).collect();
        let mut seen = vec![u32::MAX; n];
        let mut lists = Vec::with_capacity(n);
        let mut stack = Vec::new();
        for r in 0..n {
            let centre = coords[r];
            let within = |j: usize| (0..3).all(|a| coords[j][a].abs_diff(centre[a]) <= width);
            let mut list = vec![r as u32];
            seen[r] = r as u32;
            stack.push(r as u32);
            while let Some(i) = stack.pop() {
                for &j in &next[starts[i as usize] as usize..starts[i as usize + 1] as usize] {
                    if seen[j as usize] != r as u32 && within(j as usize) {
                        seen[j as usize] = r as u32;
                        list.push(j);
                        stack.push(j);
                    }
                }
            }
            list.sort_unstable();
            lists.push(list);
        }
        Ok(Self::from_lists(
            rest,
            width,
            &lists,
            Some((0..n as u32).collect()),
        ))
    }

    /// These clusters with broken links: every cluster falls into the parts that its particles
    /// hold together through unbroken links among themselves, each part a cluster of its own.
    pub(crate) fn torn(&self, rest: &RestShape<D>, links: &Links) -> Self {
        let Kind::Clusters { starts, members } = &self.kind else {
            return self.clone();
        };
        let n = rest.len();
        let (ls, next) = links.adjacency(n);
        let mut cluster_of = vec![u32::MAX; n];
        let mut seen = vec![u32::MAX; n];
        let mut lists = Vec::new();
        let mut stack = Vec::new();
        for c in 0..starts.len() - 1 {
            let list = &members[starts[c] as usize..starts[c + 1] as usize];
            for &i in list {
                cluster_of[i as usize] = c as u32;
            }
            for &s in list {
                if seen[s as usize] == c as u32 {
                    continue;
                }
                let mut part = vec![s];
                seen[s as usize] = c as u32;
                stack.push(s);
                while let Some(i) = stack.pop() {
                    for &j in &next[ls[i as usize] as usize..ls[i as usize + 1] as usize] {
                        if cluster_of[j as usize] == c as u32 && seen[j as usize] != c as u32 {
                            seen[j as usize] = c as u32;
                            part.push(j);
                            stack.push(j);
                        }
                    }
                }
                part.sort_unstable();
                lists.push(part);
            }
        }
        Self::from_lists(rest, self.width, &lists, None)
    }

    /// The members of cluster `c` (for tests).
    #[cfg(test)]
    pub(crate) fn members(&self, c: usize) -> &[u32] {
        match &self.kind {
            Kind::Clusters { starts, members } => {
                &members[starts[c] as usize..starts[c + 1] as usize]
            }
            Kind::Lattice { .. } => &[],
        }
    }

    /// The rotation of particle `i`'s own region (see `home`).
    pub(crate) fn rotation_at(&self, i: usize) -> D::Rotation {
        let r = if self.home.is_empty() {
            i
        } else {
            self.home[i] as usize
        };
        self.rotations[r]
    }

    /// Explicit clusters from member lists (every particle in at least one); `home` gives each
    /// particle's own region (default: the first cluster that holds it).
    pub(crate) fn from_lists(
        rest: &RestShape<D>,
        width: usize,
        lists: &[Vec<u32>],
        home: Option<Vec<u32>>,
    ) -> Self {
        let n = rest.len();
        let mut starts = Vec::with_capacity(lists.len() + 1);
        let mut members = Vec::new();
        let mut count = vec![0u32; n];
        starts.push(0u32);
        for l in lists {
            members.extend_from_slice(l);
            for &i in l {
                count[i as usize] += 1;
            }
            starts.push(members.len() as u32);
        }
        let home = home.unwrap_or_else(|| {
            let mut home = vec![0u32; n];
            for (c, l) in lists.iter().enumerate().rev() {
                for &i in l {
                    home[i as usize] = c as u32;
                }
            }
            home
        });
        let inv_count: Vec<f64> = count.iter().map(|&c| 1.0 / f64::from(c.max(1))).collect();
        let weight: Vec<f64> = (0..n)
            .map(|i| f64::from(rest.mass(i)) * inv_count[i])
            .collect();
        let mut region_mass = Vec::with_capacity(lists.len());
        let mut region_sum_q = Vec::with_capacity(lists.len());
        for l in lists {
            let mut m = 0.0;
            let mut sq = D::DVector::default();
            for &i in l {
                m += weight[i as usize];
                sq += D::widen(rest.offsets()[i as usize]) * weight[i as usize];
            }
            region_mass.push(m);
            region_sum_q.push(sq);
        }
        Self {
            width,
            kind: Kind::Clusters { starts, members },
            weight,
            inv_count,
            region_mass,
            region_sum_q,
            rotations: vec![D::Rotation::default(); lists.len()],
            home,
            grid: Vec::new(),
            line: Vec::new(),
            goal_sums: Vec::new(),
        }
    }

    /// The half-width `w`.
    pub(crate) fn width(&self) -> usize {
        self.width
    }

    /// The lattice regions' layout, for another backend (`None` for clusters).
    pub(crate) fn layout(&self) -> Option<RegionLayout<'_, D>> {
        match &self.kind {
            Kind::Lattice { dims, cell_of } => Some(RegionLayout {
                width: self.width,
                dims: *dims,
                cell_of,
                inv_count: &self.inv_count,
                region_mass: &self.region_mass,
                region_sum_q: &self.region_sum_q,
            }),
            Kind::Clusters { .. } => None,
        }
    }

    /// Whether the regions are lattice boxes (else clusters).
    pub(crate) fn is_lattice(&self) -> bool {
        matches!(self.kind, Kind::Lattice { .. })
    }

    /// Number of regions.
    pub(crate) fn count(&self) -> usize {
        self.region_mass.len()
    }

    /// Heap bytes held.
    pub(crate) fn heap_bytes(&self) -> usize {
        let v = std::mem::size_of::<D::DVector>();
        let kind = match &self.kind {
            Kind::Lattice { cell_of, .. } => cell_of.capacity() * 4,
            Kind::Clusters { starts, members } => (starts.capacity() + members.capacity()) * 4,
        };
        kind + (self.weight.capacity()
            + self.inv_count.capacity()
            + self.region_mass.capacity()
            + self.grid.capacity()
            + self.line.capacity())
            * 8
            + (self.region_sum_q.capacity() + self.goal_sums.capacity()) * v
            + self.rotations.capacity() * std::mem::size_of::<D::Rotation>()
            + self.home.capacity() * 4
    }

    /// Writes every particle's goal, the mean of its regions' rigid fits; `plastic` is the body's
    /// plastic state (the rest shape is `Sp q`). Sums are relative to `reference`. The goals may
    /// push and turn the body a little as a whole; `shape::balance` takes that out.
    pub(crate) fn write_goals(
        &mut self,
        positions: &[D::Vector],
        rest: &RestShape<D>,
        plastic: Option<D::DMatrix>,
        reference: D::Vector,
        goals: &mut [D::Vector],
    ) {
        let reference64 = D::widen(reference);
        let offsets = rest.offsets();
        let sp = plastic.unwrap_or_else(D::dmat_identity);
        let q_of = |i: usize| sp * D::widen(offsets[i]);
        let region_fit = |m: f64, mx: D::DVector, mxq: D::DMatrix, sq: D::DVector, prev| {
            let c = mx * (1.0 / m);
            let sq = sp * sq;
            let apq = mxq - D::outer(c, sq);
            let rot = D::optimal_rotation(apq, prev);
            let r = D::rotation_matrix(rot);
            (rot, r, c - r * (sq * (1.0 / m)))
        };
        let nn = D::N * D::N;
        match &self.kind {
            Kind::Lattice { dims, cell_of } => {
                let k = D::N + nn;
                let cells: usize = dims.iter().product();
                self.grid.clear();
                self.grid.resize(cells * k, 0.0);
                for (i, &c) in cell_of.iter().enumerate() {
                    let w = self.weight[i];
                    let x = (D::widen(positions[i]) - reference64) * w;
                    let q = q_of(i);
                    let cell = &mut self.grid[c as usize * k..(c as usize + 1) * k];
                    for a in 0..D::N {
                        let xa = D::dcomponent(x, a);
                        cell[a] = xa;
                        for b in 0..D::N {
                            cell[D::N + a * D::N + b] = xa * D::dcomponent(q, b);
                        }
                    }
                }
                box_sum(&mut self.grid, k, *dims, D::N, self.width, &mut self.line);
                // Each region's fit, written back at its own cell: R (row-major), then t.
                let mut fits = std::mem::take(&mut self.goal_sums);
                fits.clear();
                for (i, &c) in cell_of.iter().enumerate() {
                    let cell = &self.grid[c as usize * k..(c as usize + 1) * k];
                    let mx = D::dfrom_slice(&cell[..D::N]);
                    let mxq = D::dmat_from_fn(|a, b| cell[D::N + a * D::N + b]);
                    let (rot, _, t) = region_fit(
                        self.region_mass[i],
                        mx,
                        mxq,
                        self.region_sum_q[i],
                        self.rotations[i],
                    );
                    self.rotations[i] = rot;
                    fits.push(t);
                }
                self.grid.fill(0.0);
                for (i, &c) in cell_of.iter().enumerate() {
                    let r = D::rotation_matrix(self.rotations[i]);
                    let cell = &mut self.grid[c as usize * k..(c as usize + 1) * k];
                    for a in 0..D::N {
                        for b in 0..D::N {
                            cell[a * D::N + b] = D::dmat_get(r, a, b);
                        }
                        cell[nn + a] = D::dcomponent(fits[i], a);
                    }
                }
                self.goal_sums = fits;
                box_sum(&mut self.grid, k, *dims, D::N, self.width, &mut self.line);
                for (i, &c) in cell_of.iter().enumerate() {
                    let cell = &self.grid[c as usize * k..(c as usize + 1) * k];
                    let r = D::dmat_from_fn(|a, b| cell[a * D::N + b]);
                    let t = D::dfrom_slice(&cell[nn..nn + D::N]);
                    let g = (r * q_of(i) + t) * self.inv_count[i] + reference64;
                    goals[i] = D::narrow(g);
                }
            }
            Kind::Clusters { starts, members } => {
                self.goal_sums.clear();
                self.goal_sums
                    .resize(positions.len(), D::DVector::default());
                for c in 0..starts.len() - 1 {
                    let list = &members[starts[c] as usize..starts[c + 1] as usize];
                    let mut mx = D::DVector::default();
                    let mut mxq = D::dmat_zero();
                    for &i in list {
                        let i = i as usize;
                        let x = (D::widen(positions[i]) - reference64) * self.weight[i];
                        mx += x;
                        mxq += D::outer(x, q_of(i));
                    }
                    let (rot, r, t) = region_fit(
                        self.region_mass[c],
                        mx,
                        mxq,
                        self.region_sum_q[c],
                        self.rotations[c],
                    );
                    self.rotations[c] = rot;
                    for &i in list {
                        let i = i as usize;
                        self.goal_sums[i] += r * q_of(i) + t;
                    }
                }
                for (i, g) in goals.iter_mut().enumerate() {
                    *g = D::narrow(self.goal_sums[i] * self.inv_count[i] + reference64);
                }
            }
        }
    }

    /// The lattice boxes as explicit clusters: the same regions summed the slow way (for tests).
    #[cfg(test)]
    pub(crate) fn lattice_as_clusters(
        rest: &RestShape<D>,
        lattice: &Lattice,
        width: usize,
    ) -> Self {
        let mut at = vec![u32::MAX; lattice.cell_count()];
        for (i, &c) in lattice.cells().iter().enumerate() {
            at[c as usize] = i as u32;
        }
        let dims = lattice.dims();
        let w = width as isize;
        let mut lists = Vec::new();
        for &c in lattice.cells() {
            let p = lattice.coords(c);
            let mut l = Vec::new();
            for dz in -w..=w {
                for dy in -w..=w {
                    for dx in -w..=w {
                        let q = [p[0] as isize + dx, p[1] as isize + dy, p[2] as isize + dz];
                        if (0..3).any(|a| q[a] < 0 || q[a] >= dims[a] as isize) {
                            continue;
                        }
                        let cell =
                            q[0] as usize + dims[0] * (q[1] as usize + dims[1] * q[2] as usize);
                        if at[cell] != u32::MAX {
                            l.push(at[cell]);
                        }
                    }
                }
            }
            lists.push(l);
        }
        Self::from_lists(rest, width, &lists, None)
    }
}

fn beyond(width: usize, widest: usize) -> Error {
    Error::InvalidParameter {
        name: REGION_WIDTH.key.into(),
        value: width as f64,
        expected: format!(
            "[1, {}] for this body: a region of half-width {width} covers the whole body, which is {widest} cells across",
            widest.saturating_sub(1).clamp(1, 5)
        ),
    }
}

/// Replaces every cell's `k` channels by their sum over the box of half-width `w` around it
/// (cut at the lattice's edges): one sliding window per axis, two additions per cell, channel and
/// axis, whatever `w` is.
fn box_sum(
    data: &mut [f64],
    k: usize,
    dims: [usize; 3],
    ndim: usize,
    w: usize,
    line: &mut Vec<f64>,
) {
    debug_assert!(k <= MAX_CHANNELS);
    // A fixed channel count lets every cell's channels move as one array, in registers.
    match k {
        1 => box_sum_k::<1>(data, dims, ndim, w, line),
        3 => box_sum_k::<3>(data, dims, ndim, w, line),
        4 => box_sum_k::<4>(data, dims, ndim, w, line),
        6 => box_sum_k::<6>(data, dims, ndim, w, line),
        12 => box_sum_k::<12>(data, dims, ndim, w, line),
        _ => box_sum_k::<MAX_CHANNELS>(data, dims, ndim, w, line),
    }
}

fn box_sum_k<const K: usize>(
    data: &mut [f64],
    dims: [usize; 3],
    ndim: usize,
    w: usize,
    line: &mut Vec<f64>,
) {
    let total: usize = dims.iter().product();
    let cells: &mut [[f64; K]] = bytemuck::cast_slice_mut(&mut data[..total * K]);
    for axis in 0..ndim {
        let len = dims[axis];
        if len == 0 {
            continue;
        }
        let stride: usize = dims[..axis].iter().product();
        let outer = total / (stride * len);
        line.clear();
        line.resize(len * K, 0.0);
        let buf: &mut [[f64; K]] = bytemuck::cast_slice_mut(&mut line[..]);
        for o in 0..outer {
            for inner in 0..stride {
                let base = o * stride * len + inner;
                for (t, b) in buf.iter_mut().enumerate() {
                    *b = cells[base + t * stride];
                }
                let mut acc = [0.0f64; K];
                for b in &buf[..=w.min(len - 1)] {
                    for c in 0..K {
                        acc[c] += b[c];
                    }
                }
                for t in 0..len {
                    cells[base + t * stride] = acc;
                    if t + w + 1 < len {
                        for c in 0..K {
                            acc[c] += buf[t + w + 1][c];
                        }
                    }
                    if t >= w {
                        for c in 0..K {
                            acc[c] -= buf[t - w][c];
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Blueprint, BodyBuilder, Dim2};
    use glam::Vec2;

    #[test]
    fn fast_summation_gives_the_goals_of_the_regions_summed_one_by_one() {
        // An irregular blueprint with a hole, deformed by a smooth non-rigid map.
        let bp =
            Blueprint::parse("#######..\n#########\n###..####\n###..####\n#########\n.######..\n")
                .unwrap();
        let body = BodyBuilder::blueprint(&bp)
            .spacing(6.0)
            .masses(
                (0..bp.particle_count())
                    .map(|i| 1.0 + (i % 3) as f32)
                    .collect(),
            )
            .build()
            .unwrap();
        let positions: Vec<Vec2> = body
            .positions()
            .iter()
            .map(|p| Vec2::new(p.x + 0.02 * p.y * p.y, p.y + 3.0 * (p.x * 0.1).sin()))
            .collect();
        let lattice = body.lattice().unwrap();
        let sp = glam::DMat2::from_cols_array(&[1.2, 0.05, 0.05, 1.0 / 1.2]);
        for w in 1..=3 {
            let mut fast = Regions::<Dim2>::on_lattice(body.rest(), lattice, w).unwrap();
            let mut slow = Regions::<Dim2>::lattice_as_clusters(body.rest(), lattice, w);
            for plastic in [None, Some(sp)] {
                let mut a = vec![Vec2::ZERO; body.len()];
                let mut b = vec![Vec2::ZERO; body.len()];
                let r = Vec2::new(1.0, -2.0);
                fast.write_goals(&positions, body.rest(), plastic, r, &mut a);
                slow.write_goals(&positions, body.rest(), plastic, r, &mut b);
                for (i, (ga, gb)) in a.iter().zip(&b).enumerate() {
                    assert!(
                        (*ga - *gb).length() < 1e-4,
                        "w {w} particle {i}: {ga} vs {gb}"
                    );
                }
                // Mass-weighted, the goals pull the body nowhere.
                let pull: glam::DVec2 = (0..body.len())
                    .map(|i| (a[i] - positions[i]).as_dvec2() * f64::from(body.rest().mass(i)))
                    .sum();
                assert!(pull.length() < 1e-3, "w {w}: net pull {pull}");
            }
        }
    }

    #[test]
    fn box_sums_match_brute_force_for_every_width() {
        let dims = [7, 5, 1];
        let data: Vec<f64> = (0..35).map(|i| ((i * 37) % 11) as f64 - 3.0).collect();
        for w in 1..=5 {
            let mut fast = data.clone();
            box_sum(&mut fast, 1, dims, 2, w, &mut Vec::new());
            for y in 0..5i64 {
                for x in 0..7i64 {
                    let mut s = 0.0;
                    for yy in (y - w as i64).max(0)..=(y + w as i64).min(4) {
                        for xx in (x - w as i64).max(0)..=(x + w as i64).min(6) {
                            s += data[(yy * 7 + xx) as usize];
                        }
                    }
                    assert!(
                        (fast[(y * 7 + x) as usize] - s).abs() < 1e-9,
                        "w {w} at {x},{y}"
                    );
                }
            }
        }
    }
}
