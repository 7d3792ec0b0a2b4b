//! Rest detection tolerances.

use crate::error::Error;
use crate::params::{REST_POSITION_TOLERANCE, REST_VELOCITY_TOLERANCE};

/// When a body counts as at rest: every particle within `position` of its goal **and** slower than
/// `velocity`. Checking the velocity too keeps a particle that swings through its goal from
/// stopping the settle (the thesis's stop test).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct RestTolerance {
    /// Distance to the goal, in world units.
    pub position: f32,
    /// Speed, in world units per second.
    pub velocity: f32,
}

impl RestTolerance {
    /// The defaults for a body of particle spacing `spacing`: `1e-3 × spacing` and
    /// `1e-3 × spacing` per second ([`REST_POSITION_TOLERANCE`], [`REST_VELOCITY_TOLERANCE`]).
    pub fn for_spacing(spacing: f32) -> Self {
        Self {
            position: REST_POSITION_TOLERANCE.default_f32() * spacing,
            velocity: REST_VELOCITY_TOLERANCE.default_f32() * spacing,
        }
    }

    /// Tolerances relative to the spacing.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when a relative tolerance is outside its range.
    pub fn relative(spacing: f32, position: f64, velocity: f64) -> Result<Self, Error> {
        Ok(Self {
            position: REST_POSITION_TOLERANCE.check(position)? * spacing,
            velocity: REST_VELOCITY_TOLERANCE.check(velocity)? * spacing,
        })
    }
}
