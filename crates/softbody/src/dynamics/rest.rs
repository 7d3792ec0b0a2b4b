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

/// How many steps of the f32 grid at a body's distance from the origin a particle may stay from its
/// goal, and move per step, and still count as at rest ([`RestTolerance::resolved`]).
pub const RESOLVED_STEPS: f32 = 4.0;

impl RestTolerance {
    /// The defaults for a body of particle spacing `spacing`: `1e-3 × spacing` and
    /// `1e-3 × spacing` per second ([`REST_POSITION_TOLERANCE`], [`REST_VELOCITY_TOLERANCE`]).
    pub fn for_spacing(spacing: f32) -> Self {
        Self {
            position: REST_POSITION_TOLERANCE.default_f32() * spacing,
            velocity: REST_VELOCITY_TOLERANCE.default_f32() * spacing,
        }
    }

    /// These tolerances, but none below what f32 resolves at `reach` world units from the origin
    /// in steps of `h` seconds for a body of damping `damping` (δ per step): [`RESOLVED_STEPS`] of
    /// f32's spacing there (`ε · reach`, ε = 2⁻²³·2) of distance, and as many per step of speed;
    /// `√(0.02 / δ)` times more for damping under the thesis's 0.02.
    ///
    /// Near its goal a particle's update rounds to the f32 grid every step, and there the rounding
    /// alone can keep it trembling by a few grid steps at a few grid steps per step for ever: a
    /// body of spacing 1 at 250 units from the origin, stepped at h = 0.01, never came to rest by
    /// the plain tolerance (its particles held at about 3 grid steps per step, 5·10⁻³ units/s,
    /// against 10⁻³). The rounding feeds an oscillator that loses δ of its speed per step, so the
    /// trembling grows as `1/√δ` (6 grid steps from the goal with δ = 0.002). Motion below the
    /// floor is not resolved where the body is; it counts as rest.
    ///
    /// ```
    /// use softbody::dynamics::RestTolerance;
    /// let t = RestTolerance { position: 1e-3, velocity: 1e-3 };
    /// assert_eq!(t.resolved(10.0, 0.1, 0.02), t); // near the origin: unchanged
    /// let far = t.resolved(250.0, 0.01, 0.02);
    /// assert_eq!(far.position, 1e-3);
    /// assert!(far.velocity > 1e-2); // 4 · ε · 250 / 0.01
    /// assert!(t.resolved(250.0, 0.01, 0.002).velocity > 3.0 * far.velocity);
    /// ```
    pub fn resolved(self, reach: f32, h: f32, damping: f32) -> Self {
        let weak = if damping > 0.0 {
            (0.02 / damping).sqrt().max(1.0)
        } else {
            1.0
        };
        let grid = RESOLVED_STEPS * weak * f32::EPSILON * reach.abs();
        if !(grid.is_finite() && h > 0.0) {
            return self;
        }
        Self {
            position: self.position.max(grid),
            velocity: self.velocity.max(grid / h),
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
