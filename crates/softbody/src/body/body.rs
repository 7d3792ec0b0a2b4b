//! The body: particles, their rest shape, and the step that springs them back.
//!
//! # Design
//!
//! Particle data is struct-of-arrays, split by how hot it is:
//!
//! * **hot**, touched every step: `positions`, `velocities`, `goals` — one `Vec<D::Vector>` each
//!   (8 bytes per particle per array in 2D);
//! * **warm**, read by every fit: the rest offsets (and masses, when not uniform) in [`RestShape`];
//! * **cold**, per body: parameters, the fitted [`Pose`], the state, stage timers, scratch space.
//!
//! A 2D body of uniform mass costs 32 bytes per particle. [`Body::step`] runs named stages
//! ([`Stage`]): *fit* and *goals* (every step in [`Mode::Continuous`], once per release in
//! [`Mode::Release`]), then *integrate*, which also counts the particles not yet at rest. A step
//! allocates nothing once the body has stepped once.

use crate::body::{Lattice, RestShape};
use crate::dim::Dim;
use crate::drag::Falloff;
use crate::dynamics::{
    Integrator, Mode, RestTolerance, integrate, integrate_many, integrate_with_goals,
};
use crate::error::Error;
use crate::kernels::MomentSums;
use crate::params::{BETA, COLLISION_RADIUS, DAMPING, DT, STIFFNESS};
use crate::shape::{
    Deformation, FitInput, FitScratch, Moments, Plasticity, Pose, Regions, RotationEstimator,
    fit_pose, fits_from_moments_alone, goal_bias, pose_from_moments, write_goals,
};
use crate::stats::{Stage, StageTimer, StepStats};

/// What a body is doing.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum BodyState {
    /// Release mode, before [`Body::release`] or after a drag: particles stay where they are put.
    Deforming,
    /// Moving towards the goals.
    Moving,
    /// Every particle within the rest tolerances of its goal since step `step` (the body's step
    /// count when it came to rest). In the release mode nothing moves until the next drag.
    AtRest {
        /// The step count at which the body came to rest.
        step: u64,
    },
}

/// An elastic body of particles, simulated by shape matching.
///
/// Build one with [`BodyBuilder`](crate::BodyBuilder). The thesis's interaction is [`Body::pick`],
/// [`Body::drag`], [`Body::release`], then [`Body::step`] until [`Body::is_at_rest`].
///
/// ```
/// use softbody::{BodyBuilder, Builtin, Falloff, Dim2};
/// let mut body = BodyBuilder::builtin(Builtin::Rectangle { width: 8, height: 4 }).unwrap().build().unwrap();
/// let corner = body.pick([-21.0, 9.0].into(), 10.0).unwrap();
/// body.drag(corner, [30.0, 10.0].into(), Falloff::default()).unwrap();
/// body.release();
/// while !body.is_at_rest() {
///     body.step(0.1).unwrap();
/// }
/// // Back in its rest shape, at a rigid pose.
/// let rest = body.rest();
/// let pose = body.pose();
/// for (i, &x) in body.positions().iter().enumerate() {
///     assert!((x - pose.goal(rest, rest.offsets()[i])).length() < 0.01);
/// }
/// ```
#[derive(Clone, Debug)]
pub struct Body<D: Dim> {
    // Hot.
    positions: Vec<D::Vector>,
    velocities: Vec<D::Vector>,
    goals: Vec<D::Vector>,
    // Warm.
    rest: RestShape<D>,
    // Cold.
    spacing: f32,
    stiffness: f32,
    damping: f32,
    acceleration: D::Vector,
    deformation: Deformation,
    rotation: RotationEstimator,
    mode: Mode,
    tolerance: RestTolerance,
    state: BodyState,
    pose: Pose<D>,
    goal_bias: D::Vector,
    steps: u64,
    stats: StepStats,
    scratch: FitScratch<D>,
    /// [`Body::step_many`]'s working space: a copy of one chunk (the witness), the chunk masks of
    /// the last batch, and the chunk to witness the next one.
    witness: (Vec<D::Vector>, Vec<D::Vector>),
    chunk_masks: Vec<u64>,
    next_witness: usize,
    /// Per-chunk results of the continuous mode's fused pass.
    chunk_sums: Vec<(u64, MomentSums)>,
    /// Moment sums of the current positions, left by the last continuous step for the next fit;
    /// `None` after anything else touched the positions.
    fused: Option<Moments<D>>,
    /// A particle held at a point (live dragging), see [`Body::pin`].
    pin: Option<(usize, D::Vector)>,
    // The physical step (see `World`).
    /// Where a blueprint body's particles sit on its grid.
    lattice: Option<Lattice>,
    /// Collision radius, world units.
    collision_radius: f32,
    self_collision: bool,
    plasticity: Option<Plasticity>,
    /// The plastic state `Sp` (identity when the body never yielded).
    plastic: D::DMatrix,
    regions: Option<Box<Regions<D>>>,
    /// Positions at the start of the current physical step.
    previous: Vec<D::Vector>,
    /// Stage times of the physical step so far.
    pending: [f64; Stage::COUNT],
    /// Consecutive physical steps with every particle slower than the rest tolerance.
    still: u32,
}

/// A physical body is at rest after this many steps in a row with every particle slower than the
/// velocity tolerance (a single slow step is only the turning point of a swing).
pub const REST_HOLD_STEPS: u32 = 8;

impl<D: Dim> Body<D> {
    pub(crate) fn from_rest(
        rest: RestShape<D>,
        spacing: f32,
        tolerance: RestTolerance,
        lattice: Option<Lattice>,
    ) -> Self {
        let n = rest.len();
        let positions: Vec<D::Vector> = (0..n).map(|i| rest.position(i)).collect();
        let pose = Pose::identity(rest.centre());
        Self {
            goals: positions.clone(),
            positions,
            velocities: vec![D::zero(); n],
            rest,
            spacing,
            stiffness: STIFFNESS.default_f32(),
            damping: DAMPING.default_f32(),
            acceleration: D::zero(),
            deformation: Deformation::default(),
            rotation: RotationEstimator::default(),
            mode: Mode::default(),
            tolerance,
            state: BodyState::AtRest { step: 0 },
            pose,
            goal_bias: D::zero(),
            steps: 0,
            stats: StepStats::default(),
            scratch: FitScratch::default(),
            witness: (Vec::new(), Vec::new()),
            chunk_masks: Vec::new(),
            next_witness: 0,
            chunk_sums: Vec::new(),
            fused: None,
            pin: None,
            lattice,
            collision_radius: spacing * COLLISION_RADIUS.default_f32(),
            self_collision: false,
            plasticity: None,
            plastic: D::dmat_identity(),
            regions: None,
            previous: Vec::new(),
            pending: [0.0; Stage::COUNT],
            still: 0,
        }
    }

    /// Number of particles (at least 1).
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Always false: a body has at least one particle.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Current positions, in particle order.
    pub fn positions(&self) -> &[D::Vector] {
        &self.positions
    }

    /// Current velocities, in world units per second.
    pub fn velocities(&self) -> &[D::Vector] {
        &self.velocities
    }

    /// Goal positions of the last fit.
    pub fn goals(&self) -> &[D::Vector] {
        &self.goals
    }

    /// The rest shape.
    pub fn rest(&self) -> &RestShape<D> {
        &self.rest
    }

    /// The pose of the last fit (at release, or at the last step in the continuous mode).
    pub fn pose(&self) -> &Pose<D> {
        &self.pose
    }

    /// What the body is doing.
    pub fn state(&self) -> BodyState {
        self.state
    }

    /// True when at rest.
    pub fn is_at_rest(&self) -> bool {
        matches!(self.state, BodyState::AtRest { .. })
    }

    /// The step count at which the body came to rest, if it is at rest.
    pub fn rest_step(&self) -> Option<u64> {
        match self.state {
            BodyState::AtRest { step } => Some(step),
            _ => None,
        }
    }

    /// Steps taken so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Stage timers.
    pub fn stats(&self) -> &StepStats {
        &self.stats
    }

    /// Particle spacing (the scale of the rest tolerances).
    pub fn spacing(&self) -> f32 {
        self.spacing
    }

    /// Stiffness α.
    pub fn stiffness(&self) -> f32 {
        self.stiffness
    }

    /// Sets the stiffness α, in (0, 1] ([`STIFFNESS`]).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] outside the range; the body is unchanged.
    pub fn set_stiffness(&mut self, stiffness: f32) -> Result<(), Error> {
        self.stiffness = STIFFNESS.check(f64::from(stiffness))?;
        Ok(())
    }

    /// Damping.
    pub fn damping(&self) -> f32 {
        self.damping
    }

    /// Sets the damping, in [0, 1) ([`DAMPING`]).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] outside the range; the body is unchanged.
    pub fn set_damping(&mut self, damping: f32) -> Result<(), Error> {
        self.damping = DAMPING.check(f64::from(damping))?;
        Ok(())
    }

    /// The uniform acceleration applied to every particle (`f/m` of the integrator), world units/s².
    pub fn acceleration(&self) -> D::Vector {
        self.acceleration
    }

    /// Sets a uniform acceleration (gravity, say). Zero by default.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a non-finite vector; the body is unchanged.
    pub fn set_acceleration(&mut self, acceleration: D::Vector) -> Result<(), Error> {
        check_finite::<D>(acceleration, "acceleration")?;
        self.acceleration = acceleration;
        Ok(())
    }

    /// The deformation mode.
    pub fn deformation(&self) -> Deformation {
        self.deformation
    }

    /// Sets the deformation mode. Takes effect at the next fit.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for β outside [0, 1]; the body is unchanged.
    pub fn set_deformation(&mut self, deformation: Deformation) -> Result<(), Error> {
        BETA.check(f64::from(deformation.beta()))?;
        if self.plasticity.is_some() && matches!(deformation, Deformation::Quadratic { .. }) {
            return Err(plastic_quadratic());
        }
        self.deformation = deformation;
        Ok(())
    }

    /// The rotation estimator.
    pub fn rotation_estimator(&self) -> RotationEstimator {
        self.rotation
    }

    /// Sets the rotation estimator. Takes effect at the next fit.
    pub fn set_rotation_estimator(&mut self, rotation: RotationEstimator) {
        self.rotation = rotation;
    }

    /// The simulation mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Sets the simulation mode. Switching to continuous sets the body moving; switching to release
    /// leaves it where it is, deforming, until the next [`Body::release`].
    pub fn set_mode(&mut self, mode: Mode) {
        if mode != self.mode {
            self.mode = mode;
            self.state = match mode {
                Mode::Continuous => BodyState::Moving,
                Mode::Release => BodyState::Deforming,
            };
        }
    }

    /// The rest tolerances.
    pub fn rest_tolerance(&self) -> RestTolerance {
        self.tolerance
    }

    /// Sets the rest tolerances (world units and world units per second).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] when either is not positive and finite.
    pub fn set_rest_tolerance(&mut self, tolerance: RestTolerance) -> Result<(), Error> {
        for (i, v) in [tolerance.position, tolerance.velocity]
            .into_iter()
            .enumerate()
        {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::InvalidValue {
                    what: "rest tolerance".into(),
                    index: i,
                    message: format!("{v} is not a positive finite tolerance"),
                });
            }
        }
        self.tolerance = tolerance;
        Ok(())
    }

    /// Replaces the current positions (a deformed body), keeping velocities.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] or [`Error::InvalidValue`] (a non-finite point, named by index);
    /// the body is unchanged.
    pub fn set_positions(&mut self, positions: &[D::Vector]) -> Result<(), Error> {
        self.check_per_particle(positions, "positions", "not a finite point")?;
        self.positions.copy_from_slice(positions);
        self.touched();
        Ok(())
    }

    /// Replaces the current velocities (world units per second), keeping positions. A body at rest
    /// starts moving.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] or [`Error::InvalidValue`] (a non-finite velocity, named by
    /// index); the body is unchanged.
    pub fn set_velocities(&mut self, velocities: &[D::Vector]) -> Result<(), Error> {
        self.check_per_particle(velocities, "velocities", "not a finite velocity")?;
        self.velocities.copy_from_slice(velocities);
        self.fused = None;
        self.still = 0;
        if self.state != BodyState::Deforming {
            self.state = BodyState::Moving;
        }
        Ok(())
    }

    /// [`Error::LengthMismatch`] unless `values` has one entry per particle, [`Error::InvalidValue`]
    /// naming the first non-finite one.
    fn check_per_particle(
        &self,
        values: &[D::Vector],
        what: &str,
        message: &str,
    ) -> Result<(), Error> {
        if values.len() != self.len() {
            return Err(Error::LengthMismatch {
                what: what.into(),
                expected: self.len(),
                got: values.len(),
            });
        }
        match values.iter().position(|&p| !D::is_finite(p)) {
            Some(i) => Err(Error::InvalidValue {
                what: what.into(),
                index: i,
                message: message.into(),
            }),
            None => Ok(()),
        }
    }

    /// Puts every particle back at its rest position with zero velocity: the body as built.
    pub fn reset(&mut self) {
        for (i, p) in self.positions.iter_mut().enumerate() {
            *p = self.rest.position(i);
        }
        self.velocities.fill(D::zero());
        self.goals.copy_from_slice(&self.positions);
        self.pose = Pose::identity(self.rest.centre());
        self.goal_bias = D::zero();
        self.fused = None;
        self.plastic = D::dmat_identity();
        self.still = 0;
        self.state = BodyState::AtRest { step: self.steps };
    }

    /// The particle nearest `point` within `radius` (ties go to the lower index), or `None`.
    pub fn pick(&self, point: D::Vector, radius: f32) -> Option<usize> {
        let r2 = radius * radius;
        let mut best: Option<(usize, f32)> = None;
        for (i, &p) in self.positions.iter().enumerate() {
            let d2 = D::length_squared(p - point);
            if d2 <= r2 && best.is_none_or(|(_, b)| d2 < b) {
                best = Some((i, d2));
            }
        }
        best.map(|(i, _)| i)
    }

    /// Drags `particle` by `delta`; every other particle moves by `delta × falloff(d)` with `d` its
    /// rest distance to `particle`. In the release mode this stops a settle: velocities are zeroed and
    /// the body is deforming until the next [`Body::release`]. Many drags in a row build one
    /// deformation.
    ///
    /// # Errors
    /// [`Error::NoSuchParticle`], [`Error::InvalidValue`] for a non-finite delta, or the falloff's
    /// own validation error; the body is unchanged.
    pub fn drag(
        &mut self,
        particle: usize,
        delta: D::Vector,
        falloff: Falloff,
    ) -> Result<(), Error> {
        self.check_particle(particle)?;
        check_finite::<D>(delta, "drag delta")?;
        falloff.validate()?;
        let offsets = self.rest.offsets();
        let grabbed = offsets[particle];
        match falloff {
            Falloff::Individual => self.positions[particle] += delta,
            _ => {
                for (p, &q) in self.positions.iter_mut().zip(offsets) {
                    let d = D::length_squared(q - grabbed).sqrt();
                    *p += delta * falloff.factor(d);
                }
            }
        }
        self.touched();
        Ok(())
    }

    fn check_particle(&self, particle: usize) -> Result<(), Error> {
        if particle < self.len() {
            Ok(())
        } else {
            Err(Error::NoSuchParticle {
                index: particle,
                count: self.len(),
            })
        }
    }

    /// After particles were moved by hand: a release-mode body stops and deforms; a continuous one
    /// keeps moving.
    fn touched(&mut self) {
        self.fused = None;
        match self.mode {
            Mode::Release => {
                self.velocities.fill(D::zero());
                self.state = BodyState::Deforming;
            }
            Mode::Continuous => self.state = BodyState::Moving,
        }
    }

    /// Holds `particle` at `target`: it is put there now, and after every step it is put back there
    /// with zero velocity, while the rest of the body follows through shape matching — live dragging
    /// in the continuous mode. In the fit the held particle weighs as much as the rest of the body
    /// ([`PIN_WEIGHT`](crate::shape::PIN_WEIGHT)), so the body swings after it promptly. A new pin
    /// replaces the old one; [`Body::unpin`] lets go.
    ///
    /// # Errors
    /// [`Error::NoSuchParticle`] or [`Error::InvalidValue`] for a non-finite target; the body is
    /// unchanged.
    pub fn pin(&mut self, particle: usize, target: D::Vector) -> Result<(), Error> {
        self.check_particle(particle)?;
        check_finite::<D>(target, "pin target")?;
        self.pin = Some((particle, target));
        self.apply_pin();
        if self.mode == Mode::Continuous {
            self.state = BodyState::Moving;
        }
        Ok(())
    }

    /// Lets go of the pinned particle, if any.
    pub fn unpin(&mut self) {
        self.pin = None;
    }

    /// The pinned particle and where it is held.
    pub fn pinned(&self) -> Option<(usize, D::Vector)> {
        self.pin
    }

    fn apply_pin(&mut self) {
        if let Some((i, target)) = self.pin {
            self.positions[i] = target;
            self.velocities[i] = D::zero();
            self.fused = None;
        }
    }

    /// Fits the pose of the current positions without changing the body's goals or state.
    pub fn fit(&mut self) -> Pose<D> {
        self.fit_from(None)
    }

    /// A fit, from moment sums already taken when given, else with a pass of its own.
    fn fit_from(&mut self, moments: Option<Moments<D>>) -> Pose<D> {
        let input = FitInput {
            positions: &self.positions,
            rest: &self.rest,
            estimator: self.rotation,
            deformation: self.deformation,
            previous: &self.pose,
            pinned: self.pin.map(|(i, _)| i),
            plastic: self.plasticity.map(|_| self.plastic),
        };
        match moments {
            Some(moments) => pose_from_moments(moments, &input, &mut self.scratch),
            None => fit_pose(&input, &mut self.scratch),
        }
    }

    /// The thesis's `s`: fits the pose of the deformed body, fixes the goals, zeroes the velocities
    /// and starts settling. In the continuous mode it only zeroes the velocities and refits.
    pub fn release(&mut self) {
        self.fused = None;
        self.pose = self.fit();
        self.goal_bias = write_goals(&self.pose, &self.rest, &mut self.goals, &mut self.scratch);
        self.velocities.fill(D::zero());
        self.state = BodyState::Moving;
    }

    /// Advances the body by one step of `h` seconds.
    ///
    /// In the release mode a body that is deforming or at rest does not move (the step still
    /// counts). Afterwards [`Body::state`] tells whether the body is at rest.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when `h` is outside [`DT`]'s range; the body is unchanged.
    pub fn step(&mut self, h: f32) -> Result<(), Error> {
        let h = DT.check(f64::from(h))?;
        let mut timer = StageTimer::start();
        self.steps += 1;
        let fused = self.fused.take();
        let active = match self.mode {
            Mode::Release => self.state == BodyState::Moving,
            Mode::Continuous => true,
        };
        if !active {
            let n = self.len();
            timer.finish(&mut self.stats, n);
            return Ok(());
        }
        if self.mode == Mode::Continuous && self.needs_physical_step() {
            self.steps -= 1;
            let _ = timer;
            self.begin_physical(h, D::zero(), None);
            self.finish_physical(h, None, true);
            return Ok(());
        }
        let moving = match self.mode {
            Mode::Release => {
                let k = self.integrator(h);
                integrate::<D>(&mut self.positions, &mut self.velocities, &self.goals, &k)
            }
            Mode::Continuous => {
                self.fit_stage(fused);
                timer.end(Stage::Fit);
                self.goals_and_integrate_stage(h, &mut timer)
            }
        };
        timer.end(Stage::Integrate);
        self.apply_pin();
        self.state = match (moving, self.state) {
            (false, BodyState::AtRest { step }) => BodyState::AtRest { step },
            (false, _) => BodyState::AtRest { step: self.steps },
            (true, _) => BodyState::Moving,
        };
        if self.mode == Mode::Release && self.is_at_rest() {
            // The settle is over: what velocity is left is below the tolerance; the body stops.
            self.velocities.fill(D::zero());
        }
        let n = self.len();
        timer.finish(&mut self.stats, n);
        Ok(())
    }

    /// The continuous mode's fit: from the moments the last step summed on the way, when they are
    /// all the fit needs, else a pass of its own.
    fn fit_stage(&mut self, fused: Option<Moments<D>>) {
        // Fused sums exist only when nothing (a drag, a pin) touched the positions since.
        let moments = fused.filter(|_| self.fits_from_moments());
        self.pose = self.fit_from(moments);
    }

    fn fits_from_moments(&self) -> bool {
        fits_from_moments_alone(
            self.rotation,
            self.deformation,
            self.rest.masses().is_none(),
        )
    }

    /// The continuous mode's goals and integration. Rigid and linear goals are computed inside the
    /// integration pass (see `dynamics::integrate`), which also sums the next fit's moments when that
    /// fit needs nothing else; quadratic goals are written first. Returns whether some particle is
    /// not at rest.
    fn goals_and_integrate_stage(&mut self, h: f32, timer: &mut StageTimer) -> bool {
        if self.pose.quadratic.is_some() {
            self.goal_bias =
                write_goals(&self.pose, &self.rest, &mut self.goals, &mut self.scratch);
            timer.end(Stage::Goals);
            let k = self.integrator(h);
            return integrate::<D>(&mut self.positions, &mut self.velocities, &self.goals, &k);
        }
        self.goal_bias = goal_bias(&self.pose, &self.rest);
        let sums = self.fits_from_moments();
        let k = self
            .integrator(h)
            .with_goals::<D>(self.pose.linear, D::narrow(self.pose.centre));
        let moving = integrate_with_goals::<D>(
            &mut self.positions,
            &mut self.velocities,
            self.rest.offsets(),
            &mut self.goals,
            &k,
            sums,
            &mut self.chunk_sums,
        );
        if sums {
            let mut total = Moments::<D>::zero();
            for (_, chunk) in &self.chunk_sums {
                total.mx += D::dfrom_slice(&chunk.sum_x);
                total.mxq += D::dmat_from_fn(|r, c| chunk.sum_xq[r][c]);
            }
            total.mass = self.len() as f64;
            self.fused = Some(total);
        }
        moving
    }

    /// Advances the body by `n` steps of `h` seconds: the same result, bit for bit, as `n` calls of
    /// [`Body::step`], but faster in the release mode, where the goals are fixed and each particle
    /// moves on its own: particles are stepped in cache-sized chunks, up to 64 steps at a time (see
    /// `dynamics::integrate`). Stops early only where `step` would stop moving the body (at rest in
    /// the release mode); the step count still advances by `n`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when `h` is outside [`DT`]'s range; the body is unchanged.
    pub fn step_many(&mut self, h: f32, n: u64) -> Result<(), Error> {
        let h = DT.check(f64::from(h))?;
        let mut left = n;
        while left > 0 {
            if self.mode != Mode::Release
                || self.state != BodyState::Moving
                || left < 4
                || self.pin.is_some()
            {
                self.step(h)?;
                left -= 1;
                continue;
            }
            let batch = left.min(64) as u32;
            let mut timer = StageTimer::start();
            let k = self.integrator(h);
            let batched = integrate_many::<D>(
                &mut self.positions,
                &mut self.velocities,
                &self.goals,
                &k,
                batch,
                self.next_witness,
                &mut self.witness,
                &mut self.chunk_masks,
            );
            if !batched {
                // The body may come to rest inside this batch: one step at a time, which stops
                // exactly where `step` does.
                for _ in 0..batch {
                    self.step(h)?;
                }
                left -= u64::from(batch);
                self.next_witness = 0;
                continue;
            }
            timer.end(Stage::Integrate);
            // Next time, witness a chunk that was still moving at the end of this batch.
            let last = 1u64 << (batch - 1);
            if self
                .chunk_masks
                .get(self.next_witness)
                .is_none_or(|m| m & last == 0)
            {
                self.next_witness = self
                    .chunk_masks
                    .iter()
                    .position(|m| m & last != 0)
                    .unwrap_or(0);
            }
            self.steps += u64::from(batch);
            left -= u64::from(batch);
            let count = self.len();
            timer.finish_many(&mut self.stats, count, u64::from(batch));
        }
        Ok(())
    }

    /// The integrator's constants for a step of `h`: damping, pull, the acceleration with the goal
    /// bias correction, the rest tolerances.
    fn integrator(&self, h: f32) -> Integrator {
        Integrator::new::<D>(
            1.0 - self.damping,
            self.stiffness / h,
            h,
            self.acceleration * h + self.goal_bias * (self.stiffness / h),
            self.tolerance.position,
            self.tolerance.velocity,
        )
    }

    /// Kinetic energy `½ Σ m |v|²`.
    pub fn kinetic_energy(&self) -> f64 {
        let mut e = 0.0;
        for (i, &v) in self.velocities.iter().enumerate() {
            e += f64::from(self.rest.mass(i)) * f64::from(D::length_squared(v));
        }
        0.5 * e
    }

    /// The largest distance of a particle from its goal.
    pub fn max_goal_distance(&self) -> f32 {
        self.positions
            .iter()
            .zip(&self.goals)
            .map(|(&x, &g)| D::length_squared(g - x))
            .fold(0.0f32, f32::max)
            .sqrt()
    }

    /// The current centre of mass.
    pub fn centre_of_mass(&self) -> D::DVector {
        let mut sum = D::widen(D::zero());
        for (i, &x) in self.positions.iter().enumerate() {
            sum += D::widen(x) * f64::from(self.rest.mass(i));
        }
        sum * (1.0 / self.rest.total_mass())
    }

    /// Heap bytes held: the particle arrays (hot and warm) and every working buffer.
    pub fn heap_bytes(&self) -> usize {
        let v = std::mem::size_of::<D::Vector>();
        (self.positions.capacity()
            + self.velocities.capacity()
            + self.goals.capacity()
            + self.witness.0.capacity()
            + self.witness.1.capacity())
            * v
            + self.chunk_masks.capacity() * 8
            + self.chunk_sums.capacity() * std::mem::size_of::<(u64, MomentSums)>()
            + self.rest.heap_bytes()
            + self.previous.capacity() * v
            + self.lattice.as_ref().map_or(0, Lattice::heap_bytes)
            + self.regions.as_ref().map_or(0, |r| r.heap_bytes())
    }
}

/// Positions, start-of-step positions, rest offsets and masses, for the collision stage.
pub(crate) type RestView<'a, D> = (
    &'a [<D as Dim>::Vector],
    &'a [<D as Dim>::Vector],
    &'a [<D as Dim>::Vector],
    Option<&'a [f32]>,
);

/// Pushes positions (with their start-of-step positions and a radius) out of walls and obstacles.
pub(crate) type Clamp<'a, D> =
    dyn Fn(&mut [<D as Dim>::Vector], &[<D as Dim>::Vector], f32) + Sync + 'a;

fn plastic_quadratic() -> Error {
    Error::InvalidValue {
        what: "plasticity".into(),
        index: 0,
        message: "plasticity works with the rigid and linear deformation modes, not quadratic"
            .into(),
    }
}

/// [`Error::InvalidValue`] naming `what` unless every component of `v` is finite.
fn check_finite<D: Dim>(v: D::Vector, what: &str) -> Result<(), Error> {
    if D::is_finite(v) {
        Ok(())
    } else {
        Err(Error::InvalidValue {
            what: what.into(),
            index: 0,
            message: "not a finite vector".into(),
        })
    }
}

/// The physical step: collisions, plasticity and lattice regions.
///
/// A body in a [`World`](crate::World) with gravity, walls, obstacles or particle collisions, or a
/// body with plasticity or regions, steps in the continuous mode through all the stages of
/// [`Stage`], position-based:
///
/// ```text
/// forces      v ← v + h (g + a), capped at the travel limit
/// predict     x₀ ← x,  x ← x + h v
/// collide     x pushed out of walls, obstacles, other particles (world)
/// fit, goals  the pose (or the regions' fits) of the predicted x, goals g
/// plasticity  the plastic state creeps (past the yield)
/// integrate   x ← x + α (g − x), pushed out of walls and obstacles again,
///             v ← (x − x₀)/h (taken as v + (x − x̂)/h from the prediction x̂), then damped:
///             v ← v̄ + (1 − δ)(v − v̄) with v̄ the body's mean velocity
/// ```
///
/// With no collisions this is the semi-implicit Euler step of [`Body::step`] with the goals taken
/// at the predicted rather than the current positions, which is as stable and lets contacts act
/// before the shape springs back. The release mode never takes it.
impl<D: Dim> Body<D> {
    /// The lattice of a blueprint body (`None` for a point set).
    pub fn lattice(&self) -> Option<&Lattice> {
        self.lattice.as_ref()
    }

    /// Collision radius, world units: particles collide as discs (balls) of this radius.
    pub fn collision_radius(&self) -> f32 {
        self.collision_radius
    }

    /// Sets the collision radius in world units (the scene format gives it in spacings,
    /// [`COLLISION_RADIUS`]).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] unless positive, finite and at most [`COLLISION_RADIUS`]'s maximum
    /// times the spacing.
    pub fn set_collision_radius(&mut self, radius: f32) -> Result<(), Error> {
        let max = self.spacing * COLLISION_RADIUS.max as f32;
        if !(radius.is_finite() && radius > 0.0 && radius <= max) {
            return Err(Error::InvalidValue {
                what: "collision_radius".into(),
                index: 0,
                message: format!("{radius} is not a radius in (0, {max}] world units"),
            });
        }
        self.collision_radius = radius;
        Ok(())
    }

    /// Whether the body's particles collide with each other (parts folding onto other parts).
    pub fn self_collision(&self) -> bool {
        self.self_collision
    }

    /// Turns collisions of the body with itself on or off (off by default: a solid lattice is held
    /// by shape matching). Pairs that are neighbours in the rest shape never collide.
    pub fn set_self_collision(&mut self, on: bool) {
        self.self_collision = on;
    }

    /// The plasticity constants, if the body is plastic.
    pub fn plasticity(&self) -> Option<Plasticity> {
        self.plasticity
    }

    /// Makes the body plastic (`Some`) or purely elastic (`None`). Turning plasticity off forgets
    /// the plastic state: the body springs back to its original shape.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] in the quadratic deformation mode; the constants' own errors.
    pub fn set_plasticity(&mut self, plasticity: Option<Plasticity>) -> Result<(), Error> {
        if let Some(p) = plasticity {
            Plasticity::new(p.yield_strain, p.creep, p.max)?;
            if matches!(self.deformation, Deformation::Quadratic { .. }) {
                return Err(plastic_quadratic());
            }
        } else {
            self.plastic = D::dmat_identity();
        }
        self.plasticity = plasticity;
        Ok(())
    }

    /// The plastic state `Sp`: the rest shape is `Sp q`. The identity for an elastic body.
    pub fn plastic_deformation(&self) -> D::DMatrix {
        self.plastic
    }

    /// The half-width of the body's lattice regions, if it has them.
    pub fn region_width(&self) -> Option<usize> {
        self.regions.as_ref().map(|r| r.width())
    }

    /// Whether the regions are lattice boxes summed separably (`Some(true)`), overlapping clusters
    /// (`Some(false)`, a point-set body) or absent.
    pub fn regions_on_lattice(&self) -> Option<bool> {
        self.regions.as_ref().map(|r| r.is_lattice())
    }

    /// Number of regions (one per particle on a lattice).
    pub fn region_count(&self) -> usize {
        self.regions.as_ref().map_or(0, |r| r.count())
    }

    /// Gives the body lattice regions of half-width `width` ([`REGION_WIDTH`](crate::params::REGION_WIDTH);
    /// FastLSM), or takes them away (`None`). A blueprint body uses its lattice; a point set gets
    /// overlapping clusters. With regions, the continuous mode's goals are the mean of the regions'
    /// rigid fits (the deformation mode then only shapes the body-wide [`Body::pose`]).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a width outside 1…5 or one that spans the whole body; the
    /// body is unchanged.
    pub fn set_regions(&mut self, width: Option<usize>) -> Result<(), Error> {
        self.regions = match width {
            None => None,
            Some(w) => Some(Box::new(match &self.lattice {
                Some(l) => Regions::on_lattice(&self.rest, l, w)?,
                None => Regions::clusters(&self.rest, self.spacing, w)?,
            })),
        };
        self.fused = None;
        Ok(())
    }

    /// Whether a continuous step must take the physical path even alone in the void.
    pub fn needs_physical_step(&self) -> bool {
        self.plasticity.is_some() || self.regions.is_some()
    }

    /// Stages *forces* and *predict* of a physical step of `h`: gravity and the body's acceleration,
    /// the travel limit (`travel` world units per step), the predicted positions.
    pub(crate) fn begin_physical(&mut self, h: f32, gravity: D::Vector, travel: Option<f32>) {
        let mut timer = StageTimer::start();
        self.fused = None;
        let dv = (gravity + self.acceleration) * h;
        let cap2 = travel.map(|t| (t / h) * (t / h));
        for v in &mut self.velocities {
            *v += dv;
            if let Some(c2) = cap2 {
                let l2 = D::length_squared(*v);
                if l2 > c2 {
                    *v = *v * (c2 / l2).sqrt();
                }
            }
        }
        timer.end(Stage::Forces);
        self.previous.clear();
        self.previous.extend_from_slice(&self.positions);
        for (x, &v) in self.positions.iter_mut().zip(&self.velocities) {
            *x += v * h;
        }
        timer.end(Stage::Predict);
        timer.add_to(&mut self.pending);
    }

    /// The predicted positions and where the step started, for the collision stage.
    pub(crate) fn collision_view(&mut self) -> (&mut [D::Vector], &[D::Vector]) {
        (&mut self.positions, &self.previous)
    }

    /// The rest offsets and masses, for the collision stage.
    pub(crate) fn rest_view(&self) -> RestView<'_, D> {
        (
            &self.positions,
            &self.previous,
            self.rest.offsets(),
            self.rest.masses(),
        )
    }

    /// Writes gathered particle positions back (the particle collision stage).
    pub(crate) fn positions_mut(&mut self) -> &mut [D::Vector] {
        &mut self.positions
    }

    /// Stages *fit*, *goals*, *plasticity* and *integrate* of a physical step:
    /// [`Body::pull_to_goals`] then [`Body::end_physical`].
    pub(crate) fn finish_physical(
        &mut self,
        h: f32,
        clamp: Option<&Clamp<'_, D>>,
        count_step: bool,
    ) {
        self.pull_to_goals(h);
        self.end_physical(h, clamp, count_step, 1);
    }

    /// Stages *fit*, *goals*, *plasticity*, and the first half of *integrate*: the predicted
    /// positions are pulled towards the goals, `x ← x + α (g − x)`.
    pub(crate) fn pull_to_goals(&mut self, h: f32) {
        let mut timer = StageTimer::start();
        self.pose = self.fit_from(None);
        timer.end(Stage::Fit);
        let bias = match self.regions.as_mut() {
            Some(regions) => regions.write_goals(
                &self.positions,
                &self.rest,
                self.plasticity.map(|_| self.plastic),
                D::narrow(self.pose.centre),
                &mut self.goals,
            ),
            None => write_goals(&self.pose, &self.rest, &mut self.goals, &mut self.scratch),
        };
        self.goal_bias = bias;
        timer.end(Stage::Goals);
        if let (Some(p), Some(elastic)) = (self.plasticity, self.scratch.elastic) {
            self.plastic = p.update::<D>(
                self.plastic,
                elastic,
                D::rotation_matrix(self.pose.rotation),
                h,
            );
        }
        timer.end(Stage::Plasticity);
        // Stiffness acts on each substep (the documented rule, `docs/parameters.md`): n substeps
        // close 1 − (1 − α)^n of the way per step, so more substeps make a body stiffer. Damping,
        // below, is shared out over the substeps instead.
        let alpha = self.stiffness;
        for (x, &g) in self.positions.iter_mut().zip(&self.goals) {
            *x += (g + bias - *x) * alpha;
        }
        timer.end(Stage::Integrate);
        timer.add_to(&mut self.pending);
    }

    /// The second half of *integrate*: `clamp` pushes the positions out of walls and obstacles
    /// again, then velocities follow from the positions, are damped, and the rest test runs.
    /// `count_step` is false for all but the last of the step's `substeps`.
    pub(crate) fn end_physical(
        &mut self,
        h: f32,
        clamp: Option<&Clamp<'_, D>>,
        count_step: bool,
        substeps: u32,
    ) {
        let mut timer = StageTimer::start();
        if let Some(clamp) = clamp {
            clamp(&mut self.positions, &self.previous, self.collision_radius);
        }
        // v ← v + (x − x̂)/h, x̂ = x₀ + h v the prediction: the same as (x − x₀)/h, but from the
        // small correction rather than the difference of two large coordinates, so a velocity far
        // below an f32 step of the positions still decays.
        let inv_h = 1.0 / h;
        let mut momentum = D::DVector::default();
        for (i, ((v, &x), &x0)) in self
            .velocities
            .iter_mut()
            .zip(&self.positions)
            .zip(&self.previous)
            .enumerate()
        {
            let predicted = x0 + *v * h;
            *v += (x - predicted) * inv_h;
            momentum += D::widen(*v) * f64::from(self.rest.mass(i));
        }
        // Damping takes δ per step (shared out over the substeps) from each particle's velocity
        // relative to the body's mean velocity: it calms the wobble, not the flight, and leaves the
        // momentum alone.
        let mean = D::narrow(momentum * (1.0 / self.rest.total_mass()));
        let keep = libm::powf(1.0 - self.damping, 1.0 / substeps.max(1) as f32);
        let tol2 = self.tolerance.velocity * self.tolerance.velocity;
        let mut moving = false;
        for v in &mut self.velocities {
            *v = mean + (*v - mean) * keep;
            moving |= D::length_squared(*v) > tol2;
        }
        self.apply_pin();
        timer.end(Stage::Integrate);
        timer.add_to(&mut self.pending);
        if !count_step {
            return;
        }
        self.steps += 1;
        self.still = if moving { 0 } else { self.still + 1 };
        self.state = match self.state {
            BodyState::AtRest { step } if self.still >= REST_HOLD_STEPS => {
                BodyState::AtRest { step }
            }
            _ if self.still >= REST_HOLD_STEPS => BodyState::AtRest { step: self.steps },
            _ => BodyState::Moving,
        };
        let n = self.len();
        let pending = std::mem::take(&mut self.pending);
        self.stats.record(pending, n, 1);
    }
}
