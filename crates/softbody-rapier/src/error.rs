//! What the coupling refuses.

use std::fmt;

/// An attachment or a coupling setting that cannot be made, with what was wrong.
#[derive(Clone, Debug, PartialEq)]
pub enum CouplingError {
    /// No soft body at this index.
    NoBody(usize),
    /// No rigid body with this handle (its index and generation).
    NoRigidBody(u32, u32),
    /// No particle of the body within the radius of the point.
    NoParticles {
        /// The soft body's index.
        body: usize,
        /// The radius searched, world units.
        radius: f32,
    },
    /// A value out of its range.
    Invalid {
        /// Which value.
        what: String,
        /// What it is.
        value: String,
        /// What it must be.
        range: String,
    },
}

impl CouplingError {
    /// A value out of its range.
    #[cfg_attr(not(feature = "rapier"), allow(dead_code))]
    pub(crate) fn invalid(what: impl Into<String>, value: impl ToString, range: &str) -> Self {
        Self::Invalid {
            what: what.into(),
            value: value.to_string(),
            range: range.to_string(),
        }
    }
}

impl fmt::Display for CouplingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoBody(i) => write!(f, "there is no soft body {i}"),
            Self::NoRigidBody(i, g) => {
                write!(
                    f,
                    "there is no rigid body with handle ({i}, generation {g})"
                )
            }
            Self::NoParticles { body, radius } => {
                write!(
                    f,
                    "soft body {body} has no particle within {radius} of the point"
                )
            }
            Self::Invalid { what, value, range } => {
                write!(f, "{what} is {value}; it must be {range}")
            }
        }
    }
}

impl std::error::Error for CouplingError {}
