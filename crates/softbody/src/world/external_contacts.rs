//! Contacts of an external stage's surfaces with the world's bodies, for the world's own contact
//! response.
//!
//! # Design
//!
//! The world's walls and obstacles keep bodies out by pushing particles, record every push in a
//! contact patch, and leave friction and restitution to the contact response, which acts on each
//! body as a whole (`world::contact_response`). A stage supplied from outside — a rigid-body
//! engine's colliders — pushes particles too; if it gave friction and restitution to the particles
//! it pushes, a body would bounce and slide off its surfaces otherwise than off the world's own:
//! a bounce given to the bottom row is spread over the body by the shape until little is left, and
//! friction bounded by one particle's push is a fraction of Coulomb's.
//!
//! So a stage records its pushes here instead, as the world's surfaces do ([`ExternalContacts::push`],
//! [`ExternalContacts::fast`]), and the response treats them as it treats its own patches: a
//! surface that takes no impulse (a fixed or moving collider) is an obstacle, moving as the stage
//! says; a surface of a body that does (a dynamic rigid body) is a *party*, a [`RigidMotion`] the
//! stage puts in before the response ([`ExternalContacts::add_party`]) and reads back after it
//! ([`ExternalContacts::party_change`]), so that it can give the rigid body the response's impulse.
//! Momentum is kept: the response's impulses between a soft body and a party are equal and opposite.

use std::collections::HashMap;

use crate::dim::Dim;
use crate::dynamics::RigidMotion;

use super::contact_patch::{PatchSum, part};

/// What a surface of an external stage is to the response.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Surface {
    /// A surface that takes no impulse (a fixed or kinematic collider), with the stage's own key
    /// for it (one patch per body, key and part).
    Fixed(u64),
    /// A surface of party `k` ([`ExternalContacts::add_party`]), which takes the response's
    /// impulses.
    Party(usize),
}

/// One patch of an external stage: a body against one of its surfaces.
#[derive(Copy, Clone, Debug)]
pub(crate) struct ExternalPatch<D: Dim> {
    pub body: u32,
    pub party: Option<u32>,
    pub sums: PatchSum<D>,
    /// The surface's Coulomb friction and restitution with the body, or `None` for the world's.
    pub material: Option<(f32, f32)>,
}

/// The contacts an external stage recorded in a substep, and the parties the response acts on.
///
/// Filled by the stage in [`ExternalStage::collide`](super::ExternalStage::collide) and
/// [`ExternalStage::settle`](super::ExternalStage::settle), handed to the response through
/// [`ExternalStage::contacts`](super::ExternalStage::contacts), read back in
/// [`ExternalStage::end_substep`](super::ExternalStage::end_substep); [`ExternalContacts::clear`]
/// starts the next substep. Its arrays are kept between substeps.
#[derive(Clone, Debug, Default)]
pub struct ExternalContacts<D: Dim> {
    pub(crate) patches: Vec<ExternalPatch<D>>,
    /// Each party's motion before the response and after it.
    pub(crate) parties: Vec<(RigidMotion<D>, RigidMotion<D>)>,
    /// Where each (body, surface, part) has its patch.
    slots: HashMap<(u32, Surface, u32), u32>,
    /// The friction and restitution of surfaces that have their own.
    materials: HashMap<Surface, (f32, f32)>,
}

impl<D: Dim> ExternalContacts<D> {
    /// Forgets the last substep's contacts and parties.
    pub fn clear(&mut self) {
        self.patches.clear();
        self.parties.clear();
        self.slots.clear();
        self.materials.clear();
    }

    /// Gives `surface` its own Coulomb friction and restitution with the bodies it touches in this
    /// substep (else the world's: [`WorldSettings`](crate::WorldSettings)). Set it before its
    /// first push.
    pub fn set_material(&mut self, surface: Surface, friction: f32, restitution: f32) {
        self.materials.insert(surface, (friction, restitution));
    }

    /// Whether nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.patches.is_empty()
    }

    /// Adds a party: a body of the stage that takes impulses, moving as `motion` says at the end
    /// of the substep (its velocity with what the stage's pushes gave it so far). Returns its
    /// index for [`Surface::Party`].
    pub fn add_party(&mut self, motion: RigidMotion<D>) -> usize {
        self.parties.push((motion, motion));
        self.parties.len() - 1
    }

    /// The change of party `k`'s velocity and angular momentum that the response made:
    /// `(ΔV, ΔL)`, `ΔL` a skew matrix as [`RigidMotion::angular_momentum`]. Zero before the
    /// response, or for a party nothing touched.
    pub fn party_change(&self, k: usize) -> Option<(D::DVector, D::DMatrix)> {
        self.parties.get(k).map(|(before, after)| {
            (
                after.velocity - before.velocity,
                after.angular_momentum - before.angular_momentum,
            )
        })
    }

    /// Records a push of particle mass × distance `w` (`m s`) of a particle of body `body`, now at
    /// `x`, along the unit normal `n` (pointing into the body) out of `surface`, whose point there
    /// moved by `moved` over the substep (`Surface::Fixed` only: a party's motion is its own).
    /// `centre` is the body's centre (its last pose's, [`Body::pose`](crate::Body::pose)): the
    /// patch is split into parts about it, as the world's own are.
    #[allow(clippy::too_many_arguments)]
    pub fn push(
        &mut self,
        body: usize,
        surface: Surface,
        centre: D::Vector,
        w: f64,
        x: D::Vector,
        n: D::Vector,
        moved: D::Vector,
    ) {
        if !(w > 0.0 && w.is_finite()) {
            return;
        }
        let (q, reach) = part::<D>(x - centre, n);
        let slot = self.slot(body, surface, q);
        let moved = if matches!(surface, Surface::Party(_)) {
            D::zero()
        } else {
            moved
        };
        self.patches[slot].sums.add_push(w, x, reach, n, moved);
    }

    /// Records that a particle of mass `m` of body `body`, at `x`, came into `surface` along `n`
    /// at normal speed `speed` (world units/s), faster than a resting contact does: the response
    /// gives the body restitution off that surface.
    #[allow(clippy::too_many_arguments)]
    pub fn fast(
        &mut self,
        body: usize,
        surface: Surface,
        centre: D::Vector,
        m: f64,
        x: D::Vector,
        n: D::Vector,
        speed: f64,
    ) {
        if !(m > 0.0 && speed.is_finite()) {
            return;
        }
        let (q, _) = part::<D>(x - centre, n);
        let slot = self.slot(body, surface, q);
        self.patches[slot].sums.add_fast(m, speed);
    }

    fn slot(&mut self, body: usize, surface: Surface, q: usize) -> usize {
        let next = self.patches.len() as u32;
        let slot = *self
            .slots
            .entry((body as u32, surface, q as u32))
            .or_insert(next) as usize;
        if slot == self.patches.len() {
            self.patches.push(ExternalPatch {
                body: body as u32,
                party: match surface {
                    Surface::Party(k) => Some(k as u32),
                    Surface::Fixed(_) => None,
                },
                sums: PatchSum::default(),
                material: self.materials.get(&surface).copied(),
            });
        }
        slot
    }
}
