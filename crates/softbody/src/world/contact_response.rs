//! The contact response: Coulomb friction and restitution for whole bodies.
//!
//! # Design
//!
//! The collision stages keep bodies out of walls, obstacles and each other by pushing particles,
//! and record every push in a contact patch ([`PatchSum`]) per body and surface, or per pair of
//! bodies. A contact particle's own push carries only its own weight; the weight of the rows above
//! it reaches the surface later, through the shape-matching goals and the second push-out. Friction
//! bounded by a particle's own push is therefore about `1/H` of Coulomb's for a body `H` rows tall,
//! and a bounce given to the contact particles alone is spread over the body by shape matching
//! until little of it is left. So the response acts on each body as a whole, once per substep,
//! after its velocities have been taken from its positions:
//!
//! 1. Each body's rigid motion ([`RigidMotion`]: momentum and angular momentum) is taken from its
//!    particles.
//! 2. Each patch becomes one contact: at the push-weighted mean point `p`, along the push-weighted
//!    mean normal `n`, with normal impulse `J = Σ m s / h` — every push of the substep, both passes,
//!    so the whole weight of the body is in it. The relative velocity there is
//!    `v_A(p) − v_B(p)`, the second body's rigid motion or the surface's own velocity (a moving
//!    obstacle's, from its displacement at the contacts).
//! 3. *Restitution*: where contacts came in faster than a resting contact does (incoming normal
//!    speed `w`, mass-weighted over the patch), the relative normal velocity is raised to at least
//!    `e w` by a normal impulse `j ≥ 0` — the body's centre of mass leaves at `e` times its
//!    incoming speed, as a rigid body's would.
//! 4. *Coulomb friction*: a tangential impulse stops the relative sliding at `p`, bounded by
//!    `μ (J + j)`. Below the bound the contact sticks (static friction); at the bound it slides and
//!    decelerates at `g (sin θ − μ cos θ)` on a slope.
//!
//! Impulses go to the rigid motion of each body (`V += j/M`, `Ω += I⁻¹ (r × j)`), in sequential
//! passes over the contacts (Gauss–Seidel, with accumulated and clamped impulses, as rigid-body
//! solvers do), in a fixed order: bodies in order with their surfaces, then the pairs of bodies in
//! the order first touched. Each body's change of rigid motion is then given to its particles,
//! `Δvᵢ = ΔV + ΔΩ rᵢ`, leaving their relative motion (the wobble) alone. The friction part also
//! moves the particles by `h Δvᵢ`, as if the impulse had acted from the start of the substep, so
//! that a body held by static friction does not creep by the gravity of each substep. Impulses
//! between bodies are equal and opposite at one point: momentum and angular momentum are conserved.

use crate::body::Body;
use crate::dim::Dim;
use crate::dynamics::{Mode, RigidMotion, dot};

use super::contact_patch::PatchSum;
use super::external_contacts::ExternalContacts;

/// Passes over the contacts.
const PASSES: usize = 8;

/// One contact of the response: a patch reduced to a point.
#[derive(Copy, Clone, Debug)]
struct Contact<D: Dim> {
    /// The body pushed along `normal`.
    a: usize,
    /// What it touches.
    b: Other,
    at: D::DVector,
    /// Unit, pointing into `a`.
    normal: D::DVector,
    /// The surface's velocity at the contact (walls and obstacles).
    surface: D::DVector,
    /// The normal impulse of the collision stages, `J`.
    pushed: f64,
    /// The relative normal velocity the contact must leave at, at least: `e` times the incoming
    /// speed for a contact that came in fast, else 0 (it stops approaching).
    bounce: f64,
    /// Whether the contact came in fast (faster than a resting contact does).
    fast: bool,
    /// Its Coulomb friction coefficient.
    friction: f64,
    /// The accumulated normal impulse of the response, `j` (at least `−pushed` for a fast contact,
    /// at least 0 for a resting one).
    normal_impulse: f64,
    /// The accumulated friction impulse (on `a`).
    friction_impulse: D::DVector,
}

/// What a body's contact touches.
#[derive(Copy, Clone, Debug, PartialEq)]
enum Other {
    /// A wall, an obstacle or an external stage's surface that takes no impulse.
    Surface,
    /// Another body of the world.
    Body(usize),
    /// A party of the external stage ([`ExternalContacts`]).
    Party(usize),
}

/// What the response did to one body in this substep.
#[derive(Copy, Clone, Debug)]
pub(crate) struct BodyResponse<D: Dim> {
    /// The body's rigid motion before the response.
    pub before: RigidMotion<D>,
    /// The body's rigid motion after it.
    pub after: RigidMotion<D>,
    /// The change of `(V, Ω)` due to friction alone (the particles move by `h` times it).
    pub slid: (D::DVector, D::DMatrix),
}

impl<D: Dim> Default for BodyResponse<D> {
    fn default() -> Self {
        let still = RigidMotion::still(D::DVector::default());
        Self {
            before: still,
            after: still,
            slid: (D::DVector::default(), D::dmat_zero()),
        }
    }
}

impl<D: Dim> BodyResponse<D> {
    /// No response yet, from the rigid motion `motion`.
    pub(crate) fn from(motion: RigidMotion<D>) -> Self {
        Self {
            before: motion,
            after: motion,
            slid: (D::DVector::default(), D::dmat_zero()),
        }
    }

    /// Whether the response changed the body's motion.
    pub(crate) fn changed(&self) -> bool {
        self.after != self.before
    }

    fn apply(&mut self, j: D::DVector, at: D::DVector, friction: bool) {
        // Mass, centre and inertia are the same before and after: the change is computed once.
        let (dv, dw) = self.before.impulse_change(j, at);
        self.after.velocity += dv;
        self.after.spin += dw;
        if self.before.mass > 0.0 {
            self.after.angular_momentum += self.before.torque(j, at);
        }
        if friction {
            self.slid.0 += dv;
            self.slid.1 += dw;
        }
    }
}

/// The response's working list of contacts, kept between substeps.
#[derive(Clone, Debug, Default)]
pub(crate) struct ContactResponse<D: Dim> {
    contacts: Vec<Contact<D>>,
}

/// The constants of one substep's response.
#[derive(Copy, Clone, Debug)]
pub(crate) struct ResponseLaw {
    pub h: f32,
    pub restitution: f32,
    pub friction: f32,
}

impl<D: Dim> ContactResponse<D> {
    /// Heap bytes held.
    pub(crate) fn heap_bytes(&self) -> usize {
        self.contacts.capacity() * std::mem::size_of::<Contact<D>>()
    }

    /// Responds to the substep's patches: the bodies' own surface patches, `pairs` between
    /// bodies, and an external stage's patches (`external`, whose parties are left with their
    /// motion after the response). Each body's `scratch.response` must hold its rigid motion
    /// ([`BodyResponse::from`]); it is left with the motion after the response.
    pub(crate) fn respond(
        &mut self,
        bodies: &mut [Body<D>],
        pairs: &[(u32, u32, PatchSum<D>)],
        external: Option<&mut ExternalContacts<D>>,
        law: ResponseLaw,
    ) {
        let h = f64::from(law.h);
        let contact = |a: usize, b: Other, p: &PatchSum<D>, material: Option<(f32, f32)>| {
            let (friction, restitution) = material.unwrap_or((law.friction, law.restitution));
            let length = dot::<D>(p.normal, p.normal).sqrt();
            if p.push <= 0.0 || length <= 0.0 || !length.is_finite() {
                return None;
            }
            // A fast contact leaves at e × its incoming speed (with e = 0 too: it stops at once,
            // rather than being stopped, and sprung back, by the body's own elasticity); any
            // other at least stops approaching, which is what holds a tall body up on its base.
            let bounce = if p.fast_mass > 0.0 {
                f64::from(restitution) * p.fast_speed / p.fast_mass
            } else {
                0.0
            };
            Some(Contact {
                a,
                b,
                at: if p.reach >= 0.0 {
                    p.far
                } else {
                    p.at * (1.0 / p.push)
                },
                normal: p.normal * (1.0 / length),
                surface: p.carried * (1.0 / (p.push * h)),
                pushed: p.push / h,
                bounce,
                fast: p.fast_mass > 0.0,
                friction: f64::from(friction),
                normal_impulse: 0.0,
                friction_impulse: D::DVector::default(),
            })
        };
        self.contacts.clear();
        // Room for every patch there is, so that contacts made one by one do not grow it.
        let surfaces: usize = bodies.iter().map(|b| b.scratch.surface_patches.len()).sum();
        let outside = external.as_ref().map_or(0, |e| e.patches.len());
        self.contacts.reserve(surfaces + pairs.len() + outside);
        for (i, body) in bodies.iter().enumerate() {
            if body.mode() != Mode::Continuous {
                continue;
            }
            for p in &body.scratch.surface_patches {
                self.contacts.extend(contact(i, Other::Surface, p, None));
            }
        }
        if let Some(e) = external.as_deref() {
            for p in &e.patches {
                let a = p.body as usize;
                if bodies.get(a).is_none_or(|b| b.mode() != Mode::Continuous) {
                    continue;
                }
                let other = match p.party {
                    Some(k) if (k as usize) < e.parties.len() => Other::Party(k as usize),
                    Some(_) => continue,
                    None => Other::Surface,
                };
                self.contacts.extend(contact(a, other, &p.sums, p.material));
            }
        }
        for (a, b, p) in pairs {
            self.contacts
                .extend(contact(*a as usize, Other::Body(*b as usize), p, None));
        }
        if self.contacts.is_empty() {
            return;
        }
        let mut none = Vec::new();
        let parties = match external {
            Some(e) => &mut e.parties,
            None => &mut none,
        };
        for _ in 0..PASSES {
            for c in &mut self.contacts {
                // Restitution, or no approach: the relative normal velocity up to the target.
                {
                    let (ma, mb) = motions(bodies, parties, c);
                    let k = ma.inverse_mass_along(c.normal, c.at)
                        + mb.map_or(0.0, |m| m.inverse_mass_along(c.normal, c.at));
                    let vn = dot::<D>(c.relative(&ma, mb.as_ref()), c.normal);
                    if k > 0.0 {
                        // A fast contact leaves at exactly the target: the response may take back
                        // what the pushes of the collision stage gave beyond it (never more, so
                        // the contact only ever pushes). A resting one is only kept from
                        // approaching.
                        let least = if c.fast { -c.pushed } else { 0.0 };
                        let total = (c.normal_impulse + (c.bounce - vn) / k).max(least);
                        let dj = total - c.normal_impulse;
                        c.normal_impulse = total;
                        if dj != 0.0 {
                            c.push(bodies, parties, c.normal * dj, false);
                        }
                    }
                }
                // Coulomb friction: stop the sliding at the contact, within μ × the normal impulse.
                let (ma, mb) = motions(bodies, parties, c);
                let rel = c.relative(&ma, mb.as_ref());
                let tangent = rel - c.normal * dot::<D>(rel, c.normal);
                let slide = dot::<D>(tangent, tangent).sqrt();
                let bound = c.friction * (c.pushed + c.normal_impulse).max(0.0);
                let mut wanted = c.friction_impulse;
                if slide > 0.0 {
                    let t = tangent * (1.0 / slide);
                    let k = ma.inverse_mass_along(t, c.at)
                        + mb.map_or(0.0, |m| m.inverse_mass_along(t, c.at));
                    if k > 0.0 {
                        wanted = wanted - t * (slide / k);
                    }
                }
                // Only the tangential part, and no more than the bound.
                wanted = wanted - c.normal * dot::<D>(wanted, c.normal);
                let size = dot::<D>(wanted, wanted).sqrt();
                if size > bound {
                    wanted = wanted * (bound / size);
                }
                let dj = wanted - c.friction_impulse;
                c.friction_impulse = wanted;
                if dot::<D>(dj, dj) > 0.0 {
                    c.push(bodies, parties, dj, true);
                }
            }
        }
    }
}

/// The external stage's parties: each one's motion before the response and after it.
type Parties<D> = Vec<(RigidMotion<D>, RigidMotion<D>)>;

/// The current rigid motions of a contact's two bodies (none for a surface).
fn motions<D: Dim>(
    bodies: &[Body<D>],
    parties: &Parties<D>,
    c: &Contact<D>,
) -> (RigidMotion<D>, Option<RigidMotion<D>>) {
    let other = match c.b {
        Other::Surface => None,
        Other::Body(k) => Some(bodies[k].scratch.response.after),
        Other::Party(k) => Some(parties[k].1),
    };
    (bodies[c.a].scratch.response.after, other)
}

impl<D: Dim> Contact<D> {
    /// The velocity of `a` relative to `b` (or the surface) at the contact.
    fn relative(&self, ma: &RigidMotion<D>, mb: Option<&RigidMotion<D>>) -> D::DVector {
        ma.velocity_at(self.at) - mb.map_or(self.surface, |m| m.velocity_at(self.at))
    }

    /// Applies impulse `j` to `a` at the contact, and `−j` to `b`.
    fn push(
        &self,
        bodies: &mut [Body<D>],
        parties: &mut Parties<D>,
        j: D::DVector,
        friction: bool,
    ) {
        bodies[self.a].scratch.response.apply(j, self.at, friction);
        match self.b {
            Other::Surface => {}
            Other::Body(b) => bodies[b]
                .scratch
                .response
                .apply(j * -1.0, self.at, friction),
            Other::Party(k) => parties[k].1.apply(j * -1.0, self.at),
        }
    }
}
