//! Which links break: the strain and bend tests, cuts and blades.
//!
//! # Design
//!
//! After every step of a world, each body with fracture limits tests all its unbroken links in
//! one pass: a link `[i, j]` is over its strain when `|x_j − x_i|² > (1 + s)² |Sp (q_j − q_i)|²`
//! (no square root unless it is), and, with the bend test on, over its bend when the rotations
//! of the regions of `i` and `j` differ by more than the limit (`cos θ = (tr(R_iᵀ R_j) − N + 2) / 2`).
//! A link over a limit scores the larger of stretch / strain and bend / limit. The pass runs on
//! fixed chunks of links (in parallel for large bodies); each chunk lists its candidates, and the
//! lists are joined in chunk order, sorted by score (highest first) and then by link index, and cut
//! to `max_breaks_per_step`: the same links break for any thread count.
//!
//! Cuts and blades are not limited: every link they cross breaks.
//!
//! **The screen.** A body that wobbles without breaking would pay for the whole pass every
//! step. The pass also finds the largest stretch ratio `ρ = max |x_j − x_i| / r` and the shortest
//! rest length `r_min`; a link's length changes by at most the travel of its two ends, so while
//! no particle has moved more than `(1 + s − ρ) r_min / 2` from where the pass saw it, no link
//! can have reached its limit and the pass is skipped — a pass over the positions instead of the
//! links. It is exact (the same links break as with a pass every step), and used without
//! plasticity (which changes rest lengths) and without the bend test. A body wobbling harder than
//! that fails the check every step; after 1, 2, 3, 4 failures in a row the next 1, 3, 7, 15 steps
//! go straight to the pass, without the check or the copy of the positions it needs.
//!
//! **Runs.** On a lattice the links of one direction along a row join particles `i + t` and
//! `i + o + t` at one rest length: the pass reads their ends as two contiguous slices, and the
//! largest square as an integer maximum of its bits (squares are never negative), which the
//! compiler vectorises. Point sets, plastic bodies and the bend test take the plain loop.

use crate::body::Body;
use crate::dim::Dim;
use crate::error::Error;
use crate::world::Obstacle;

use super::{Cut, Fracture, Links};

/// Runs per chunk of the strain test over runs (about 8192 links).
const RUNS_PER_CHUNK: usize = 8;

/// Runs from which the strain test goes parallel (about 32 768 links).
const RUNS_PARALLEL_MIN: usize = 32;

/// The end of a strain test: the screen's slack when nothing is over a limit; else the
/// `max_breaks_per_step` highest scores (ties by link index) break.
#[allow(clippy::too_many_arguments)]
fn finish<D: Dim>(
    links: &mut Links,
    scratch: &mut BreakScratch<D>,
    fracture: &Fracture,
    x: &[D::Vector],
    mut all: Vec<(f32, u32)>,
    stretch: f32,
    shortest: f32,
    screened: bool,
) -> usize {
    scratch.slack = 0.0;
    scratch.watch.clear();
    if all.is_empty() {
        // The next step checks the screen (no skip to run down): it needs the positions now.
        if screened && scratch.skip == 0 {
            // Each link's length moves by at most twice the farthest particle's travel: half
            // the way from the most stretched link's ratio to the limit, at the shortest link,
            // is how far particles may go before the next full pass. A little is kept back for
            // rounding.
            let limit = 1.0 + fracture.strain;
            let room = (limit - stretch.sqrt() - 1e-5 * limit) * shortest.sqrt();
            scratch.slack = (0.5 * room).max(0.0);
            scratch.watch.extend_from_slice(x);
        }
        return 0;
    }
    all.sort_unstable_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    all.truncate(fracture.max_breaks_per_step as usize);
    let chosen = &mut scratch.chosen;
    chosen.clear();
    chosen.extend(all.iter().map(|&(_, k)| k));
    chosen.sort_unstable();
    links.break_at(chosen)
}

/// What one chunk of the strain test found.
#[derive(Clone, Debug)]
struct Pass {
    /// `(score, link)` of the links over a limit: the link as its index and 0, or (from runs) as
    /// its two particles.
    over: Vec<(f32, (u32, u32))>,
    /// The largest `(length / rest length)²`.
    stretch: f32,
    /// The smallest rest length².
    shortest: f32,
}

impl Default for Pass {
    fn default() -> Self {
        Self {
            over: Vec::new(),
            stretch: 0.0,
            shortest: f32::INFINITY,
        }
    }
}

/// The strain test's working space, kept between steps.
#[derive(Clone, Debug)]
pub(crate) struct BreakScratch<D: Dim> {
    /// Per chunk of links, what the pass found; per chunk of runs.
    chunks: Vec<Pass>,
    run_chunks: Vec<Pass>,
    /// The chosen links, by index.
    chosen: Vec<u32>,
    /// The positions at the last full pass, and how far a particle may move from them before the
    /// next (0: pass at the next step).
    watch: Vec<D::Vector>,
    slack: f32,
    /// Per chunk, the farthest move² since the last pass (its bits: see the pass).
    moved: Vec<u32>,
    /// Checks of the screen that failed in a row (at most 4), and steps left to pass over the
    /// links without one: 1, 3, 7, 15 after 1, 2, 3, 4 failures.
    misses: u32,
    skip: u32,
}

impl<D: Dim> Default for BreakScratch<D> {
    fn default() -> Self {
        Self {
            chunks: Vec::new(),
            run_chunks: Vec::new(),
            chosen: Vec::new(),
            watch: Vec::new(),
            slack: 0.0,
            moved: Vec::new(),
            misses: 0,
            skip: 0,
        }
    }
}

impl<D: Dim> BreakScratch<D> {
    /// Heap bytes held.
    pub(crate) fn heap_bytes(&self) -> usize {
        (self.chunks.capacity() + self.run_chunks.capacity()) * std::mem::size_of::<Pass>()
            + self.chosen.capacity() * 4
            + self.watch.capacity() * std::mem::size_of::<D::Vector>()
            + self.moved.capacity() * 4
    }

    /// Forgets the screen: the links or the particles changed (a cut, a split).
    pub(crate) fn forget(&mut self) {
        self.slack = 0.0;
        self.watch.clear();
        self.misses = 0;
        self.skip = 0;
    }
}

impl<D: Dim> Body<D> {
    /// The fracture limits, if the body breaks by itself.
    pub fn fracture(&self) -> Option<Fracture> {
        self.material.fracture
    }

    /// Gives the body fracture limits (`Some`: its links break past them, after every step of a
    /// [`World`](crate::World)), or takes them away (`None`: it breaks only where it is cut).
    /// Links it already lost stay broken.
    ///
    /// ```
    /// use softbody::{BodyBuilder, Builtin, Dim2, Mode, World};
    /// use softbody::fracture::Fracture;
    /// let mut bar = BodyBuilder::<Dim2>::builtin(Builtin::Rectangle { width: 12, height: 2 }).unwrap()
    ///     .mode(Mode::Continuous).build().unwrap();
    /// bar.set_fracture(Some(Fracture::new(0.3, 0.0, 64, 2).unwrap())).unwrap();
    /// // Pull the two ends apart fast: the middle tears.
    /// let v: Vec<_> = bar.positions().iter().map(|p| [p.x.signum() * 400.0, 0.0].into()).collect();
    /// bar.set_velocities(&v).unwrap();
    /// let mut world = World::new(0.02).unwrap();
    /// world.add(bar);
    /// for _ in 0..20 {
    ///     world.step().unwrap();
    /// }
    /// assert!(world.bodies().len() >= 2, "in pieces");
    /// ```
    ///
    /// # Errors
    /// As [`Fracture::validate`]; the body is unchanged.
    pub fn set_fracture(&mut self, fracture: Option<Fracture>) -> Result<(), Error> {
        if let Some(f) = &fracture {
            f.validate()?;
            self.ensure_links();
        }
        self.material.fracture = fracture;
        self.scratch.breaks.forget();
        Ok(())
    }

    /// The body's links, once it has them (with fracture limits, or after its first cut).
    pub fn links(&self) -> Option<&Links> {
        self.links.as_deref()
    }

    /// Links broken over the body's life (see [`Links::broken_total`]; 0 for a body that never
    /// had links).
    pub fn broken_links(&self) -> u64 {
        self.links.as_ref().map_or(0, |l| l.broken_total())
    }

    /// Builds the links if the body has none yet.
    pub(crate) fn ensure_links(&mut self) {
        if self.links.is_none() {
            let links = match &self.lattice {
                Some(l) => Links::on_lattice(l, D::N),
                None => Links::near::<D>(self.rest.offsets(), self.link_reach()),
            };
            self.links = Some(Box::new(links.measured::<D>(self.rest.offsets())));
        }
    }

    /// The rest distance within which two particles of the body are linked: a little over √N
    /// spacings on a lattice (its neighbours, corners included), [`POINT_REACH`] spacings in a
    /// point set. [`Links::near`] with it gives the body's links from its rest positions.
    ///
    /// [`POINT_REACH`]: super::links::POINT_REACH
    pub fn link_reach(&self) -> f32 {
        match &self.lattice {
            Some(_) => (D::N as f32).sqrt() * 1.01 * self.spacing,
            None => super::links::POINT_REACH[D::N - 2] * self.spacing,
        }
    }

    /// Breaks the links past the body's fracture limits, at most
    /// [`Fracture::max_breaks_per_step`], the most strained first; returns how many broke. A
    /// [`World`](crate::World) does this after every step; then [`Body::split`] gives the pieces.
    pub fn break_links(&mut self) -> usize {
        let (Some(fracture), Some(links)) = (self.material.fracture, self.links.as_deref_mut())
        else {
            return 0;
        };
        let x = &self.particles.positions;
        let q = self.rest.offsets();
        let plastic = self
            .material
            .plasticity
            .is_some()
            .then(|| D::narrow_matrix(self.fit.plastic));
        let bend = self
            .regions
            .as_deref()
            .filter(|_| fracture.rotation > 0.0)
            .map(|r| (r, libm::cos(f64::from(fracture.rotation))));
        let scratch = &mut self.scratch.breaks;
        // The screen (see the module docs): with fixed rest lengths and no bend test, no link
        // can have reached its limit while no particle has moved `slack` since the last pass.
        let screened = plastic.is_none() && bend.is_none();
        if scratch.skip > 0 {
            // The last checks failed: a body wobbling harder than the slack is passed over
            // without them for a few steps.
            scratch.skip -= 1;
        } else if screened && scratch.watch.len() == x.len() && scratch.slack > 0.0 {
            let snapshot = &scratch.watch;
            crate::parallel::map_chunks(x.len(), &mut scratch.moved, |s, e| {
                x[s..e]
                    .iter()
                    .zip(&snapshot[s..e])
                    .map(|(&a, &b)| D::length_squared(a - b).to_bits())
                    .fold(0u32, u32::max)
            });
            let moved = f32::from_bits(scratch.moved.iter().copied().fold(0u32, u32::max));
            if moved < scratch.slack * scratch.slack {
                scratch.misses = 0;
                return 0;
            }
            scratch.misses = (scratch.misses + 1).min(4);
            scratch.skip = (1 << scratch.misses) - 1;
        }
        let k2 = (1.0 + fracture.strain) * (1.0 + fracture.strain);
        if plastic.is_none() && bend.is_none() {
            links.build_runs::<D>(q);
        }
        if let Some(runs) = links.runs().filter(|_| plastic.is_none() && bend.is_none()) {
            // Runs of one direction and rest length: each link's two ends are two contiguous
            // slices of the positions, and the loop has no branch.
            crate::parallel::fill_chunks(
                runs.len(),
                RUNS_PER_CHUNK,
                RUNS_PARALLEL_MIN,
                &mut scratch.run_chunks,
                |s, e, pass: &mut Pass| {
                    pass.over.clear();
                    pass.stretch = 0.0;
                    pass.shortest = f32::INFINITY;
                    for run in &runs[s..e] {
                        let (a, len) = (run.first as usize, run.len as usize);
                        let b = a + run.offset as usize;
                        let (from, to) = (&x[a..a + len], &x[b..b + len]);
                        // Squares are never negative, so their bits order as they do: an integer
                        // maximum, which vectorises (a float one, minding NaN, does not).
                        let most = f32::from_bits(
                            from.iter()
                                .zip(to)
                                .map(|(&p, &q)| D::length_squared(q - p).to_bits())
                                .fold(0u32, u32::max),
                        ) * run.inv_rest2;
                        pass.stretch = if most > pass.stretch {
                            most
                        } else {
                            pass.stretch
                        };
                        let r2 = 1.0 / run.inv_rest2;
                        pass.shortest = if r2 < pass.shortest {
                            r2
                        } else {
                            pass.shortest
                        };
                        if most > k2 {
                            for (t, (&p, &q)) in from.iter().zip(to).enumerate() {
                                let ratio = D::length_squared(q - p) * run.inv_rest2;
                                if ratio > k2 {
                                    pass.over.push((
                                        (ratio.sqrt() - 1.0) / fracture.strain,
                                        ((a + t) as u32, (b + t) as u32),
                                    ));
                                }
                            }
                        }
                    }
                },
            );
            let mut all: Vec<(f32, u32)> = Vec::new();
            let (mut stretch, mut shortest) = (0.0f32, f32::INFINITY);
            for c in &scratch.run_chunks {
                for &(score, (i, j)) in &c.over {
                    let k = links.index_of(i, j).expect("a run's link is unbroken");
                    all.push((score, k as u32));
                }
                stretch = stretch.max(c.stretch);
                shortest = shortest.min(c.shortest);
            }
            return finish(links, scratch, &fracture, x, all, stretch, shortest, true);
        }
        let pairs = links.pairs();
        let (inv_rest2, shortest2) = (links.inv_rest2(), links.shortest2());
        crate::parallel::map_chunks(pairs.len(), &mut scratch.chunks, |s, e| {
            let mut pass = Pass::default();
            let chunk = &pairs[s..e];
            if plastic.is_none() && bend.is_none() {
                // The common case, in blocks: every link's stretch ratio `|x_j − x_i|² / r²`
                // (its rest length kept, so no division) into a small array, no branch; the
                // block's largest; and only in a block with one over the limit, which.
                const BLOCK: usize = 64;
                let inv = &inv_rest2[s..e];
                let mut stretch = 0.0f32;
                let mut ratio = [0.0f32; BLOCK];
                for (b, (block, inv)) in chunk.chunks(BLOCK).zip(inv.chunks(BLOCK)).enumerate() {
                    let mut most = 0.0f32;
                    for ((r, &[i, j]), &inv) in ratio.iter_mut().zip(block).zip(inv) {
                        *r = D::length_squared(x[j as usize] - x[i as usize]) * inv;
                        most = if *r > most { *r } else { most };
                    }
                    stretch = if most > stretch { most } else { stretch };
                    if most > k2 {
                        for (k, &r) in ratio[..block.len()].iter().enumerate() {
                            if r > k2 {
                                let index = s + b * BLOCK + k;
                                pass.over
                                    .push(((r.sqrt() - 1.0) / fracture.strain, (index as u32, 0)));
                            }
                        }
                    }
                }
                pass.stretch = stretch;
                pass.shortest = shortest2;
                return pass;
            }
            for (k, &[i, j]) in chunk.iter().enumerate() {
                let (i, j) = (i as usize, j as usize);
                let d = x[j] - x[i];
                let r = match plastic {
                    Some(sp) => sp * (q[j] - q[i]),
                    None => q[j] - q[i],
                };
                let (d2, r2) = (D::length_squared(d), D::length_squared(r));
                let ratio = d2 / r2;
                pass.stretch = pass.stretch.max(ratio);
                pass.shortest = pass.shortest.min(r2);
                let mut score = 0.0f32;
                if d2 > k2 * r2 {
                    score = (ratio.sqrt() - 1.0) / fracture.strain;
                }
                if let Some((regions, cos_limit)) = bend {
                    let ri = D::rotation_matrix(regions.rotation_at(i));
                    let rj = D::rotation_matrix(regions.rotation_at(j));
                    let trace: f64 = (0..D::N)
                        .map(|a| {
                            (0..D::N)
                                .map(|b| D::dmat_get(ri, b, a) * D::dmat_get(rj, b, a))
                                .sum::<f64>()
                        })
                        .sum();
                    let cos = ((trace - (D::N as f64 - 2.0)) * 0.5).clamp(-1.0, 1.0);
                    if cos < cos_limit {
                        let angle = libm::acos(cos) as f32;
                        score = score.max(angle / fracture.rotation);
                    }
                }
                if score > 0.0 {
                    pass.over.push((score, ((s + k) as u32, 0)));
                }
            }
            pass
        });
        let mut all: Vec<(f32, u32)> = Vec::new();
        let (mut stretch, mut shortest) = (0.0f32, f32::INFINITY);
        for c in &scratch.chunks {
            all.extend(c.over.iter().map(|&(score, (k, _))| (score, k)));
            stretch = stretch.max(c.stretch);
            shortest = shortest.min(c.shortest);
        }
        finish(
            links, scratch, &fracture, x, all, stretch, shortest, screened,
        )
    }

    /// Breaks every link of the body that crosses `cut` (building the links first if the body has
    /// none); returns how many broke. [`Body::split`] then gives the pieces.
    pub fn cut(&mut self, cut: &Cut<D>) -> usize {
        self.ensure_links();
        let x = &self.particles.positions;
        let links = self.links.as_deref_mut().expect("built above");
        let broke = links.break_where(|[i, j]| cut.crosses(x[i as usize], x[j as usize]));
        self.scratch.breaks.forget();
        broke
    }

    /// Breaks every link that the blade `obstacle` passes through; returns how many broke.
    pub(crate) fn cut_by(&mut self, obstacle: &Obstacle<D>) -> usize {
        let x = &self.particles.positions;
        let Some(links) = self.links.as_deref_mut() else {
            return 0;
        };
        let broke = links.break_where(|[i, j]| obstacle.separates(x[i as usize], x[j as usize]));
        if broke > 0 {
            self.scratch.breaks.forget();
        }
        broke
    }
}
