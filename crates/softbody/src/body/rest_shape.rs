//! The rest shape: what a body returns to, precomputed once.

use crate::dim::Dim;
use crate::dim::MAX_QUAD_TERMS;
use crate::error::Error;
use crate::math::SmallMatrix;

/// Cut-off for the pseudo-inverses of the rest moment matrices, relative to their largest eigenvalue.
const PSEUDO_INVERSE_CUTOFF: f64 = 1e-9;

/// A body's rest shape: rest offsets from the rest centre of mass, masses, and the moment matrices
/// shape matching needs, computed once when the body is built.
///
/// Cold data: read by every fit, written only when a body is built (or, later, by plasticity).
#[derive(Clone, Debug)]
pub struct RestShape<D: Dim> {
    offsets: Vec<D::Vector>,
    masses: Option<Vec<f32>>,
    total_mass: f64,
    centre: D::DVector,
    sum_mq: D::DVector,
    aqq: D::DMatrix,
    aqq_inv: D::DMatrix,
    quad_mean: [f32; MAX_QUAD_TERMS],
    quad_sum: [f64; MAX_QUAD_TERMS],
    quad_inv: SmallMatrix,
    quad: SmallMatrix,
    radius: f32,
}

impl<D: Dim> RestShape<D> {
    /// Builds the rest shape of particles at `positions` with optional per-particle `masses`
    /// (uniform when `None`).
    ///
    /// # Errors
    /// [`Error::EmptyBody`] for no particles, [`Error::InvalidValue`] for a non-finite position or a
    /// mass that is not finite and positive, [`Error::LengthMismatch`] when `masses` has the wrong
    /// length.
    pub fn new(positions: &[D::Vector], masses: Option<Vec<f32>>) -> Result<Self, Error> {
        if positions.is_empty() {
            return Err(Error::EmptyBody);
        }
        if let Some(i) = positions.iter().position(|&p| !D::is_finite(p)) {
            return Err(Error::InvalidValue {
                what: "rest positions".into(),
                index: i,
                message: "not a finite point".into(),
            });
        }
        if let Some(m) = &masses {
            if m.len() != positions.len() {
                return Err(Error::LengthMismatch {
                    what: "masses".into(),
                    expected: positions.len(),
                    got: m.len(),
                });
            }
            if let Some(i) = m.iter().position(|&w| !(w.is_finite() && w > 0.0)) {
                return Err(Error::InvalidValue {
                    what: "masses".into(),
                    index: i,
                    message: format!("{} is not a positive finite mass", m[i]),
                });
            }
        }
        let weight = |i: usize| masses.as_ref().map_or(1.0, |m| f64::from(m[i]));
        let mut total_mass = 0.0;
        let mut sum = D::widen(D::zero());
        for (i, &p) in positions.iter().enumerate() {
            let w = weight(i);
            total_mass += w;
            sum += D::widen(p) * w;
        }
        let centre = sum * (1.0 / total_mass);
        let centre32 = D::narrow(centre);
        let offsets: Vec<D::Vector> = positions.iter().map(|&p| p - centre32).collect();
        // The quadratic basis is centred on its weighted mean, so that Σ m q̃ = 0 like Σ m q: goals
        // then keep the centre of mass where it is, and the fit needs no constant term.
        let mut mean = [0.0f64; MAX_QUAD_TERMS];
        for (i, &q) in offsets.iter().enumerate() {
            let w = weight(i);
            for (m, b) in mean.iter_mut().zip(D::quad_basis(q)) {
                *m += w * f64::from(b);
            }
        }
        let mut quad_mean = [0.0f32; MAX_QUAD_TERMS];
        for (k, m) in quad_mean.iter_mut().enumerate().take(D::QUAD_TERMS) {
            // The linear terms' mean is zero by construction of the offsets.
            if k >= D::N {
                *m = (mean[k] / total_mass) as f32;
            }
        }
        let mut sum_mq = D::widen(D::zero());
        let mut aqq = D::dmat_zero();
        let mut quad = SmallMatrix::zeros(D::QUAD_TERMS, D::QUAD_TERMS);
        let mut quad_sum = [0.0f64; MAX_QUAD_TERMS];
        for (i, &q) in offsets.iter().enumerate() {
            let w = weight(i);
            let qd = D::widen(q);
            sum_mq += qd * w;
            aqq += D::outer(qd, qd) * w;
            let basis = centred_basis::<D>(q, &quad_mean).map(f64::from);
            for (s, b) in quad_sum.iter_mut().zip(basis) {
                *s += w * b;
            }
            quad.add_outer(&basis, &basis, w);
        }
        let mut aqq_small = SmallMatrix::zeros(D::N, D::N);
        for r in 0..D::N {
            for c in 0..D::N {
                aqq_small.set(r, c, D::dmat_get(aqq, r, c));
            }
        }
        let aqq_inv_small = aqq_small.pseudo_inverse_symmetric(PSEUDO_INVERSE_CUTOFF);
        let aqq_inv = D::dmat_from_fn(|r, c| aqq_inv_small.get(r, c));
        let quad_inv = quad.pseudo_inverse_symmetric(PSEUDO_INVERSE_CUTOFF);
        let radius = offsets
            .iter()
            .map(|&q| D::length_squared(q))
            .fold(0.0f32, f32::max)
            .sqrt();
        Ok(Self {
            offsets,
            masses,
            total_mass,
            centre,
            sum_mq,
            aqq,
            aqq_inv,
            quad_mean,
            quad_sum,
            quad_inv,
            quad,
            radius,
        })
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.offsets.len()
    }

    /// Always false: a rest shape has at least one particle.
    pub fn is_empty(&self) -> bool {
        self.offsets.is_empty()
    }

    /// The largest rest offset's length: how far the rest shape reaches from its centre of mass.
    pub fn radius(&self) -> f32 {
        self.radius
    }

    /// Rest offsets `q` from the rest centre of mass, in particle order.
    pub fn offsets(&self) -> &[D::Vector] {
        &self.offsets
    }

    /// Per-particle masses, or `None` when all are 1.
    pub fn masses(&self) -> Option<&[f32]> {
        self.masses.as_deref()
    }

    /// Mass of particle `i` (1 when masses are uniform).
    pub fn mass(&self, i: usize) -> f32 {
        self.masses.as_ref().map_or(1.0, |m| m[i])
    }

    /// Sum of masses.
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }

    /// The rest centre of mass.
    pub fn centre(&self) -> D::DVector {
        self.centre
    }

    /// Rest position of particle `i`: centre + offset.
    pub fn position(&self, i: usize) -> D::Vector {
        D::narrow(self.centre) + self.offsets[i]
    }

    /// `Σ m q`: zero up to rounding; kept so that moment sums can subtract it exactly.
    pub(crate) fn sum_mq(&self) -> D::DVector {
        self.sum_mq
    }

    /// `Σ m q qᵀ`, the rest moment matrix (the rest shape's second moment).
    pub(crate) fn aqq(&self) -> D::DMatrix {
        self.aqq
    }

    /// `(Σ m q qᵀ)⁺`, the pseudo-inverse of the rest moment matrix.
    pub(crate) fn aqq_inv(&self) -> D::DMatrix {
        self.aqq_inv
    }

    /// The quadratic basis `q̃` of rest offset `q`, centred so that `Σ m q̃ = 0` over the body.
    #[inline]
    pub(crate) fn quad_basis(&self, q: D::Vector) -> [f32; MAX_QUAD_TERMS] {
        centred_basis::<D>(q, &self.quad_mean)
    }

    /// The means over the body that [`RestShape::quad_basis`] centres the quadratic terms on (zero
    /// for the linear ones), in the basis' order.
    pub(crate) fn quad_mean(&self) -> &[f32; MAX_QUAD_TERMS] {
        &self.quad_mean
    }

    /// `Σ m q̃` of the centred quadratic basis as f32 computes it: zero but for rounding.
    pub(crate) fn quad_sum(&self) -> &[f64; MAX_QUAD_TERMS] {
        &self.quad_sum
    }

    /// `Σ m q̃ q̃ᵀ` over the centred quadratic basis.
    pub(crate) fn quad_moments(&self) -> &SmallMatrix {
        &self.quad
    }

    /// `(Σ m q̃ q̃ᵀ)⁺` over the centred quadratic basis.
    pub(crate) fn quad_inv(&self) -> &SmallMatrix {
        &self.quad_inv
    }

    /// Bytes of heap memory held.
    pub fn heap_bytes(&self) -> usize {
        self.offsets.capacity() * std::mem::size_of::<D::Vector>()
            + self.masses.as_ref().map_or(0, |m| m.capacity() * 4)
    }
}

#[inline]
fn centred_basis<D: Dim>(q: D::Vector, mean: &[f32; MAX_QUAD_TERMS]) -> [f32; MAX_QUAD_TERMS] {
    let mut b = D::quad_basis(q);
    for (b, m) in b.iter_mut().zip(mean) {
        *b -= m;
    }
    b
}
