//! [`Coupling`]: a Rapier world and all that couples it to a soft world.

use super::attachment::{check_stiffness, particles_near};
use super::contacts::{Scratch, Stage};
use super::mirror::Mirrors;
use super::rapier::prelude::PhysicsWorld;
use super::{Anchor, Attachment, D, to_rapier};
use crate::{CouplingError, CouplingStats};
use softbody::{Dim, Error, World};

/// The Rapier side of a coupling: a Rapier [`PhysicsWorld`], the attachments, and the working
/// arrays of the coupling stage. It steps a soft [`World`] that it is handed
/// ([`Coupling::step`]), so that a program that keeps its soft world elsewhere (a scene, an app)
/// can couple it; [`Coupled`](super::Coupled) holds both for one that does not.
pub struct Coupling {
    rapier: PhysicsWorld,
    attachments: Vec<Attachment>,
    scratch: Scratch,
    stats: CouplingStats,
    /// Colliders when Rapier's broad phase was last brought up to date.
    colliders_seen: Option<usize>,
    mirror: bool,
    mirrors: Mirrors,
    /// The rigid body held by a point (a pointer's drag), if any.
    pub(crate) held: Option<super::Hold>,
    /// The rigid bodies added from descriptions, in order.
    pub(crate) described: Vec<super::rapier::prelude::RigidBodyHandle>,
}

impl Default for Coupling {
    fn default() -> Self {
        Self::new(PhysicsWorld::default())
    }
}

impl Coupling {
    /// A coupling with a Rapier world the caller already has (its bodies, colliders, joints and
    /// parameters are kept; its gravity is replaced by the soft world's at every step).
    ///
    /// Rapier caps every rigid body's speed at `normalized_max_linear_velocity` (400 length
    /// units per second by default), silently. The coupled world needs no such cap: the soft
    /// world takes enough substeps that no collider moves further than a collision radius in one
    /// ([`softbody::world::ExternalStage::sweep`]). So a Rapier world that still has Rapier's
    /// default cap gets none; a cap the caller chose is kept.
    pub fn new(mut rapier: PhysicsWorld) -> Self {
        let params = &mut rapier.integration_parameters;
        let default = super::rapier::prelude::IntegrationParameters::default();
        if params.normalized_max_linear_velocity == default.normalized_max_linear_velocity {
            params.normalized_max_linear_velocity = f32::MAX;
        }
        Self {
            rapier,
            attachments: Vec::new(),
            scratch: Scratch::default(),
            stats: CouplingStats::default(),
            colliders_seen: None,
            mirror: false,
            mirrors: Mirrors::default(),
            held: None,
            described: Vec::new(),
        }
    }

    /// The Rapier world back.
    pub fn into_rapier(self) -> PhysicsWorld {
        self.rapier
    }

    /// The Rapier world.
    pub fn rapier(&self) -> &PhysicsWorld {
        &self.rapier
    }

    /// The Rapier world, to change. After moving colliders by hand (teleporting a body), call
    /// [`Coupling::refresh`] so that particles find them where they are now.
    pub fn rapier_mut(&mut self) -> &mut PhysicsWorld {
        &mut self.rapier
    }

    /// Tells the coupling that colliders were moved by hand (teleported), so that the next step
    /// finds them where they are rather than where Rapier's broad phase last saw them (done by
    /// itself when colliders are added or removed).
    pub fn refresh(&mut self) {
        self.colliders_seen = None;
    }

    /// Whether the soft world's walls and obstacles are mirrored as Rapier colliders, so that
    /// rigid bodies meet them too (off by default).
    pub fn mirrors_surfaces(&self) -> bool {
        self.mirror
    }

    /// Mirrors the walls and obstacles of `soft` as Rapier colliders (fixed slabs for the walls,
    /// a kinematic body for each obstacle, moved to the obstacle before every step), or removes the
    /// mirrors. Particles never collide with the mirrors.
    pub fn mirror_surfaces(&mut self, soft: &World<D>, on: bool) {
        self.mirror = on;
        self.mirrors.update(on, soft, &mut self.rapier);
    }

    /// Holds the particles of `soft`'s body `body` within `radius` of `at` to `anchor` — where
    /// each is now, in the world or in the rigid body's frame — closing `stiffness` (0, 1] of the
    /// gap per reference step of 1/60 s (see [`Attachment::stiffness`]). Returns the attachment's
    /// index.
    ///
    /// # Errors
    /// [`CouplingError`] for a body or rigid body that does not exist, a radius that is not
    /// positive and finite or takes no particle, or a stiffness outside (0, 1].
    pub fn attach(
        &mut self,
        soft: &World<D>,
        body: usize,
        at: <D as Dim>::Vector,
        radius: f32,
        anchor: Anchor,
        stiffness: f32,
    ) -> Result<usize, CouplingError> {
        let stiffness = check_stiffness(stiffness)?;
        if !(radius > 0.0 && radius.is_finite()) {
            return Err(CouplingError::invalid(
                "an attachment's radius",
                radius,
                "positive and finite",
            ));
        }
        let body_ref = soft.bodies().get(body).ok_or(CouplingError::NoBody(body))?;
        let pose = match anchor {
            Anchor::Fixed => None,
            Anchor::Rigid(handle) => {
                let rb = self.rapier.bodies.get(handle).ok_or_else(|| {
                    let (i, g) = handle.into_raw_parts();
                    CouplingError::NoRigidBody(i, g)
                })?;
                Some(*rb.position())
            }
        };
        if !D::is_finite(at) {
            return Err(CouplingError::invalid(
                "an attachment's point",
                f32::NAN,
                "finite",
            ));
        }
        let near = particles_near(body_ref, at, radius);
        if near.is_empty() {
            return Err(CouplingError::NoParticles { body, radius });
        }
        let targets = near
            .iter()
            .map(|&(_, p)| pose.map_or(p, |pose| pose.inverse_transform_point(p)))
            .collect();
        let mut a = Attachment {
            key: body_ref.key(),
            originals: near.iter().map(|&(o, _)| o).collect(),
            targets,
            anchor,
            stiffness,
            resolved: Vec::new(),
        };
        a.resolve(soft);
        self.attachments.push(a);
        Ok(self.attachments.len() - 1)
    }

    /// The attachments, in the order made.
    pub fn attachments(&self) -> &[Attachment] {
        &self.attachments
    }

    /// The attachments, to change their stiffness.
    pub fn attachments_mut(&mut self) -> &mut [Attachment] {
        &mut self.attachments
    }

    /// Keeps the attachments for which `keep` holds.
    pub(crate) fn attachments_retain(&mut self, keep: impl FnMut(&Attachment) -> bool) {
        self.attachments.retain(keep);
    }

    /// Removes attachment `index` (the later ones move down); `None` if there is none.
    pub fn detach(&mut self, index: usize) -> Option<Attachment> {
        (index < self.attachments.len()).then(|| self.attachments.remove(index))
    }

    /// One step of both worlds: `soft`'s step (`dt` of its clock), with Rapier stepped in each of
    /// its substeps.
    ///
    /// # Errors
    /// As [`World::step`].
    pub fn step(&mut self, soft: &mut World<D>) -> Result<(), Error> {
        let start = softbody::stats::now();
        if self.mirror || !self.mirrors.is_empty() {
            self.mirrors.update(self.mirror, soft, &mut self.rapier);
        }
        let stale = self.colliders_seen != Some(self.rapier.colliders.len());
        self.colliders_seen = Some(self.rapier.colliders.len());
        for a in &mut self.attachments {
            a.resolve(soft);
        }
        let settings = soft.settings();
        let mut stage = Stage {
            rapier: &mut self.rapier,
            attachments: &mut self.attachments,
            scratch: &mut self.scratch,
            friction: settings.friction,
            restitution: settings.restitution,
            gravity: <D as Dim>::length_squared(settings.gravity).sqrt(),
            stale,
            hold: self.held,
            rapier_seconds: 0.0,
            coupling_seconds: 0.0,
            contacts: 0,
            search: None,
        };
        let stepped = soft.step_with(&mut stage);
        let (rapier, coupling, contacts) =
            (stage.rapier_seconds, stage.coupling_seconds, stage.contacts);
        stepped?;
        let total = (softbody::stats::now() - start).max(0.0);
        let own = (total - rapier - coupling).max(0.0);
        self.stats.record(own, rapier, coupling, contacts);
        Ok(())
    }

    /// Where the time of the steps went: the soft world's stages, Rapier, the coupling.
    pub fn stats(&self) -> CouplingStats {
        self.stats
    }

    /// The total linear momentum of `soft`'s bodies and the dynamic rigid bodies, in f64 (the
    /// third component 0 in 2D).
    pub fn momentum(&self, soft: &World<D>) -> [f64; 3] {
        let mut total = [0.0f64; 3];
        for b in soft.bodies() {
            for (i, v) in b.velocities().iter().enumerate() {
                let m = f64::from(b.rest().mass(i));
                let v = to_rapier(*v).to_array();
                for (t, c) in total.iter_mut().zip(v) {
                    *t += m * f64::from(c);
                }
            }
        }
        for (_, rb) in self.rapier.bodies.iter() {
            if rb.is_dynamic() {
                let m = f64::from(rb.mass());
                for (t, c) in total.iter_mut().zip(rb.linvel().to_array()) {
                    *t += m * f64::from(c);
                }
            }
        }
        total
    }
}
