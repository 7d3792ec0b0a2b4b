//! Stage timers of a step.

use std::sync::OnceLock;

/// The named stages of a step, in the order they run.
///
/// A body alone in the void in the release mode or the plain continuous mode runs only *fit*,
/// *goals* and *integrate* ([`Body::step`](crate::Body::step)); a body in a physical world
/// ([`World`](crate::World) with gravity, walls, obstacles or collisions, or a body with plasticity or
/// lattice regions) runs the first seven; *fracture* runs after the step of a world, for the bodies
/// that can break.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Stage {
    /// External forces: gravity and the body's own acceleration are added to the velocities (capped
    /// at the travel limit only when the world could not take enough substeps, and then counted:
    /// see [`World::clipped`](crate::World::clipped)).
    Forces,
    /// Prediction: every particle moves by `h v` to a predicted position.
    Predict,
    /// Collisions: predicted positions are pushed out of walls, obstacles and other particles, every
    /// push recorded in a contact patch; and the contact response, Coulomb friction and restitution
    /// for whole bodies from those patches (timed with it).
    Collide,
    /// Shape matching, part one: centre of mass, moment matrices, rotation and deformation fit.
    /// Runs every step in the continuous mode, once per release in the release mode.
    Fit,
    /// Shape matching, part two: goal positions `g = T q + c` from the fitted pose (or the average of
    /// the lattice regions' fits). In the plain continuous rigid and linear modes the goals are
    /// computed inside the integration pass (one pass over the particles instead of two), and their
    /// time is counted there.
    Goals,
    /// Plasticity: the rest shape creeps towards the current deformation past the yield limit.
    Plasticity,
    /// Semi-implicit Euler: velocities pulled towards the goals, damped (relative to the rigid
    /// motion in the continuous mode) and accelerated, then positions advanced; on the physical path
    /// also the second push-out, the velocities from the positions, the contact response given to
    /// the particles and the damping. The rest test is counted here.
    Integrate,
    /// Fracture, after the step: links stretched or bent past the body's limits break, blades
    /// cut, and bodies that no unbroken link holds together fall apart into pieces. Bodies with no
    /// fracture limits and nothing to cut skip it.
    Fracture,
}

impl Stage {
    /// Every stage, in order.
    pub const ALL: [Stage; 8] = [
        Stage::Forces,
        Stage::Predict,
        Stage::Collide,
        Stage::Fit,
        Stage::Goals,
        Stage::Plasticity,
        Stage::Integrate,
        Stage::Fracture,
    ];
    /// Number of stages.
    pub const COUNT: usize = Self::ALL.len();

    /// A short lower-case name.
    pub fn name(&self) -> &'static str {
        match self {
            Stage::Forces => "forces",
            Stage::Predict => "predict",
            Stage::Collide => "collide",
            Stage::Fit => "fit",
            Stage::Goals => "goals",
            Stage::Plasticity => "plasticity",
            Stage::Integrate => "integrate",
            Stage::Fracture => "fracture",
        }
    }
}

/// Wall time spent in each stage, for the last step and in total.
///
/// Timings are measurements, not results: they differ run to run and are never part of a
/// simulation's output.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct StepStats {
    /// Seconds per stage of the last step, indexed like [`Stage::ALL`].
    pub last: [f64; Stage::COUNT],
    /// Seconds per stage over all steps.
    pub total: [f64; Stage::COUNT],
    /// Steps measured.
    pub steps: u64,
    /// Particles in the last step.
    pub particles: usize,
}

impl StepStats {
    /// Seconds of the last step, all stages.
    pub fn last_seconds(&self) -> f64 {
        self.last.iter().sum()
    }

    /// Seconds of all steps, all stages.
    pub fn total_seconds(&self) -> f64 {
        self.total.iter().sum()
    }

    /// Mean seconds per step.
    pub fn mean_step_seconds(&self) -> f64 {
        if self.steps == 0 {
            0.0
        } else {
            self.total_seconds() / self.steps as f64
        }
    }

    /// Seconds of one stage in the last step.
    pub fn stage(&self, stage: Stage) -> f64 {
        self.last[stage as usize]
    }

    /// Charges `seconds` to `stage` in the last step and the total (time spent outside any one
    /// body, such as the world's collision stage).
    pub fn charge(&mut self, stage: Stage, seconds: f64) {
        self.last[stage as usize] += seconds;
        self.total[stage as usize] += seconds;
    }

    /// Records `steps` steps that took `times` per stage.
    pub(crate) fn record(&mut self, times: [f64; Stage::COUNT], particles: usize, steps: u64) {
        let share = 1.0 / steps.max(1) as f64;
        self.last = times.map(|t| t * share);
        for (total, t) in self.total.iter_mut().zip(times) {
            *total += t;
        }
        self.steps += steps;
        self.particles = particles;
    }

    /// Adds another body's stats of the same step (for a world of several bodies).
    pub fn merge(&mut self, other: &StepStats) {
        for i in 0..Stage::COUNT {
            self.last[i] += other.last[i];
            self.total[i] += other.total[i];
        }
        self.particles += other.particles;
        self.steps = self.steps.max(other.steps);
    }
}

/// The clock the stage timers read, when the host set one ([`set_time_source`]).
static TIME_SOURCE: OnceLock<fn() -> f64> = OnceLock::new();

/// Sets the clock the stage timers of [`StepStats`] read: a function giving seconds from any fixed
/// origin, never decreasing. Returns `false` (and changes nothing) when one was already set.
///
/// Native builds need none: they use `std::time::Instant`. On `wasm32-unknown-unknown` there is
/// no standard clock (`Instant::now` panics there), so the stage times read 0 until the host
/// gives one — a web page passes `performance.now() / 1000`. The core itself stays free of any
/// web dependency.
pub fn set_time_source(now: fn() -> f64) -> bool {
    TIME_SOURCE.set(now).is_ok()
}

/// Seconds from a fixed origin: the host's clock when set ([`set_time_source`]), else the
/// platform's (0 where there is none). Stage timers beside the core (the Rapier coupling) read
/// it too, so they work wherever the core's do.
pub fn now() -> f64 {
    match TIME_SOURCE.get() {
        Some(source) => source(),
        None => platform_now(),
    }
}

#[cfg(not(all(target_arch = "wasm32", target_os = "unknown")))]
fn platform_now() -> f64 {
    static ORIGIN: OnceLock<std::time::Instant> = OnceLock::new();
    ORIGIN
        .get_or_init(std::time::Instant::now)
        .elapsed()
        .as_secs_f64()
}

#[cfg(all(target_arch = "wasm32", target_os = "unknown"))]
fn platform_now() -> f64 {
    0.0
}

/// Times the stages of one step.
pub(crate) struct StageTimer {
    last: [f64; Stage::COUNT],
    mark: f64,
}

impl StageTimer {
    pub(crate) fn start() -> Self {
        Self {
            last: [0.0; Stage::COUNT],
            mark: now(),
        }
    }

    /// Ends `stage`: the time since the last mark is charged to it.
    pub(crate) fn end(&mut self, stage: Stage) {
        let now = now();
        self.last[stage as usize] += (now - self.mark).max(0.0);
        self.mark = now;
    }

    /// Folds a batch of `steps` steps into `stats` (the last step's share is the batch's mean).
    pub(crate) fn finish_many(self, stats: &mut StepStats, particles: usize, steps: u64) {
        let share = 1.0 / steps.max(1) as f64;
        stats.last = self.last.map(|t| t * share);
        for i in 0..Stage::COUNT {
            stats.total[i] += self.last[i];
        }
        stats.steps += steps;
        stats.particles = particles;
    }

    /// Adds the stage times so far to `acc` (a step whose stages run in several calls).
    pub(crate) fn add_to(self, acc: &mut [f64; Stage::COUNT]) {
        for (a, t) in acc.iter_mut().zip(self.last) {
            *a += t;
        }
    }

    /// Folds this step into `stats`.
    pub(crate) fn finish(self, stats: &mut StepStats, particles: usize) {
        stats.last = self.last;
        for i in 0..Stage::COUNT {
            stats.total[i] += self.last[i];
        }
        stats.steps += 1;
        stats.particles = particles;
    }
}
