//! The physical step: its stages, in order, each a function over the world's bodies.
//!
//! # Design
//!
//! This file alone orders the physical step. A body in a [`World`](crate::World) with gravity,
//! walls, obstacles or particle collisions, or a body with plasticity or lattice regions, steps in
//! the continuous mode through the stages of [`Stage`], position-based, once per substep:
//!
//! ```text
//! forces      v ← v + h (g + a), capped at the travel limit            forces_and_predict
//! predict     x₀ ← x,  x ← x + h v
//! collide     x pushed out of walls and obstacles (restitution,         collide
//!             friction), then out of other particles; then any
//!             external stage (ExternalStage::collide)
//! fit, goals  the pose (or the regions' fits) of the predicted x,       shape_match
//!             goals g
//! plasticity  the plastic state creeps (past the yield)
//! integrate   x ← x + α (g − x); contacts projected once more;          shape_match, finish
//!             x pushed out of walls and obstacles again;
//!             v ← (x − x₀)/h (taken as v + (x − x̂)/h from the
//!             prediction x̂), then damped: v ← v̄ + (1 − δ)(v − v̄)
//!             with v̄ the body's mean velocity; the rest test
//! ```
//!
//! Bodies in the release mode take none of these stages: they settle by the thesis's rule
//! ([`Body::step`], run once per step before the substeps), untouched by gravity, walls, obstacles
//! or other bodies until they are switched to the continuous mode.
//!
//! With no collisions this is the semi-implicit Euler step of [`Body::step`] with the goals taken
//! at the predicted rather than the current positions, which is as stable and lets contacts act
//! before the shape springs back. A lone body that needs this step (plasticity, regions) takes it
//! through [`step_alone`]: the same stages with an empty world. The release mode never takes it.
//!
//! **Parallelism.** Per-body stages run on the bodies in parallel when the world holds
//! [`PARALLEL_MIN`] particles or more, and inside a body of that many particles on fixed chunks of
//! [`CHUNK`](crate::parallel::CHUNK) particles. Element-wise loops give the same bits however the
//! chunks are spread; the one sum, the momentum of the velocity pass, is taken per chunk and added
//! in chunk order. Results are bit-identical for any thread count.
//!
//! **Seams.** Nothing here keeps an index into the bodies or their particles from one substep to
//! the next: the collision stage gathers its particles afresh every substep, and every per-body
//! buffer is sized from the body at the start of the step. Bodies may therefore be added, removed,
//! split or given other particles between steps (tearing). A stage may be supplied from outside
//! through [`ExternalStage`] (a rigid-body engine's contacts, run after the world's own collisions
//! on the predicted positions, and told when each substep ends).

use crate::body::Body;
use crate::dim::Dim;
use crate::dynamics::Mode;
use crate::parallel::{CHUNK, PARALLEL_MIN, chunks_or, zip2_or, zip3_map};
use crate::shape::write_goals;
use crate::stats::{Stage, StageTimer, now};

use super::contact::{Response, Surfaces, collide_surfaces};
use super::particle_contacts::ParticleContacts;

/// One substep of the physical step, as every stage sees it.
#[derive(Copy, Clone, Debug)]
pub struct Substep<D: Dim> {
    /// The substep's length, seconds.
    pub h: f32,
    /// Which substep of the step this is, from 0.
    pub index: u32,
    /// Substeps in this step.
    pub count: u32,
    /// Simulated seconds at the end of this substep.
    pub time: f64,
    /// Gravity, world units/s².
    pub gravity: D::Vector,
    /// Whether particle displacements are capped at their collision radius (the travel limit):
    /// on whenever anything collides.
    pub travel_limit: bool,
    /// Restitution of wall and obstacle contacts.
    pub restitution: f32,
    /// Coulomb friction of every contact.
    pub friction: f32,
    /// Whether particles of different bodies collide.
    pub particle_collisions: bool,
    /// Projection passes over the particle contacts.
    pub collision_iterations: u32,
}

impl<D: Dim> Substep<D> {
    /// Whether this substep ends the step (the rest test and the step count run then).
    pub fn is_last(&self) -> bool {
        self.index + 1 >= self.count
    }
}

/// A stage of the physical step supplied from outside the core: a rigid-body engine's contacts,
/// say. The world calls it in every substep of [`World::step_with`](crate::World::step_with).
///
/// ```
/// use softbody::{BodyBuilder, Builtin, Dim2, Mode, World};
/// use softbody::world::{ExternalStage, Substep};
///
/// /// A floor at y = 0 that the core knows nothing about.
/// struct Floor;
/// impl ExternalStage<Dim2> for Floor {
///     fn collide(&mut self, _: &Substep<Dim2>, bodies: &mut [softbody::Body<Dim2>]) {
///         for body in bodies {
///             let r = body.collision_radius();
///             let (x, _) = body.predicted_mut();
///             for p in x {
///                 p.y = p.y.max(r);
///             }
///         }
///     }
/// }
///
/// let block = BodyBuilder::builtin(Builtin::Rectangle { width: 6, height: 4 }).unwrap()
///     .origin([0.0, 30.0]).mode(Mode::Continuous).stiffness(0.5).build().unwrap();
/// let mut world = World::<Dim2>::new(0.02).unwrap();
/// world.add(block);
/// let mut settings = world.settings();
/// settings.gravity = [0.0, -200.0].into();
/// world.set_settings(settings).unwrap();
/// for _ in 0..200 {
///     world.step_with(&mut Floor).unwrap();
/// }
/// let lowest = world.bodies()[0].positions().iter().map(|p| p.y).fold(f32::MAX, f32::min);
/// assert!(lowest > 0.0 && lowest < 3.0, "on the external floor: {lowest}");
/// ```
pub trait ExternalStage<D: Dim> {
    /// Runs after the world's own collisions, on the predicted positions
    /// ([`Body::predicted_mut`]), before shape matching. Bodies in the release mode are included
    /// and should be left alone ([`Body::mode`]).
    fn collide(&mut self, substep: &Substep<D>, bodies: &mut [Body<D>]) {
        let _ = (substep, bodies);
    }

    /// Runs when the substep is over: positions and velocities are final for it.
    fn end_substep(&mut self, substep: &Substep<D>, bodies: &[Body<D>]) {
        let _ = (substep, bodies);
    }
}

/// No external stage.
pub(crate) struct NoExternal;

impl<D: Dim> ExternalStage<D> for NoExternal {}

/// Runs every stage of one substep on `bodies`; returns the seconds spent colliding.
pub(crate) fn substep<D: Dim>(
    bodies: &mut [Body<D>],
    step: &Substep<D>,
    surfaces: &Surfaces<'_, D>,
    contacts: &mut ParticleContacts<D>,
    external: &mut dyn ExternalStage<D>,
) -> f64 {
    let parallel = bodies.iter().map(Body::len).sum::<usize>() >= PARALLEL_MIN;
    // Release-mode bodies are the thesis's settle (their goals fixed at `s`, stepped by
    // `Body::step` before the substeps): the world's forces and contacts act on the others.
    for_bodies(bodies, parallel, |b| {
        if b.mode() == Mode::Continuous {
            forces_and_predict(b, step);
        }
    });
    let start = now();
    collide(bodies, step, surfaces, contacts, parallel);
    external.collide(step, bodies);
    let mut collide_seconds = (now() - start).max(0.0);
    for_bodies(bodies, parallel, |b| {
        if b.mode() == Mode::Continuous {
            shape_match(b, step.h);
        }
    });
    if step.particle_collisions && contacts.pair_count() > 0 {
        // The goals' pull may push contacts back together: one more projection pass on the same
        // pairs, so that bodies pressed together do not end a step overlapping.
        let start = now();
        contacts.reproject(bodies, step.friction);
        collide_seconds += (now() - start).max(0.0);
    }
    for_bodies(bodies, parallel, |b| {
        if b.mode() == Mode::Continuous {
            finish(b, step, surfaces);
        }
    });
    external.end_substep(step, bodies);
    collide_seconds
}

/// The physical step of a body alone in the void: [`substep`] with an empty world.
pub(crate) fn step_alone<D: Dim>(body: &mut Body<D>, h: f32) {
    let step = Substep {
        h,
        index: 0,
        count: 1,
        time: 0.0,
        gravity: D::zero(),
        travel_limit: false,
        restitution: 0.0,
        friction: 0.0,
        particle_collisions: false,
        collision_iterations: 0,
    };
    let surfaces = Surfaces {
        bounds: None,
        obstacles: &[],
        frames: &[],
    };
    let mut contacts = ParticleContacts::default();
    substep(
        std::slice::from_mut(body),
        &step,
        &surfaces,
        &mut contacts,
        &mut NoExternal,
    );
}

/// Stages *forces* and *predict*: gravity and the body's acceleration, the travel limit, the
/// predicted positions.
fn forces_and_predict<D: Dim>(b: &mut Body<D>, step: &Substep<D>) {
    let mut timer = StageTimer::start();
    let h = step.h;
    b.fit.fused = None;
    let dv = (step.gravity + b.acceleration) * h;
    let travel = step.travel_limit.then(|| b.collision_radius());
    let cap2 = travel.map(|t| (t / h) * (t / h));
    let p = &mut b.particles;
    chunks_or(&mut p.velocities, |_, vs| {
        for v in vs {
            *v += dv;
            if let Some(c2) = cap2 {
                let l2 = D::length_squared(*v);
                if l2 > c2 {
                    *v = *v * (c2 / l2).sqrt();
                }
            }
        }
        0
    });
    timer.end(Stage::Forces);
    p.previous.clear();
    p.previous.extend_from_slice(&p.positions);
    zip2_or(&mut p.positions, &p.velocities, |_, xs, vs| {
        for (x, &v) in xs.iter_mut().zip(vs) {
            *x += v * h;
        }
        0
    });
    timer.end(Stage::Predict);
    timer.add_to(&mut b.scratch.stage_seconds);
}

/// Stage *collide*: every body's predicted particles out of the walls and obstacles, with
/// restitution and friction; then the particle contacts.
fn collide<D: Dim>(
    bodies: &mut [Body<D>],
    step: &Substep<D>,
    surfaces: &Surfaces<'_, D>,
    contacts: &mut ParticleContacts<D>,
    parallel: bool,
) {
    if !surfaces.is_empty() {
        let g = D::length_squared(step.gravity).sqrt();
        let h = step.h;
        for_bodies(bodies, parallel, |b| {
            if b.mode() != Mode::Continuous {
                return;
            }
            let r = b.collision_radius();
            let response = Response {
                h,
                restitution: step.restitution,
                friction: step.friction,
                bounce_threshold: 2.0 * g * h + 0.01 * r / h,
            };
            let p = &mut b.particles;
            zip2_or(&mut p.positions, &p.previous, |_, x, x0| {
                collide_surfaces(x, x0, r, surfaces, Some(&response));
                0
            });
        });
    }
    if step.particle_collisions {
        contacts.collide(bodies, step.collision_iterations, step.friction);
    }
}

/// Stages *fit*, *goals*, *plasticity*, and the first half of *integrate*: the predicted positions
/// are pulled towards the goals, `x ← x + α (g − x)`.
fn shape_match<D: Dim>(b: &mut Body<D>, h: f32) {
    let mut timer = StageTimer::start();
    b.fit.pose = b.fit_from(None);
    timer.end(Stage::Fit);
    let bias = match b.regions.as_mut() {
        Some(regions) => regions.write_goals(
            &b.particles.positions,
            &b.rest,
            b.material.plasticity.map(|_| b.fit.plastic),
            D::narrow(b.fit.pose.centre),
            &mut b.particles.goals,
        ),
        None => write_goals(
            &b.fit.pose,
            &b.rest,
            &mut b.particles.goals,
            &mut b.scratch.fit,
        ),
    };
    b.fit.goal_bias = bias;
    timer.end(Stage::Goals);
    if let (Some(p), Some(elastic)) = (b.material.plasticity, b.scratch.fit.elastic) {
        b.fit.plastic = p.update::<D>(
            b.fit.plastic,
            elastic,
            D::rotation_matrix(b.fit.pose.rotation),
            h,
        );
    }
    timer.end(Stage::Plasticity);
    // Stiffness acts on each substep (the documented rule, `docs/parameters.md`): n substeps close
    // 1 − (1 − α)^n of the way per step, so more substeps make a body stiffer. Damping, below, is
    // shared out over the substeps instead.
    let alpha = b.material.stiffness;
    let p = &mut b.particles;
    zip2_or(&mut p.positions, &p.goals, |_, xs, gs| {
        for (x, &g) in xs.iter_mut().zip(gs) {
            *x += (g + bias - *x) * alpha;
        }
        0
    });
    timer.end(Stage::Integrate);
    timer.add_to(&mut b.scratch.stage_seconds);
}

/// The second half of *integrate*: the positions are pushed out of walls and obstacles again,
/// then velocities follow from the positions, are damped, and (in the last substep) the rest test
/// runs and the step is counted.
fn finish<D: Dim>(b: &mut Body<D>, step: &Substep<D>, surfaces: &Surfaces<'_, D>) {
    let mut timer = StageTimer::start();
    let h = step.h;
    let r = b.collision_radius();
    let p = &mut b.particles;
    if !surfaces.is_empty() {
        zip2_or(&mut p.positions, &p.previous, |_, x, x0| {
            collide_surfaces(x, x0, r, surfaces, None);
            0
        });
    }
    // v ← v + (x − x̂)/h, x̂ = x₀ + h v the prediction: the same as (x − x₀)/h, but from the small
    // correction rather than the difference of two large coordinates, so a velocity far below an
    // f32 step of the positions still decays.
    let inv_h = 1.0 / h;
    let rest = &b.rest;
    zip3_map(
        &mut p.velocities,
        &mut p.positions,
        &p.previous,
        &mut b.scratch.chunk_momenta,
        |k, vs, xs, x0s| {
            let start = k * CHUNK;
            let mut momentum = D::DVector::default();
            for (i, ((v, &mut x), &x0)) in vs.iter_mut().zip(xs).zip(x0s).enumerate() {
                let predicted = x0 + *v * h;
                *v += (x - predicted) * inv_h;
                momentum += D::widen(*v) * f64::from(rest.mass(start + i));
            }
            momentum
        },
    );
    let momentum = b
        .scratch
        .chunk_momenta
        .iter()
        .copied()
        .reduce(|a, c| a + c)
        .unwrap_or_default();
    // Damping takes δ per step (shared out over the substeps) from each particle's velocity
    // relative to the body's mean velocity: it calms the wobble, not the flight, and leaves the
    // momentum alone.
    let mean = D::narrow(momentum * (1.0 / rest.total_mass()));
    let keep = libm::powf(1.0 - b.material.damping, 1.0 / step.count.max(1) as f32);
    let tol2 = b.activation.tolerance.velocity * b.activation.tolerance.velocity;
    let moving = chunks_or(&mut p.velocities, |_, vs| {
        let mut moving = false;
        for v in vs {
            *v = mean + (*v - mean) * keep;
            moving |= D::length_squared(*v) > tol2;
        }
        u64::from(moving)
    }) != 0;
    b.apply_pin();
    timer.end(Stage::Integrate);
    timer.add_to(&mut b.scratch.stage_seconds);
    if !step.is_last() {
        return;
    }
    b.activation.steps += 1;
    b.activation.physical(moving);
    let n = b.len();
    let seconds = std::mem::take(&mut b.scratch.stage_seconds);
    b.stats.record(seconds, n, 1);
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
