//! A world: several bodies stepped together on one clock.

use crate::body::Body;
use crate::clock::FixedClock;
use crate::dim::Dim;
use crate::error::Error;
use crate::params::{DT, MAX_STEPS_PER_FRAME};
use crate::stats::StepStats;

/// Bodies that share a step interval and a fixed-step clock.
///
/// ```
/// use softbody::{BodyBuilder, Builtin, Dim2, World};
/// let body = BodyBuilder::builtin(Builtin::Glass).unwrap().build().unwrap();
/// let mut world = World::<Dim2>::new(0.1).unwrap();
/// world.add(body);
/// let steps = world.advance(0.35).unwrap(); // wall time in, fixed steps out
/// assert_eq!(steps, 3);
/// ```
#[derive(Clone, Debug)]
pub struct World<D: Dim> {
    bodies: Vec<Body<D>>,
    clock: FixedClock,
    steps: u64,
}

impl<D: Dim> World<D> {
    /// An empty world with steps of `dt` seconds.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] outside [`DT`]'s range.
    pub fn new(dt: f64) -> Result<Self, Error> {
        Ok(Self {
            bodies: Vec::new(),
            clock: FixedClock::new(dt, MAX_STEPS_PER_FRAME.default as u32)?,
            steps: 0,
        })
    }

    /// Adds a body; returns its index.
    pub fn add(&mut self, body: Body<D>) -> usize {
        self.bodies.push(body);
        self.bodies.len() - 1
    }

    /// The bodies.
    pub fn bodies(&self) -> &[Body<D>] {
        &self.bodies
    }

    /// The bodies, mutable.
    pub fn bodies_mut(&mut self) -> &mut [Body<D>] {
        &mut self.bodies
    }

    /// The step interval in seconds.
    pub fn dt(&self) -> f64 {
        self.clock.dt()
    }

    /// The clock, to change its step or cap.
    pub fn clock_mut(&mut self) -> &mut FixedClock {
        &mut self.clock
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// True when every body is at rest.
    pub fn is_at_rest(&self) -> bool {
        self.bodies.iter().all(Body::is_at_rest)
    }

    /// One step of every body.
    ///
    /// # Errors
    /// Only if the step interval is invalid, which [`World::new`] prevents.
    pub fn step(&mut self) -> Result<(), Error> {
        let h = DT.check(self.clock.dt())?;
        for body in &mut self.bodies {
            body.step(h)?;
        }
        self.steps += 1;
        Ok(())
    }

    /// `n` steps of every body, with [`Body::step_many`] (bit-identical to `n` calls of
    /// [`World::step`], faster for bodies settling in the release mode).
    ///
    /// # Errors
    /// As [`World::step`].
    pub fn step_many(&mut self, n: u64) -> Result<(), Error> {
        let h = DT.check(self.clock.dt())?;
        for body in &mut self.bodies {
            body.step_many(h, n)?;
        }
        self.steps += n;
        Ok(())
    }

    /// Adds `elapsed` seconds of wall time to the clock and runs the steps that are due; returns
    /// how many ran.
    ///
    /// # Errors
    /// As [`World::step`].
    pub fn advance(&mut self, elapsed: f64) -> Result<u32, Error> {
        let n = self.clock.advance(elapsed);
        self.step_many(u64::from(n))?;
        Ok(n)
    }

    /// Stage timers of every body, added up.
    pub fn stats(&self) -> StepStats {
        let mut s = StepStats::default();
        for b in &self.bodies {
            s.merge(b.stats());
        }
        s
    }
}
