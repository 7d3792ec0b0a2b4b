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
//! The moment sums are taken relative to a reference point near the centre of mass (the previous
//! fit's), so the summands are offsets, not coordinates far from the origin. [`FLUSH`] blocks are
//! summed in f32 lanes, then added to f64 totals: f32 arithmetic at SIMD width, with the error of a
//! short sum of small terms per flush, while a million particles still add up in f64.

// The kernels index several block arrays with one lane index on purpose: that is the shape the
// compiler vectorises.
#![allow(clippy::needless_range_loop)]

/// Floats per block: a multiple of 2, 3 and 4.
pub(crate) const W: usize = 12;

/// Floats per block in 2D: 8 keeps every block array in SSE registers.
pub(crate) const W2: usize = 8;

/// Blocks summed in f32 before they are added to the f64 moment totals.
const FLUSH: usize = 16;

#[inline(always)]
const fn partner(j: usize, s: usize, n: usize) -> usize {
    j - j % n + (j % n + s) % n
}

/// `partner(j, s, N)` for every lane `j` of a block of `B` and shift `s`, as a table: the loops index
/// it with constants, so no lane index needs a division by `N` at run time (which for `N = 3` the
/// compiler would otherwise emit in the hot loop).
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

/// What the goal-and-integrate kernel needs, spread into block patterns.
#[derive(Copy, Clone, Debug)]
pub(crate) struct GoalStep {
    /// `coef[s][j] = T[j mod N][(j + s) mod N]`.
    coef: [[f32; W]; 3],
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

impl GoalStep {
    /// The step constants for `n` components: row-major `rows` of `T`, centre `c`, `h a` per axis.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        n: usize,
        rows: [[f32; 3]; 3],
        centre: [f32; 3],
        accel_h: [f32; 3],
        pull: f32,
        keep: f32,
        h: f32,
        tol_position2: f32,
        tol_velocity2: f32,
        rigid: Option<RigidShare>,
    ) -> Self {
        let pattern = |rows: [[f32; 3]; 3]| {
            let mut coef = [[0.0f32; W]; 3];
            for (s, row) in coef.iter_mut().enumerate().take(n) {
                for (j, c) in row.iter_mut().enumerate() {
                    *c = rows[j % n][(j % n + s) % n];
                }
            }
            coef
        };
        let coef = pattern(rows);
        Self {
            coef,
            centre: std::array::from_fn(|j| centre[j % n]),
            accel_h: std::array::from_fn(|j| accel_h[j % n]),
            pull,
            keep,
            h,
            tol_position2,
            tol_velocity2,
            rigid: rigid.map(|r| (std::array::from_fn(|j| r.lin[j % n]), pattern(r.spin))),
        }
    }
}

/// Moment sums of a run of particles relative to a reference point `r`: `Σ (x − r)` and
/// `Σ (x − r) qᵀ` (row-major), uniform mass.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub(crate) struct MomentSums {
    pub sum_x: [f64; 3],
    pub sum_xq: [[f64; 3]; 3],
}

/// `T q` of one block (or a shorter tail).
#[inline(always)]
fn transform<const N: usize, const B: usize>(q: &[f32], k: &GoalStep, tq: &mut [f32; B]) {
    if q.len() == B {
        let p = const { partners::<N, B>() };
        for j in 0..B {
            let mut acc = 0.0;
            for s in 0..N {
                acc += k.coef[s][j] * q[p[s][j]];
            }
            tq[j] = acc;
        }
    } else {
        for j in 0..q.len() {
            let mut acc = 0.0;
            for s in 0..N {
                acc += k.coef[s][j] * q[partner(j, s, N)];
            }
            tq[j] = acc;
        }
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
        if L == B {
            let p = const { partners::<N, B>() };
            for s in 1..N {
                for j in 0..B {
                    u[j] += spin[s][j] * rel[p[s][j]];
                }
            }
        } else {
            for s in 1..N {
                for j in 0..L {
                    u[j] += spin[s][j] * rel[partner(j, s, N)];
                }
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
struct LaneSums<const N: usize, const B: usize> {
    sx: [f32; B],
    sxq: [[f32; B]; 3],
    blocks: usize,
    wide_x: [f64; B],
    wide_xq: [[f64; B]; 3],
}

impl<const N: usize, const B: usize> LaneSums<N, B> {
    fn new() -> Self {
        Self {
            sx: [0.0; B],
            sxq: [[0.0; B]; 3],
            blocks: 0,
            wide_x: [0.0; B],
            wide_xq: [[0.0; B]; 3],
        }
    }

    /// Adds one full block: offsets `d = x − r` and rest offsets `q`.
    #[inline(always)]
    fn add(&mut self, d: &[f32; B], q: &[f32; B]) {
        for j in 0..B {
            self.sx[j] += d[j];
        }
        let p = const { partners::<N, B>() };
        for s in 0..N {
            for j in 0..B {
                self.sxq[s][j] += d[j] * q[p[s][j]];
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
            for s in 0..N {
                self.wide_xq[s][j] += f64::from(self.sxq[s][j]);
                self.sxq[s][j] = 0.0;
            }
        }
        self.blocks = 0;
    }

    /// The totals, per component, plus particles `tail_x − r`, `tail_q` taken one at a time.
    fn finish(mut self, tail_x: &[f32], tail_q: &[f32], r: &[f32; W]) -> MomentSums {
        self.flush();
        let mut out = MomentSums::default();
        for j in 0..B {
            let a = j % N;
            out.sum_x[a] += self.wide_x[j];
            for s in 0..N {
                out.sum_xq[a][(a + s) % N] += self.wide_xq[s][j];
            }
        }
        for i in 0..tail_x.len() / N {
            for a in 0..N {
                let xa = f64::from(tail_x[i * N + a] - r[a]);
                out.sum_x[a] += xa;
                for c in 0..N {
                    out.sum_xq[a][c] += xa * f64::from(tail_q[i * N + c]);
                }
            }
        }
        out
    }
}

/// Goals `g = T q + c` and one Euler step over a run of particles of `N` components (`x.len()` a
/// multiple of `N`). Returns 1 when some particle is not within the tolerances afterwards, and — with
/// `SUMS` — the moment sums of the *new* positions relative to `c`, which are what the next step's
/// fit needs: the continuous mode then reads the particles once per step instead of twice.
pub(crate) fn goals_step<const N: usize, const B: usize, const SUMS: bool>(
    x: &mut [f32],
    v: &mut [f32],
    q: &[f32],
    g: &mut [f32],
    k: &GoalStep,
) -> (u64, MomentSums) {
    if k.rigid.is_some() {
        goals_step_with::<N, B, SUMS, true>(x, v, q, g, k)
    } else {
        goals_step_with::<N, B, SUMS, false>(x, v, q, g, k)
    }
}

/// [`goals_step`], with or without the rigid motion's share of the velocity.
fn goals_step_with<const N: usize, const B: usize, const SUMS: bool, const RIGID: bool>(
    x: &mut [f32],
    v: &mut [f32],
    q: &[f32],
    g: &mut [f32],
    k: &GoalStep,
) -> (u64, MomentSums) {
    debug_assert!(B.is_multiple_of(N) && B <= W);
    let mut moving = false;
    let full = x.len() / B * B;
    let mut tq = [0.0f32; B];
    let mut sums = LaneSums::<N, B>::new();
    {
        let (xb, _) = x[..full].as_chunks_mut::<B>();
        let (vb, _) = v[..full].as_chunks_mut::<B>();
        let (qb, _) = q[..full].as_chunks::<B>();
        let (gb, _) = g[..full].as_chunks_mut::<B>();
        for (((x, v), q), g) in xb.iter_mut().zip(vb.iter_mut()).zip(qb).zip(gb.iter_mut()) {
            transform::<N, B>(q, k, &mut tq);
            moving |= update_block::<N, B, B, RIGID>(x, v, g, &tq, k);
            if SUMS {
                let mut d = [0.0f32; B];
                for j in 0..B {
                    d[j] = x[j] - k.centre[j];
                }
                sums.add(&d, q);
            }
        }
    }
    // The tail, one particle at a time.
    for start in (full..x.len()).step_by(N) {
        let end = start + N;
        transform::<N, B>(&q[start..end], k, &mut tq);
        moving |= update_block::<N, B, N, RIGID>(
            &mut x[start..end],
            &mut v[start..end],
            &mut g[start..end],
            &tq,
            k,
        );
    }
    let sums = if SUMS {
        sums.finish(&x[full..], &q[full..], &k.centre)
    } else {
        MomentSums::default()
    };
    (u64::from(moving), sums)
}

/// `Σ (x − r)` and `Σ (x − r) qᵀ` over a run of particles of `N` components, uniform mass.
pub(crate) fn moments<const N: usize, const B: usize>(
    x: &[f32],
    q: &[f32],
    r: [f32; 3],
) -> MomentSums {
    let rp: [f32; W] = std::array::from_fn(|j| r[j % N]);
    let mut sums = LaneSums::<N, B>::new();
    let full = x.len() / B * B;
    let (xb, _) = x[..full].as_chunks::<B>();
    let (qb, _) = q[..full].as_chunks::<B>();
    for (xb, qb) in xb.iter().zip(qb) {
        let mut d = [0.0f32; B];
        for j in 0..B {
            d[j] = xb[j] - rp[j];
        }
        sums.add(&d, qb);
    }
    sums.finish(&x[full..], &q[full..], &rp)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check<const N: usize>() {
        for particles in [0usize, 1, 3, 4, 5, 9, 33, 500] {
            let x: Vec<f32> = (0..N * particles)
                .map(|i| (i as f32 * 0.7).sin() * 50.0 + 100.0)
                .collect();
            let q: Vec<f32> = (0..N * particles)
                .map(|i| (i as f32 * 1.3).cos() * 20.0)
                .collect();
            let reference = [100.0, 90.0, 80.0];
            let m = if N == 2 {
                moments::<N, W2>(&x, &q, reference)
            } else {
                moments::<N, W>(&x, &q, reference)
            };
            let mut want = MomentSums::default();
            let mut scale = 1.0f64;
            for i in 0..particles {
                for a in 0..N {
                    let d = f64::from(x[N * i + a]) - f64::from(reference[a]);
                    want.sum_x[a] += d;
                    for c in 0..N {
                        want.sum_xq[a][c] += d * f64::from(q[N * i + c]);
                        scale += (d * f64::from(q[N * i + c])).abs();
                    }
                }
            }
            for a in 0..N {
                assert!(
                    (m.sum_x[a] - want.sum_x[a]).abs() < 1e-5 * scale,
                    "{N}D {particles}"
                );
                for c in 0..N {
                    assert!(
                        (m.sum_xq[a][c] - want.sum_xq[a][c]).abs() < 1e-5 * scale,
                        "{N}D {particles}"
                    );
                }
            }
        }
    }

    #[test]
    fn moments_match_a_plain_sum_for_any_length() {
        check::<2>();
        check::<3>();
    }

    #[test]
    fn goal_transform_matches_the_matrix_product() {
        // T q for a 3D rotation-and-shear matrix, through the block patterns.
        let rows = [[0.0, -1.0, 0.5], [1.0, 0.0, 0.0], [0.2, 0.0, 1.0]];
        let k = GoalStep::new(
            3,
            rows,
            [1.0, 2.0, 3.0],
            [0.0; 3],
            0.0,
            1.0,
            1.0,
            1.0,
            1.0,
            None,
        );
        let q: Vec<f32> = (0..15).map(|i| i as f32 - 7.0).collect();
        let mut x = vec![0.0f32; 15];
        let mut v = vec![0.0f32; 15];
        let mut g = vec![0.0f32; 15];
        goals_step::<3, W, false>(&mut x, &mut v, &q, &mut g, &k);
        for p in 0..5 {
            for r in 0..3 {
                let want: f32 =
                    (0..3).map(|c| rows[r][c] * q[3 * p + c]).sum::<f32>() + [1.0, 2.0, 3.0][r];
                assert!((g[3 * p + r] - want).abs() < 1e-5, "particle {p} row {r}");
            }
        }
    }
}
