//! Dragging: how a grabbed particle's motion spreads to the rest of the body.
//!
//! The thesis moves the grabbed particle by the full mouse delta and every other particle by
//! `delta / d`, with `d` its *rest* distance to the grabbed particle: near ones follow, far ones
//! barely move. [`Falloff`] generalises that factor. Dragging lives in the core so that the app and
//! headless scenes (`drags` in a scene file) deform bodies the same way; see [`Body::drag`] and
//! [`Body::pick`].
//!
//! [`Body::drag`]: crate::Body::drag
//! [`Body::pick`]: crate::Body::pick

use crate::error::Error;
use crate::params::{FALLOFF_LENGTH, GAUSSIAN_RADIUS};

/// How much of a drag a particle receives, as a function of its rest distance `d` to the grabbed
/// particle. The grabbed particle itself (d = 0) always moves by the full delta.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Falloff {
    /// The thesis's `q` mode: only the grabbed particle moves.
    Individual,
    /// The thesis's falloff: factor `min(1, L / d)`. The thesis divided by `d` in pixels, which is
    /// `L = 1` ([`FALLOFF_LENGTH`]'s default) with one world unit per pixel.
    InverseDistance {
        /// `L`, in world units.
        length: f32,
    },
    /// A smooth bump: factor `exp(−(d / r)²)`.
    Gaussian {
        /// `r`, in world units ([`GAUSSIAN_RADIUS`]).
        radius: f32,
    },
}

impl Default for Falloff {
    fn default() -> Self {
        Falloff::InverseDistance {
            length: FALLOFF_LENGTH.default_f32(),
        }
    }
}

impl Falloff {
    /// The names as scene files spell them.
    pub const NAMES: &'static [&'static str] = &["inverse_distance", "individual", "gaussian"];

    /// The name as scene files spell it.
    pub fn name(&self) -> &'static str {
        match self {
            Falloff::Individual => "individual",
            Falloff::InverseDistance { .. } => "inverse_distance",
            Falloff::Gaussian { .. } => "gaussian",
        }
    }

    /// The Gaussian falloff with the default radius.
    pub fn gaussian() -> Self {
        Falloff::Gaussian {
            radius: GAUSSIAN_RADIUS.default_f32(),
        }
    }

    /// Checks the falloff's length or radius.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a length or radius that is not positive and finite.
    pub fn validate(&self) -> Result<(), Error> {
        match *self {
            Falloff::Individual => Ok(()),
            Falloff::InverseDistance { length } => {
                FALLOFF_LENGTH.check(f64::from(length)).map(|_| ())
            }
            Falloff::Gaussian { radius } => GAUSSIAN_RADIUS.check(f64::from(radius)).map(|_| ()),
        }
    }

    /// The factor for a particle at rest distance `d ≥ 0` from the grabbed particle; 1 at `d = 0`,
    /// never above 1, never negative. Particles that share the grabbed particle's rest position
    /// (d = 0) move with it.
    #[inline]
    pub fn factor(&self, d: f32) -> f32 {
        match *self {
            Falloff::Individual => {
                if d == 0.0 {
                    1.0
                } else {
                    0.0
                }
            }
            Falloff::InverseDistance { length } => {
                if d <= length {
                    1.0
                } else {
                    length / d
                }
            }
            Falloff::Gaussian { radius } => {
                let t = d / radius;
                libm::expf(-t * t)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factors_are_one_at_the_grabbed_particle_and_fall_off() {
        for f in [Falloff::Individual, Falloff::default(), Falloff::gaussian()] {
            assert_eq!(f.factor(0.0), 1.0, "{f:?}");
            let mut last = 1.0;
            for d in [0.5f32, 1.0, 2.0, 10.0, 100.0] {
                let v = f.factor(d);
                assert!((0.0..=last).contains(&v), "{f:?} at {d}: {v}");
                last = v;
            }
        }
        // The thesis: delta / d with d in pixels.
        let thesis = Falloff::InverseDistance { length: 1.0 };
        assert_eq!(thesis.factor(4.0), 0.25);
        assert_eq!(thesis.factor(0.5), 1.0);
        assert!(
            Falloff::InverseDistance { length: f32::NAN }
                .validate()
                .is_err()
        );
        assert!(Falloff::Gaussian { radius: 0.0 }.validate().is_err());
    }
}
