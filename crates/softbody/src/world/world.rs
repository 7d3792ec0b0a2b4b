//! The world: bodies, obstacles and settings, stepped together on one clock.
//!
//! # Design
//!
//! A world with nothing physical in it — no gravity, walls, obstacles or particle collisions — is
//! the thesis's void: each body takes its own [`Body::step`], and the release and plain continuous
//! modes run their fast paths. Otherwise every continuous-mode body takes the physical step (see
//! [`Body`]'s physical-step section), stage by stage, all bodies together:
//!
//! 1. *forces* and *predict*, per body;
//! 2. *collide*, for the world: each body's predicted particles are pushed out of the walls and
//!    obstacles (with restitution and friction), then, with particle collisions on, out of each
//!    other (see `particle_contacts`);
//! 3. *fit*, *goals*, *plasticity*, *integrate*, per body, with a last push out of walls and
//!    obstacles.
//!
//! Release-mode bodies keep the thesis's behaviour and ignore the world.
//!
//! **No tunnelling.** A particle's displacement per substep is capped at its collision radius (the
//! *travel limit*), so it can neither skip over a wall or an obstacle (it is always detected before
//! its centre crosses the surface) nor jump through another particle. The cap limits speed to
//! `radius / (dt / substeps)`; more [`WorldSettings::substeps`] raise it. A kinematic obstacle could
//! still sweep past particles in one substep, so the world adds substeps until no obstacle moves
//! more than the smallest collision radius per substep (at most [`MAX_AUTO_SUBSTEPS`]).
//!
//! Per-body stages run on the bodies in parallel (with the `parallel` feature and enough particles);
//! each body's arithmetic is its own, and the pair list of the collision stage is built in a fixed
//! order, so results are bit-identical for any thread count.

use crate::body::{Body, Clamp};
use crate::clock::FixedClock;
use crate::dim::Dim;
use crate::dynamics::Mode;
use crate::error::Error;
use crate::parallel::PARALLEL_MIN;
use crate::params::{DT, MAX_STEPS_PER_FRAME};
use crate::stats::{Stage, StepStats};

use super::contact::{ObstacleStep, Response, collide_surfaces};
use super::obstacle::{Frame, Obstacle};
use super::particle_contacts::{BodyView, ParticleContacts};
use super::settings::WorldSettings;

/// The most substeps a world adds on its own for fast obstacles.
pub const MAX_AUTO_SUBSTEPS: u32 = 64;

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
    contacts: ParticleContacts<D>,
    /// The world's own stage time (collisions), last step and total.
    collide_time: (f64, f64),
    substeps_last: u32,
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
            contacts: ParticleContacts::default(),
            collide_time: (0.0, 0.0),
            substeps_last: 1,
        })
    }

    /// Adds a body; returns its index.
    pub fn add(&mut self, body: Body<D>) -> usize {
        self.bodies.push(body);
        self.bodies.len() - 1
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

    /// Substeps the last physical step took (the setting, or more for fast obstacles).
    pub fn last_substeps(&self) -> u32 {
        self.substeps_last
    }

    /// Particle contact pairs found in the last substep.
    pub fn contact_pairs(&self) -> usize {
        self.contacts.pair_count()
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
        if !self.is_physical() {
            for body in &mut self.bodies {
                body.step(h)?;
            }
            self.time += f64::from(h);
            self.collide_time.0 = 0.0;
            self.steps += 1;
            return Ok(());
        }
        let substeps = self.substeps_for(h);
        self.substeps_last = substeps;
        self.collide_time.0 = 0.0;
        let hs = h / substeps as f32;
        for s in 0..substeps {
            if s == 0 {
                for body in &mut self.bodies {
                    if body.mode() == Mode::Release {
                        body.step(h)?;
                    }
                }
            }
            self.substep(hs, substeps - s, s + 1 == substeps, substeps);
        }
        self.steps += 1;
        Ok(())
    }

    /// The substeps of a step of `h`: the setting, or enough that no obstacle moves further than
    /// the smallest collision radius in one.
    fn substeps_for(&self, h: f32) -> u32 {
        let base = self.settings.substeps.max(1);
        let radius = self
            .bodies
            .iter()
            .filter(|b| b.mode() == Mode::Continuous)
            .map(Body::collision_radius)
            .fold(f32::INFINITY, f32::min);
        if !radius.is_finite() || self.obstacles.is_empty() {
            return base;
        }
        let t0 = self.time;
        let t1 = t0 + f64::from(h);
        let travel = self
            .obstacles
            .iter()
            .map(|o| {
                let to = o.path_pose(t1).unwrap_or((o.position(), o.angle()));
                o.travel(o.simulated, to)
            })
            .fold(0.0f32, f32::max);
        let needed = (travel / radius).ceil();
        if needed.is_finite() && needed > base as f32 {
            (needed as u32).min(MAX_AUTO_SUBSTEPS).max(base)
        } else {
            base
        }
    }

    fn substep(&mut self, h: f32, left: u32, last: bool, substeps: u32) {
        let t1 = self.time + f64::from(h);
        let settings = self.settings;
        let collides =
            settings.bounds.is_some() || settings.particle_collisions || !self.obstacles.is_empty();
        let poses: Vec<_> = self
            .obstacles
            .iter()
            .map(|o| (o.simulated, o.next_pose(t1, left)))
            .collect();
        for (o, &(_, to)) in self.obstacles.iter_mut().zip(&poses) {
            o.arrive(to);
        }
        let steps: Vec<ObstacleStep<'_, D>> = self
            .obstacles
            .iter()
            .zip(&poses)
            .map(|(o, &(from, to))| ObstacleStep {
                shape: o.shape(),
                from: Frame::new(from.0, from.1),
                to: Frame::new(to.0, to.1),
                centre: to.0,
                radius: o.shape().bounding_radius(),
            })
            .collect();
        let bounds = settings.bounds;
        let g = D::length_squared(settings.gravity).sqrt();
        let parallel = self.bodies.iter().map(Body::len).sum::<usize>() >= PARALLEL_MIN;

        for_bodies(&mut self.bodies, parallel, |b| {
            let travel = collides.then(|| b.collision_radius());
            b.begin_physical(h, settings.gravity, travel);
        });

        let start = crate::stats::now();
        if bounds.is_some() || !steps.is_empty() {
            for_bodies(&mut self.bodies, parallel, |b| {
                let r = b.collision_radius();
                let response = Response {
                    h,
                    restitution: settings.restitution,
                    friction: settings.friction,
                    bounce_threshold: 2.0 * g * h + 0.01 * r / h,
                };
                let (x, x0) = b.collision_view();
                collide_surfaces(x, x0, r, bounds.as_ref(), &steps, Some(&response));
            });
        }
        if settings.particle_collisions {
            collide_particles(&mut self.bodies, &mut self.contacts, &settings);
        }
        let took = (crate::stats::now() - start).max(0.0);
        self.collide_time.0 += took;
        self.collide_time.1 += took;

        let clamp = |x: &mut [D::Vector], x0: &[D::Vector], r: f32| {
            collide_surfaces(x, x0, r, bounds.as_ref(), &steps, None);
        };
        let clamp: Option<&Clamp<'_, D>> =
            (bounds.is_some() || !steps.is_empty()).then_some(&clamp);
        for_bodies(&mut self.bodies, parallel, |b| {
            if b.mode() == Mode::Continuous {
                b.pull_to_goals(h);
            }
        });
        if settings.particle_collisions && self.contacts.pair_count() > 0 {
            // The goals' pull may push contacts back together: one more projection pass on the
            // same pairs, so that bodies pressed together do not end a step overlapping.
            let start = crate::stats::now();
            reproject_particles(&mut self.bodies, &mut self.contacts, &settings);
            let took = (crate::stats::now() - start).max(0.0);
            self.collide_time.0 += took;
            self.collide_time.1 += took;
        }
        for_bodies(&mut self.bodies, parallel, |b| {
            if b.mode() == Mode::Continuous {
                b.end_physical(h, clamp.map(|c| c as _), last, substeps);
            }
        });
        self.time = t1;
    }

    /// `n` steps of every body, with [`Body::step_many`] in a world that is not physical
    /// (bit-identical to `n` calls of [`World::step`], faster for bodies settling in the release
    /// mode).
    ///
    /// # Errors
    /// As [`World::step`].
    pub fn step_many(&mut self, n: u64) -> Result<(), Error> {
        if self.is_physical() {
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
        s
    }

    /// Heap bytes held by the bodies and the collision stage's working arrays.
    pub fn heap_bytes(&self) -> usize {
        self.bodies.iter().map(Body::heap_bytes).sum::<usize>() + self.contacts.heap_bytes()
    }

    /// Particles looked at by the particle collision stage in the last substep.
    pub fn contact_candidates(&self) -> usize {
        self.contacts.candidate_count()
    }
}

fn collide_particles<D: Dim>(
    bodies: &mut [Body<D>],
    contacts: &mut ParticleContacts<D>,
    settings: &WorldSettings<D>,
) {
    let views: Vec<BodyView<'_, D>> = bodies
        .iter()
        .filter(|b| b.mode() == Mode::Continuous)
        .map(|b| {
            let (positions, previous, offsets, masses) = b.rest_view();
            BodyView {
                positions,
                previous,
                offsets,
                masses,
                radius: b.collision_radius(),
                self_collision: b.self_collision(),
            }
        })
        .collect();
    let index: Vec<usize> = bodies
        .iter()
        .enumerate()
        .filter(|(_, b)| b.mode() == Mode::Continuous)
        .map(|(i, _)| i)
        .collect();
    if !contacts.gather(&views) {
        return;
    }
    drop(views);
    contacts.find_pairs();
    for _ in 0..settings.collision_iterations.max(1) {
        contacts.project(settings.friction);
    }
    for (&(b, i), &p) in contacts.origin.iter().zip(contacts.positions()) {
        bodies[index[b as usize]].positions_mut()[i as usize] = p;
    }
}

/// Projects the particle contacts found this substep again, from the bodies' current positions.
fn reproject_particles<D: Dim>(
    bodies: &mut [Body<D>],
    contacts: &mut ParticleContacts<D>,
    settings: &WorldSettings<D>,
) {
    let index: Vec<usize> = bodies
        .iter()
        .enumerate()
        .filter(|(_, b)| b.mode() == Mode::Continuous)
        .map(|(i, _)| i)
        .collect();
    contacts.refresh(|b, i| bodies[index[b as usize]].positions()[i as usize]);
    contacts.project(settings.friction);
    for (&(b, i), &p) in contacts.origin.iter().zip(contacts.positions()) {
        bodies[index[b as usize]].positions_mut()[i as usize] = p;
    }
}

/// Runs `f` on every body, on the thread pool when `parallel` (each body on its own: the same bits
/// either way).
fn for_bodies<D: Dim>(
    bodies: &mut [Body<D>],
    parallel: bool,
    f: impl Fn(&mut Body<D>) + Sync + Send,
) {
    #[cfg(feature = "parallel")]
    if parallel && bodies.len() > 1 {
        use rayon::prelude::*;
        bodies.par_iter_mut().for_each(f);
        return;
    }
    let _ = parallel;
    bodies.iter_mut().for_each(f);
}
