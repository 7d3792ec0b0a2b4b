//! Attachments: particles of a soft body held to points of a rigid body's frame, or to fixed
//! points, by a stiffness.
//!
//! An attachment names its particles by the soft body's key and each particle's original index
//! ([`softbody::Body::key`], [`softbody::Body::original_index`]), so it keeps holding them when
//! the body tears into pieces; where they are now is looked up again only when the bodies have
//! changed.

use super::rapier::math::Vector;
use super::rapier::prelude::RigidBodyHandle;
use super::{D, to_rapier};
use crate::CouplingError;
use softbody::{Body, World};

/// What an [`Attachment`] holds its particles to.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Anchor {
    /// Points fixed in the world: where each particle was when attached.
    Fixed,
    /// Points of a rigid body's frame: where each particle was in it when attached. A dynamic
    /// rigid body is pulled back by what holds the particles (two-way).
    Rigid(RigidBodyHandle),
}

/// Particles of one soft body held to an [`Anchor`].
#[derive(Clone, Debug)]
pub struct Attachment {
    pub(crate) key: u64,
    /// Each particle's index in the body as first built.
    pub(crate) originals: Vec<u32>,
    /// Each particle's target: world coordinates ([`Anchor::Fixed`]) or the rigid body's local
    /// ones ([`Anchor::Rigid`]).
    pub(crate) targets: Vec<Vector>,
    pub(crate) anchor: Anchor,
    pub(crate) stiffness: f32,
    /// Where each particle is now: (body index, particle index), or `u32::MAX` when it is gone.
    pub(crate) resolved: Vec<(u32, u32)>,
}

impl Attachment {
    /// What the particles are held to.
    pub fn anchor(&self) -> Anchor {
        self.anchor
    }

    /// The fraction of the gap to its target that each particle closes per reference step
    /// ([`softbody::body::REFERENCE_STEP`], 1/60 s), in (0, 1]; a substep of `h` closes
    /// [`softbody::body::stiffness_over`] of it, so the hold is as stiff at any substep count.
    /// 1 closes the whole gap in every substep.
    pub fn stiffness(&self) -> f32 {
        self.stiffness
    }

    /// Sets the stiffness.
    ///
    /// # Errors
    /// [`CouplingError::Invalid`] outside (0, 1].
    pub fn set_stiffness(&mut self, stiffness: f32) -> Result<(), CouplingError> {
        self.stiffness = check_stiffness(stiffness)?;
        Ok(())
    }

    /// How many particles are held.
    pub fn len(&self) -> usize {
        self.originals.len()
    }

    /// Whether no particle is held (never, for an attachment that was made).
    pub fn is_empty(&self) -> bool {
        self.originals.is_empty()
    }

    /// The key of the soft body whose particles are held (kept by its pieces).
    pub fn body_key(&self) -> u64 {
        self.key
    }

    /// The held particles' targets, in world coordinates for [`Anchor::Fixed`], in the rigid
    /// body's frame for [`Anchor::Rigid`].
    pub fn targets(&self) -> &[Vector] {
        &self.targets
    }

    /// Where the held particles are now: (body index, particle index) for each, `None` for one
    /// that is gone (its body removed).
    pub fn particles(&self) -> impl Iterator<Item = Option<(usize, usize)>> + '_ {
        self.resolved
            .iter()
            .map(|&(b, i)| (b != u32::MAX).then_some((b as usize, i as usize)))
    }

    /// Finds the held particles again if the bodies have changed (a split, a removal).
    pub(crate) fn resolve(&mut self, world: &World<D>) {
        let bodies = world.bodies();
        let valid = self.resolved.len() == self.originals.len()
            && self
                .resolved
                .iter()
                .zip(&self.originals)
                .all(|(&(b, i), &o)| holds(bodies, b, i, self.key, o));
        if valid {
            return;
        }
        self.resolved.clear();
        self.resolved
            .resize(self.originals.len(), (u32::MAX, u32::MAX));
        // The original index of each particle of the body's pieces, looked up by binary search
        // over the attachment's (sorted) originals.
        for b in world.pieces_of(self.key) {
            let body = &bodies[b];
            for i in 0..body.len() {
                let o = body.original_index(i) as u32;
                if let Ok(k) = self.originals.binary_search(&o) {
                    self.resolved[k] = (b as u32, i as u32);
                }
            }
        }
    }
}

/// Whether particle `i` of body `b` is the one first built as particle `original` of body `key`.
fn holds(bodies: &[Body<D>], b: u32, i: u32, key: u64, original: u32) -> bool {
    bodies.get(b as usize).is_some_and(|body| {
        body.key() == key
            && (i as usize) < body.len()
            && body.original_index(i as usize) == original as usize
    })
}

/// The stiffness if it is in (0, 1].
pub(crate) fn check_stiffness(stiffness: f32) -> Result<f32, CouplingError> {
    if stiffness > 0.0 && stiffness <= 1.0 {
        Ok(stiffness)
    } else {
        Err(CouplingError::invalid(
            "an attachment's stiffness",
            stiffness,
            "in (0, 1]",
        ))
    }
}

/// The particles of `body` within `radius` of `at` (sorted by original index) and where they
/// are, for a new attachment.
pub(crate) fn particles_near(
    body: &Body<D>,
    at: <D as softbody::Dim>::Vector,
    radius: f32,
) -> Vec<(u32, Vector)> {
    let r2 = radius * radius;
    let mut found: Vec<(u32, Vector)> = body
        .positions()
        .iter()
        .enumerate()
        .filter(|(_, p)| (**p - at).length_squared() <= r2)
        .map(|(i, &p)| (body.original_index(i) as u32, to_rapier(p)))
        .collect();
    found.sort_by_key(|&(o, _)| o);
    found
}
