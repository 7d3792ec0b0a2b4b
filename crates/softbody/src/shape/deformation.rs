//! The deformation modes of Müller et al. 2005.

use crate::error::Error;
use crate::params::BETA;

/// What a fitted pose may do besides translate and rotate.
///
/// Goals are `g = T q + c` with `q` a particle's rest offset from the rest centre of mass and `c` the
/// current centre of mass. The mode chooses `T`.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub enum Deformation {
    /// `T = R`: the body returns to its exact rest shape.
    #[default]
    Rigid,
    /// `T = β A + (1 − β) R` with `A = Apq Aqq⁻¹` scaled to unit determinant (area- or
    /// volume-preserving). The body may keep shears and stretches in proportion to β. An inverted or
    /// collapsed fit (`det A ≤ 0`) is replaced by `R`, so the body always recovers.
    Linear {
        /// Blend towards the linear fit, in `[0, 1]`; see [`BETA`].
        beta: f32,
    },
    /// `T̃ = β Ã + (1 − β) [R 0]` over the quadratic basis `q̃` (5 terms in 2D): bending and
    /// twisting modes as well.
    Quadratic {
        /// Blend towards the quadratic fit, in `[0, 1]`; see [`BETA`].
        beta: f32,
    },
}

impl Deformation {
    /// The names as scene files spell them.
    pub const NAMES: &'static [&'static str] = &["rigid", "linear", "quadratic"];

    /// A mode by name with its β.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for an unknown name, [`Error::InvalidParameter`] for β outside
    /// `[0, 1]` or NaN.
    pub fn from_name(name: &str, beta: f64) -> Result<Self, Error> {
        match name {
            "rigid" => Ok(Deformation::Rigid),
            "linear" => Ok(Deformation::Linear {
                beta: BETA.check(beta)?,
            }),
            "quadratic" => Ok(Deformation::Quadratic {
                beta: BETA.check(beta)?,
            }),
            other => Err(Error::InvalidValue {
                what: "deformation".into(),
                index: 0,
                message: format!("unknown mode {other:?} (known: {})", Self::NAMES.join(", ")),
            }),
        }
    }

    /// The name as scene files spell it.
    pub fn name(&self) -> &'static str {
        match self {
            Deformation::Rigid => "rigid",
            Deformation::Linear { .. } => "linear",
            Deformation::Quadratic { .. } => "quadratic",
        }
    }

    /// β, or 0 for the rigid mode.
    pub fn beta(&self) -> f32 {
        match *self {
            Deformation::Rigid => 0.0,
            Deformation::Linear { beta } | Deformation::Quadratic { beta } => beta,
        }
    }
}
