//! Lane kernels: the two hottest loops of the continuous mode.
//!
//! # Design
//!
//! Positions, velocities, goals and rest offsets are interleaved (`x0 y0 x1 y1 …`). Element-wise
//! loops vectorise on that layout as they are (see `dynamics::integrate`); the loops here also mix a
//! particle's components — `T q` for the goals, `Σ x qᵀ` for the fit. They work on blocks of
//! [`W2`] = 8 floats (4 particles) in 2D and [`W`] = 12 floats (4 particles) in 3D — small enough
//! that every block array stays in SSE registers — and never de-interleave: the component `s` places
//! further along in the same particle is a fixed permutation of the block, `partner(j, s)`, so
//! `(T q)[j] = Σₛ Tₛ[j] · q[partner(j, s)]` with `Tₛ[j] = T[j mod N][(j + s) mod N]` spread into
//! block-long patterns once per step. The blocks have constant size, the compiler unrolls the loops,
//! the permutations become shuffles and the arithmetic 4-wide SIMD on any x86-64 or aarch64
//! baseline. The code is the same for 2 and 3 components; `N` is a const parameter.
//!
//! # Basis terms
//!
//! Goals are `T b(q) + c` for a basis `b` of `F` terms: the rest offset itself (`F = N`, rigid and
//! linear goals) or the quadratic basis of Müller et al. 2005 (`F` = 5 in 2D, 9 in 3D: the offset,
//! its squares, its cross products, each centred on its mean over the body). Every term is again a
//! lane pattern of the block — *feature* `f` of lane `j` (component `a = j mod N`) is term
//! [`column()`]`(f, a)` of its particle: `q[partner(j, s)]`, its square, or its product with the next
//! component `q[partner(j, s)] · q[partner(j, s + 1)]`, which at lane `a` is the cross term of the
//! pair `(a + s, a + s + 1)`. So the quadratic goals need no stored basis and no de-interleaving:
//! `(T b)[j] = Σ_f T[a][column(f, a)] · feature_f[j]`, and the fit's sums `Σ (x − r) bᵀ` add
//! `d[j] · feature_f[j]` lane by lane, to be put in their columns once per chunk.
//!
//! The moment sums are taken relative to a reference point near the centre of mass (the previous
//! fit's), so the summands are offsets, not coordinates far from the origin. [`FLUSH`] blocks are
//! summed in f32 lanes, then added to f64 totals: f32 arithmetic at SIMD width, with the error of a
//! short sum of small terms per flush, while a million particles still add up in f64.

// The kernels index several block arrays with one lane index on purpose: that is the shape the
// compiler vectorises.
#![allow(clippy::needless_range_loop)]

use crate::dim::MAX_QUAD_TERMS;

/// Floats per block: a multiple of 2, 3 and 4.
pub(crate) const W: usize = 12;

/// Floats per block in 2D: 8 keeps every block array in SSE registers.
pub(crate) const W2: usize = 8;

/// The most basis terms a kernel evaluates per particle (the 3D quadratic basis).
pub(crate) const MAX_TERMS: usize = MAX_QUAD_TERMS;

/// Blocks summed in f32 before they are added to the f64 moment totals.
const FLUSH: usize = 16;

#[inline(always)]
const fn partner(j: usize, s: usize, n: usize) -> usize {
    j - j % n + (j % n + s) % n
}

/// The basis term that feature `f` is at a lane of component `a`, for `n` components: the offset's
/// component `a + f`; for `f` in `n..2n` the square of component `a + f − n`; past that the cross
/// term starting at component `a + f − 2n` (in 2D the one cross term `xy`, at every lane). Terms are
/// numbered as [`crate::dim::Dim::quad_basis`] orders them: the offset, the squares, then `xy`,
/// `yz`, `zx`.
pub(crate) const fn column(f: usize, a: usize, n: usize) -> usize {
    if f < n {
        (a + f) % n
    } else if f < 2 * n {
        n + (a + f - n) % n
    } else {
        let cross = if n == 2 { 1 } else { 3 };
        2 * n + (a + f - 2 * n) % cross
    }
}

/// `partner(j, s, N)` for every lane `j` of a block of `B` and shift `s`, as a table: the loops index
/// it with constants, so no lane index needs a division by `N` at run time (which for `N = 3` the
/// compiler would otherwise emit in the hot loop). Lanes of a block's first particle are also the
/// lanes of a lone particle (a tail), so the same table serves both.
const fn partners<const N: usize, const B: usize>() -> [[usize; B]; 3] {
    let mut out = [[0usize; B]; 3];
    let mut s = 0;
    while s < 3 {
        let mut j = 0;
        while j < B {
            out[s][j] = partner(j, s % N, N);
            j += 1;
        }
        s += 1;
    }
    out
}

/// The basis terms' means (zero for the offset's own terms), in the lane pattern of each feature:
/// `mean[f][j]` is the mean of term [`column()`]`(f, j mod N)`.
#[derive(Copy, Clone, Debug)]
pub(crate) struct BasisMean {
    mean: [[f32; W]; MAX_TERMS],
}

impl BasisMean {
    /// The pattern of `means` (indexed by term, in the basis' order) for `n` components.
    pub(crate) fn new(n: usize, means: &[f32; MAX_TERMS]) -> Self {
        let mut mean = [[0.0f32; W]; MAX_TERMS];
        for (f, row) in mean.iter_mut().enumerate() {
            for (j, m) in row.iter_mut().enumerate() {
                let c = column(f, j % n, n);
                *m = if c < MAX_TERMS { means[c] } else { 0.0 };
            }
        }
        Self { mean }
    }

    /// No offsets to subtract: the basis of the rest offset alone (`F = N`).
    pub(crate) fn none() -> Self {
        Self {
            mean: [[0.0; W]; MAX_TERMS],
        }
    }
}

/// The offset's own features, `q[partner(j, s)]` for shifts `s < N`, of the first `L` lanes of
/// `q` (a block, `L = B`, or a lone particle, `L = N`), loaded straight from memory. The quadratic
/// features are products of these, `q_s q_s` and `q_s q_(s+1)`, and are never stored: the goals
/// and the sums take them as they go (see [`transform`] and `LaneSums::add`).
#[inline(always)]
fn shifts<const N: usize, const B: usize, const L: usize>(q: &[f32]) -> [[f32; B]; N] {
    let p = const { partners::<N, B>() };
    let q = &q[..L];
    let mut out = [[0.0f32; B]; N];
    for s in 0..N {
        for j in 0..L {
            out[s][j] = q[p[s][j]];
        }
    }
    out
}

/// What the goal-and-integrate kernel needs, spread into block patterns.
#[derive(Copy, Clone, Debug)]
pub(crate) struct GoalStep {
    /// `coef[f][j] = T[a][column(f, a)]`, `a = j mod N`.
    coef: [[f32; W]; MAX_TERMS],
    /// The basis terms' means (in `LaneSums::finish`'s correction of the sums).
    mean: BasisMean,
    /// `K[j] = Σ_f T[a][column(f, a)] · m_f`: what centring the quadratic terms on their means `m`
    /// takes off the goals.
    offset: [f32; W],
    centre: [f32; W],
    accel_h: [f32; W],
    pull: f32,
    keep: f32,
    h: f32,
    tol_position2: f32,
    tol_velocity2: f32,
    /// The rigid motion's share of the new velocity, `u = lin + Ω̃ (x − c)`, if any: `lin` per lane,
    /// and `Ω̃`'s coefficients in the pattern of `coef`.
    rigid: Option<([f32; W], [[f32; W]; 3])>,
}

/// The part of the damped velocity that follows the rigid motion (see `dynamics::integrate`):
/// `lin` is added to every particle, `spin` (an `N × N` matrix, row-major) times its offset from
/// the centre.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) struct RigidShare {
    pub lin: [f32; 3],
    pub spin: [[f32; 3]; 3],
}

/// The goal transform of a step: `N` rows of `T` over the basis' terms (the first `N` for rigid and
/// linear goals, all of [`crate::dim::Dim::QUAD_TERMS`] for quadratic ones), and the terms' means.
#[derive(Copy, Clone, Debug)]
pub(crate) struct GoalRows {
    /// `rows[r][t]`: row `r`, term `t`.
    pub rows: [[f32; MAX_TERMS]; 3],
    /// The mean of every term over the body, subtracted before `T` applies (zero for the offset's own
    /// terms).
    pub mean: [f32; MAX_TERMS],
}

/// `rows` spread into feature patterns: `out[f][j] = rows[a][column(f, a)]` for `f < terms`.
fn pattern(n: usize, terms: usize, rows: &[[f32; MAX_TERMS]; 3]) -> [[f32; W]; MAX_TERMS] {
    let mut coef = [[0.0f32; W]; MAX_TERMS];
    for (f, row) in coef.iter_mut().enumerate().take(terms) {
        for (j, c) in row.iter_mut().enumerate() {
            *c = rows[j % n][column(f, j % n, n)];
        }
    }
    coef
}

impl GoalStep {
    /// The step constants for `n` components and `terms` basis terms (`n` or the quadratic basis'
    /// count): the goal transform `t`, centre `c`, `h a` per axis.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        n: usize,
        terms: usize,
        t: &GoalRows,
        centre: [f32; 3],
        accel_h: [f32; 3],
        pull: f32,
        keep: f32,
        h: f32,
        tol_position2: f32,
        tol_velocity2: f32,
        rigid: Option<RigidShare>,
    ) -> Self {
        let coef = pattern(n, terms, &t.rows);
        let mean = BasisMean::new(n, &t.mean);
        let offset = std::array::from_fn(|j| {
            (n..terms)
                .map(|f| f64::from(coef[f][j]) * f64::from(mean.mean[f][j]))
                .sum::<f64>() as f32
        });
        Self {
            coef,
            mean,
            offset,
            centre: std::array::from_fn(|j| centre[j % n]),
            accel_h: std::array::from_fn(|j| accel_h[j % n]),
            pull,
            keep,
            h,
            tol_position2,
            tol_velocity2,
            rigid: rigid.map(|r| {
                let mut spin = [[0.0f32; MAX_TERMS]; 3];
                for (row, from) in spin.iter_mut().zip(r.spin) {
                    row[..3].copy_from_slice(&from);
                }
                let spin = pattern(n, n, &spin);
                (
                    std::array::from_fn(|j| r.lin[j % n]),
                    [spin[0], spin[1], spin[2]],
                )
            }),
        }
    }
}

/// Moment sums of a run of particles relative to a reference point `r`: `Σ (x − r)` and
/// `Σ (x − r) bᵀ` (row-major, one column per basis term: the first `N` are `Σ (x − r) qᵀ`), uniform
/// mass.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub(crate) struct MomentSums {
    pub sum_x: [f64; 3],
    pub sum_xq: [[f64; MAX_TERMS]; 3],
}

/// `T b(q)` of the first `L` lanes of a block, from its shifted offsets `qs`. Per lane,
/// `Σ_s q_s (T_lin + T_sq q_s + T_cross q_(s+1)) − K`: the quadratic terms' means are folded into the
/// constant `K = Σ T_f m_f` (`GoalStep::offset`), so the centred basis is never formed.
#[inline(always)]
fn transform<const N: usize, const B: usize, const F: usize, const L: usize>(
    qs: &[[f32; B]; N],
    k: &GoalStep,
    tq: &mut [f32; B],
) {
    for j in 0..L {
        let mut acc = 0.0;
        for s in 0..N {
            let mut coef = k.coef[s][j];
            if F > N {
                coef += k.coef[N + s][j] * qs[s][j];
                if s < F - 2 * N {
                    coef += k.coef[2 * N + s][j] * qs[(s + 1) % N][j];
                }
            }
            acc += coef * qs[s][j];
        }
        tq[j] = if F > N { acc - k.offset[j] } else { acc };
    }
}

/// The update of one block, given `T q`; returns whether some particle is outside a tolerance.
#[inline(always)]
fn update_block<const N: usize, const B: usize, const L: usize, const RIGID: bool>(
    x: &mut [f32],
    v: &mut [f32],
    g: &mut [f32],
    tq: &[f32; B],
    k: &GoalStep,
) -> bool {
    let mut left2 = [0.0f32; B];
    let mut speed2 = [0.0f32; B];
    let (x, v, g) = (&mut x[..L], &mut v[..L], &mut g[..L]);
    // The rigid motion's share, u = lin + Ω̃ (x − c), from the positions before the update.
    let mut u = [0.0f32; B];
    if let (true, Some((lin, spin))) = (RIGID, &k.rigid) {
        let mut rel = [0.0f32; B];
        for j in 0..L {
            rel[j] = x[j] - k.centre[j];
        }
        u[..L].copy_from_slice(&lin[..L]);
        let p = const { partners::<N, B>() };
        for s in 1..N {
            for j in 0..L {
                u[j] += spin[s][j] * rel[p[s][j]];
            }
        }
    }
    for j in 0..L {
        // Relative coordinates: d = T q − (x − c), no rounding at the scale of the positions.
        let d = tq[j] - (x[j] - k.centre[j]);
        let mut nv = (v[j] + d * k.pull + k.accel_h[j]) * k.keep;
        if RIGID {
            nv += u[j];
        }
        let step = nv * k.h;
        let left = d - step;
        left2[j] = left * left;
        speed2[j] = nv * nv;
        g[j] = tq[j] + k.centre[j];
        x[j] += step;
        v[j] = nv;
    }
    // Per particle: the sum of its components' squares.
    let mut moving = 0u32;
    for j in (0..L).step_by(N) {
        let mut l2 = 0.0;
        let mut s2 = 0.0;
        for c in 0..N {
            l2 += left2[j + c];
            s2 += speed2[j + c];
        }
        moving |= u32::from(l2 > k.tol_position2) | u32::from(s2 > k.tol_velocity2);
    }
    moving != 0
}

/// Lane-wise moment sums in the layout of a block: f32 lanes for the last few blocks, f64 lanes for
/// the rest (see the module docs).
struct LaneSums<const N: usize, const B: usize, const F: usize> {
    sx: [f32; B],
    sxq: [[f32; B]; F],
    blocks: usize,
    wide_x: [f64; B],
    wide_xq: [[f64; B]; F],
}

impl<const N: usize, const B: usize, const F: usize> LaneSums<N, B, F> {
    fn new() -> Self {
        Self {
            sx: [0.0; B],
            sxq: [[0.0; B]; F],
            blocks: 0,
            wide_x: [0.0; B],
            wide_xq: [[0.0; B]; F],
        }
    }

    /// Adds one full block of positions `x` relative to `r` (in a block's pattern), with the rest
    /// offsets' shifts.
    #[inline(always)]
    fn add_block(&mut self, x: &[f32; B], r: &[f32; W], qs: &[[f32; B]; N]) {
        let mut d = [0.0f32; B];
        for j in 0..B {
            d[j] = x[j] - r[j];
        }
        for j in 0..B {
            self.sx[j] += d[j];
        }
        // `d q_s` for the offset's terms; the quadratic ones reuse it: `d q_s q_s` and
        // `d q_s q_(s+1)`, uncentred (their means are taken off once, in `finish`).
        for s in 0..N {
            let mut dq = [0.0f32; B];
            for j in 0..B {
                dq[j] = d[j] * qs[s][j];
                self.sxq[s][j] += dq[j];
            }
            if F > N {
                for j in 0..B {
                    self.sxq[N + s][j] += dq[j] * qs[s][j];
                }
                if s < F - 2 * N {
                    for j in 0..B {
                        self.sxq[2 * N + s][j] += dq[j] * qs[(s + 1) % N][j];
                    }
                }
            }
        }
        self.blocks += 1;
        if self.blocks == FLUSH {
            self.flush();
        }
    }

    fn flush(&mut self) {
        for j in 0..B {
            self.wide_x[j] += f64::from(self.sx[j]);
            self.sx[j] = 0.0;
            for f in 0..F {
                self.wide_xq[f][j] += f64::from(self.sxq[f][j]);
                self.sxq[f][j] = 0.0;
            }
        }
        self.blocks = 0;
    }

    /// The totals, per component and term, plus particles `tail_x − r`, `tail_q` taken one at a
    /// time.
    fn finish(
        mut self,
        tail_x: &[f32],
        tail_q: &[f32],
        r: &[f32; W],
        mean: &BasisMean,
    ) -> MomentSums {
        self.flush();
        let mut out = MomentSums::default();
        for j in 0..B {
            let a = j % N;
            out.sum_x[a] += self.wide_x[j];
            for f in 0..F {
                out.sum_xq[a][column(f, a, N)] += self.wide_xq[f][j];
            }
        }
        for (x, q) in tail_x.chunks_exact(N).zip(tail_q.chunks_exact(N)) {
            for a in 0..N {
                let xa = f64::from(x[a] - r[a]);
                out.sum_x[a] += xa;
                for f in 0..F {
                    let t = column(f, a, N);
                    out.sum_xq[a][t] += xa * f64::from(uncentred_term::<N>(q, t));
                }
            }
        }
        // The quadratic terms were summed uncentred: Σ d (b − m) = Σ d b − m Σ d.
        for a in 0..N {
            for f in N..F {
                out.sum_xq[a][column(f, a, N)] -= f64::from(mean.mean[f][a]) * out.sum_x[a];
            }
        }
        out
    }
}

/// Basis term `t` of one particle's rest offset `q`, not centred, with the arithmetic of the lanes.
fn uncentred_term<const N: usize>(q: &[f32], t: usize) -> f32 {
    if t < N {
        q[t]
    } else if t < 2 * N {
        q[t - N] * q[t - N]
    } else {
        let c = t - 2 * N;
        q[c] * q[(c + 1) % N]
    }
}

/// Goals `g = T b(q) + c` over `F` basis terms and one Euler step over a run of particles of `N`
/// components (`x.len()` a multiple of `N`). Returns 1 when some particle is not within the
/// tolerances afterwards, and — with `SUMS` — the moment sums of the *new* positions relative to
/// `c` over the same basis, which are what the next step's fit needs: the continuous mode then reads
/// the particles once per step instead of twice.
pub(crate) fn goals_step<const N: usize, const B: usize, const F: usize, const SUMS: bool>(
    x: &mut [f32],
    v: &mut [f32],
    q: &[f32],
    g: &mut [f32],
    k: &GoalStep,
) -> (u64, MomentSums) {
    if k.rigid.is_some() {
        goals_step_with::<N, B, F, SUMS, true>(x, v, q, g, k)
    } else {
        goals_step_with::<N, B, F, SUMS, false>(x, v, q, g, k)
    }
}

/// [`goals_step`], with or without the rigid motion's share of the velocity.
fn goals_step_with<
    const N: usize,
    const B: usize,
    const F: usize,
    const SUMS: bool,
    const RIGID: bool,
>(
    x: &mut [f32],
    v: &mut [f32],
    q: &[f32],
    g: &mut [f32],
    k: &GoalStep,
) -> (u64, MomentSums) {
    debug_assert!(B.is_multiple_of(N) && B <= W && F <= MAX_TERMS);
    let mut moving = false;
    let full = x.len() / B * B;
    let mut tq = [0.0f32; B];
    let mut sums = LaneSums::<N, B, F>::new();
    {
        let (xb, _) = x[..full].as_chunks_mut::<B>();
        let (vb, _) = v[..full].as_chunks_mut::<B>();
        let (qb, _) = q[..full].as_chunks::<B>();
        let (gb, _) = g[..full].as_chunks_mut::<B>();
        for (((x, v), q), g) in xb.iter_mut().zip(vb.iter_mut()).zip(qb).zip(gb.iter_mut()) {
            let qs = shifts::<N, B, B>(q);
            transform::<N, B, F, B>(&qs, k, &mut tq);
            moving |= update_block::<N, B, B, RIGID>(x, v, g, &tq, k);
            if SUMS {
                sums.add_block(x, &k.centre, &qs);
            }
        }
    }
    // The tail, one particle at a time.
    for start in (full..x.len()).step_by(N) {
        let end = start + N;
        let qs = shifts::<N, B, N>(&q[start..end]);
        transform::<N, B, F, N>(&qs, k, &mut tq);
        moving |= update_block::<N, B, N, RIGID>(
            &mut x[start..end],
            &mut v[start..end],
            &mut g[start..end],
            &tq,
            k,
        );
    }
    let sums = if SUMS {
        sums.finish(&x[full..], &q[full..], &k.centre, &k.mean)
    } else {
        MomentSums::default()
    };
    (u64::from(moving), sums)
}

/// `Σ (x − r)` and `Σ (x − r) bᵀ` over `F` basis terms (terms' means `mean`) for a run of particles
/// of `N` components, uniform mass.
pub(crate) fn moments<const N: usize, const B: usize, const F: usize>(
    x: &[f32],
    q: &[f32],
    mean: &BasisMean,
    r: [f32; 3],
) -> MomentSums {
    let rp: [f32; W] = std::array::from_fn(|j| r[j % N]);
    let mut sums = LaneSums::<N, B, F>::new();
    let full = x.len() / B * B;
    let (xb, _) = x[..full].as_chunks::<B>();
    let (qb, _) = q[..full].as_chunks::<B>();
    for (xb, qb) in xb.iter().zip(qb) {
        sums.add_block(xb, &rp, &shifts::<N, B, B>(qb));
    }
    sums.finish(&x[full..], &q[full..], &rp, mean)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The basis terms of `q` (`n` components) as the kernels number them, centred on `mean`.
    fn basis(q: &[f32], n: usize, terms: usize, mean: &[f32; MAX_TERMS]) -> Vec<f64> {
        let mut b: Vec<f32> = q.to_vec();
        if terms > n {
            b.extend(q.iter().map(|v| v * v));
            if n == 2 {
                b.push(q[0] * q[1]);
            } else {
                b.extend([q[0] * q[1], q[1] * q[2], q[2] * q[0]]);
            }
        }
        b.iter()
            .zip(mean)
            .map(|(&v, &m)| f64::from(v - m))
            .collect()
    }

    fn means(n: usize, terms: usize) -> [f32; MAX_TERMS] {
        std::array::from_fn(|t| {
            if t >= n && t < terms {
                40.0 + t as f32
            } else {
                0.0
            }
        })
    }

    fn sums_of<const N: usize, const F: usize>(x: &[f32], q: &[f32], r: [f32; 3]) -> MomentSums {
        let mean = BasisMean::new(N, &means(N, F));
        if N == 2 {
            moments::<N, W2, F>(x, q, &mean, r)
        } else {
            moments::<N, W, F>(x, q, &mean, r)
        }
    }

    fn check<const N: usize, const F: usize>() {
        let mean = means(N, F);
        for particles in [0usize, 1, 3, 4, 5, 9, 33, 500] {
            let x: Vec<f32> = (0..N * particles)
                .map(|i| (i as f32 * 0.7).sin() * 50.0 + 100.0)
                .collect();
            let q: Vec<f32> = (0..N * particles)
                .map(|i| (i as f32 * 1.3).cos() * 20.0)
                .collect();
            let reference = [100.0, 90.0, 80.0];
            let m = sums_of::<N, F>(&x, &q, reference);
            let mut want = MomentSums::default();
            let mut scale = 1.0f64;
            for i in 0..particles {
                let b = basis(&q[N * i..N * i + N], N, F, &mean);
                for a in 0..N {
                    let d = f64::from(x[N * i + a]) - f64::from(reference[a]);
                    want.sum_x[a] += d;
                    for (t, &bt) in b.iter().enumerate() {
                        want.sum_xq[a][t] += d * bt;
                        scale += (d * bt).abs();
                    }
                }
            }
            for a in 0..N {
                assert!(
                    (m.sum_x[a] - want.sum_x[a]).abs() < 1e-5 * scale,
                    "{N}D {F} terms, {particles}"
                );
                for t in 0..MAX_TERMS {
                    assert!(
                        (m.sum_xq[a][t] - want.sum_xq[a][t]).abs() < 1e-5 * scale,
                        "{N}D {F} terms, {particles}: row {a} term {t}"
                    );
                }
            }
        }
    }

    #[test]
    fn moments_match_a_plain_sum_for_any_length() {
        check::<2, 2>();
        check::<3, 3>();
    }

    #[test]
    fn quadratic_moments_match_a_plain_sum_for_any_length() {
        check::<2, 5>();
        check::<3, 9>();
    }

    #[test]
    fn every_term_has_one_feature_per_lane() {
        // At each component the features cover the basis' terms once each.
        for (n, terms) in [(2, 2), (2, 5), (3, 3), (3, 9)] {
            for a in 0..n {
                let mut cols: Vec<usize> = (0..terms).map(|f| column(f, a, n)).collect();
                cols.sort_unstable();
                assert_eq!(
                    cols,
                    (0..terms).collect::<Vec<_>>(),
                    "{n}D, {terms}, lane {a}"
                );
            }
        }
    }

    fn goals_match<const N: usize, const B: usize, const F: usize>(rows: [[f32; MAX_TERMS]; 3]) {
        let centre = [1.0, 2.0, 3.0];
        let mean = means(N, F);
        let t = GoalRows { rows, mean };
        let k = GoalStep::new(N, F, &t, centre, [0.0; 3], 0.0, 1.0, 1.0, 1.0, 1.0, None);
        // Four full blocks and a tail.
        let particles = 4 * B / N + 3;
        let q: Vec<f32> = (0..N * particles).map(|i| i as f32 * 0.37 - 7.0).collect();
        let mut x = vec![0.0f32; q.len()];
        let mut v = vec![0.0f32; q.len()];
        let mut g = vec![0.0f32; q.len()];
        goals_step::<N, B, F, false>(&mut x, &mut v, &q, &mut g, &k);
        for p in 0..particles {
            let b = basis(&q[N * p..N * p + N], N, F, &mean);
            for r in 0..N {
                let want: f64 = b
                    .iter()
                    .enumerate()
                    .map(|(c, &bc)| f64::from(rows[r][c]) * bc)
                    .sum::<f64>()
                    + f64::from(centre[r]);
                let tol = 1e-5 * (1.0 + want.abs());
                assert!(
                    (f64::from(g[N * p + r]) - want).abs() < tol,
                    "{N}D {F} terms: particle {p} row {r}: {} against {want}",
                    g[N * p + r]
                );
            }
        }
    }

    #[test]
    fn goal_transform_matches_the_matrix_product() {
        // T q for a 3D rotation-and-shear matrix, through the block patterns.
        let mut rows = [[0.0f32; MAX_TERMS]; 3];
        rows[0][..3].copy_from_slice(&[0.0, -1.0, 0.5]);
        rows[1][..3].copy_from_slice(&[1.0, 0.0, 0.0]);
        rows[2][..3].copy_from_slice(&[0.2, 0.0, 1.0]);
        goals_match::<3, W, 3>(rows);
        goals_match::<2, W2, 2>(rows);
    }

    #[test]
    fn quadratic_goals_match_the_matrix_product() {
        // Every term with a coefficient of its own, so that a term in the wrong column shows.
        let rows = std::array::from_fn(|r| std::array::from_fn(|t| 0.1 * (r * 9 + t) as f32 - 0.9));
        goals_match::<3, W, 9>(rows);
        goals_match::<2, W2, 5>(rows);
    }
}
