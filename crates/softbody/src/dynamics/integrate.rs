//! The semi-implicit Euler step.
//!
//! Per particle, with goal `g`, step `h`, stiffness `α`, damping `δ` and acceleration `a = f/m`,
//! in the **release mode** (the thesis's settle, goals fixed at `s`):
//!
//! ```text
//! v ← (1 − δ) · (v + α (g − x) / h + h a)
//! x ← x + h v
//! ```
//!
//! The thesis wrote `v ← fp · (v + a (g − x) / interval)`, `x ← x + v · interval`: its `a` is `α`, its
//! `fp` is `1 − δ` and its `interval` is `h`. For `0 < α ≤ 1` and `0 < δ < 1` the update is stable for
//! any `h`: per axis the error `e = x − g` and `u = h v` evolve by a matrix of determinant `1 − δ < 1`
//! and trace `1 + (1 − δ)(1 − α)`, both eigenvalues inside the unit circle.
//!
//! In the **continuous mode** damping takes only the velocity relative to the body's rigid motion
//! `v_r = V + Ω (x − c)` (the momentum and angular momentum it must have, [`RigidMotion`]; see
//! `Body`'s continuous integrator), and air drag `k` slows everything:
//!
//! ```text
//! w  = v + α (g − x) / h + h a
//! v ← e^(−k h) · (v_r + h a + (1 − δ) (w − v_r − h a))
//! x ← x + h v
//! ```
//!
//! which is `e^(−k h) ((1 − δ) w + δ (V + h a + Ω r))`: the uniform part joins the acceleration,
//! and the turn is one more term per particle in the same pass while the body turns. The pull has
//! neither net push nor net turn, so a body thrown or spun in the void keeps its momentum and
//! angular momentum and only its wobble dies down — the rule of the physical step
//! (`world::pipeline`), here for a body alone.
//!
//! [`RigidMotion`]: crate::RigidMotion
//!
//! # Design
//!
//! The hot loop runs over the position, velocity and goal arrays viewed as flat `f32` slices, in
//! blocks of [`BLOCK`] floats (a whole number of particles in 2D and 3D). Every float of a block
//! gets the same arithmetic — per-axis constants such as the acceleration are pre-spread into
//! block-long patterns — so the compiler turns it into straight SIMD code with no shuffles.
//!
//! In the continuous mode the goals are computed in the same pass, particle by particle, from the
//! rest offsets (`g = T q + c`, or `T̃ q̃ + c` over the quadratic basis, its terms computed on the
//! fly): one pass reads `x`, `v`, `q` and writes `x`, `v`, `g`.
//!
//! In the release mode the goals are fixed and every particle moves on its own, so
//! [`integrate_many`] runs a batch of steps chunk by chunk (temporal blocking): a chunk's positions,
//! velocities and goals stay in cache for the whole batch, and memory is touched once per batch
//! rather than once per step. The arithmetic per particle is unchanged, so the results are the same
//! bits as one step at a time. A batch that might end the settle inside it is detected beforehand,
//! on a copy of one chunk, and taken one step at a time instead; no copy of the body is kept.
//!
//! The rest test needs each particle's Euclidean distance to its goal and speed, which pairs floats
//! up. The loop instead ORs one per-float flag: some component above `tolerance / √N`. Without it,
//! every particle of the chunk is certainly at rest. With it, an exact per-particle test runs over
//! the chunk while it is still in cache, and stops at the first particle that is not at rest — at
//! once while a body is moving, over the whole chunk only in the last steps of a settle. The result
//! is the exact Euclidean test.

use crate::dim::Dim;
use crate::kernels::{GoalRows, GoalStep, MAX_TERMS, MomentSums, RigidShare, W, W2, goals_step};
use crate::math::SmallMatrix;
use crate::parallel::{CHUNK, zip3_map, zip3_or, zip4_map};

/// Floats per block: a multiple of 2 and of 3, and of the SIMD widths in use.
pub(crate) const BLOCK: usize = 48;

/// The constants of one integration step, spread into block patterns.
#[derive(Copy, Clone, Debug)]
pub(crate) struct Integrator {
    keep: f32,
    pull: f32,
    h: f32,
    accel_h: [f32; BLOCK],
    tol_position2: f32,
    tol_velocity2: f32,
    edge_position2: f32,
    edge_velocity2: f32,
    /// Goal transform for the continuous mode: `coef[s][j]` and `centre[j]`.
    transform: Option<GoalTransform>,
    /// The rigid motion's share of the damped velocity (continuous mode): `δ e^(−k h) (V + h a)`
    /// and `δ e^(−k h) Ω`, about the goals' centre.
    rigid: Option<RigidShare>,
    dims: usize,
}

#[derive(Copy, Clone, Debug)]
struct GoalTransform {
    /// The `N` rows over the basis' terms, and the terms' means.
    rows: GoalRows,
    /// How many basis terms: `N` (rigid and linear goals) or the quadratic basis' count.
    terms: usize,
    centre: [f32; BLOCK],
}

impl Integrator {
    /// Constants for step `h`; `accel_h` is `h a` (plus any uniform correction), per axis.
    pub(crate) fn new<D: Dim>(
        keep: f32,
        pull: f32,
        h: f32,
        accel_h: D::Vector,
        tol_position: f32,
        tol_velocity: f32,
    ) -> Self {
        let n = D::N as f32;
        Self {
            keep,
            pull,
            h,
            accel_h: std::array::from_fn(|j| D::component(accel_h, j % D::N)),
            tol_position2: tol_position * tol_position,
            tol_velocity2: tol_velocity * tol_velocity,
            edge_position2: tol_position * tol_position / n,
            edge_velocity2: tol_velocity * tol_velocity / n,
            transform: None,
            rigid: None,
            dims: D::N,
        }
    }

    /// Computes goals `g = t q + centre` in the same pass (continuous mode, rigid or linear).
    pub(crate) fn with_goals<D: Dim>(mut self, t: D::DMatrix, centre: D::Vector) -> Self {
        let mut rows = [[0.0f32; MAX_TERMS]; 3];
        for (r, row) in rows.iter_mut().enumerate().take(D::N) {
            for (c, v) in row.iter_mut().enumerate().take(D::N) {
                *v = D::dmat_get(t, r, c) as f32;
            }
        }
        self.transform = Some(GoalTransform {
            rows: GoalRows {
                rows,
                mean: [0.0; MAX_TERMS],
            },
            terms: D::N,
            centre: std::array::from_fn(|j| D::component(centre, j % D::N)),
        });
        self
    }

    /// Computes quadratic goals `g = t b(q) + centre` in the same pass (continuous mode): `t` is
    /// `N × QUAD_TERMS`, `mean` the basis terms' means over the body, which `b` is centred on.
    pub(crate) fn with_quadratic_goals<D: Dim>(
        mut self,
        t: &SmallMatrix,
        mean: &[f32; MAX_TERMS],
        centre: D::Vector,
    ) -> Self {
        let mut rows = [[0.0f32; MAX_TERMS]; 3];
        for (r, row) in rows.iter_mut().enumerate().take(D::N) {
            for (c, v) in row.iter_mut().enumerate().take(D::QUAD_TERMS) {
                *v = t.get(r, c) as f32;
            }
        }
        self.transform = Some(GoalTransform {
            rows: GoalRows { rows, mean: *mean },
            terms: D::QUAD_TERMS,
            centre: std::array::from_fn(|j| D::component(centre, j % D::N)),
        });
        self
    }
}

impl Integrator {
    /// Adds `a` to the velocity change of every particle before the damping factor (`accel_h`).
    pub(crate) fn with_extra_accel<D: Dim>(mut self, a: D::Vector) -> Self {
        for (j, v) in self.accel_h.iter_mut().enumerate() {
            *v += D::component(a, j % D::N);
        }
        self
    }

    /// Replaces the factor every new velocity is multiplied by (`1 − δ`, times the air drag's
    /// `e^(−k h)` in the continuous mode).
    pub(crate) fn with_keep(mut self, keep: f32) -> Self {
        self.keep = keep;
        self
    }

    /// Adds the rigid motion's share to the damped velocity (continuous mode): every particle's new
    /// velocity gains `lin + spin (x − c)` about the goals' centre `c` (see the module docs).
    pub(crate) fn with_rigid<D: Dim>(mut self, lin: D::Vector, spin_rows: [[f32; 3]; 3]) -> Self {
        self.rigid = Some(RigidShare {
            lin: std::array::from_fn(|j| if j < D::N { D::component(lin, j) } else { 0.0 }),
            spin: spin_rows,
        });
        self
    }
}

/// The Euler update of `x.len()` floats towards goals `g`; returns whether some float is above the
/// edge thresholds (`tolerance² / N`) afterwards.
#[inline(always)]
fn update_to_goals(x: &mut [f32], v: &mut [f32], g: &[f32], k: &Integrator) -> u32 {
    let mut edge = 0u32;
    for (((x, v), &g), &a) in x.iter_mut().zip(v.iter_mut()).zip(g).zip(&k.accel_h) {
        let nv = (*v + (g - *x) * k.pull + a) * k.keep;
        let nx = *x + nv * k.h;
        *v = nv;
        *x = nx;
        let left = g - nx;
        edge |= u32::from(left * left > k.edge_position2) | u32::from(nv * nv > k.edge_velocity2);
    }
    edge
}

/// One chunk of particles: the update, then — only when some float is near a tolerance — the exact
/// per-particle test, stopping at the first moving particle. Returns 1 when some particle of the
/// chunk is not at rest.
/// One step of one chunk towards stored goals; returns 1 when some particle of it is not at rest.
fn chunk_to_goals<D: Dim>(
    x: &mut [D::Vector],
    v: &mut [D::Vector],
    goals: &[D::Vector],
    k: &Integrator,
) -> u64 {
    let mut edge = 0u32;
    {
        let xf: &mut [f32] = bytemuck::cast_slice_mut(x);
        let vf: &mut [f32] = bytemuck::cast_slice_mut(v);
        let gf: &[f32] = bytemuck::cast_slice(goals);
        for ((x, v), g) in xf
            .chunks_mut(BLOCK)
            .zip(vf.chunks_mut(BLOCK))
            .zip(gf.chunks(BLOCK))
        {
            edge |= update_to_goals(x, v, g, k);
        }
    }
    if edge == 0 {
        return 0;
    }
    let moving = x.iter().zip(v.iter()).zip(goals).any(|((&x, &v), &g)| {
        D::length_squared(g - x) > k.tol_position2 || D::length_squared(v) > k.tol_velocity2
    });
    u64::from(moving)
}

/// Up to 64 steps of one chunk towards stored goals; bit `s` of the result is set when some particle
/// of the chunk is not at rest after step `s`.
fn chunk_to_goals_many<D: Dim>(
    x: &mut [D::Vector],
    v: &mut [D::Vector],
    goals: &[D::Vector],
    k: &Integrator,
    steps: u32,
) -> u64 {
    let mut mask = 0u64;
    for s in 0..steps {
        mask |= chunk_to_goals::<D>(x, v, goals, k) << s;
    }
    mask
}

/// One chunk in the continuous mode: goals `g = T q + c` computed and written in the same pass, by
/// the lane kernel of [`crate::kernels`]. The pull is taken in relative coordinates,
/// `d = T q − (x − c)`, so that rounding the goals far from the origin does not bias it (see
/// `shape::fit::goal_bias`). The rest test here is the exact per-particle one.
fn chunk_with_goals<D: Dim>(
    x: &mut [D::Vector],
    v: &mut [D::Vector],
    offsets: &[D::Vector],
    goals: &mut [D::Vector],
    k: &Integrator,
    sums: bool,
) -> (u64, MomentSums) {
    let t = k.transform.as_ref().expect("goal transform set");
    let step = GoalStep::new(
        D::N,
        t.terms,
        &t.rows,
        [t.centre[0], t.centre[1], t.centre[2 % D::N]],
        [k.accel_h[0], k.accel_h[1], k.accel_h[2 % D::N]],
        k.pull,
        k.keep,
        k.h,
        k.tol_position2,
        k.tol_velocity2,
        k.rigid,
    );
    let (x, v) = (bytemuck::cast_slice_mut(x), bytemuck::cast_slice_mut(v));
    let (q, g) = (
        bytemuck::cast_slice(offsets),
        bytemuck::cast_slice_mut(goals),
    );
    let quadratic = t.terms > D::N;
    match (D::N, quadratic, sums) {
        (2, false, true) => goals_step::<2, W2, 2, true>(x, v, q, g, &step),
        (2, false, false) => goals_step::<2, W2, 2, false>(x, v, q, g, &step),
        (2, true, true) => goals_step::<2, W2, 5, true>(x, v, q, g, &step),
        (2, true, false) => goals_step::<2, W2, 5, false>(x, v, q, g, &step),
        (_, false, true) => goals_step::<3, W, 3, true>(x, v, q, g, &step),
        (_, false, false) => goals_step::<3, W, 3, false>(x, v, q, g, &step),
        (_, true, true) => goals_step::<3, W, 9, true>(x, v, q, g, &step),
        (_, true, false) => goals_step::<3, W, 9, false>(x, v, q, g, &step),
    }
}

/// One step for every particle towards stored goals (the release mode); returns whether some
/// particle is not at rest (the exact Euclidean test).
pub(crate) fn integrate<D: Dim>(
    positions: &mut [D::Vector],
    velocities: &mut [D::Vector],
    goals: &[D::Vector],
    k: &Integrator,
) -> bool {
    debug_assert!(k.dims == D::N && k.transform.is_none() && k.rigid.is_none());
    zip3_or(positions, velocities, goals, |x, v, g| {
        chunk_to_goals::<D>(x, v, g, k)
    }) != 0
}

/// One step for every particle with the goals computed in the same pass from the rest offsets
/// (continuous mode, [`Integrator::with_goals`]) and written to `goals`. Returns whether some
/// particle is not at rest; with `sums`, also stores per chunk, in `out_sums`, the moment sums of
/// the new positions relative to the pose's centre (the next fit's input).
pub(crate) fn integrate_with_goals<D: Dim>(
    positions: &mut [D::Vector],
    velocities: &mut [D::Vector],
    offsets: &[D::Vector],
    goals: &mut [D::Vector],
    k: &Integrator,
    sums: bool,
    out: &mut Vec<(u64, MomentSums)>,
) -> bool {
    debug_assert!(k.dims == D::N && k.transform.is_some());
    zip4_map(positions, velocities, offsets, goals, out, |x, v, q, g| {
        chunk_with_goals::<D>(x, v, q, g, k, sums)
    });
    out.iter().any(|&(m, _)| m != 0)
}

/// `steps` (at most 64) steps towards fixed goals (release mode), chunk by chunk: each chunk of
/// particles takes all its steps while it is in cache, so memory is read and written once per batch
/// instead of once per step. Each particle's arithmetic is exactly that of `steps` calls of
/// [`integrate`].
///
/// A batch must not run past the step at which the body comes to rest (the release mode stops
/// there). So it first runs one *witness* chunk on a copy (`scratch`): if some particle of the
/// witness is moving after every step of the batch, the body cannot come to rest inside it, the copy
/// is written back and the other chunks run; the result is their per-chunk masks (bit `s` set when
/// some particle of the chunk is moving after step `s`), in `masks`. Otherwise nothing is changed
/// and `false` is returned: the caller takes these steps one at a time.
#[allow(clippy::too_many_arguments)]
pub(crate) fn integrate_many<D: Dim>(
    positions: &mut [D::Vector],
    velocities: &mut [D::Vector],
    goals: &[D::Vector],
    k: &Integrator,
    steps: u32,
    witness: usize,
    scratch: &mut (Vec<D::Vector>, Vec<D::Vector>),
    masks: &mut Vec<u64>,
) -> bool {
    debug_assert!(steps <= 64 && k.transform.is_none());
    let full = if steps == 64 {
        u64::MAX
    } else {
        (1u64 << steps) - 1
    };
    let chunks = positions.len().div_ceil(CHUNK);
    let w = witness.min(chunks - 1);
    let (s, e) = (w * CHUNK, ((w + 1) * CHUNK).min(positions.len()));
    scratch.0.clear();
    scratch.0.extend_from_slice(&positions[s..e]);
    scratch.1.clear();
    scratch.1.extend_from_slice(&velocities[s..e]);
    let witness_mask =
        chunk_to_goals_many::<D>(&mut scratch.0, &mut scratch.1, &goals[s..e], k, steps);
    if witness_mask & full != full {
        return false;
    }
    positions[s..e].copy_from_slice(&scratch.0);
    velocities[s..e].copy_from_slice(&scratch.1);
    zip3_map(positions, velocities, goals, masks, |c, x, v, g| {
        if c == w {
            witness_mask
        } else {
            chunk_to_goals_many::<D>(x, v, g, k, steps)
        }
    });
    true
}
