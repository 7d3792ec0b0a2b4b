//! The coupling stage, run by the soft world in every substep: particles against Rapier's
//! colliders, attachments, the impulses on rigid bodies, and Rapier's own step.
//!
//! # Design
//!
//! *Finding* is per soft body and reads only: the body's box of predicted positions, widened by
//! its collision radius and by how far a rigid body may have moved since Rapier's broad phase was
//! last built, is looked up in that broad phase; each collider found (less sensors and the
//! mirrors of the soft world's own surfaces) becomes a [`Target`] at its predicted pose at the end
//! of the substep; each particle inside a target's box is tested as a ball against its shape.
//! Bodies are searched on the thread pool when the world is large; each writes its own list.
//!
//! *Applying* runs in one thread, in the order of bodies, their contacts (particle order, then
//! collider order), then attachments, in [`PASSES`] passes: a constraint's push is shared between
//! the particle and a dynamic rigid body by their inverse masses at the contact, the rigid body's
//! multiplied by its number of constraints in the substep (mass splitting: each pass moves it by
//! all of them at once, so no order of the constraints is favoured and none is given the whole
//! body). At the end of each pass the rigid body's share moves it in the passes' reckoning (its
//! centre by `P/m`, its turn by `I⁻¹ (r × P)`, scaled by how much of that Rapier's own substeps
//! will move it), so that the next pass sees it there: a box pressed between two soft bodies is
//! pushed by both consistently. The impulses on each rigid body are added up and given to it once,
//! as a force over Rapier's step (beside the user's own forces, which are put back after it).
//!
//! There are two projections a substep, as the soft world has for its own walls and obstacles:
//! `collide`, on the predicted positions, so that the shapes' goals see the contacts, and `settle`,
//! after the shapes' pull, so that no particle ends the substep inside a fixed or moving collider.
//! Contacts with those colliders take no friction or restitution here: their pushes are recorded
//! in the soft world's [`ExternalContacts`] and its contact response gives both to each soft body as
//! a whole, exactly as off a static obstacle. Contacts with dynamic rigid bodies are projected in
//! `collide` alone (pushed again after the pull, a box resting on particles rocks), with their
//! bounce in the push and Coulomb friction per particle, up to μ times each contact's push.
//! Attachments pull in `settle`, after the shapes' pull, so that a rigid body feels a soft body's
//! elasticity in the substep it acts, and their impulses change the rigid body's velocity before
//! Rapier's step rather than acting as a force over it: the held point's velocity is then its
//! change of position over the substep, as the particle's is, and a bar on a hinge gains no energy
//! from the coupling.

use super::rapier::math::{AngVector, Pose, Vector};
use super::rapier::parry::bounding_volume::{Aabb, BoundingVolume};
use super::rapier::parry::query;
use super::rapier::parry::shape::Ball;
use super::rapier::prelude::{
    Collider, ColliderHandle, PhysicsWorld, QueryFilter, RigidBody, RigidBodyHandle,
    RigidBodyVelocity,
};
use super::{
    Anchor, Attachment, D, displacement, inv_mass_along, spin_at, spin_speed, to_rapier, torque,
};
use softbody::world::{ExternalContacts, ExternalStage, Substep, Surface};
use softbody::{Body, Dim, Mode};

/// The user data of a collider that mirrors one of the soft world's own surfaces (a wall, an
/// obstacle) for the rigid bodies: particles skip it, as they meet the surface itself.
pub const MIRROR: u128 = 0x736f_6674_626f_6479_5f6d_6972_726f_7221;

/// Past this many particles in the world, bodies are searched for contacts on the thread pool.
const PARALLEL_MIN: usize = softbody::parallel::PARALLEL_MIN;

/// A collider near a soft body, where it will be at the end of the substep.
#[derive(Copy, Clone, Debug)]
struct Target {
    collider: ColliderHandle,
    pose: Pose,
    /// The collider's box at `pose`, widened by the soft body's collision radius.
    aabb: Aabb,
    /// The rigid body that takes impulses: a dynamic one.
    dynamic: Option<RigidBodyHandle>,
    /// The centre of mass at the end of the substep, the linear and angular velocity (zero for a
    /// collider without a moving body).
    com: Vector,
    linvel: Vector,
    angvel: AngVector,
    /// The velocity now, before the substep's gravity (the same as `linvel` but for a dynamic
    /// body): what restitution measures approach against, since a body held up by others (a box
    /// on the ground) will not fall by gravity's `h` in the substep, as its predicted pose does.
    linvel_now: Vector,
    friction: f32,
    restitution: f32,
}

impl Target {
    /// The target's velocity at the point `p`.
    fn velocity_at(&self, p: Vector) -> Vector {
        self.linvel + spin_at(self.angvel, p - self.com)
    }

    /// The target's velocity at the point `p` without the substep's gravity.
    fn velocity_now_at(&self, p: Vector) -> Vector {
        self.linvel_now + spin_at(self.angvel, p - self.com)
    }
}

/// A particle in a collider: the contact normal (out of the collider), the depth, the point on
/// the collider's surface.
#[derive(Copy, Clone, Debug)]
struct Found {
    particle: u32,
    target: u32,
    mass: f32,
    normal: Vector,
    depth: f32,
    point: Vector,
    /// The particle's position when found.
    at: Vector,
    /// A dynamic target's: the extra push of a bounce (restitution), world units.
    bounce: f32,
    /// A dynamic target's: the projections' total push along the normal (mass × length).
    pushed: f32,
    /// A dynamic target's: the friction taken so far in the substep (mass × length), at most
    /// μ × `pushed`.
    rubbed: f32,
}

/// One soft body's targets and contacts in the current substep.
#[derive(Clone, Debug, Default)]
pub(crate) struct BodyContacts {
    targets: Vec<Target>,
    found: Vec<Found>,
}

/// The stage's working arrays, kept between substeps and steps.
#[derive(Clone, Debug, Default)]
pub(crate) struct Scratch {
    per_body: Vec<BodyContacts>,
    impulses: Impulses,
    /// The substep's pushes and incoming speeds, for the soft world's contact response.
    external: ExternalContacts<D>,
}

/// What one rigid body received in the substep.
#[derive(Copy, Clone, Debug, Default)]
struct Slot {
    /// The velocity impulse and torque impulse, for Rapier's step.
    impulse: Vector,
    torque: AngVector,
    /// The impulse and torque impulse of joints (attachments), given to the velocity before
    /// Rapier's step.
    held: Vector,
    held_torque: AngVector,
    /// How far the passes before this one have moved and turned it.
    moved: Vector,
    turned: AngVector,
    /// What this pass adds to that, when it ends.
    moving: Vector,
    turning: AngVector,
    /// The constraints on it in this substep (contacts and held particles).
    count: u32,
    /// Whether it is in `touched`.
    touched: bool,
}

/// What the rigid bodies receive at the end of the stage.
#[derive(Clone, Debug, Default)]
struct Impulses {
    /// Each rigid body's, by arena index.
    sums: Vec<Slot>,
    /// The rigid bodies given impulses, in the order first given.
    touched: Vec<RigidBodyHandle>,
    /// The share of `p/m · h` that a force of `p/h` over Rapier's step moves a body: Rapier
    /// takes `k` substeps of its own (`num_solver_iterations`), adding the force's velocity in each
    /// before it moves, which comes to `(k + 1) / 2k` of it.
    reach: f32,
    /// Their own forces and torques, kept while the impulses act.
    user: Vec<(Vector, AngVector)>,
}

/// The coupling stage of one step.
pub(crate) struct Stage<'a> {
    pub rapier: &'a mut PhysicsWorld,
    pub attachments: &'a mut [Attachment],
    pub scratch: &'a mut Scratch,
    /// Coulomb friction and restitution of the soft world, combined with each collider's by the
    /// mean (Rapier's default rule).
    pub friction: f32,
    pub restitution: f32,
    /// The soft world's gravity, for the rigid bodies' sweep.
    pub gravity: f32,
    /// Whether Rapier's broad phase may lack colliders (added since its last step, or moved by
    /// hand): the colliders are then searched one by one until Rapier has stepped.
    pub stale: bool,
    /// The rigid body a pointer holds, driven before Rapier steps.
    pub hold: Option<super::Hold>,
    pub rapier_seconds: f64,
    pub coupling_seconds: f64,
    /// The search of the substep's first projection, for its second (`settle`); `None` before.
    pub search: Option<Search>,
    pub contacts: u64,
}

impl ExternalStage<D> for Stage<'_> {
    fn collide(&mut self, step: &Substep<D>, bodies: &mut [Body<D>]) {
        let start = softbody::stats::now();
        let margin = self.margin(step.h);
        let search = Search {
            h: step.h,
            gravity: to_rapier(step.gravity),
            margin,
            stale: self.stale,
        };
        find(self.rapier, bodies, &mut self.scratch.per_body, search);
        self.prepare(step, bodies);
        self.project(step, bodies, search, false);
        self.search = Some(search);
        self.coupling_seconds += (softbody::stats::now() - start).max(0.0);
    }

    fn settle(&mut self, step: &Substep<D>, bodies: &mut [Body<D>]) {
        let Some(search) = self.search.take() else {
            return;
        };
        let start = softbody::stats::now();
        self.project(step, bodies, search, true);
        self.coupling_seconds += (softbody::stats::now() - start).max(0.0);
    }

    fn contacts(&mut self) -> Option<&mut ExternalContacts<D>> {
        let external = &mut self.scratch.external;
        (!external.is_empty()).then_some(external)
    }

    fn end_substep(&mut self, step: &Substep<D>, _: &[Body<D>]) {
        let start = softbody::stats::now();
        let rapier = &mut *self.rapier;
        rapier.gravity = to_rapier(step.gravity);
        rapier.integration_parameters.dt = step.h;
        // Each rigid body's impulses from the particles act as a force over the step, beside
        // gravity and the user's own forces, so that Rapier's inner substeps see them as they see
        // gravity (a box resting on particles then reads at rest); the user's forces are put back
        // as they were afterwards. Rapier's `k` inner substeps move a body by `(k + 1) / 2k` of
        // what such a force's velocity would over the whole step, as they do under gravity: the
        // passes reckon with that share (`Impulses::reach`). Joints' impulses change the velocity
        // before the step instead (`Impulses::hold`).
        let impulses = &mut self.scratch.impulses;
        let inv_h = 1.0 / step.h;
        impulses.user.clear();
        for &handle in &impulses.touched {
            let k = handle.into_raw_parts().0 as usize;
            let Slot {
                impulse: j,
                torque: t,
                held,
                held_torque,
                ..
            } = impulses.sums[k];
            if let Some(rb) = rapier.bodies.get_mut(handle) {
                impulses.user.push((rb.user_force(), rb.user_torque()));
                rb.add_force(j * inv_h, true);
                rb.add_torque(t * inv_h, true);
                rb.apply_impulse(held, true);
                rb.apply_torque_impulse(held_torque, true);
            }
        }
        if let Some(hold) = &self.hold {
            hold.drive(rapier, step.h);
        }
        rapier.step();
        let mut user = impulses.user.iter();
        for &handle in &impulses.touched {
            let k = handle.into_raw_parts().0 as usize;
            impulses.sums[k] = Slot::default();
            if let Some(rb) = rapier.bodies.get_mut(handle)
                && let Some(&(f, t)) = user.next()
            {
                rb.reset_forces(false);
                rb.reset_torques(false);
                rb.add_force(f, false);
                rb.add_torque(t, false);
            }
        }
        impulses.touched.clear();
        self.stale = false;
        self.rapier_seconds += (softbody::stats::now() - start).max(0.0);
    }

    fn sweep(&self, h: f32) -> Option<f32> {
        let rapier = &*self.rapier;
        let mut any = false;
        let mut travel = 0.0f32;
        for (_, co) in rapier.colliders.iter() {
            if co.user_data == MIRROR || co.is_sensor() || !co.is_enabled() {
                continue;
            }
            any = true;
            let Some(rb) = co.parent().and_then(|p| rapier.bodies.get(p)) else {
                continue;
            };
            if rb.is_fixed() {
                continue;
            }
            let radius = reach(rb, co);
            let mut speed = rb.linvel().length() + spin_speed(rb.angvel(), radius);
            if let Some(hold) = self.hold.filter(|h| Some(h.body) == co.parent()) {
                speed += hold.speed(rapier);
            }
            travel = travel.max((speed + self.gravity * h) * h);
        }
        any.then_some(travel)
    }
}

impl Stage<'_> {
    /// How far a rigid body's collider may be from its place in the broad phase at the end of a
    /// substep of `h`: Rapier's broad phase is built at the start of its step, so two substeps of
    /// motion, plus Rapier's prediction distance.
    fn margin(&self, h: f32) -> f32 {
        let rapier = &*self.rapier;
        let mut fastest = 0.0f32;
        for (_, rb) in rapier.bodies.iter() {
            if rb.is_fixed() {
                continue;
            }
            let radius = rb
                .colliders()
                .iter()
                .filter_map(|&c| rapier.colliders.get(c))
                .map(|co| reach(rb, co))
                .fold(0.0f32, f32::max);
            fastest = fastest.max(rb.linvel().length() + spin_speed(rb.angvel(), radius));
        }
        2.0 * (fastest + self.gravity * h) * h + rapier.integration_parameters.prediction_distance()
    }

    /// Counts the constraints on each rigid body, and records the contacts that came in fast
    /// (restitution) for the response, with each collider's friction and restitution.
    fn prepare(&mut self, step: &Substep<D>, bodies: &mut [Body<D>]) {
        let h = step.h;
        let Scratch {
            per_body,
            impulses,
            external,
        } = &mut *self.scratch;
        external.clear();
        let k = self
            .rapier
            .integration_parameters
            .num_solver_iterations
            .max(1) as f32;
        impulses.reach = (k + 1.0) / (2.0 * k);
        let rigid = &self.rapier.bodies;
        let g = step.gravity.length();
        for contacts in per_body.iter().take(bodies.len()) {
            for f in &contacts.found {
                if let Some(handle) = contacts.targets[f.target as usize].dynamic {
                    impulses.count(handle, 1);
                }
            }
        }
        for a in self.attachments.iter() {
            if let Anchor::Rigid(handle) = a.anchor
                && rigid.get(handle).is_some_and(RigidBody::is_dynamic)
            {
                let held = a.resolved.iter().filter(|r| r.0 != u32::MAX).count();
                impulses.count(handle, held as u32);
            }
        }
        for (bi, (body, contacts)) in bodies.iter_mut().zip(per_body.iter_mut()).enumerate() {
            self.contacts += contacts.found.len() as u64;
            if contacts.found.is_empty() {
                continue;
            }
            let r = body.collision_radius();
            let centre = <D as Dim>::narrow(body.pose().centre);
            // Incoming normal speeds up to this are resting contact, not a bounce (as the soft
            // world's own contacts).
            let resting = 2.0 * g * h + 0.01 * r / h;
            for t in contacts.targets.iter().filter(|t| t.dynamic.is_none()) {
                external.set_material(
                    surface_of(t),
                    0.5 * (self.friction + t.friction),
                    0.5 * (self.restitution + t.restitution),
                );
            }
            let (_, x0) = body.predicted_mut();
            for f in &mut contacts.found {
                let t = &contacts.targets[f.target as usize];
                let u = t.velocity_now_at(f.point);
                let approach =
                    ((f.at - to_rapier(x0[f.particle as usize])) * (1.0 / h) - u).dot(f.normal);
                let e = 0.5 * (self.restitution + t.restitution);
                (f.bounce, f.pushed, f.rubbed) = (0.0, 0.0, 0.0);
                if approach >= -resting {
                    continue;
                }
                if t.dynamic.is_some() {
                    f.bounce = e * -approach * h;
                } else {
                    external.fast(
                        bi,
                        surface_of(t),
                        centre,
                        f64::from(f.mass),
                        super::from_rapier(f.at),
                        super::from_rapier(f.normal),
                        f64::from(-approach),
                    );
                }
            }
        }
    }

    /// Pushes the particles out of the colliders in [`PASSES`] passes (see the file's design
    /// notes), and with `settled` pulls the attached ones too; every push is recorded for the
    /// response, which gives friction and restitution. The first projection (`settled` false)
    /// runs on the predicted positions, before the shape's pull, so the goals see the contacts;
    /// the second after the pull, on the positions the substep ends with, so that no particle
    /// ends it inside a collider and the rigid bodies' impulses hold all that the particles did
    /// in it (the pull included: otherwise a rigid body would feel a soft body's elasticity a
    /// substep late, and a heavy body on a stiff hinge would gain energy). What the rigid bodies
    /// received is given to them in `end_substep`.
    fn project(
        &mut self,
        step: &Substep<D>,
        bodies: &mut [Body<D>],
        search: Search,
        settled: bool,
    ) {
        let h = step.h;
        let Scratch {
            per_body,
            impulses,
            external,
        } = &mut *self.scratch;
        let rigid = &self.rapier.bodies;
        for _ in 0..PASSES {
            for (bi, (body, contacts)) in bodies.iter_mut().zip(per_body.iter_mut()).enumerate() {
                if contacts.found.is_empty() {
                    continue;
                }
                let centre = <D as Dim>::narrow(body.pose().centre);
                let (x, _) = body.predicted_mut();
                for f in &mut contacts.found {
                    let t = &contacts.targets[f.target as usize];
                    if settled && t.dynamic.is_some() {
                        // Dynamic rigid bodies take their contacts' pushes once, on the predicted
                        // positions: pushed again after the pull, a body resting on particles
                        // would be pushed up twice by what holds it up, and rock.
                        continue;
                    }
                    let i = f.particle as usize;
                    let n = f.normal;
                    let arm = f.point - t.com;
                    let (moved, w_r) = match t.dynamic {
                        Some(handle) => (
                            impulses.moved(handle, arm),
                            impulses.inv_mass(&rigid[handle], handle, arm, n),
                        ),
                        None => (Vector::ZERO, 0.0),
                    };
                    let xi = to_rapier(x[i]);
                    // A dynamic target's bounce is given once, by the first projection; the
                    // second only keeps the particle out.
                    let bounce = if settled { 0.0 } else { f.bounce };
                    let c = f.depth + bounce - ((xi - f.at) - moved).dot(n);
                    if c <= 0.0 {
                        continue;
                    }
                    let w_p = 1.0 / f.mass;
                    let lambda = c / (w_p + w_r);
                    x[i] = super::from_rapier(xi + n * (lambda * w_p));
                    match t.dynamic {
                        Some(handle) => {
                            f.pushed += lambda;
                            impulses.push(&rigid[handle], handle, arm, n * -lambda, h);
                        }
                        None => external.push(
                            bi,
                            surface_of(t),
                            centre,
                            f64::from(lambda),
                            x[i],
                            super::from_rapier(n),
                            super::from_rapier(t.velocity_at(f.point) * h),
                        ),
                    }
                }
            }
            if settled {
                for a in self.attachments.iter() {
                    pull(a, bodies, rigid, impulses, search);
                }
            }
            impulses.commit();
        }
        // Coulomb friction against dynamic targets, particle by particle, in the first
        // projection: the slide relative to the collider over the substep, taken out up to μ
        // times the contact's push. Fixed and moving colliders get theirs from the response, as
        // the world's own obstacles do.
        for (body, contacts) in bodies.iter_mut().zip(per_body.iter_mut()) {
            if contacts.found.is_empty() || settled {
                continue;
            }
            let (x, x0) = body.predicted_mut();
            for f in &mut contacts.found {
                let t = &contacts.targets[f.target as usize];
                let Some(handle) = t.dynamic else { continue };
                if f.pushed <= 0.0 {
                    continue;
                }
                let i = f.particle as usize;
                let n = f.normal;
                let arm = f.point - t.com;
                let moved = impulses.moved(handle, arm);
                let xi = to_rapier(x[i]);
                let slide = (xi - to_rapier(x0[i])) - (t.velocity_at(f.point) * h + moved);
                let tangent = slide - n * slide.dot(n);
                let length = tangent.length();
                if length <= 0.0 {
                    continue;
                }
                let dir = tangent * (1.0 / length);
                let w_p = 1.0 / f.mass;
                let w_r = impulses.inv_mass(&rigid[handle], handle, arm, dir);
                let mu = 0.5 * (self.friction + t.friction);
                let lambda = (length / (w_p + w_r)).min(mu * f.pushed - f.rubbed);
                if lambda <= 0.0 {
                    continue;
                }
                f.rubbed += lambda;
                x[i] = super::from_rapier(xi - dir * (lambda * w_p));
                impulses.push(&rigid[handle], handle, arm, dir * lambda, h);
            }
        }
        impulses.commit();
    }
}

/// A fixed or moving collider as a surface of the soft world's response (one patch per body,
/// collider and part).
fn surface_of(t: &Target) -> Surface {
    let (index, generation) = t.collider.into_raw_parts();
    Surface::Fixed((u64::from(index) << 32) | u64::from(generation))
}

/// How far the farthest point of collider `co` is from the centre of mass of its body `rb` (at
/// most): what its turn sweeps.
fn reach(rb: &RigidBody, co: &Collider) -> f32 {
    let aabb = co.compute_aabb();
    (aabb.center() - rb.mass_properties().world_com).length() + aabb.half_extents().length()
}

/// Projection passes over the contacts and attachments of a substep.
pub(crate) const PASSES: usize = 4;

impl Impulses {
    /// The slot of `handle`, made if need be.
    fn slot(&mut self, handle: RigidBodyHandle) -> &mut Slot {
        let k = handle.into_raw_parts().0 as usize;
        if self.sums.len() <= k {
            self.sums.resize(k + 1, Slot::default());
        }
        let slot = &mut self.sums[k];
        if !slot.touched {
            slot.touched = true;
            self.touched.push(handle);
        }
        slot
    }

    /// Adds `n` constraints on `handle` in this substep.
    fn count(&mut self, handle: RigidBodyHandle, n: u32) {
        self.slot(handle).count += n;
    }

    /// The inverse mass rigid body `handle` puts up against a push along `n` at offset `arm`,
    /// times its constraints in the substep: each pass pushes it by all of them at once (mass
    /// splitting), so that none is given the whole body, and no order of the constraints is
    /// favoured.
    fn inv_mass(&self, rb: &RigidBody, handle: RigidBodyHandle, arm: Vector, n: Vector) -> f32 {
        let count = self
            .sums
            .get(handle.into_raw_parts().0 as usize)
            .map_or(1, |s| s.count.max(1));
        inv_mass_along(rb, arm, n) * count as f32
    }

    /// Ends a pass: what it moved the rigid bodies by is counted for the next.
    fn commit(&mut self) {
        for &handle in &self.touched {
            let s = &mut self.sums[handle.into_raw_parts().0 as usize];
            s.moved += std::mem::take(&mut s.moving);
            s.turned += std::mem::take(&mut s.turning);
        }
    }

    /// How far the passes have moved rigid body `handle`'s point at offset `arm` from its centre.
    fn moved(&self, handle: RigidBodyHandle, arm: Vector) -> Vector {
        self.sums
            .get(handle.into_raw_parts().0 as usize)
            .map_or(Vector::ZERO, |s| s.moved + spin_at(s.turned, arm))
    }

    /// Gives rigid body `handle` the positional impulse `p` (mass × length) at offset `arm`: it
    /// moves by its inverse mass when the pass ends (in the passes' reckoning), and the velocity
    /// impulse `p / h` is kept for Rapier's step.
    fn push(&mut self, rb: &RigidBody, handle: RigidBodyHandle, arm: Vector, p: Vector, h: f32) {
        let (moved, turned) = displacement(rb, arm, p * self.reach);
        let slot = self.slot(handle);
        slot.moving += moved;
        slot.turning += turned;
        let j = p * (1.0 / h);
        slot.impulse += j;
        slot.torque += torque(arm, j);
    }

    /// As [`Impulses::push`], for a joint (an attachment): the impulse changes the rigid body's
    /// velocity before Rapier's step, which moves it by all of `p/m`, so that the held point's
    /// velocity is its change of position over the substep, as the particle's is. (As a force
    /// over the step, it would move the body by only `reach` of that while its velocity took all
    /// of it, and a body swinging on a hinge would gain energy.)
    fn hold(&mut self, rb: &RigidBody, handle: RigidBodyHandle, arm: Vector, p: Vector, h: f32) {
        let (moved, turned) = displacement(rb, arm, p);
        let slot = self.slot(handle);
        slot.moving += moved;
        slot.turning += turned;
        let j = p * (1.0 / h);
        slot.held += j;
        slot.held_torque += torque(arm, j);
    }
}

/// Pulls an attachment's particles towards their targets in one of the [`PASSES`] (each pass
/// closing what makes the attachment's stiffness over all of them), the pull shared with a
/// dynamic rigid body as a contact's push is.
fn pull(
    a: &Attachment,
    bodies: &mut [Body<D>],
    rigid: &super::rapier::prelude::RigidBodySet,
    impulses: &mut Impulses,
    search: Search,
) {
    let h = search.h;
    let body = match a.anchor {
        Anchor::Fixed => None,
        Anchor::Rigid(handle) => match rigid.get(handle) {
            Some(rb) => Some((handle, rb)),
            None => return,
        },
    };
    let motion = body.map(|(_, rb)| predicted(rb, search));
    let pose = body.zip(motion).map(|((_, rb), m)| {
        m.integrate(
            h,
            rb.position(),
            &rb.mass_properties().local_mprops.local_com,
        )
    });
    let com = body
        .zip(motion)
        .map(|((_, rb), m)| rb.mass_properties().world_com + m.linvel * h);
    // The stiffness is given per reference step, as a soft body's is: over this substep it closes
    // k_h of the gap (`stiffness_over`), 1 − (1 − k_h)^(1/passes) per pass.
    let k_h = softbody::body::stiffness_over(a.stiffness, h);
    let k = 1.0 - (1.0 - k_h).powf(1.0 / PASSES as f32);
    let dynamic = body.filter(|(_, rb)| rb.is_dynamic());
    for (&(b, i), &target) in a.resolved.iter().zip(&a.targets) {
        let Some(soft) = bodies.get_mut(b as usize) else {
            continue;
        };
        if soft.mode() != Mode::Continuous {
            continue;
        }
        let i = i as usize;
        let m = soft.rest().mass(i);
        let mut goal = pose.map_or(target, |p| p.transform_point(target));
        let arm = goal - com.unwrap_or(goal);
        if let Some((handle, _)) = dynamic {
            goal += impulses.moved(handle, arm);
        }
        let (x, _) = soft.predicted_mut();
        let xi = to_rapier(x[i]);
        let gap = goal - xi;
        let length = gap.length();
        if length == 0.0 {
            continue;
        }
        let dir = gap * (1.0 / length);
        let w_p = 1.0 / m;
        let w_r = dynamic.map_or(0.0, |(handle, rb)| impulses.inv_mass(rb, handle, arm, dir));
        let lambda = k * length / (w_p + w_r);
        x[i] = super::from_rapier(xi + dir * (lambda * w_p));
        if let Some((handle, rb)) = dynamic {
            impulses.hold(rb, handle, arm, dir * -lambda, h);
        }
    }
}

/// How the contacts of a substep are searched for.
#[derive(Copy, Clone, Debug)]
pub(crate) struct Search {
    /// The substep, seconds.
    h: f32,
    /// Gravity, world units/s².
    gravity: Vector,
    /// How far a collider may be from its box in the broad phase ([`Stage::margin`]).
    margin: f32,
    /// Whether the broad phase may lack colliders (see [`Stage::stale`]).
    stale: bool,
}

/// Finds every body's contacts with the colliders (on the thread pool for large worlds).
fn find(
    rapier: &PhysicsWorld,
    bodies: &[Body<D>],
    per_body: &mut Vec<BodyContacts>,
    search: Search,
) {
    per_body.resize_with(bodies.len(), BodyContacts::default);
    #[cfg(feature = "parallel")]
    if bodies.iter().map(Body::len).sum::<usize>() >= PARALLEL_MIN && bodies.len() > 1 {
        use rayon::prelude::*;
        bodies
            .par_iter()
            .zip(per_body.par_iter_mut())
            .for_each(|(body, out)| find_body(rapier, body, out, search));
        return;
    }
    for (body, out) in bodies.iter().zip(per_body.iter_mut()) {
        find_body(rapier, body, out, search);
    }
}

/// A rigid body's velocity at the end of the substep if nothing touched it: a dynamic body's
/// with the substep's gravity added, as Rapier will add it. Contacts are taken against the body
/// moved by it, so that a body resting on particles is held up in the substep it would fall in
/// (and reads at rest after the step).
fn predicted(rb: &RigidBody, search: Search) -> RigidBodyVelocity<f32> {
    let mut linvel = rb.linvel();
    if rb.is_dynamic() {
        linvel += search.gravity * (rb.gravity_scale() * search.h);
    }
    RigidBodyVelocity {
        linvel,
        angvel: rb.angvel(),
    }
}

/// One body's targets and contacts.
fn find_body(rapier: &PhysicsWorld, body: &Body<D>, out: &mut BodyContacts, search: Search) {
    let h = search.h;
    out.targets.clear();
    out.found.clear();
    if body.mode() != Mode::Continuous || body.is_empty() {
        return;
    }
    let positions = body.positions();
    let mut lo = to_rapier(positions[0]);
    let mut hi = lo;
    for &p in positions {
        let p = to_rapier(p);
        lo = lo.min(p);
        hi = hi.max(p);
    }
    let r = body.collision_radius();
    let query = Aabb::new(lo, hi).loosened(r + search.margin);
    let pipeline = rapier.broad_phase.as_query_pipeline(
        rapier.narrow_phase.query_dispatcher(),
        &rapier.bodies,
        &rapier.colliders,
        QueryFilter::default().exclude_sensors(),
    );
    // Every collider while the broad phase may lack some, else those the broad phase finds.
    let mut consider = |handle: ColliderHandle, co: &Collider| {
        if co.user_data == MIRROR || !co.is_enabled() || co.is_sensor() {
            return;
        }
        let rb = co
            .parent()
            .and_then(|p| rapier.bodies.get(p).map(|rb| (p, rb)));
        let target = match rb {
            Some((p, rb)) if !rb.is_fixed() => {
                let motion = predicted(rb, search);
                let pose = motion.integrate(
                    h,
                    rb.position(),
                    &rb.mass_properties().local_mprops.local_com,
                );
                let local = co.position_wrt_parent().copied().unwrap_or(Pose::IDENTITY);
                Target {
                    collider: handle,
                    pose: pose * local,
                    aabb: Aabb::new(Vector::ZERO, Vector::ZERO),
                    dynamic: rb.is_dynamic().then_some(p),
                    com: rb.mass_properties().world_com + motion.linvel * h,
                    linvel: motion.linvel,
                    angvel: motion.angvel,
                    linvel_now: rb.linvel(),
                    friction: co.friction(),
                    restitution: co.restitution(),
                }
            }
            _ => Target {
                collider: handle,
                pose: *co.position(),
                aabb: Aabb::new(Vector::ZERO, Vector::ZERO),
                dynamic: None,
                com: Vector::ZERO,
                linvel: Vector::ZERO,
                angvel: Default::default(),
                linvel_now: Vector::ZERO,
                friction: co.friction(),
                restitution: co.restitution(),
            },
        };
        let aabb = co.shape().compute_aabb(&target.pose).loosened(r);
        if aabb.intersects(&query) {
            out.targets.push(Target { aabb, ..target });
        }
    };
    if search.stale {
        for (handle, co) in rapier.colliders.iter() {
            consider(handle, co);
        }
    } else {
        for (handle, co) in pipeline.intersect_aabb_conservative(query) {
            consider(handle, co);
        }
    }
    out.targets.sort_by_key(|t| t.collider.into_raw_parts());
    if out.targets.is_empty() {
        return;
    }
    let ball = Ball::new(r);
    for (i, &p) in positions.iter().enumerate() {
        let p = to_rapier(p);
        for (k, t) in out.targets.iter().enumerate() {
            if !t.aabb.contains_local_point(p) {
                continue;
            }
            let Some(co) = rapier.colliders.get(t.collider) else {
                continue;
            };
            let at = Pose::from_translation(p);
            if let Ok(Some(c)) = query::contact(&t.pose, co.shape(), &at, &ball, 0.0)
                && c.dist < 0.0
            {
                out.found.push(Found {
                    particle: i as u32,
                    target: k as u32,
                    mass: body.rest().mass(i),
                    normal: c.normal1,
                    depth: -c.dist,
                    point: c.point1,
                    at: p,
                    bounce: 0.0,
                    pushed: 0.0,
                    rubbed: 0.0,
                });
            }
        }
    }
}
