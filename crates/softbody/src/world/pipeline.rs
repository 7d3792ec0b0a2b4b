//! The physical step: its stages, in order, each a function over the world's bodies.
//!
//! # Design
//!
//! This file alone orders the physical step. A body in a [`World`](crate::World) with gravity,
//! walls, obstacles or particle collisions, or a body with plasticity or lattice regions, steps in
//! the continuous mode through the stages of [`Stage`], position-based, once per substep:
//!
//! ```text
//! forces      v ← v + h (g + a)                                        forces_and_predict
//! predict     x₀ ← x,  x ← x + h v
//! collide     x pushed out of walls and obstacles, then out of other    collide
//!             particles, every push recorded in a contact patch; then
//!             any external stage (ExternalStage::collide)
//! fit, goals  the pose (or the regions' fits) of the predicted x,       shape_match
//!             goals g
//! plasticity  the plastic state creeps (past the yield)
//! integrate   x ← x + α_h (g − x); contacts projected once more, and    shape_match, settle
//!             the external stage's (ExternalStage::settle);
//!             x pushed out of walls and obstacles again (recorded);
//!             v ← (x − x₀)/h (taken as v + (x − x̂)/h from the
//!             prediction x̂); the body's rigid motion (V, Ω)
//! respond     Coulomb friction and restitution on each body's rigid     ContactResponse
//!             motion, from its contact patches and the external stage's
//!             (ExternalStage::contacts, contact_response)
//! damp        the response given to the particles; then              finish
//!             v ← v_r + (1 − δ)^(1/n) (v − v_r), v_r = V + Ω (x − c),
//!             and v ← e^(−k h) v (air drag k); the rest test
//! ```
//!
//! There is no speed cap: the world takes enough substeps that no particle travels further than
//! its collision radius in one ([`World`](crate::World)), so nothing tunnels. Only past
//! [`MAX_AUTO_SUBSTEPS`](crate::world::MAX_AUTO_SUBSTEPS) substeps is a particle's velocity capped
//! at that travel limit, and then the particles capped and the momentum taken are counted
//! ([`World::clipped`](crate::World::clipped)) and reported by the CLI and the app.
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
use crate::dynamics::{Mode, MotionSums};
use crate::parallel::{
    CHUNK, PARALLEL_MIN, chunks_or, zip_chunks, zip2_mut_or, zip2_or, zip2_slots, zip3_map,
};
use crate::shape::{balance, write_goals};
use crate::stats::{Stage, StageTimer, now};

use super::contact::{Pass, Surfaces, collide_surfaces};
use super::contact_patch::{PatchSum, parts};
use super::contact_response::{BodyResponse, ContactResponse, ResponseLaw};
use super::external_contacts::ExternalContacts;
use super::particle_contacts::{PairPass, ParticleContacts};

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
    /// Whether particle speeds are capped at the travel limit (collision radius per substep): only
    /// when something collides and the world could not take enough substeps to stay below it.
    pub speed_cap: bool,
    /// Restitution of every contact.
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

    /// Runs after the shapes' pull, on the positions the substep ends with (before velocities are
    /// taken from them): a second projection of the stage's constraints, as the world's own
    /// walls and obstacles push particles out again there, so that the pull does not leave them
    /// inside, and so that what the stage gives to bodies of its own (impulses on rigid bodies)
    /// holds all the particles did in the substep. Bodies in the release mode are included and
    /// should be left alone.
    fn settle(&mut self, substep: &Substep<D>, bodies: &mut [Body<D>]) {
        let _ = (substep, bodies);
    }

    /// The contacts the stage recorded in this substep's `collide` and `settle`, for the world's
    /// contact response, which gives the bodies friction and restitution off the stage's
    /// surfaces as off its own walls and obstacles, and the stage's parties their share (see
    /// [`ExternalContacts`]). Asked once per substep, after `settle`. `None` (the default): the
    /// stage recorded none, and gives friction and restitution itself if it gives any.
    fn contacts(&mut self) -> Option<&mut ExternalContacts<D>> {
        None
    }

    /// Runs when the substep is over: positions and velocities are final for it.
    fn end_substep(&mut self, substep: &Substep<D>, bodies: &[Body<D>]) {
        let _ = (substep, bodies);
    }

    /// Whether this stage has surfaces that particles collide with and, if so, the farthest any
    /// point of them moves in a step of `h` seconds. The world then takes enough substeps that
    /// neither its particles nor these surfaces move further than a collision radius in one, as
    /// it does for its own obstacles. `None` (the default): the stage has no surfaces.
    fn sweep(&self, h: f32) -> Option<f32> {
        let _ = h;
        None
    }
}

/// No external stage.
pub(crate) struct NoExternal;

impl<D: Dim> ExternalStage<D> for NoExternal {}

/// The pipeline's working arrays that outlive a substep: the particle contacts and the contact
/// response.
#[derive(Clone, Debug, Default)]
pub(crate) struct PipelineScratch<D: Dim> {
    pub contacts: ParticleContacts<D>,
    pub response: ContactResponse<D>,
}

/// Runs every stage of one substep on `bodies`; returns the seconds spent colliding (the response
/// included).
pub(crate) fn substep<D: Dim>(
    bodies: &mut [Body<D>],
    step: &Substep<D>,
    surfaces: &Surfaces<'_, D>,
    scratch: &mut PipelineScratch<D>,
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
    collide(bodies, step, surfaces, &mut scratch.contacts, parallel);
    external.collide(step, bodies);
    let mut collide_seconds = (now() - start).max(0.0);
    for_bodies(bodies, parallel, |b| {
        if b.mode() == Mode::Continuous {
            shape_match(b, step.h);
        }
    });
    let contacts = &mut scratch.contacts;
    if step.particle_collisions && contacts.pair_count() > 0 {
        // The goals' pull may push contacts back together: one more projection pass on the same
        // pairs, so that bodies pressed together do not end a step overlapping.
        let start = now();
        contacts.reproject(bodies, pair_pass(step, None));
        collide_seconds += (now() - start).max(0.0);
    }
    let start = now();
    external.settle(step, bodies);
    collide_seconds += (now() - start).max(0.0);
    for_bodies(bodies, parallel, |b| {
        if b.mode() == Mode::Continuous {
            settle(b, step, surfaces);
        }
    });
    let start = now();
    let pairs: &[_] = if step.particle_collisions {
        contacts.patches()
    } else {
        &[]
    };
    scratch.response.respond(
        bodies,
        pairs,
        external.contacts(),
        ResponseLaw {
            h: step.h,
            restitution: step.restitution,
            friction: step.friction,
        },
    );
    collide_seconds += (now() - start).max(0.0);
    for_bodies(bodies, parallel, |b| {
        if b.mode() == Mode::Continuous {
            finish(b, step);
        }
    });
    external.end_substep(step, bodies);
    collide_seconds
}

/// The particle contacts' pass constants; `approach` the resting threshold of the first pass.
fn pair_pass<D: Dim>(step: &Substep<D>, approach: Option<f32>) -> PairPass {
    let g = D::length_squared(step.gravity).sqrt();
    let mut up = [0.0f32; 3];
    if g > 0.0 && g.is_finite() {
        for (k, u) in up.iter_mut().enumerate().take(D::N) {
            *u = -D::component(step.gravity, k) / g;
        }
    }
    PairPass {
        h: step.h,
        friction: step.friction,
        approach,
        up,
    }
}

/// Incoming normal speeds up to this are resting contact, not a bounce: what gravity adds in two
/// substeps, plus a hundredth of the radius per substep.
fn resting_speed<D: Dim>(step: &Substep<D>, radius: f32) -> f32 {
    let g = D::length_squared(step.gravity).sqrt();
    2.0 * g * step.h + 0.01 * radius / step.h
}

/// The physical step of a body alone in the void: [`substep`] with an empty world.
pub(crate) fn step_alone<D: Dim>(body: &mut Body<D>, h: f32) {
    let step = Substep {
        h,
        index: 0,
        count: 1,
        time: 0.0,
        gravity: D::zero(),
        speed_cap: false,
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
    substep(
        std::slice::from_mut(body),
        &step,
        &surfaces,
        &mut PipelineScratch::default(),
        &mut NoExternal,
    );
}

/// Stages *forces* and *predict*: gravity and the body's acceleration, the predicted positions.
/// Speeds are capped at the travel limit only with [`Substep::speed_cap`], and what the cap takes
/// is counted.
fn forces_and_predict<D: Dim>(b: &mut Body<D>, step: &Substep<D>) {
    let mut timer = StageTimer::start();
    let h = step.h;
    b.fit.forget();
    if step.index == 0 {
        b.scratch.clipped = (0, 0.0);
    }
    let dv = (step.gravity + b.acceleration) * h;
    let limit = b.collision_radius() / h;
    let p = &mut b.particles;
    chunks_or(&mut p.velocities, |_, vs| {
        for v in vs {
            *v += dv;
        }
        0
    });
    if step.speed_cap {
        let t = limit;
        let c2 = t * t;
        let (mut count, mut lost) = (0u64, 0.0f64);
        for (i, v) in p.velocities.iter_mut().enumerate() {
            let l2 = D::length_squared(*v);
            if l2 > c2 {
                let l = l2.sqrt();
                *v = *v * (t / l);
                count += 1;
                lost += f64::from(b.rest.mass(i)) * f64::from(l - t);
            }
        }
        b.scratch.clipped.0 += count;
        b.scratch.clipped.1 += lost;
    }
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

/// Stage *collide*: every body's predicted particles out of the walls and obstacles, then the
/// particle contacts; every push recorded in its contact patch.
fn collide<D: Dim>(
    bodies: &mut [Body<D>],
    step: &Substep<D>,
    surfaces: &Surfaces<'_, D>,
    contacts: &mut ParticleContacts<D>,
    parallel: bool,
) {
    let count = surfaces.count();
    for_bodies(bodies, parallel, |b| {
        if b.mode() != Mode::Continuous {
            return;
        }
        let chunks = b.len().div_ceil(CHUNK);
        let slots = &mut b.scratch.surface_slots;
        slots.clear();
        if surfaces.is_empty() || chunks == 0 {
            return;
        }
        slots.resize(chunks * count * parts::<D>(), PatchSum::default());
        let pass = Pass::Predicted {
            h: step.h,
            threshold: resting_speed(step, b.collision_radius()),
        };
        surface_pass(b, surfaces, pass);
    });
    if step.particle_collisions {
        let r = bodies
            .iter()
            .filter(|b| b.mode() == Mode::Continuous)
            .map(Body::collision_radius)
            .fold(0.0f32, f32::max);
        let pass = pair_pass(step, Some(resting_speed(step, r)));
        contacts.collide(bodies, step.collision_iterations, pass);
    }
}

/// One pass of a body's particles over the surfaces, its pushes added to its per-chunk slots.
fn surface_pass<D: Dim>(b: &mut Body<D>, surfaces: &Surfaces<'_, D>, pass: Pass) {
    let count = surfaces.count() * parts::<D>();
    let r = b.collision_radius();
    let centre = D::narrow(b.fit.pose.centre);
    let masses = b.rest.masses();
    let p = &mut b.particles;
    zip2_slots(
        &mut p.positions,
        &p.previous,
        &mut b.scratch.surface_slots,
        count,
        |start, x, x0, slots| {
            let m = masses.map(|m| &m[start..start + x.len()]);
            collide_surfaces(x, x0, m, r, centre, surfaces, pass, slots);
        },
    );
}

/// Stages *fit*, *goals*, *plasticity*, and the first half of *integrate*: the predicted positions
/// are pulled towards the goals, `x ← x + α (g − x)`.
fn shape_match<D: Dim>(b: &mut Body<D>, h: f32) {
    let mut timer = StageTimer::start();
    b.fit.pose = b.fit_from(None);
    timer.end(Stage::Fit);
    match b.regions.as_mut() {
        Some(regions) => regions.write_goals(
            &b.particles.positions,
            &b.rest,
            b.material.plasticity.map(|_| b.fit.plastic),
            D::narrow(b.fit.pose.centre),
            &mut b.particles.goals,
        ),
        None => {
            write_goals(
                &b.fit.pose,
                &b.rest,
                &mut b.particles.goals,
                &mut b.scratch.fit,
            );
        }
    }
    let p = &mut b.particles;
    let bias = balance(
        &p.previous,
        &p.positions,
        &b.rest,
        D::narrow(b.fit.pose.centre),
        &mut p.goals,
        &mut b.scratch.balance,
    );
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
    // Stiffness is given per reference step and taken over the substep's h (`stiffness_over`, an
    // implicit spring of the same k at any h), so that neither dt nor the substep count, automatic
    // ones included, changes how stiff a body is. Damping, below, likewise.
    // The pull has no net push in exact arithmetic; what rounding the positions to f32 gives it
    // is summed here and taken back out of the velocities (`settle`), so that momentum is kept to
    // the rounding of the velocities, not of the positions.
    let alpha = b.material.stiffness_over(h);
    let rest = &b.rest;
    let p = &mut b.particles;
    zip_chunks(
        &mut p.positions,
        &p.goals,
        &mut b.scratch.chunk_pull,
        |s, xs, gs| {
            let mut pushed = D::DVector::default();
            for (i, (x, &g)) in xs.iter_mut().zip(gs).enumerate() {
                let before = *x;
                *x += (g + bias - *x) * alpha;
                pushed += D::widen(*x - before) * f64::from(rest.mass(s + i));
            }
            pushed
        },
    );
    let mut pushed = D::DVector::default();
    for &c in &b.scratch.chunk_pull {
        pushed += c;
    }
    b.scratch.pull_rounding = pushed;
    timer.end(Stage::Integrate);
    timer.add_to(&mut b.scratch.stage_seconds);
}

/// The second half of *integrate*: the positions are pushed out of walls and obstacles again,
/// velocities follow from the positions, and the body's contact patches and rigid motion are added
/// up for the response.
fn settle<D: Dim>(b: &mut Body<D>, step: &Substep<D>, surfaces: &Surfaces<'_, D>) {
    let mut timer = StageTimer::start();
    let h = step.h;
    let count = surfaces.count() * parts::<D>();
    if !b.scratch.surface_slots.is_empty() {
        surface_pass(b, surfaces, Pass::Settled);
        let s = &mut b.scratch;
        s.surface_patches.clear();
        s.surface_patches.resize(count, PatchSum::default());
        for chunk in s.surface_slots.chunks(count) {
            for (total, part) in s.surface_patches.iter_mut().zip(chunk) {
                total.merge(part);
            }
        }
    } else {
        b.scratch.surface_patches.clear();
    }
    // v ← v + (x − x̂)/h, x̂ = x₀ + h v the prediction: the same as (x − x₀)/h, but from the small
    // correction rather than the difference of two large coordinates, so a velocity far below an
    // f32 step of the positions still decays.
    let inv_h = 1.0 / h;
    let rest = &b.rest;
    let origin = D::narrow(b.fit.pose.centre);
    let rounding = D::narrow(b.scratch.pull_rounding * (1.0 / (rest.total_mass() * f64::from(h))));
    let p = &mut b.particles;
    zip3_map(
        &mut p.velocities,
        &mut p.positions,
        &p.previous,
        &mut b.scratch.chunk_motion,
        |k, vs, xs, x0s| {
            let start = k * CHUNK;
            let mut sums = MotionSums::<D>::default();
            for (i, ((v, &mut x), &x0)) in vs.iter_mut().zip(xs).zip(x0s).enumerate() {
                let predicted = x0 + *v * h;
                *v += (x - predicted) * inv_h - rounding;
                sums.add(f64::from(rest.mass(start + i)), x - origin, *v);
            }
            sums
        },
    );
    let mut sums = MotionSums::<D>::default();
    for chunk in &b.scratch.chunk_motion {
        sums.merge(chunk);
    }
    b.scratch.response = BodyResponse::from(sums.motion(D::widen(origin)));
    timer.end(Stage::Integrate);
    timer.add_to(&mut b.scratch.stage_seconds);
}

/// The end of the substep: the contact response given to the particles, damping relative to the
/// rigid motion, air drag, and (in the last substep) the rest test and the step count.
fn finish<D: Dim>(b: &mut Body<D>, step: &Substep<D>) {
    let mut timer = StageTimer::start();
    let h = step.h;
    let response = b.scratch.response;
    let before = response.before;
    let after = response.after;
    // Per particle at r = x − c: v += ΔV + ΔΩ r (the response), x += h (ΔV_f + ΔΩ_f r) (its
    // friction part), then v ← v_r + keep (v − v_r), v_r = V + Ω r after the response, then the
    // air drag.
    let centre = D::narrow(before.centre);
    let changed = response.changed();
    let dv = D::narrow(after.velocity - before.velocity);
    let dw = D::narrow_matrix(after.spin - before.spin);
    let sv = D::narrow(response.slid.0) * h;
    let sw = D::narrow_matrix(response.slid.1 * f64::from(h));
    let vr = D::narrow(after.velocity);
    let wr = D::narrow_matrix(after.spin);
    // Damping takes δ per reference step, (1 − δ)^(h / h_ref) kept per substep; air drag k per
    // second.
    let keep = b.material.keep_over(h);
    let drag = libm::expf(-b.material.air_drag * h);
    let tol = b.tested_tolerance(h).velocity;
    let tol2 = tol * tol;
    let p = &mut b.particles;
    let moving = zip2_mut_or(&mut p.velocities, &mut p.positions, |vs, xs| {
        let mut moving = false;
        for (v, x) in vs.iter_mut().zip(xs) {
            let r = *x - centre;
            if changed {
                *v += dv + dw * r;
                *x += sv + sw * r;
            }
            let rigid = vr + wr * r;
            *v = (rigid + (*v - rigid) * keep) * drag;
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
