//! The body: particles, their rest shape, their material, and the step that springs them back.
//!
//! # Design
//!
//! A body is made of parts with one meaning each, grouped by how hot they are:
//!
//! | part | type | what | touched |
//! |---|---|---|---|
//! | particles | `Particles` | positions, velocities, goals (struct of arrays) | every step |
//! | rest shape | [`RestShape`] | rest offsets, masses, moment matrices | every fit |
//! | structure | [`Lattice`], regions | where particles sit on their grid; FastLSM regions | with regions |
//! | material | [`Material`] | stiffness, damping, deformation, rotation, plasticity, collision | read per step |
//! | fit | `FitState` | the pose, the goal bias, the plastic state, fused sums | every fit |
//! | activation | `Activation` | mode, state, rest tolerances, counters | every step |
//! | scratch | `BodyScratch` | working buffers kept between steps | inside a step |
//!
//! A 2D body of uniform mass costs 32 bytes per particle. [`Body::step`] runs named stages
//! ([`Stage`]). A body that settles (the release mode, or the continuous mode alone in the void)
//! takes the thesis's step here: *fit* and *goals* (every step in [`Mode::Continuous`], once per
//! release in [`Mode::Release`]), then *integrate*, which also runs the rest test. A body that
//! needs the physical step (plasticity, regions) takes the world's pipeline (`world::pipeline`)
//! with an empty world: there is one implementation of that step. A step allocates nothing once
//! the body has stepped once.

use crate::body::activation::Activation;
use crate::body::body_scratch::BodyScratch;
use crate::body::fit_state::{FitState, Ledger};
use crate::body::material::{check_collision_radius, plastic_quadratic};
use crate::body::particles::Particles;
use crate::body::{BodyState, Lattice, Material, RestShape};
use crate::dim::Dim;
use crate::drag::Falloff;
use crate::dynamics::{
    Integrator, Mode, RestTolerance, integrate, integrate_many, integrate_with_goals,
};
use crate::error::Error;
use crate::fracture::{Links, Origin};
use crate::parallel::CHUNK;
use crate::params::{BETA, DAMPING, DT, STIFFNESS};
use crate::shape::{
    Deformation, FitInput, Moments, Plasticity, Pose, Regions, RotationEstimator, fit_pose,
    fits_from_moments_alone, goal_bias, pose_from_moments, write_goals,
};
use crate::stats::{Stage, StageTimer, StepStats};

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
///
/// See also [`World`](crate::World), which steps bodies together with gravity, walls, obstacles
/// and collisions.
#[derive(Clone, Debug)]
pub struct Body<D: Dim> {
    pub(crate) particles: Particles<D>,
    pub(crate) rest: RestShape<D>,
    /// Where a blueprint body's particles sit on its grid (`None` for a point set).
    pub(crate) lattice: Option<Lattice>,
    /// The lattice regions built for [`Material::regions`].
    pub(crate) regions: Option<Box<Regions<D>>>,
    /// Particle spacing, world units (the scale of tolerances and radii).
    pub(crate) spacing: f32,
    pub(crate) material: Material,
    /// The uniform acceleration of every particle (`f/m`), world units/s².
    pub(crate) acceleration: D::Vector,
    pub(crate) fit: FitState<D>,
    pub(crate) activation: Activation,
    /// A particle held at a point (live dragging), see [`Body::pin`].
    pub(crate) pin: Option<(usize, D::Vector)>,
    pub(crate) stats: StepStats,
    pub(crate) scratch: BodyScratch<D>,
    /// The links fracture tests and cuts break (built with [`Material::fracture`] or at the first
    /// cut).
    pub(crate) links: Option<Box<Links>>,
    /// Where the particles of a piece broken off another body came from.
    pub(crate) origin: Option<Box<Origin<D>>>,
    /// The world's key of the body this one is, or broke off from (0 outside a world).
    pub(crate) key: u64,
}

impl<D: Dim> Body<D> {
    pub(crate) fn from_rest(
        rest: RestShape<D>,
        spacing: f32,
        tolerance: RestTolerance,
        lattice: Option<Lattice>,
    ) -> Self {
        let positions: Vec<D::Vector> = (0..rest.len()).map(|i| rest.position(i)).collect();
        let fit = FitState::identity(rest.centre());
        Self {
            particles: Particles::at(positions),
            rest,
            lattice,
            regions: None,
            spacing,
            material: Material::for_spacing(spacing),
            acceleration: D::zero(),
            fit,
            activation: Activation::new(tolerance),
            pin: None,
            stats: StepStats::default(),
            scratch: BodyScratch::default(),
            links: None,
            origin: None,
            key: 0,
        }
    }

    /// Number of particles (at least 1).
    pub fn len(&self) -> usize {
        self.particles.len()
    }

    /// Always false: a body has at least one particle.
    pub fn is_empty(&self) -> bool {
        self.particles.positions.is_empty()
    }

    /// Current positions, in particle order.
    pub fn positions(&self) -> &[D::Vector] {
        &self.particles.positions
    }

    /// Current velocities, in world units per second.
    pub fn velocities(&self) -> &[D::Vector] {
        &self.particles.velocities
    }

    /// Goal positions of the last fit.
    pub fn goals(&self) -> &[D::Vector] {
        &self.particles.goals
    }

    /// The rest shape.
    pub fn rest(&self) -> &RestShape<D> {
        &self.rest
    }

    /// The pose of the last fit (at release, or at the last step in the continuous mode).
    pub fn pose(&self) -> &Pose<D> {
        &self.fit.pose
    }

    /// What the body is doing.
    pub fn state(&self) -> BodyState {
        self.activation.state
    }

    /// True when at rest (by the rule of the body's step path: see [`BodyState::AtRest`]).
    pub fn is_at_rest(&self) -> bool {
        self.activation.is_at_rest()
    }

    /// The step count at which the body came to rest, if it is at rest.
    pub fn rest_step(&self) -> Option<u64> {
        match self.activation.state {
            BodyState::AtRest { step } => Some(step),
            _ => None,
        }
    }

    /// Steps taken so far.
    pub fn steps(&self) -> u64 {
        self.activation.steps
    }

    /// Stage timers.
    pub fn stats(&self) -> &StepStats {
        &self.stats
    }

    /// Particle spacing (the scale of the rest tolerances).
    pub fn spacing(&self) -> f32 {
        self.spacing
    }

    /// The material: stiffness, damping, deformation, rotation estimator, plasticity, regions,
    /// collision radius and self-collision.
    pub fn material(&self) -> &Material {
        &self.material
    }

    /// Replaces the material, every field checked first ([`Material::validate`], and the regions'
    /// width against this body). A change of regions or plasticity takes effect as their own
    /// setters say ([`Body::set_regions`], [`Body::set_plasticity`]).
    ///
    /// # Errors
    /// The first field out of its range, named; the body is unchanged.
    pub fn set_material(&mut self, material: Material) -> Result<(), Error> {
        material.validate(self.spacing)?;
        let regions = if material.regions == self.material.regions {
            None
        } else {
            Some(self.build_regions(material.regions)?)
        };
        if material.plasticity.is_none() {
            self.fit.plastic = D::dmat_identity();
        }
        if let Some(regions) = regions {
            self.regions = regions;
            self.fit.forget();
        }
        if material.fracture.is_some() {
            self.ensure_links();
        }
        if material.fracture != self.material.fracture {
            self.scratch.breaks.forget();
        }
        self.material = material;
        Ok(())
    }

    /// Stiffness α.
    pub fn stiffness(&self) -> f32 {
        self.material.stiffness
    }

    /// Sets the stiffness α, in (0, 1] ([`STIFFNESS`]).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] outside the range; the body is unchanged.
    pub fn set_stiffness(&mut self, stiffness: f32) -> Result<(), Error> {
        self.material.stiffness = STIFFNESS.check(f64::from(stiffness))?;
        Ok(())
    }

    /// Damping.
    pub fn damping(&self) -> f32 {
        self.material.damping
    }

    /// Sets the damping, in [0, 1) ([`DAMPING`]).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] outside the range; the body is unchanged.
    pub fn set_damping(&mut self, damping: f32) -> Result<(), Error> {
        self.material.damping = DAMPING.check(f64::from(damping))?;
        Ok(())
    }

    /// Air drag, 1/s ([`AIR_DRAG`](crate::params::AIR_DRAG)).
    pub fn air_drag(&self) -> f32 {
        self.material.air_drag
    }

    /// Sets the air drag, 1/s ([`AIR_DRAG`](crate::params::AIR_DRAG)): the body's whole motion
    /// decays as `e^(−air_drag · t)` in the continuous mode.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] outside the range; the body is unchanged.
    pub fn set_air_drag(&mut self, air_drag: f32) -> Result<(), Error> {
        self.material.air_drag = crate::params::AIR_DRAG.check(f64::from(air_drag))?;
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
        self.material.deformation
    }

    /// Sets the deformation mode. Takes effect at the next fit.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for β outside [0, 1]; the body is unchanged.
    pub fn set_deformation(&mut self, deformation: Deformation) -> Result<(), Error> {
        BETA.check(f64::from(deformation.beta()))?;
        if self.material.plasticity.is_some()
            && matches!(deformation, Deformation::Quadratic { .. })
        {
            return Err(plastic_quadratic());
        }
        self.material.deformation = deformation;
        Ok(())
    }

    /// The rotation estimator.
    pub fn rotation_estimator(&self) -> RotationEstimator {
        self.material.rotation
    }

    /// Sets the rotation estimator. Takes effect at the next fit.
    pub fn set_rotation_estimator(&mut self, rotation: RotationEstimator) {
        self.material.rotation = rotation;
    }

    /// The simulation mode.
    pub fn mode(&self) -> Mode {
        self.activation.mode
    }

    /// Sets the simulation mode. Switching to continuous sets the body moving; switching to release
    /// leaves it where it is, deforming, until the next [`Body::release`].
    pub fn set_mode(&mut self, mode: Mode) {
        if mode != self.activation.mode {
            self.activation.mode = mode;
            self.activation.state = match mode {
                Mode::Continuous => BodyState::Moving,
                Mode::Release => BodyState::Deforming,
            };
        }
    }

    /// Consecutive physical steps so far with every particle slower than the velocity tolerance:
    /// a body in a physical world comes to rest after
    /// [`REST_HOLD_STEPS`](crate::body::REST_HOLD_STEPS) of them.
    pub fn calm_steps(&self) -> u32 {
        self.activation.calm_steps
    }

    /// Takes on the count of calm steps that steps run elsewhere (the GPU's) left; see
    /// [`Body::calm_steps`]. Call it after [`Body::adopt_steps`].
    pub fn adopt_calm_steps(&mut self, calm: u32) {
        self.activation.calm_steps = calm;
    }

    /// The rest tolerances.
    pub fn rest_tolerance(&self) -> RestTolerance {
        self.activation.tolerance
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
        self.activation.tolerance = tolerance;
        Ok(())
    }

    /// Replaces the current positions (a deformed body), keeping velocities.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] or [`Error::InvalidValue`] (a non-finite point, named by index);
    /// the body is unchanged.
    pub fn set_positions(&mut self, positions: &[D::Vector]) -> Result<(), Error> {
        self.check_per_particle(positions, "positions", "not a finite point")?;
        self.particles.positions.copy_from_slice(positions);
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
        self.particles.velocities.copy_from_slice(velocities);
        self.fit.forget();
        self.activation.calm_steps = 0;
        if self.activation.state != BodyState::Deforming {
            self.activation.state = BodyState::Moving;
        }
        Ok(())
    }

    /// Takes on what `steps` steps run elsewhere (another backend: the GPU's) left: the positions,
    /// the velocities and the state, and `steps` more on the step count, as if [`Body::step`] had
    /// taken them. In the release mode the goals and the fit stay (the mode does not change
    /// them); in the continuous mode the next step fits the pose and takes the rigid motion from
    /// the particles afresh.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] or [`Error::InvalidValue`] (a non-finite value, named by index);
    /// the body is unchanged.
    pub fn adopt_steps(
        &mut self,
        positions: &[D::Vector],
        velocities: &[D::Vector],
        state: BodyState,
        steps: u64,
    ) -> Result<(), Error> {
        self.check_per_particle(positions, "positions", "not a finite point")?;
        self.check_per_particle(velocities, "velocities", "not a finite velocity")?;
        self.particles.positions.copy_from_slice(positions);
        self.particles.velocities.copy_from_slice(velocities);
        self.activation.state = state;
        self.activation.steps += steps;
        if self.activation.mode == Mode::Continuous {
            self.fit.forget();
        }
        Ok(())
    }

    /// Takes on the goals and the fitted pose that steps run elsewhere (the GPU's, in the
    /// continuous mode, which refits every step) left, so that what the body shows and what its
    /// next fit starts from are theirs: call it after [`Body::adopt_steps`].
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] or [`Error::InvalidValue`] (a non-finite goal, named by index, or
    /// a non-finite pose); the body is unchanged.
    pub fn adopt_pose(&mut self, goals: &[D::Vector], pose: Pose<D>) -> Result<(), Error> {
        self.check_per_particle(goals, "goals", "not a finite point")?;
        if !pose.is_finite() {
            return Err(Error::InvalidValue {
                what: "pose".into(),
                index: 0,
                message: "not finite".into(),
            });
        }
        self.particles.goals.copy_from_slice(goals);
        self.fit.pose = pose;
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
        for (i, p) in self.particles.positions.iter_mut().enumerate() {
            *p = self.rest.position(i);
        }
        self.particles.velocities.fill(D::zero());
        self.particles
            .goals
            .copy_from_slice(&self.particles.positions);
        self.fit = FitState::identity(self.rest.centre());
        self.activation.calm_steps = 0;
        self.activation.state = BodyState::AtRest {
            step: self.activation.steps,
        };
    }

    /// The particle nearest `point` within `radius` (ties go to the lower index), or `None`.
    pub fn pick(&self, point: D::Vector, radius: f32) -> Option<usize> {
        let r2 = radius * radius;
        let mut best: Option<(usize, f32)> = None;
        for (i, &p) in self.particles.positions.iter().enumerate() {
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
            Falloff::Individual => self.particles.positions[particle] += delta,
            _ => {
                for (p, &q) in self.particles.positions.iter_mut().zip(offsets) {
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
        self.fit.forget();
        match self.activation.mode {
            Mode::Release => {
                self.particles.velocities.fill(D::zero());
                self.activation.state = BodyState::Deforming;
            }
            Mode::Continuous => self.activation.state = BodyState::Moving,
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
        if self.activation.mode == Mode::Continuous {
            self.activation.state = BodyState::Moving;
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

    /// Puts the pinned particle back at its target, at rest.
    pub(crate) fn apply_pin(&mut self) {
        if let Some((i, target)) = self.pin {
            self.particles.positions[i] = target;
            self.particles.velocities[i] = D::zero();
            self.fit.forget();
        }
    }

    /// Fits the pose of the current positions without changing the body's goals or state.
    pub fn fit(&mut self) -> Pose<D> {
        self.fit_from(None)
    }

    /// A fit, from moment sums already taken when given, else with a pass of its own.
    pub(crate) fn fit_from(&mut self, moments: Option<Moments<D>>) -> Pose<D> {
        fit_parts(
            &self.particles,
            &self.rest,
            &self.material,
            &self.fit,
            self.pin,
            moments,
            &mut self.scratch.fit,
        )
    }

    /// The thesis's `s`: fits the pose of the deformed body, fixes the goals, zeroes the velocities
    /// and starts settling. In the continuous mode it only zeroes the velocities and refits.
    pub fn release(&mut self) {
        self.fit.forget();
        self.fit.pose = self.fit();
        self.fit.goal_bias = write_goals(
            &self.fit.pose,
            &self.rest,
            &mut self.particles.goals,
            &mut self.scratch.fit,
        );
        self.particles.velocities.fill(D::zero());
        self.activation.state = BodyState::Moving;
    }

    /// Advances the body by one step of `h` seconds.
    ///
    /// In the release mode a body that is deforming or at rest does not move (the step still
    /// counts). A body that needs the physical step ([`Body::needs_physical_step`]) takes it as
    /// the only body of an empty world. Afterwards [`Body::state`] tells whether the body is at
    /// rest.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when `h` is outside [`DT`]'s range; the body is unchanged.
    pub fn step(&mut self, h: f32) -> Result<(), Error> {
        let h = DT.check(f64::from(h))?;
        let ledger = self.fit.ledger.take();
        let active = match self.activation.mode {
            Mode::Release => self.activation.state == BodyState::Moving,
            Mode::Continuous => true,
        };
        if active && self.activation.mode == Mode::Continuous && self.needs_physical_step() {
            crate::world::pipeline::step_alone(self, h);
            return Ok(());
        }
        let mut timer = StageTimer::start();
        self.activation.steps += 1;
        let fused = self.fit.fused.take();
        if !active {
            let n = self.len();
            timer.finish(&mut self.stats, n);
            return Ok(());
        }
        let moving = match self.activation.mode {
            Mode::Release => {
                let k = self.integrator(h);
                let p = &mut self.particles;
                integrate::<D>(&mut p.positions, &mut p.velocities, &p.goals, &k)
            }
            Mode::Continuous => {
                self.fit_stage(fused);
                timer.end(Stage::Fit);
                self.goals_and_integrate_stage(h, ledger, &mut timer)
            }
        };
        timer.end(Stage::Integrate);
        self.apply_pin();
        self.activation.settled(moving);
        if self.activation.mode == Mode::Release && self.is_at_rest() {
            // The settle is over: what velocity is left is below the tolerance; the body stops.
            self.particles.velocities.fill(D::zero());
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
        self.fit.pose = self.fit_from(moments);
    }

    fn fits_from_moments(&self) -> bool {
        fits_from_moments_alone(self.material.rotation, self.rest.masses().is_none())
    }

    /// The continuous mode's goals and integration. Rigid and linear goals are computed inside the
    /// integration pass (see `dynamics::integrate`), which also sums the next fit's moments when that
    /// fit needs nothing else; quadratic goals are written first. Returns whether some particle is
    /// not at rest.
    fn goals_and_integrate_stage(
        &mut self,
        h: f32,
        ledger: Option<Ledger<D>>,
        timer: &mut StageTimer,
    ) -> bool {
        self.fit.goal_bias = goal_bias(&self.fit.pose, &self.rest);
        timer.end(Stage::Goals);
        let sums = self.fits_from_moments();
        let centre = D::narrow(self.fit.pose.centre);
        let k = self.continuous_integrator(h, ledger);
        let k = match &self.fit.pose.quadratic {
            None => k.with_goals::<D>(self.fit.pose.linear, centre),
            Some(t) => k.with_quadratic_goals::<D>(t, self.rest.quad_mean(), centre),
        };
        let p = &mut self.particles;
        let moving = integrate_with_goals::<D>(
            &mut p.positions,
            &mut p.velocities,
            self.rest.offsets(),
            &mut p.goals,
            &k,
            sums,
            &mut self.scratch.chunk_sums,
        );
        if sums {
            let quadratic = self.fit.pose.quadratic.is_some();
            let mut total = Moments::<D>::zero_with(quadratic);
            let n = self.len();
            for (k, (_, chunk)) in self.scratch.chunk_sums.iter().enumerate() {
                let particles = CHUNK.min(n - k * CHUNK);
                total.add(&Moments::from_lanes(chunk, particles, quadratic));
            }
            self.fit.fused = Some(total);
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
            if self.activation.mode != Mode::Release
                || self.activation.state != BodyState::Moving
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
            let s = &mut self.scratch;
            let p = &mut self.particles;
            let batched = integrate_many::<D>(
                &mut p.positions,
                &mut p.velocities,
                &p.goals,
                &k,
                batch,
                s.next_witness,
                &mut s.witness,
                &mut s.chunk_masks,
            );
            if !batched {
                // The body may come to rest inside this batch: one step at a time, which stops
                // exactly where `step` does.
                for _ in 0..batch {
                    self.step(h)?;
                }
                left -= u64::from(batch);
                self.scratch.next_witness = 0;
                continue;
            }
            timer.end(Stage::Integrate);
            // Next time, witness a chunk that was still moving at the end of this batch.
            let last = 1u64 << (batch - 1);
            if s.chunk_masks
                .get(s.next_witness)
                .is_none_or(|m| m & last == 0)
            {
                s.next_witness = s
                    .chunk_masks
                    .iter()
                    .position(|m| m & last != 0)
                    .unwrap_or(0);
            }
            self.activation.steps += u64::from(batch);
            left -= u64::from(batch);
            let count = self.len();
            timer.finish_many(&mut self.stats, count, u64::from(batch));
        }
        Ok(())
    }

    /// The continuous mode's integrator: damping relative to the rigid motion, and air drag (see
    /// `dynamics::integrate`).
    ///
    /// The rigid motion is the one the body must have: with `ledger` (what the last continuous
    /// step left, nothing having touched the body since), the centre-of-mass velocity and angular
    /// momentum carried on from it, with the inertia of the fitted pose (`T Aqq Tᵀ`); else that of
    /// the particles, from a pass of its own. Damping towards it calms the wobble and also pulls
    /// back, by `δ` per step, what rounding took from the momentum and angular momentum. The ledger
    /// for the next step is stored in `fit.ledger`.
    fn continuous_integrator(&mut self, h: f32, ledger: Option<Ledger<D>>) -> Integrator {
        let m = self.material;
        let drag = libm::expf(-m.air_drag * h);
        let centre = D::narrow(self.fit.pose.centre);
        let kept = match ledger {
            Some(l) => l,
            None => {
                let motion = rigid_motion_of(
                    &self.particles.positions,
                    &self.particles.velocities,
                    &self.rest,
                    centre,
                    &mut self.scratch.chunk_motion,
                );
                Ledger {
                    velocity: motion.velocity,
                    angular_momentum: motion.angular_momentum,
                }
            }
        };
        let ah = D::widen(self.acceleration * h);
        let drag64 = f64::from(drag);
        self.fit.ledger = Some(Ledger {
            velocity: (kept.velocity + ah) * drag64,
            angular_momentum: kept.angular_momentum * drag64,
        });
        let t = self.fit.pose.linear;
        let inertia = D::inverse_inertia(t * self.rest.aqq() * D::dmat_transpose(t));
        let spin = D::spin(inertia, kept.angular_momentum);
        // u = δ e^(−k h) (V + h a + Ω (x − c)): the uniform part goes with the acceleration (which
        // the integrator multiplies by (1 − δ) e^(−k h)), the turn into the pass when there is one.
        let damping = m.damping_over(h);
        let share = f64::from(damping * drag);
        let keep = (1.0 - damping) * drag;
        let lin = D::narrow((kept.velocity + ah) * share);
        let mut k = Self::integrator_of(h, self.continuous_constants(h)).with_keep(keep);
        let turning = D::dmat_max_abs(spin) > 1e-9;
        if keep > 0.0 && !turning {
            return k.with_extra_accel::<D>(lin * (1.0 / keep));
        }
        let spin = spin * share;
        let rows = std::array::from_fn(|r| {
            std::array::from_fn(|c| {
                if r < D::N && c < D::N {
                    D::dmat_get(spin, r, c) as f32
                } else {
                    0.0
                }
            })
        });
        k = k.with_rigid::<D>(lin, rows);
        k
    }

    /// The constants of this body's next release-mode step of `h` seconds: what another backend
    /// (the GPU's, `softbody-gpu`) needs to take that step as [`Body::step`] does. Per particle,
    /// per axis, `v ← (v + (g − x) · pull + accel_h) · keep`, then `x ← x + h v`; the body is at
    /// rest when no particle is farther than `tolerance.position` from its goal or faster than
    /// `tolerance.velocity` (and then its velocities are set to zero).
    pub fn release_constants(&self, h: f32) -> ReleaseConstants<D> {
        let m = &self.material;
        self.constants_with(h, m.stiffness, m.damping)
    }

    /// The same constants for a continuous-mode step of `h` seconds, whose stiffness and damping
    /// are taken over `h` from the [reference step](crate::body::REFERENCE_STEP)
    /// ([`Material::stiffness_over`], [`Material::damping_over`]); the integrator then damps
    /// relative to the rigid motion rather than by `keep` alone (see [`Body::continuous_start`]).
    pub fn continuous_constants(&self, h: f32) -> ReleaseConstants<D> {
        let m = &self.material;
        self.constants_with(h, m.stiffness_over(h), m.damping_over(h))
    }

    /// A step's constants for stiffness `alpha` and damping `damping` of that step.
    fn constants_with(&self, h: f32, alpha: f32, damping: f32) -> ReleaseConstants<D> {
        ReleaseConstants {
            keep: 1.0 - damping,
            pull: alpha / h,
            accel_h: self.acceleration * h + self.fit.goal_bias * (alpha / h),
            tolerance: self.tested_tolerance(h),
        }
    }

    /// The rest tolerances a step of `h` seconds tests: [`Body::rest_tolerance`], floored at what
    /// f32 resolves where the body is ([`RestTolerance::resolved`], at the pose's largest
    /// coordinate plus the rest shape's radius, for the body's damping).
    pub fn tested_tolerance(&self, h: f32) -> RestTolerance {
        let c = D::narrow(self.fit.pose.centre);
        let far = (0..D::N)
            .map(|a| D::component(c, a).abs())
            .fold(0.0f32, f32::max);
        self.activation
            .tolerance
            .resolved(far + self.rest.radius(), h, self.material.damping)
    }

    /// Where this body's next continuous-mode step starts: what another backend (the GPU's,
    /// `softbody-gpu`) needs to take that step and the ones after it as [`Body::step`] does. The
    /// pose is the fit that step makes (from the sums the last step left when it left them, else
    /// from the positions), the rigid motion the one it damps towards (carried on from the last
    /// step, else the particles'); the rest shape's moments do not change. Nothing is changed.
    pub fn continuous_start(&self) -> ContinuousStart<D> {
        let pose = fit_parts(
            &self.particles,
            &self.rest,
            &self.material,
            &self.fit,
            self.pin,
            self.fit.fused.filter(|_| self.fits_from_moments()),
            &mut crate::shape::FitScratch::default(),
        );
        let (velocity, angular_momentum) = match self.fit.ledger {
            Some(l) => (l.velocity, l.angular_momentum),
            None => {
                let motion = rigid_motion_of(
                    &self.particles.positions,
                    &self.particles.velocities,
                    &self.rest,
                    D::narrow(pose.centre),
                    &mut Vec::new(),
                );
                (motion.velocity, motion.angular_momentum)
            }
        };
        ContinuousStart {
            pose,
            velocity,
            angular_momentum,
            aqq: self.rest.aqq(),
            aqq_inv: self.rest.aqq_inv(),
            sum_mq: self.rest.sum_mq(),
            quadratic: matches!(self.material.deformation, Deformation::Quadratic { .. }).then(
                || QuadraticRest {
                    terms: D::QUAD_TERMS,
                    mean: *self.rest.quad_mean(),
                    sum: *self.rest.quad_sum(),
                    aqq: *self.rest.quad_moments(),
                    aqq_inv: *self.rest.quad_inv(),
                },
            ),
        }
    }

    /// The integrator's constants for a step of `h`: damping, pull, the acceleration with the goal
    /// bias correction, the rest tolerances.
    fn integrator(&self, h: f32) -> Integrator {
        Self::integrator_of(h, self.release_constants(h))
    }

    /// The integrator of constants `c` for a step of `h`.
    fn integrator_of(h: f32, c: ReleaseConstants<D>) -> Integrator {
        Integrator::new::<D>(
            c.keep,
            c.pull,
            h,
            c.accel_h,
            c.tolerance.position,
            c.tolerance.velocity,
        )
    }

    /// The body's rigid motion: the velocity field `V + Ω (x − c)` with its momentum and angular
    /// momentum about its centre of mass (see [`RigidMotion`](crate::RigidMotion)).
    ///
    /// ```
    /// use softbody::{BodyBuilder, Builtin, Dim2};
    /// let mut body = BodyBuilder::<Dim2>::builtin(Builtin::Rectangle { width: 4, height: 2 })
    ///     .unwrap().build().unwrap();
    /// let v = vec![[3.0, 0.0].into(); body.len()];
    /// body.set_velocities(&v).unwrap();
    /// let motion = body.rigid_motion();
    /// assert!((motion.velocity.x - 3.0).abs() < 1e-9 && motion.spin.col(0).y.abs() < 1e-9);
    /// ```
    pub fn rigid_motion(&self) -> crate::RigidMotion<D> {
        rigid_motion_of(
            &self.particles.positions,
            &self.particles.velocities,
            &self.rest,
            D::narrow(self.fit.pose.centre),
            &mut Vec::new(),
        )
    }

    /// Kinetic energy `½ Σ m |v|²`.
    pub fn kinetic_energy(&self) -> f64 {
        let mut e = 0.0;
        for (i, &v) in self.particles.velocities.iter().enumerate() {
            e += f64::from(self.rest.mass(i)) * f64::from(D::length_squared(v));
        }
        0.5 * e
    }

    /// The elastic energy of the body's shape as a continuous-mode body's stiffness sees it:
    /// `½ k Σ m |x − g|²`, with `g` the goals of a fit of the positions now (one fit of the whole
    /// body, in its deformation mode) and `k = α / ((1 − α) h_ref²)` the spring that its
    /// stiffness is per second ([`stiffness_over`](crate::body::stiffness_over), `h_ref` the
    /// [reference step](crate::body::REFERENCE_STEP)). With the kinetic energy and the potential
    /// of gravity it is the energy that damping takes away and nothing else should add to. A
    /// body of stiffness 1 (rigid goals) has none to store: infinite unless it is exactly at its
    /// goals. Nothing of the body changes.
    pub fn elastic_energy(&self) -> f64 {
        let mut scratch = crate::shape::FitScratch::default();
        let pose = fit_parts(
            &self.particles,
            &self.rest,
            &self.material,
            &self.fit,
            self.pin,
            None,
            &mut scratch,
        );
        let mut goals = vec![D::zero(); self.len()];
        let bias = write_goals(&pose, &self.rest, &mut goals, &mut scratch);
        let mut sum = 0.0;
        for (i, (&x, &g)) in self.particles.positions.iter().zip(&goals).enumerate() {
            sum += f64::from(self.rest.mass(i)) * f64::from(D::length_squared(g + bias - x));
        }
        let alpha = f64::from(self.material.stiffness);
        if alpha >= 1.0 {
            return if sum > 0.0 { f64::INFINITY } else { 0.0 };
        }
        let h = f64::from(crate::body::REFERENCE_STEP);
        0.5 * alpha / ((1.0 - alpha) * h * h) * sum
    }

    /// The largest distance of a particle from its goal.
    pub fn max_goal_distance(&self) -> f32 {
        self.particles
            .positions
            .iter()
            .zip(&self.particles.goals)
            .map(|(&x, &g)| D::length_squared(g - x))
            .fold(0.0f32, f32::max)
            .sqrt()
    }

    /// The current centre of mass.
    pub fn centre_of_mass(&self) -> D::DVector {
        let mut sum = D::widen(D::zero());
        for (i, &x) in self.particles.positions.iter().enumerate() {
            sum += D::widen(x) * f64::from(self.rest.mass(i));
        }
        sum * (1.0 / self.rest.total_mass())
    }

    /// Heap bytes held: the particle arrays (hot and warm) and every working buffer.
    pub fn heap_bytes(&self) -> usize {
        self.particles.heap_bytes()
            + self.scratch.heap_bytes()
            + self.rest.heap_bytes()
            + self.lattice.as_ref().map_or(0, Lattice::heap_bytes)
            + self.regions.as_ref().map_or(0, |r| r.heap_bytes())
            + self.links.as_ref().map_or(0, |l| l.heap_bytes())
            + self
                .origin
                .as_ref()
                .map_or(0, |o| o.particles.capacity() * 4)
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

/// What the physical step reads of a body: collisions, plasticity and lattice regions. The step
/// itself is `world::pipeline`'s.
impl<D: Dim> Body<D> {
    /// The lattice of a blueprint body (`None` for a point set).
    pub fn lattice(&self) -> Option<&Lattice> {
        self.lattice.as_ref()
    }

    /// Collision radius, world units: particles collide as discs (balls) of this radius.
    pub fn collision_radius(&self) -> f32 {
        self.material.collision_radius
    }

    /// Sets the collision radius in world units (the scene format gives it in spacings,
    /// [`COLLISION_RADIUS`](crate::params::COLLISION_RADIUS)).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] unless positive, finite and at most
    /// [`COLLISION_RADIUS`](crate::params::COLLISION_RADIUS)'s maximum times the spacing.
    pub fn set_collision_radius(&mut self, radius: f32) -> Result<(), Error> {
        check_collision_radius(radius, self.spacing)?;
        self.material.collision_radius = radius;
        Ok(())
    }

    /// Whether the body's particles collide with each other (parts folding onto other parts).
    pub fn self_collision(&self) -> bool {
        self.material.self_collision
    }

    /// Turns collisions of the body with itself on or off (off by default: a solid lattice is held
    /// by shape matching). Pairs that are neighbours in the rest shape never collide.
    pub fn set_self_collision(&mut self, on: bool) {
        self.material.self_collision = on;
    }

    /// The plasticity constants, if the body is plastic.
    pub fn plasticity(&self) -> Option<Plasticity> {
        self.material.plasticity
    }

    /// Makes the body plastic (`Some`) or purely elastic (`None`). Turning plasticity off forgets
    /// the plastic state: the body springs back to its original shape.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] in the quadratic deformation mode; the constants' own errors.
    pub fn set_plasticity(&mut self, plasticity: Option<Plasticity>) -> Result<(), Error> {
        if let Some(p) = plasticity {
            Plasticity::new(p.yield_strain, p.creep, p.max)?;
            if matches!(self.material.deformation, Deformation::Quadratic { .. }) {
                return Err(plastic_quadratic());
            }
        } else {
            self.fit.plastic = D::dmat_identity();
        }
        self.material.plasticity = plasticity;
        Ok(())
    }

    /// The plastic state `Sp`: the rest shape is `Sp q`. The identity for an elastic body.
    pub fn plastic_deformation(&self) -> D::DMatrix {
        self.fit.plastic
    }

    /// Takes on the plastic state that steps run elsewhere (the GPU's) left; see
    /// [`Body::plastic_deformation`].
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a state that is not finite or not of positive determinant, or
    /// for an elastic body; the body is unchanged.
    pub fn adopt_plastic_deformation(&mut self, sp: D::DMatrix) -> Result<(), Error> {
        let det = D::determinant(sp);
        let reason = if self.material.plasticity.is_none() {
            Some("the body is not plastic")
        } else if !(D::dmat_max_abs(sp).is_finite() && det.is_finite() && det > 0.0) {
            Some("not a finite matrix of positive determinant")
        } else {
            None
        };
        if let Some(message) = reason {
            return Err(Error::InvalidValue {
                what: "plastic deformation".into(),
                index: 0,
                message: message.into(),
            });
        }
        self.fit.plastic = sp;
        Ok(())
    }

    /// The half-width of the body's lattice regions, if it has them.
    pub fn region_width(&self) -> Option<usize> {
        self.regions.as_ref().map(|r| r.width())
    }

    /// The layout of the body's lattice regions (`None` without regions, or with clusters over a
    /// point set): what another backend needs to take them.
    pub fn region_layout(&self) -> Option<crate::shape::RegionLayout<'_, D>> {
        self.regions.as_ref().and_then(|r| r.layout())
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
        self.regions = self.build_regions(width)?;
        self.material.regions = width;
        self.fit.forget();
        Ok(())
    }

    /// The regions of half-width `width` for this body (with broken links, regions keep only what
    /// their particle still reaches).
    pub(crate) fn build_regions(
        &self,
        width: Option<usize>,
    ) -> Result<Option<Box<Regions<D>>>, Error> {
        Ok(match width {
            None => None,
            Some(w) => {
                let torn = self.links.as_deref().filter(|l| !l.broken().is_empty());
                Some(Box::new(match (&self.lattice, torn) {
                    (Some(l), None) => Regions::on_lattice(&self.rest, l, w)?,
                    (Some(l), Some(links)) => Regions::on_torn_lattice(&self.rest, l, w, links)?,
                    (None, None) => Regions::clusters(&self.rest, self.spacing, w)?,
                    (None, Some(links)) => {
                        Regions::clusters(&self.rest, self.spacing, w)?.torn(&self.rest, links)
                    }
                }))
            }
        })
    }

    /// The predicted positions of the current physical substep, to push out of something the core
    /// does not know (an [`ExternalStage`](crate::world::ExternalStage)), with where each particle
    /// started the substep. Velocities follow from the positions at the end of the substep, so a
    /// push here acts as a contact. Outside a substep: the current positions, and where the last
    /// substep started (empty before the first).
    pub fn predicted_mut(&mut self) -> (&mut [D::Vector], &[D::Vector]) {
        self.fit.forget();
        (&mut self.particles.positions, &self.particles.previous)
    }

    /// Whether a continuous step must take the physical path even alone in the void.
    pub fn needs_physical_step(&self) -> bool {
        self.material.plasticity.is_some() || self.regions.is_some()
    }
}

/// A fit of a body, from its parts (taken apart so that the fit's scratch, another part, can be
/// borrowed beside them): from moment sums already taken when given, else with a pass of its own.
fn fit_parts<D: Dim>(
    particles: &Particles<D>,
    rest: &RestShape<D>,
    material: &Material,
    fit: &FitState<D>,
    pin: Option<(usize, D::Vector)>,
    moments: Option<Moments<D>>,
    scratch: &mut crate::shape::FitScratch<D>,
) -> Pose<D> {
    let input = FitInput {
        positions: &particles.positions,
        rest,
        estimator: material.rotation,
        deformation: material.deformation,
        previous: &fit.pose,
        pinned: pin.map(|(i, _)| i),
        plastic: material.plasticity.map(|_| fit.plastic),
    };
    match moments {
        Some(moments) => pose_from_moments(moments, &input, scratch),
        None => fit_pose(&input, scratch),
    }
}

/// The rigid motion of particles at `positions` moving at `velocities`, summed per chunk relative
/// to `origin` (`chunks` is working space) and added in chunk order.
fn rigid_motion_of<D: Dim>(
    positions: &[D::Vector],
    velocities: &[D::Vector],
    rest: &RestShape<D>,
    origin: D::Vector,
    chunks: &mut Vec<crate::dynamics::MotionSums<D>>,
) -> crate::RigidMotion<D> {
    crate::parallel::map_chunks(positions.len(), chunks, |s, e| {
        let mut sums = crate::dynamics::MotionSums::<D>::default();
        for i in s..e {
            sums.add(
                f64::from(rest.mass(i)),
                positions[i] - origin,
                velocities[i],
            );
        }
        sums
    });
    let mut total = crate::dynamics::MotionSums::<D>::default();
    for c in chunks.iter() {
        total.merge(c);
    }
    total.motion(D::widen(origin))
}

/// Where a body's next continuous-mode step starts (see [`Body::continuous_start`]).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ContinuousStart<D: Dim> {
    /// The pose the step's goals come from, `g = T q + c` (centre, rotation, `T`).
    pub pose: Pose<D>,
    /// The velocity of the rigid motion the step damps towards.
    pub velocity: D::DVector,
    /// Its angular momentum about the pose's centre, as a skew matrix `Σ m (r vᵀ − v rᵀ)`.
    pub angular_momentum: D::DMatrix,
    /// The rest shape's `Aqq = Σ m q qᵀ`.
    pub aqq: D::DMatrix,
    /// `Aqq⁻¹` (zero for a body on a line).
    pub aqq_inv: D::DMatrix,
    /// `Σ m q`: zero up to rounding.
    pub sum_mq: D::DVector,
    /// For quadratic goals, the rest shape's moments over the quadratic basis (`None` for rigid
    /// and linear goals).
    pub quadratic: Option<QuadraticRest>,
}

/// A rest shape's moments over the centred quadratic basis `q̃` (Müller et al. 2005, section
/// 4.3): the linear terms `q`, then the squares, then the cross terms (`x y` in 2D; `x y`, `y z`,
/// `z x` in 3D), each quadratic term less its mean over the body. Quadratic goals are
/// `T̃ q̃ + c` with `T̃ = β Apq̃ Aq̃q̃⁻¹ + (1 − β) [R 0]`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct QuadraticRest {
    /// The basis' length: 5 in 2D, 9 in 3D.
    pub terms: usize,
    /// The means the quadratic terms are centred on (zero for the linear ones), in the basis'
    /// order; entries past `terms` are zero.
    pub mean: [f32; crate::dim::MAX_QUAD_TERMS],
    /// `Σ m q̃` as f32 computes the basis: zero but for rounding.
    pub sum: [f64; crate::dim::MAX_QUAD_TERMS],
    /// `Aq̃q̃ = Σ m q̃ q̃ᵀ`, `terms × terms`.
    pub aqq: crate::math::SmallMatrix,
    /// Its pseudo-inverse.
    pub aqq_inv: crate::math::SmallMatrix,
}

/// The constants of a release-mode step (see [`Body::release_constants`]).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ReleaseConstants<D: Dim> {
    /// `1 − δ`: what every new velocity is multiplied by.
    pub keep: f32,
    /// `α / h`: the share of the distance to the goal added to the velocity, per second.
    pub pull: f32,
    /// `h a` plus the goal bias correction, added to every velocity before `keep`.
    pub accel_h: D::Vector,
    /// The rest test's tolerances.
    pub tolerance: RestTolerance,
}
