//! The world: bodies, obstacles and settings, stepped together on one clock.
//!
//! # Design
//!
//! A world with nothing physical in it — no gravity, walls, obstacles or particle collisions — is
//! the thesis's void: each body takes its own [`Body::step`], and the release and plain continuous
//! modes run their fast paths. Otherwise every continuous-mode body takes the physical step, whose
//! stages `world::pipeline` alone orders (forces, predict, collide, fit, goals, plasticity,
//! integrate), all bodies together, once per substep. This file owns what lasts between steps:
//! the bodies, the obstacles and their scripted paths, the clock, the substep count, and the
//! pipeline's scratch (obstacle frames, the particle-contact arrays), kept so that a step
//! allocates nothing after the first.
//!
//! Release-mode bodies take their own step (the thesis's settle) and none of the pipeline's
//! stages: gravity, walls, obstacles and other bodies act on continuous-mode bodies only.
//!
//! **No tunnelling.** No particle may travel further than its collision radius in one substep: it
//! can then neither skip over a wall or an obstacle (it is always detected before its centre
//! crosses the surface) nor jump through another particle. So the world takes more substeps than
//! [`WorldSettings::substeps`] when it must: enough that the fastest particle of every
//! continuous-mode body (its speed plus what gravity adds in the step) and every kinematic obstacle
//! move at most the smallest collision radius per substep. Past [`MAX_AUTO_SUBSTEPS`] it takes that
//! many and caps the speed of faster particles at the travel limit instead; the capped particles
//! and the momentum the cap took are counted ([`World::clipped`]), never lost unreported.
//!
//! Per-body stages run on the bodies in parallel, and inside large bodies on fixed chunks (see
//! `pipeline`); the pair list of the collision stage is built in a fixed order, so results are
//! bit-identical for any thread count.

use crate::body::Body;
use crate::clock::FixedClock;
use crate::dim::Dim;
use crate::dynamics::Mode;
use crate::error::Error;
use crate::fracture::Cut;
use crate::params::{DT, MAX_STEPS_PER_FRAME};
use crate::stats::{Stage, StepStats};

use super::contact::{ObstacleFrames, Surfaces};
use super::obstacle::{Frame, Obstacle};
use super::pipeline::{ExternalStage, NoExternal, PipelineScratch, Substep};
use super::settings::WorldSettings;

/// The most substeps a world takes on its own for fast particles and obstacles.
pub const MAX_AUTO_SUBSTEPS: u32 = 64;

/// What the travel limit took in a step: particles whose speed was capped, and the momentum the cap
/// removed. Zero unless the world needed more than [`MAX_AUTO_SUBSTEPS`] substeps.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Clipped {
    /// Particle speeds capped, counted over the step's substeps.
    pub particles: u64,
    /// The momentum removed, `Σ m (|v| − limit)`, mass × world units/s.
    pub momentum: f64,
}

/// Bodies and obstacles that share a step interval, a fixed-step clock and physical settings.
///
/// ```
/// use softbody::{BodyBuilder, Builtin, Dim2, Mode, World};
/// use softbody::world::{Bounds, Obstacle, Shape};
///
/// // The thesis's world: one body, no gravity, no walls.
/// let body = BodyBuilder::builtin(Builtin::Glass).unwrap().build().unwrap();
/// let mut world = World::<Dim2>::new(0.1).unwrap();
/// world.add(body);
/// let steps = world.advance(0.35).unwrap(); // wall time in, fixed steps out
/// assert_eq!(steps, 3);
///
/// // A physical one: a block dropped onto a floor.
/// let block = BodyBuilder::builtin(Builtin::Rectangle { width: 6, height: 4 }).unwrap()
///     .origin([0.0, 40.0]).mode(Mode::Continuous).stiffness(0.5).build().unwrap();
/// let mut world = World::<Dim2>::new(0.02).unwrap();
/// world.add(block);
/// let mut settings = world.settings();
/// settings.gravity = [0.0, -200.0].into();
/// settings.bounds = Some(Bounds::new([-100.0, 0.0].into(), [100.0, 200.0].into()).unwrap());
/// world.set_settings(settings).unwrap();
/// world.add_obstacle(Obstacle::new(Shape::ball(5.0).unwrap(), [60.0, 5.0].into()).unwrap());
/// for _ in 0..300 {
///     world.step().unwrap();
/// }
/// let lowest = world.bodies()[0].positions().iter().map(|p| p.y).fold(f32::MAX, f32::min);
/// assert!(lowest >= 3.0 - 0.01, "resting on the floor, not in it: {lowest}");
/// ```
#[derive(Clone, Debug)]
pub struct World<D: Dim> {
    bodies: Vec<Body<D>>,
    obstacles: Vec<Obstacle<D>>,
    settings: WorldSettings<D>,
    clock: FixedClock,
    steps: u64,
    /// Simulated seconds (for scripted obstacle paths).
    time: f64,
    scratch: PipelineScratch<D>,
    /// Each obstacle's frames over the current substep, in obstacle order.
    frames: Vec<ObstacleFrames<D>>,
    /// The world's own stage time (collisions), last step and total.
    collide_time: (f64, f64),
    substeps_last: u32,
    /// Whether the last step needed more substeps than it could take (the speed cap was on).
    capped_last: bool,
    clipped_last: Clipped,
    /// The key the next body added gets.
    next_key: u64,
    /// Links broken in the last step (fracture, blades) or cut since.
    broken_last: usize,
    /// The fracture stage's time, last step and total.
    fracture_time: (f64, f64),
}

impl<D: Dim> World<D> {
    /// An empty world with steps of `dt` seconds and default (void) settings.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] outside [`DT`]'s range.
    pub fn new(dt: f64) -> Result<Self, Error> {
        Ok(Self {
            bodies: Vec::new(),
            obstacles: Vec::new(),
            settings: WorldSettings::default(),
            clock: FixedClock::new(dt, MAX_STEPS_PER_FRAME.default as u32)?,
            steps: 0,
            time: 0.0,
            scratch: PipelineScratch::default(),
            frames: Vec::new(),
            collide_time: (0.0, 0.0),
            substeps_last: 1,
            capped_last: false,
            clipped_last: Clipped::default(),
            next_key: 1,
            broken_last: 0,
            fracture_time: (0.0, 0.0),
        })
    }

    /// Adds a body; returns its index. The body gets a new [key](Body::key), which every piece
    /// that breaks off it keeps: keys count from 1 in the order bodies are added.
    pub fn add(&mut self, mut body: Body<D>) -> usize {
        body.key = self.next_key;
        self.next_key += 1;
        self.bodies.push(body);
        self.bodies.len() - 1
    }

    /// The indices of the bodies with key `key`: a body as added, or the pieces it broke into
    /// (the one that kept its place first).
    pub fn pieces_of(&self, key: u64) -> impl Iterator<Item = usize> + '_ {
        self.bodies
            .iter()
            .enumerate()
            .filter(move |(_, b)| b.key == key)
            .map(|(i, _)| i)
    }

    /// Breaks every link that crosses `cut`, in every body, and lets the bodies fall apart: pieces
    /// are added at the end of the bodies (see [`Body::split`]). Returns how many links broke.
    pub fn cut(&mut self, cut: &Cut<D>) -> usize {
        let mut broke = 0;
        for b in &mut self.bodies {
            broke += b.cut(cut);
        }
        self.broken_last += broke;
        self.split_all();
        broke
    }

    /// As [`World::cut`], for body `index` alone; `None` past the end.
    pub fn cut_body(&mut self, index: usize, cut: &Cut<D>) -> Option<usize> {
        let broke = self.bodies.get_mut(index)?.cut(cut);
        self.broken_last += broke;
        self.split_all();
        Some(broke)
    }

    /// Links broken in the last step — by fracture limits, blades and cuts since the step before.
    pub fn last_broken(&self) -> usize {
        self.broken_last
    }

    /// Every body that fell apart keeps its first piece; the others join the world at the end.
    fn split_all(&mut self) {
        for k in 0..self.bodies.len() {
            let pieces = self.bodies[k].split();
            self.bodies.extend(pieces);
        }
    }

    /// The fracture stage, after a step: links past their limits break, and bodies fall apart.
    /// Costs nothing when no body can break.
    fn fracture_stage(&mut self) {
        let due = self
            .bodies
            .iter()
            .any(|b| b.material.fracture.is_some() || b.links.as_ref().is_some_and(|l| l.fresh));
        if !due {
            self.fracture_time.0 = 0.0;
            self.broken_last = 0;
            return;
        }
        let timer = crate::stats::now();
        let mut broke = std::mem::take(&mut self.broken_last);
        for b in &mut self.bodies {
            broke += b.break_links();
        }
        self.split_all();
        self.broken_last = broke;
        let took = crate::stats::now() - timer;
        self.fracture_time.0 = took;
        self.fracture_time.1 += took;
    }

    /// Blades: every link a blade passes through breaks (run after each substep).
    fn blades(&mut self) {
        if !self.obstacles.iter().any(Obstacle::cuts) {
            return;
        }
        for b in &mut self.bodies {
            for o in self.obstacles.iter().filter(|o| o.cuts()) {
                if b.links.is_none() {
                    // A body meets its first blade: it gets links when the blade is near.
                    let reach = o.shape().bounding_radius() + 2.0 * b.spacing();
                    let near = b
                        .positions()
                        .iter()
                        .any(|&p| D::length_squared(p - o.position()) < reach * reach);
                    if !near {
                        continue;
                    }
                    b.ensure_links();
                }
                self.broken_last += b.cut_by(o);
            }
        }
    }

    /// Removes and returns body `index`, or `None` past the end.
    pub fn remove(&mut self, index: usize) -> Option<Body<D>> {
        (index < self.bodies.len()).then(|| self.bodies.remove(index))
    }

    /// The bodies.
    pub fn bodies(&self) -> &[Body<D>] {
        &self.bodies
    }

    /// The bodies, mutable.
    pub fn bodies_mut(&mut self) -> &mut [Body<D>] {
        &mut self.bodies
    }

    /// Adds an obstacle; returns its index.
    pub fn add_obstacle(&mut self, obstacle: Obstacle<D>) -> usize {
        self.obstacles.push(obstacle);
        self.obstacles.len() - 1
    }

    /// Removes and returns obstacle `index`, or `None` past the end.
    pub fn remove_obstacle(&mut self, index: usize) -> Option<Obstacle<D>> {
        (index < self.obstacles.len()).then(|| self.obstacles.remove(index))
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle<D>] {
        &self.obstacles
    }

    /// The obstacles, mutable (to move one with [`Obstacle::move_to`]).
    pub fn obstacles_mut(&mut self) -> &mut [Obstacle<D>] {
        &mut self.obstacles
    }

    /// The physical settings.
    pub fn settings(&self) -> WorldSettings<D> {
        self.settings
    }

    /// Replaces the physical settings.
    ///
    /// # Errors
    /// As [`WorldSettings::validate`]; the world is unchanged.
    pub fn set_settings(&mut self, settings: WorldSettings<D>) -> Result<(), Error> {
        settings.validate()?;
        self.settings = settings;
        Ok(())
    }

    /// True when a step is physical: gravity, walls, obstacles or particle collisions.
    pub fn is_physical(&self) -> bool {
        self.settings.is_physical() || !self.obstacles.is_empty()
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

    /// Simulated seconds of the physical steps so far.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Substeps the last physical step took (the setting, or more for fast particles and
    /// obstacles).
    pub fn last_substeps(&self) -> u32 {
        self.substeps_last
    }

    /// What the travel limit took in the last step: zero unless it needed more than
    /// [`MAX_AUTO_SUBSTEPS`] substeps, when particle speeds were capped (see the module docs).
    pub fn clipped(&self) -> Clipped {
        self.clipped_last
    }

    /// Particle contact pairs found in the last substep.
    pub fn contact_pairs(&self) -> usize {
        self.scratch.contacts.pair_count()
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
        self.step_inner(&mut NoExternal, false)
    }

    /// One step of every body with a stage supplied from outside, run in every substep (see
    /// [`ExternalStage`]). The step is physical even in an otherwise empty world: every
    /// continuous-mode body takes the pipeline, so that the external stage sees it.
    ///
    /// # Errors
    /// As [`World::step`].
    pub fn step_with(&mut self, external: &mut dyn ExternalStage<D>) -> Result<(), Error> {
        self.step_inner(external, true)
    }

    fn step_inner(
        &mut self,
        external: &mut dyn ExternalStage<D>,
        physical: bool,
    ) -> Result<(), Error> {
        let h = DT.check(self.clock.dt())?;
        if !physical && !self.is_physical() {
            for body in &mut self.bodies {
                body.step(h)?;
            }
            self.time += f64::from(h);
            self.collide_time.0 = 0.0;
            self.steps += 1;
            self.fracture_stage();
            return Ok(());
        }
        let (substeps, capped) = self.substeps_for(h, external.sweep(h));
        self.substeps_last = substeps;
        self.capped_last = capped;
        self.collide_time.0 = 0.0;
        let hs = h / substeps as f32;
        for body in &mut self.bodies {
            if body.mode() == Mode::Release {
                body.step(h)?;
            }
        }
        for s in 0..substeps {
            self.substep(hs, s, substeps, external);
        }
        self.clipped_last = Clipped::default();
        for b in &self.bodies {
            if b.mode() == Mode::Continuous {
                self.clipped_last.particles += b.scratch.clipped.0;
                self.clipped_last.momentum += b.scratch.clipped.1;
            }
        }
        self.steps += 1;
        self.fracture_stage();
        Ok(())
    }

    /// True when anything collides: walls, obstacles or particle collisions.
    fn collides(&self) -> bool {
        self.settings.bounds.is_some()
            || self.settings.particle_collisions
            || !self.obstacles.is_empty()
    }

    /// The substeps of a step of `h`, and whether they are too few: the setting, or enough that no
    /// particle of a continuous-mode body, no obstacle and no surface of the external stage
    /// (`external`: its sweep, [`ExternalStage::sweep`]) moves further than the smallest
    /// collision radius in one, up to [`MAX_AUTO_SUBSTEPS`].
    fn substeps_for(&self, h: f32, external: Option<f32>) -> (u32, bool) {
        let base = self.settings.substeps.max(1);
        if !self.collides() && external.is_none() {
            return (base, false);
        }
        let continuous = || self.bodies.iter().filter(|b| b.mode() == Mode::Continuous);
        let radius = continuous()
            .map(Body::collision_radius)
            .fold(f32::INFINITY, f32::min);
        if !radius.is_finite() {
            return (base, false);
        }
        // The fastest particle at the end of the step: its speed now plus what the forces add.
        let g = D::length_squared(self.settings.gravity).sqrt();
        let fastest = continuous()
            .map(|b| {
                let a = D::length_squared(b.acceleration()).sqrt();
                b.max_speed() + (g + a) * h
            })
            .fold(0.0f32, f32::max);
        let t0 = self.time;
        let t1 = t0 + f64::from(h);
        let sweep = self
            .obstacles
            .iter()
            .map(|o| {
                let to = o.path_pose(t1).unwrap_or((o.position(), o.angle()));
                o.travel(o.simulated, to)
            })
            .fold(0.0f32, f32::max)
            .max(external.unwrap_or(0.0));
        let travel = (fastest * h).max(sweep);
        let needed = (travel / radius).ceil();
        if !needed.is_finite() {
            return (MAX_AUTO_SUBSTEPS.max(base), true);
        }
        if needed > base as f32 {
            let capped = needed > MAX_AUTO_SUBSTEPS as f32;
            ((needed as u32).min(MAX_AUTO_SUBSTEPS).max(base), capped)
        } else {
            (base, false)
        }
    }

    /// Substep `index` of `count`, of `h` seconds: the obstacles move along their paths, then the
    /// pipeline runs.
    fn substep(&mut self, h: f32, index: u32, count: u32, external: &mut dyn ExternalStage<D>) {
        let t1 = self.time + f64::from(h);
        let settings = self.settings;
        let left = count - index;
        self.frames.clear();
        for o in &mut self.obstacles {
            let from = o.simulated;
            let to = o.next_pose(t1, left);
            o.arrive(to);
            self.frames.push(ObstacleFrames {
                from: Frame::new(from.0, from.1),
                to: Frame::new(to.0, to.1),
                centre: to.0,
                radius: o.shape().bounding_radius(),
            });
        }
        let step = Substep {
            h,
            index,
            count,
            time: t1,
            gravity: settings.gravity,
            speed_cap: self.capped_last,
            restitution: settings.restitution,
            friction: settings.friction,
            particle_collisions: settings.particle_collisions,
            collision_iterations: settings.collision_iterations,
        };
        let surfaces = Surfaces {
            bounds: settings.bounds.as_ref(),
            obstacles: &self.obstacles,
            frames: &self.frames,
        };
        let took = super::pipeline::substep(
            &mut self.bodies,
            &step,
            &surfaces,
            &mut self.scratch,
            external,
        );
        self.collide_time.0 += took;
        self.collide_time.1 += took;
        self.time = t1;
        self.blades();
    }

    /// `n` steps of every body, with [`Body::step_many`] in a world that is not physical
    /// (bit-identical to `n` calls of [`World::step`], faster for bodies settling in the release
    /// mode).
    ///
    /// # Errors
    /// As [`World::step`].
    pub fn step_many(&mut self, n: u64) -> Result<(), Error> {
        if self.is_physical() || self.bodies.iter().any(|b| b.material.fracture.is_some()) {
            for _ in 0..n {
                self.step()?;
            }
            return Ok(());
        }
        let h = DT.check(self.clock.dt())?;
        for body in &mut self.bodies {
            body.step_many(h, n)?;
        }
        self.time += f64::from(h) * n as f64;
        self.steps += n;
        Ok(())
    }

    /// Counts `n` steps taken elsewhere (another backend: the GPU's), whose results the bodies
    /// took on ([`Body::adopt_steps`](crate::Body::adopt_steps)): the step count
    /// and the simulated time advance as [`World::step_many`] would advance them.
    pub fn adopt_steps(&mut self, n: u64) {
        self.time += f64::from(self.clock.dt() as f32) * n as f64;
        self.steps += n;
    }

    /// Takes on the substeps of the last step taken elsewhere ([`World::adopt_steps`]), for
    /// [`World::last_substeps`].
    pub fn adopt_substeps(&mut self, substeps: u32) {
        self.substeps_last = substeps.max(1);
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

    /// Stage timers of every body, added up, with the world's collision stage.
    pub fn stats(&self) -> StepStats {
        let mut s = StepStats::default();
        for b in &self.bodies {
            s.merge(b.stats());
        }
        s.last[Stage::Collide as usize] += self.collide_time.0;
        s.total[Stage::Collide as usize] += self.collide_time.1;
        s.last[Stage::Fracture as usize] += self.fracture_time.0;
        s.total[Stage::Fracture as usize] += self.fracture_time.1;
        s
    }

    /// Heap bytes held by the bodies and the pipeline's working arrays.
    pub fn heap_bytes(&self) -> usize {
        self.bodies.iter().map(Body::heap_bytes).sum::<usize>()
            + self.scratch.contacts.heap_bytes()
            + self.scratch.response.heap_bytes()
            + self.frames.capacity() * std::mem::size_of::<ObstacleFrames<D>>()
    }

    /// Particles looked at by the particle collision stage in the last substep.
    pub fn contact_candidates(&self) -> usize {
        self.scratch.contacts.candidate_count()
    }
}
