//! Fitting a pose to deformed particles, and turning a pose into goal positions.
//!
//! # Design
//!
//! A fit is one pass over the particles for the moments `Σ m`, `Σ m x` and `Σ m x qᵀ`, from which
//! come the centre of mass `c` and `Apq = Σ m x qᵀ − c (Σ m q)ᵀ = Σ m (x − c) qᵀ` (the rest offsets'
//! weighted sum is zero up to rounding, and is subtracted exactly rather than assumed). The rotation
//! comes from `Apq` in closed form, or — for the thesis's average-angle estimator, which needs
//! `x − c` per particle — from a second pass. The quadratic mode's moments `Σ m (x − r) q̃ᵀ` over
//! the quadratic basis come from the same first pass (the lane kernels compute the basis on the
//! fly; particles of unequal mass take a second pass). Sums are f64 and taken per
//! fixed chunk, then added in chunk order (see [`crate::parallel`]): a million particles fit without
//! losing precision, with the same bits on any thread count.

use crate::body::RestShape;
use crate::dim::{Dim, MAX_QUAD_TERMS};
use crate::kernels::{BasisMean, MomentSums, W, W2, moments};
use crate::math::SmallMatrix;
use crate::parallel::{map_chunks, zip_chunks};

use super::{Deformation, Pose, RotationEstimator};

/// Per-chunk moment sums, relative to a reference point: `Σ m`, `Σ m (x − r)`, `Σ m (x − r) qᵀ`.
#[derive(Copy, Clone, Debug)]
pub(crate) struct Moments<D: Dim> {
    /// `Σ m`.
    pub mass: f64,
    /// `Σ m (x − r)`.
    pub mx: D::DVector,
    /// `Σ m (x − r) qᵀ`.
    pub mxq: D::DMatrix,
    /// `Σ m (x − r) q̃ᵀ` over the centred quadratic basis (`N` rows, one column per term), when the
    /// sums were taken for a quadratic fit.
    pub quad: Option<QuadMoments>,
}

/// `Σ m (x − r) q̃ᵀ`: row `a`, term `t` at `[a][t]`.
pub(crate) type QuadMoments = [[f64; MAX_QUAD_TERMS]; 3];

impl<D: Dim> Moments<D> {
    /// No particles.
    pub(crate) fn zero() -> Self {
        Self {
            mass: 0.0,
            mx: D::DVector::default(),
            mxq: D::dmat_zero(),
            quad: None,
        }
    }

    /// No particles, with the quadratic sums too when `quadratic` (a total to [`Moments::add`] the
    /// chunks' sums to).
    pub(crate) fn zero_with(quadratic: bool) -> Self {
        Self {
            quad: quadratic.then_some([[0.0; MAX_QUAD_TERMS]; 3]),
            ..Self::zero()
        }
    }

    /// The sums of a run of uniform-mass particles, as the lane kernels return them; `quadratic`
    /// when they were taken over the quadratic basis.
    pub(crate) fn from_lanes(sums: &MomentSums, particles: usize, quadratic: bool) -> Self {
        Self {
            mass: particles as f64,
            mx: D::dfrom_slice(&sums.sum_x),
            mxq: D::dmat_from_fn(|r, c| sums.sum_xq[r][c]),
            quad: quadratic.then_some(sums.sum_xq),
        }
    }

    /// Adds the sums of more particles (taken relative to the same point). The quadratic sums are
    /// kept only when both have them.
    pub(crate) fn add(&mut self, other: &Self) {
        self.mass += other.mass;
        self.mx += other.mx;
        self.mxq += other.mxq;
        self.quad = match (self.quad, other.quad) {
            (Some(mut a), Some(b)) => {
                for (ra, rb) in a.iter_mut().zip(&b) {
                    for (x, y) in ra.iter_mut().zip(rb) {
                        *x += y;
                    }
                }
                Some(a)
            }
            _ => None,
        };
    }
}

/// Reusable buffers for the per-chunk partial sums of a fit, so that a step allocates nothing.
#[derive(Clone, Debug)]
pub(crate) struct FitScratch<D: Dim> {
    moments: Vec<Moments<D>>,
    rotations: Vec<D::RotationSum>,
    quadratic: Vec<SmallMatrix>,
    goal_sums: Vec<D::DVector>,
    /// The last fit's elastic deformation `A'` relative to the plastic rest shape (only fits with a
    /// plastic state set it).
    pub(crate) elastic: Option<D::DMatrix>,
}

impl<D: Dim> Default for FitScratch<D> {
    fn default() -> Self {
        Self {
            moments: Vec::new(),
            rotations: Vec::new(),
            quadratic: Vec::new(),
            goal_sums: Vec::new(),
            elastic: None,
        }
    }
}

/// What a fit looks at.
pub(crate) struct FitInput<'a, D: Dim> {
    /// The current positions.
    pub positions: &'a [D::Vector],
    /// The rest shape.
    pub rest: &'a RestShape<D>,
    /// How to estimate the rotation.
    pub estimator: RotationEstimator,
    /// What the goals may keep besides a rotation.
    pub deformation: Deformation,
    /// The last fit: its centre is the sums' reference point, and its rotation is kept when the
    /// current one is undefined (a body collapsed to a point).
    pub previous: &'a Pose<D>,
    /// A particle held by [`Body::pin`](crate::Body::pin), which weighs more in the fit.
    pub pinned: Option<usize>,
    /// The plastic state `Sp` (see [`super::plasticity`]): the rest shape is `Sp q`. `None` for a
    /// body without plasticity.
    pub plastic: Option<D::DMatrix>,
}

/// Fits the pose of the particles to the rest shape. The result is always finite when the positions
/// are.
pub(crate) fn fit_pose<D: Dim>(input: &FitInput<'_, D>, scratch: &mut FitScratch<D>) -> Pose<D> {
    let FitInput {
        positions,
        rest,
        previous,
        ..
    } = *input;
    let n = positions.len();
    let offsets = rest.offsets();
    let masses = rest.masses();
    // Sums are taken relative to the previous centre of mass, so that they add offsets, not
    // coordinates far from the origin.
    let reference32 = reference_of(previous);
    let reference = D::widen(reference32);
    let mut reference3 = [0.0f32; 3];
    for (i, r) in reference3.iter_mut().enumerate().take(D::N) {
        *r = D::component(reference32, i);
    }

    // Quadratic goals of uniform-mass particles take all their sums in this one pass.
    let quadratic = masses.is_none() && matches!(input.deformation, Deformation::Quadratic { .. });
    let mean = if quadratic {
        BasisMean::new(D::N, rest.quad_mean())
    } else {
        BasisMean::none()
    };
    map_chunks(n, &mut scratch.moments, |s, e| match masses {
        None => {
            let (x, q) = (
                bytemuck::cast_slice(&positions[s..e]),
                bytemuck::cast_slice(&offsets[s..e]),
            );
            let sums = match (D::N, quadratic) {
                (2, false) => moments::<2, W2, 2>(x, q, &mean, reference3),
                (2, true) => moments::<2, W2, 5>(x, q, &mean, reference3),
                (_, false) => moments::<3, W, 3>(x, q, &mean, reference3),
                (_, true) => moments::<3, W, 9>(x, q, &mean, reference3),
            };
            Moments::<D>::from_lanes(&sums, e - s, quadratic)
        }
        Some(w) => {
            let mut m = Moments::<D>::zero();
            for ((&x, &q), &w) in positions[s..e].iter().zip(&offsets[s..e]).zip(&w[s..e]) {
                let w = f64::from(w);
                let x = D::widen(x) - reference;
                m.mass += w;
                m.mx += x * w;
                m.mxq += D::outer(x, D::widen(q)) * w;
            }
            m
        }
    });
    let mut total = Moments::<D>::zero_with(quadratic);
    for m in &scratch.moments {
        total.add(m);
    }
    pose_from_moments(total, input, scratch)
}

/// The extra weight of a pinned particle in a fit, as a multiple of the body's mass.
pub const PIN_WEIGHT: f64 = 1.0;

/// The reference point of the moment sums of a fit that follows `previous`: its centre, in f32.
pub(crate) fn reference_of<D: Dim>(previous: &Pose<D>) -> D::Vector {
    D::narrow(previous.centre)
}

/// Whether a fit needs nothing but the moments `Σ m`, `Σ m (x − r)`, `Σ m (x − r) qᵀ` (and, for
/// quadratic goals, `Σ m (x − r) q̃ᵀ`) of uniform-mass particles — which the continuous mode's
/// integration pass can sum on the way. Sums without the quadratic part (taken before the mode
/// changed to quadratic) make the fit take its own pass for it.
pub(crate) fn fits_from_moments_alone(estimator: RotationEstimator, uniform_mass: bool) -> bool {
    uniform_mass && estimator == RotationEstimator::Optimal
}

/// The rest of a fit, from the moment sums (relative to [`reference_of`]`(previous)`). The
/// average-angle estimator and the quadratic mode make a second pass over `positions`.
///
/// A `pinned` particle (held by [`Body::pin`](crate::Body::pin)) counts with an extra weight of
/// [`PIN_WEIGHT`] × the body's mass in the centre and the moment matrix: the fitted pose then follows
/// the held particle, so the body swings after it at the speed of its stiffness instead of creeping
/// after one particle among thousands.
pub(crate) fn pose_from_moments<D: Dim>(
    mut total: Moments<D>,
    input: &FitInput<'_, D>,
    scratch: &mut FitScratch<D>,
) -> Pose<D> {
    let FitInput {
        positions,
        rest,
        estimator,
        deformation,
        previous,
        pinned,
        plastic,
    } = *input;
    let n = positions.len();
    let offsets = rest.offsets();
    let masses = rest.masses();
    let reference = D::widen(reference_of(previous));
    let mut sum_mq = rest.sum_mq();
    if let Some(i) = pinned {
        let w = PIN_WEIGHT * rest.total_mass();
        let x = D::widen(positions[i]) - reference;
        let q = D::widen(offsets[i]);
        total.mass += w;
        total.mx += x * w;
        total.mxq += D::outer(x, q) * w;
        sum_mq += q * w;
    }
    // The sums are relative to `reference`: c = r + Σ m (x − r) / M, and
    // Apq = Σ m (x − c) qᵀ = Σ m (x − r) qᵀ − (c − r) (Σ m q)ᵀ.
    let relative_centre = total.mx * (1.0 / total.mass);
    let centre = reference + relative_centre;
    let apq = total.mxq - D::outer(relative_centre, sum_mq);
    // With a plastic state the rest shape is q' = Sp q: Apq' = Apq Spᵀ, A' = Apq Aqq⁻¹ Sp⁻¹.
    let plastic = plastic.and_then(|sp| D::dmat_inverse(sp).map(|inv| (sp, inv)));
    let (apq, deformation_of) = match plastic {
        Some((sp, sp_inv)) => (apq * D::dmat_transpose(sp), apq * rest.aqq_inv() * sp_inv),
        None => (apq, apq * rest.aqq_inv()),
    };
    scratch.elastic = plastic.map(|_| deformation_of);

    let weight = |i: usize| masses.map_or(1.0, |m| f64::from(m[i]));
    let rotation = match estimator {
        RotationEstimator::Optimal => D::optimal_rotation(apq, previous.rotation),
        RotationEstimator::AverageAngle => {
            map_chunks(n, &mut scratch.rotations, |s, e| {
                let mut sum = D::RotationSum::default();
                for i in s..e {
                    let p = D::widen(positions[i]) - centre;
                    let q = D::widen(offsets[i]);
                    let q = plastic.map_or(q, |(sp, _)| sp * q);
                    if let Some(r) = D::arc_rotation(q, p, weight(i)) {
                        sum += r;
                    }
                }
                sum
            });
            let mut sum = D::RotationSum::default();
            for &r in &scratch.rotations {
                sum += r;
            }
            D::mean_rotation(sum).unwrap_or(previous.rotation)
        }
    };
    let r = D::rotation_matrix(rotation);

    let mut pose = match deformation {
        Deformation::Rigid => Pose {
            centre,
            rotation,
            linear: r,
            quadratic: None,
        },
        Deformation::Linear { beta } => {
            let a = volume_preserving::<D>(deformation_of).unwrap_or(r);
            let beta = f64::from(beta);
            Pose {
                centre,
                rotation,
                linear: a * beta + r * (1.0 - beta),
                quadratic: None,
            }
        }
        Deformation::Quadratic { beta } => {
            let apq_quad = match &total.quad {
                // Σ m (x − c) q̃ᵀ = Σ m (x − r) q̃ᵀ − (c − r) (Σ m q̃)ᵀ.
                Some(sums) => {
                    let sum_b = rest.quad_sum();
                    let mut apq_quad = SmallMatrix::zeros(D::N, D::QUAD_TERMS);
                    for (row, sums) in sums.iter().enumerate().take(D::N) {
                        let c = D::dcomponent(relative_centre, row);
                        for (col, (&s, &b)) in
                            sums.iter().zip(sum_b).enumerate().take(D::QUAD_TERMS)
                        {
                            apq_quad.set(row, col, s - c * b);
                        }
                    }
                    apq_quad
                }
                None => {
                    map_chunks(n, &mut scratch.quadratic, |s, e| {
                        let mut apq_quad = SmallMatrix::zeros(D::N, D::QUAD_TERMS);
                        for i in s..e {
                            let p = D::widen(positions[i]) - centre;
                            let p = [
                                D::dcomponent(p, 0),
                                D::dcomponent(p, 1),
                                if D::N > 2 { D::dcomponent(p, 2) } else { 0.0 },
                            ];
                            let basis = rest.quad_basis(offsets[i]).map(f64::from);
                            apq_quad.add_outer(&p, &basis, weight(i));
                        }
                        apq_quad
                    });
                    let mut apq_quad = SmallMatrix::zeros(D::N, D::QUAD_TERMS);
                    for m in &scratch.quadratic {
                        apq_quad.add_assign(m);
                    }
                    apq_quad
                }
            };
            let fit = apq_quad.mul(rest.quad_inv());
            let beta = f64::from(beta);
            let mut t = SmallMatrix::zeros(D::N, D::QUAD_TERMS);
            for row in 0..D::N {
                for col in 0..D::QUAD_TERMS {
                    let rigid = if col < D::N {
                        D::dmat_get(r, row, col)
                    } else {
                        0.0
                    };
                    t.set(row, col, beta * fit.get(row, col) + (1.0 - beta) * rigid);
                }
            }
            let linear = D::dmat_from_fn(|row, col| t.get(row, col));
            Pose {
                centre,
                rotation,
                linear,
                quadratic: Some(t),
            }
        }
    };
    if let Some((sp, _)) = plastic {
        // Goals are T' (Sp q) + c.
        pose.linear = pose.linear * sp;
    }
    if pinned.is_some() {
        // With the pin's weight the rest offsets are centred on the weighted rest centre
        // q̄ = Σ w q / Σ w, not on the plain one: goals are T (q − q̄) + c, i.e. the centre moves by
        // −T q̄. Then a rigid body hanging still off the pin is exactly at its goals.
        let mean_q = sum_mq * (1.0 / total.mass);
        pose.centre = pose.centre - pose.linear * mean_q;
    }
    if pose.is_finite() {
        pose
    } else {
        // Only reachable through overflow of enormous coordinates: fall back to a rigid pose.
        Pose {
            centre,
            rotation,
            linear: r,
            quadratic: None,
        }
    }
}

/// `A` scaled to unit determinant, or `None` when `det A` is not clearly positive (an inverted or
/// collapsed fit, which must not become a goal).
fn volume_preserving<D: Dim>(a: D::DMatrix) -> Option<D::DMatrix> {
    let det = D::determinant(a);
    let mut norm2 = 0.0;
    for r in 0..D::N {
        for c in 0..D::N {
            let v = D::dmat_get(a, r, c);
            norm2 += v * v;
        }
    }
    let scale = libm::pow(norm2 / D::N as f64, D::N as f64 / 2.0);
    if det.is_finite() && det > 1e-9 * scale && scale > 0.0 {
        Some(a * (1.0 / libm::pow(det, 1.0 / D::N as f64)))
    } else {
        None
    }
}

/// Writes `g = T q + c` (or `T̃ q̃ + c`) for every particle into `goals`.
///
/// Returns the *goal bias* `b = c − Σ m g / Σ m`: what rounding the goals to f32 took away from their
/// centre of mass. The integrator adds `α b / h` to every velocity, so that the pull towards the goals
/// sums to no net force and the centre of mass does not creep by rounding (the bias is far below the
/// rest tolerance, but it is the same for every particle and would otherwise accumulate).
pub(crate) fn write_goals<D: Dim>(
    pose: &Pose<D>,
    rest: &RestShape<D>,
    goals: &mut [D::Vector],
    scratch: &mut FitScratch<D>,
) -> D::Vector {
    let offsets = rest.offsets();
    let masses = rest.masses();
    let centre = D::narrow(pose.centre);
    let sum_goals = |start: usize, g: &[D::Vector]| {
        let mut sum = D::DVector::default();
        match masses {
            None => g.iter().for_each(|&g| sum += D::widen(g)),
            Some(m) => g
                .iter()
                .zip(&m[start..])
                .for_each(|(&g, &m)| sum += D::widen(g) * f64::from(m)),
        }
        sum
    };
    match &pose.quadratic {
        None => {
            let t = D::narrow_matrix(pose.linear);
            zip_chunks(goals, offsets, &mut scratch.goal_sums, |start, g, q| {
                for (g, &q) in g.iter_mut().zip(q) {
                    *g = t * q + centre;
                }
                sum_goals(start, g)
            });
        }
        Some(tq) => {
            let mut rows = [[0.0f32; crate::dim::MAX_QUAD_TERMS]; 3];
            for (r, row) in rows.iter_mut().enumerate().take(D::N) {
                for (k, v) in row.iter_mut().enumerate().take(D::QUAD_TERMS) {
                    *v = tq.get(r, k) as f32;
                }
            }
            zip_chunks(goals, offsets, &mut scratch.goal_sums, |start, g, q| {
                for (g, &q) in g.iter_mut().zip(q) {
                    let basis = rest.quad_basis(q);
                    let mut comps = [0.0f32; 3];
                    for (r, comp) in comps.iter_mut().enumerate().take(D::N) {
                        *comp = (0..D::QUAD_TERMS).map(|k| rows[r][k] * basis[k]).sum();
                    }
                    *g = D::from_slice(&comps) + centre;
                }
                sum_goals(start, g)
            });
        }
    }
    let mut sum = D::DVector::default();
    for &s in &scratch.goal_sums {
        sum += s;
    }
    D::narrow(pose.centre - sum * (1.0 / rest.total_mass()))
}

/// The goal bias for goals computed inside the integration pass, which pulls by `T q − (x − c₃₂)`
/// (relative coordinates, no rounding at the scale of the positions): `b = c − c₃₂ − T Σ m q / Σ m`,
/// the centre of mass's rounding to f32 and the rest offsets' tiny weighted sum.
///
/// Quadratic goals pull by `T̃ q̃ − (x − c₃₂)`, so their bias is `c − c₃₂ − T̃ Σ m q̃ / Σ m`.
pub(crate) fn goal_bias<D: Dim>(pose: &Pose<D>, rest: &RestShape<D>) -> D::Vector {
    let centre32 = D::widen(D::narrow(pose.centre));
    let spread = match &pose.quadratic {
        None => pose.linear * (rest.sum_mq() * (1.0 / rest.total_mass())),
        Some(t) => {
            let sum = rest.quad_sum();
            let mut out = [0.0f64; 3];
            for (r, o) in out.iter_mut().enumerate().take(D::N) {
                *o = (0..D::QUAD_TERMS)
                    .map(|c| t.get(r, c) * sum[c])
                    .sum::<f64>()
                    / rest.total_mass();
            }
            D::dfrom_slice(&out[..D::N])
        }
    };
    D::narrow(pose.centre - centre32 - spread)
}
