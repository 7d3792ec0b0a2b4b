//! Plasticity: a body that yields keeps part of its deformation (Müller et al. 2005, section 4.4).
//!
//! # Design
//!
//! The plastic state is one matrix per body, `Sp` (identity at first): the rest shape is `Sp q`
//! rather than `q`. It is never written into the rest offsets; a fit instead folds it into its
//! sums, which is exact for a linear map: with `q' = Sp q`,
//!
//! ```text
//! Apq' = Apq Spᵀ        Aq'q'⁻¹ = Sp⁻ᵀ Aqq⁻¹ Sp⁻¹        A' = Apq Aqq⁻¹ Sp⁻¹
//! ```
//!
//! and the goals are `T' Sp q + c`, so the pose's linear part becomes `T' Sp`. A step therefore
//! costs nothing per particle for plasticity.
//!
//! After a fit, the elastic deformation `A'` and its rotation `R` give the stretch
//! `S = sym(Rᵀ A')`. When `‖S − I‖ > c_yield` (Frobenius norm) the plastic state creeps:
//! `Sp ← (I + min(1, h c_creep) (S − I)) Sp` — the creep per step capped at 1, as Müller et al. keep
//! it within [0, 1], so that a large `c_creep` with a long step cannot overshoot; then `‖Sp − I‖` is capped at `c_max`, and `Sp` is scaled to
//! determinant 1, so the body keeps its area (volume in 3D).

use crate::dim::Dim;
use crate::error::Error;
use crate::params::{PLASTIC_CREEP, PLASTIC_MAX, PLASTIC_YIELD};

/// The three constants of Müller et al. 2005's plasticity.
///
/// ```
/// use softbody::shape::Plasticity;
/// let clay = Plasticity::new(0.05, 5.0, 0.6).unwrap();
/// assert!(Plasticity::new(-1.0, 5.0, 0.6).is_err());
/// # let _ = clay;
/// ```
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Plasticity {
    /// `c_yield` ([`PLASTIC_YIELD`]).
    pub yield_strain: f32,
    /// `c_creep`, 1/s ([`PLASTIC_CREEP`]).
    pub creep: f32,
    /// `c_max` ([`PLASTIC_MAX`]).
    pub max: f32,
}

impl Default for Plasticity {
    fn default() -> Self {
        Self {
            yield_strain: PLASTIC_YIELD.default_f32(),
            creep: PLASTIC_CREEP.default_f32(),
            max: PLASTIC_MAX.default_f32(),
        }
    }
}

impl Plasticity {
    /// Checked constants.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `plasticity.yield`, `plasticity.creep` or
    /// `plasticity.max` when out of range.
    pub fn new(yield_strain: f32, creep: f32, max: f32) -> Result<Self, Error> {
        Ok(Self {
            yield_strain: PLASTIC_YIELD.check(f64::from(yield_strain))?,
            creep: PLASTIC_CREEP.check(f64::from(creep))?,
            max: PLASTIC_MAX.check(f64::from(max))?,
        })
    }

    /// One step of the plastic flow: the new plastic state from the old one `sp`, the elastic
    /// deformation `elastic` (`A'` above) and its rotation `rotation`, for a step of `h` seconds.
    /// Returns `sp` unchanged below the yield, or when the update would not be a finite matrix of
    /// positive determinant (an inverted body never becomes its own rest shape).
    pub fn update<D: Dim>(
        &self,
        sp: D::DMatrix,
        elastic: D::DMatrix,
        rotation: D::DMatrix,
        h: f32,
    ) -> D::DMatrix {
        let id = D::dmat_identity();
        let s = D::dmat_transpose(rotation) * elastic;
        let s = (s + D::dmat_transpose(s)) * 0.5;
        let strain = s - id;
        let size = D::dmat_norm(strain);
        if size.is_nan() || size <= f64::from(self.yield_strain) || self.creep == 0.0 {
            return sp;
        }
        // Müller et al. 2005 keep the creep per step within [0, 1]: past 1 the state would
        // overshoot the stretch it creeps towards and oscillate or drift. So `h × creep` is
        // capped at 1 (at most the whole stretch is taken in one step).
        let rate = (f64::from(h) * f64::from(self.creep)).min(1.0);
        let mut next = (id + strain * rate) * sp;
        let off = next - id;
        let off_size = D::dmat_norm(off);
        if off_size > f64::from(self.max) {
            next = id + off * (f64::from(self.max) / off_size);
        }
        let det = D::determinant(next);
        if !(det.is_finite() && det > 1e-6) {
            return sp;
        }
        let next = next * (1.0 / libm::pow(det, 1.0 / D::N as f64));
        if D::dmat_max_abs(next).is_finite() {
            next
        } else {
            sp
        }
    }
}
