//! The fitted pose of a body.

use crate::body::RestShape;
use crate::dim::Dim;
use crate::math::SmallMatrix;

/// A body's fitted pose: where its centre of mass is, how it is turned, and the transform that maps
/// rest offsets to goal offsets.
///
/// Goals are `g = T q + c` (or `T̃ q̃ + c` in the quadratic mode, with `q̃` centred on its mean). For the rigid mode `T` is the
/// rotation matrix.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Pose<D: Dim> {
    /// The current centre of mass `c`, in world units.
    pub centre: D::DVector,
    /// The rotation from the rest shape.
    pub rotation: D::Rotation,
    /// `T`: the linear part of the goal transform.
    pub linear: D::DMatrix,
    /// `T̃` (`N × QUAD_TERMS`) in the quadratic mode; its first `N` columns equal `linear`.
    pub quadratic: Option<SmallMatrix>,
}

impl<D: Dim> Pose<D> {
    /// The rest pose of a body whose rest centre of mass is `centre`.
    pub fn identity(centre: D::DVector) -> Self {
        Self {
            centre,
            rotation: D::Rotation::default(),
            linear: D::dmat_identity(),
            quadratic: None,
        }
    }

    /// The goal of the particle with rest offset `q` in `rest`.
    #[inline]
    pub fn goal(&self, rest: &RestShape<D>, q: D::Vector) -> D::Vector {
        D::narrow(self.goal_f64(rest, q))
    }

    fn goal_f64(&self, rest: &RestShape<D>, q: D::Vector) -> D::DVector {
        match &self.quadratic {
            None => self.linear * D::widen(q) + self.centre,
            Some(t) => {
                let basis = rest.quad_basis(q);
                let mut comps = [0.0f64; 3];
                for (r, comp) in comps.iter_mut().enumerate().take(D::N) {
                    *comp = (0..D::QUAD_TERMS)
                        .map(|k| t.get(r, k) * f64::from(basis[k]))
                        .sum();
                }
                D::dfrom_slice(&comps[..D::N]) + self.centre
            }
        }
    }

    /// Whether every number in the pose is finite.
    pub fn is_finite(&self) -> bool {
        let finite_c = (0..D::N).all(|i| D::dcomponent(self.centre, i).is_finite());
        let finite_t =
            (0..D::N).all(|r| (0..D::N).all(|c| D::dmat_get(self.linear, r, c).is_finite()));
        let finite_q = self
            .quadratic
            .as_ref()
            .is_none_or(|t| (0..t.rows()).all(|r| (0..t.cols()).all(|c| t.get(r, c).is_finite())));
        finite_c && finite_t && finite_q
    }
}
