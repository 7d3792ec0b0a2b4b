//! The fixed-step clock: how many simulation steps a frame of wall time is worth.
//!
//! The thesis advanced its physics only when a fixed interval of real time had passed, so that the
//! simulation runs at the same speed on any computer. [`FixedClock`] does that with an accumulator:
//! each frame adds its elapsed time, and whole steps of `dt` are taken out. Because the remainder is
//! carried, a 30 fps display and a 144 fps display run the same number of steps per second.

use crate::error::Error;
use crate::params::{DT, MAX_STEPS_PER_FRAME};

/// A fixed-step accumulator clock.
///
/// ```
/// use softbody::FixedClock;
/// let mut clock = FixedClock::new(0.1, 8).unwrap();
/// assert_eq!(clock.advance(0.25), 2); // two steps of 0.1 s, 0.05 s carried
/// assert_eq!(clock.advance(0.05), 1); // the carried time completes a step
/// ```
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct FixedClock {
    dt: f64,
    accumulator: f64,
    max_steps_per_frame: u32,
    dropped: f64,
}

impl FixedClock {
    /// A clock of steps of `dt` seconds that runs at most `max_steps_per_frame` steps per call.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when `dt` or the cap is outside its range ([`DT`],
    /// [`MAX_STEPS_PER_FRAME`]).
    pub fn new(dt: f64, max_steps_per_frame: u32) -> Result<Self, Error> {
        DT.check(dt)?;
        MAX_STEPS_PER_FRAME.check(f64::from(max_steps_per_frame))?;
        Ok(Self {
            dt,
            accumulator: 0.0,
            max_steps_per_frame,
            dropped: 0.0,
        })
    }

    /// The step interval in seconds.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Changes the step interval, keeping the carried time.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] outside [`DT`]'s range.
    pub fn set_dt(&mut self, dt: f64) -> Result<(), Error> {
        DT.check(dt)?;
        self.dt = dt;
        Ok(())
    }

    /// Adds `elapsed` seconds of wall time and returns how many steps to run now.
    ///
    /// Negative, NaN or infinite `elapsed` counts as no time. When more than the cap of steps is
    /// due, the cap is returned and the surplus time is dropped (see [`FixedClock::dropped`]): a
    /// slow frame makes the simulation lag, never snowball.
    pub fn advance(&mut self, elapsed: f64) -> u32 {
        if elapsed.is_finite() && elapsed > 0.0 {
            self.accumulator += elapsed;
        }
        // A tiny tolerance so that e.g. ten frames of 0.01 s make exactly one step of 0.1 s.
        let due = ((self.accumulator + self.dt * 1e-9) / self.dt).floor();
        let steps = due.min(f64::from(self.max_steps_per_frame));
        self.accumulator -= steps * self.dt;
        if due > steps {
            self.dropped += self.accumulator;
            self.accumulator = 0.0;
        }
        self.accumulator = self.accumulator.max(0.0);
        steps as u32
    }

    /// Time carried to the next frame, in `[0, dt)`.
    pub fn carried(&self) -> f64 {
        self.accumulator
    }

    /// How far into the next step the carried time is, in `[0, 1)`: for drawing an interpolated state.
    pub fn fraction(&self) -> f64 {
        (self.accumulator / self.dt).clamp(0.0, 1.0)
    }

    /// Total wall time dropped because frames were too slow, in seconds.
    pub fn dropped(&self) -> f64 {
        self.dropped
    }

    /// Forgets carried time (after a pause).
    pub fn reset(&mut self) {
        self.accumulator = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steps_over(total: f64, fps: f64, dt: f64) -> u64 {
        let mut clock = FixedClock::new(dt, 1000).unwrap();
        let frames = (total * fps).round() as u64;
        (0..frames)
            .map(|_| u64::from(clock.advance(1.0 / fps)))
            .sum()
    }

    #[test]
    fn simulation_speed_does_not_depend_on_the_frame_rate() {
        for dt in [0.1, 0.01, 1.0 / 60.0] {
            let at30 = steps_over(10.0, 30.0, dt);
            let at144 = steps_over(10.0, 144.0, dt);
            let at7 = steps_over(10.0, 7.0, dt);
            let want = (10.0 / dt).round() as u64;
            for got in [at30, at144, at7] {
                assert!(got.abs_diff(want) <= 1, "dt {dt}: {got} steps, want {want}");
            }
        }
    }

    #[test]
    fn a_slow_frame_is_capped_and_its_surplus_dropped() {
        let mut clock = FixedClock::new(0.1, 4).unwrap();
        assert_eq!(clock.advance(10.0), 4);
        assert!(clock.dropped() > 9.5);
        assert_eq!(clock.advance(0.1), 1);
        assert_eq!(clock.advance(f64::NAN), 0);
        assert_eq!(clock.advance(-3.0), 0);
        assert!(FixedClock::new(0.0, 4).is_err());
        assert!(FixedClock::new(0.1, 0).is_err());
    }
}
