//! Whether a body moves, and when it counts as at rest.
//!
//! # The rest rules
//!
//! A body takes one of two step paths, and each has one rest rule:
//!
//! * **Settling** — the release mode, and the continuous mode alone in the void (no plasticity,
//!   no regions): the step of the thesis, with fixed or refitted goals. The body is at rest after
//!   a step in which **every particle is within the position tolerance of its goal and slower than
//!   the velocity tolerance** ([`RestTolerance`]). The test is exact per particle and fused into
//!   the integration pass. In the release mode the body then stops (its velocities are zeroed)
//!   until the next drag; in the continuous mode it keeps stepping and stays at rest while the
//!   test holds.
//! * **Physical** — the continuous mode in a world with gravity, walls, obstacles or particle
//!   collisions, or a body with plasticity or lattice regions. Goals move with every contact, and
//!   a body resting on a floor is pressed a little off its goals for good, so the position test
//!   would never pass. The body is at rest after [`REST_HOLD_STEPS`] steps in a row with **every
//!   particle slower than the velocity tolerance** (a single slow step is only the turning point
//!   of a swing).
//!
//! Either way [`BodyState::AtRest`] keeps the step at which the body first came to rest, for as
//! long as it stays at rest.

use crate::dynamics::{Mode, RestTolerance};

/// What a body is doing.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum BodyState {
    /// Release mode, before [`Body::release`](crate::Body::release) or after a drag: particles stay
    /// where they are put.
    Deforming,
    /// Moving towards the goals.
    Moving,
    /// At rest by the rule of the body's step path (see the module docs of `body::activation`:
    /// position and velocity within the tolerances when settling; velocity alone, for
    /// [`REST_HOLD_STEPS`] steps, on the physical path) since step `step`. In the release mode
    /// nothing moves until the next drag.
    AtRest {
        /// The step count at which the body came to rest.
        step: u64,
    },
}

/// A physical body is at rest after this many steps in a row with every particle slower than the
/// velocity tolerance (a single slow step is only the turning point of a swing).
pub const REST_HOLD_STEPS: u32 = 8;

/// A body's mode, state, tolerances and counters.
#[derive(Copy, Clone, Debug)]
pub(crate) struct Activation {
    /// Release or continuous.
    pub mode: Mode,
    /// What the body is doing.
    pub state: BodyState,
    /// The rest tolerances.
    pub tolerance: RestTolerance,
    /// Steps taken.
    pub steps: u64,
    /// Consecutive physical steps with every particle slower than the velocity tolerance.
    pub calm_steps: u32,
}

impl Activation {
    /// A body at rest at step 0, in the default mode.
    pub fn new(tolerance: RestTolerance) -> Self {
        Self {
            mode: Mode::default(),
            state: BodyState::AtRest { step: 0 },
            tolerance,
            steps: 0,
            calm_steps: 0,
        }
    }

    /// True when at rest.
    pub fn is_at_rest(&self) -> bool {
        matches!(self.state, BodyState::AtRest { .. })
    }

    /// The settling rule after a step: `moving` is whether some particle failed the position and
    /// velocity test.
    pub fn settled(&mut self, moving: bool) {
        self.state = match (moving, self.state) {
            (false, BodyState::AtRest { step }) => BodyState::AtRest { step },
            (false, _) => BodyState::AtRest { step: self.steps },
            (true, _) => BodyState::Moving,
        };
    }

    /// The physical rule after a step: `moving` is whether some particle is faster than the
    /// velocity tolerance.
    pub fn physical(&mut self, moving: bool) {
        self.calm_steps = if moving { 0 } else { self.calm_steps + 1 };
        let calm = self.calm_steps >= REST_HOLD_STEPS;
        self.state = match self.state {
            BodyState::AtRest { step } if calm => BodyState::AtRest { step },
            _ if calm => BodyState::AtRest { step: self.steps },
            _ => BodyState::Moving,
        };
    }
}
