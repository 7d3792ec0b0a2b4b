//! What a body's last fit left: its pose, the goal bias, the plastic state, the fused sums.

use crate::dim::Dim;
use crate::shape::{Moments, Pose};

/// The pose of the last fit and what follows from it.
#[derive(Clone, Debug)]
pub(crate) struct FitState<D: Dim> {
    /// The pose of the last fit.
    pub pose: Pose<D>,
    /// The correction that keeps f32 goals from pulling the centre of mass (`shape::fit`).
    pub goal_bias: D::Vector,
    /// The plastic state `Sp` (identity when the body never yielded).
    pub plastic: D::DMatrix,
    /// Moment sums of the current positions, left by the last continuous step for the next fit;
    /// `None` after anything else touched the positions.
    pub fused: Option<Moments<D>>,
    /// The momentum and angular momentum the body must have at the next continuous step, left by
    /// the last one (nothing else acts on a lone body): what rounding took from them there is given
    /// back. `None` after anything else touched the body.
    pub ledger: Option<Ledger<D>>,
}

/// What a lone continuous body's next step must start with: the velocity of its centre of mass
/// and its angular momentum (a skew matrix, about the centre of mass).
#[derive(Copy, Clone, Debug)]
pub(crate) struct Ledger<D: Dim> {
    pub velocity: D::DVector,
    pub angular_momentum: D::DMatrix,
}

impl<D: Dim> FitState<D> {
    /// The identity pose about `centre`, elastic, no sums.
    pub fn identity(centre: D::DVector) -> Self {
        Self {
            pose: Pose::identity(centre),
            goal_bias: D::zero(),
            plastic: D::dmat_identity(),
            fused: None,
            ledger: None,
        }
    }

    /// Forgets what the last step left for the next (the positions or velocities were touched).
    pub fn forget(&mut self) {
        self.fused = None;
        self.ledger = None;
    }
}
