//! [`Coupled`]: a soft world and a Rapier world stepped together.

use super::attachment::{check_stiffness, particles_near};
use super::contacts::{Scratch, Stage};
use super::mirror::Mirrors;
use super::rapier::prelude::PhysicsWorld;
use super::{Anchor, Attachment, D, to_rapier};
use crate::{CouplingError, CouplingStats};
use softbody::{Dim, Error, World};

/// A softbody [`World`] and a Rapier [`PhysicsWorld`] stepped together, each pushing the other.
///
/// [`Coupled::step`] runs one step of the soft world; in each of its substeps the particles are
/// pushed out of Rapier's colliders, the attachments pull, the rigid bodies receive the opposite
/// impulses, and Rapier takes one step of the substep's length. The soft world's gravity is the
/// gravity of both. See the [crate documentation](crate) for the method.
///
/// Rapier's state is public ([`PhysicsWorld`]'s fields): add, move and remove rigid bodies and
/// colliders through [`Coupled::rapier_mut`] as in any Rapier program.
pub struct Coupled {
    soft: World<D>,
    rapier: PhysicsWorld,
    attachments: Vec<Attachment>,
    scratch: Scratch,
    stats: CouplingStats,
    /// Colliders when Rapier's broad phase was last brought up to date.
    colliders_seen: Option<usize>,
    mirror: bool,
    mirrors: Mirrors,
}

impl Coupled {
    /// The soft world with a new, empty Rapier world.
    pub fn new(soft: World<D>) -> Self {
        Self::with_rapier(soft, PhysicsWorld::default())
    }

    /// The soft world with a Rapier world the caller already has (its bodies, colliders, joints
    /// and parameters are kept; its gravity is replaced by the soft world's at every step).
    pub fn with_rapier(soft: World<D>, rapier: PhysicsWorld) -> Self {
        Self {
            soft,
            rapier,
            attachments: Vec::new(),
            scratch: Scratch::default(),
            stats: CouplingStats::default(),
            colliders_seen: None,
            mirror: false,
            mirrors: Mirrors::default(),
        }
    }

    /// The two worlds back.
    pub fn into_parts(self) -> (World<D>, PhysicsWorld) {
        (self.soft, self.rapier)
    }

    /// The soft world.
    pub fn soft(&self) -> &World<D> {
        &self.soft
    }

    /// The soft world, to change.
    pub fn soft_mut(&mut self) -> &mut World<D> {
        &mut self.soft
    }

    /// The Rapier world.
    pub fn rapier(&self) -> &PhysicsWorld {
        &self.rapier
    }

    /// The Rapier world, to change. After moving colliders by hand (teleporting a body), call
    /// [`Coupled::refresh`] so that particles find them where they are now.
    pub fn rapier_mut(&mut self) -> &mut PhysicsWorld {
        &mut self.rapier
    }

    /// Both worlds at once, to change.
    pub fn parts_mut(&mut self) -> (&mut World<D>, &mut PhysicsWorld) {
        (&mut self.soft, &mut self.rapier)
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

    /// Mirrors the soft world's walls and obstacles as Rapier colliders (fixed slabs for the walls,
    /// a kinematic body for each obstacle, moved to the obstacle before every step), or removes the
    /// mirrors. Particles never collide with the mirrors.
    pub fn mirror_surfaces(&mut self, on: bool) {
        self.mirror = on;
        self.mirrors.update(on, &self.soft, &mut self.rapier);
    }

    /// Holds the particles of soft body `body` within `radius` of `at` to `anchor` — where each
    /// is now, in the world or in the rigid body's frame — closing `stiffness` (0, 1] of the gap
    /// per substep. Returns the attachment's index.
    ///
    /// # Errors
    /// [`CouplingError`] for a body or rigid body that does not exist, a radius that is not
    /// positive and finite or takes no particle, or a stiffness outside (0, 1].
    pub fn attach(
        &mut self,
        body: usize,
        at: <D as Dim>::Vector,
        radius: f32,
        anchor: Anchor,
        stiffness: f32,
    ) -> Result<usize, CouplingError> {
        let stiffness = check_stiffness(stiffness)?;
        if !(radius > 0.0 && radius.is_finite()) {
            return Err(CouplingError::Invalid {
                what: "an attachment's radius",
                value: radius,
                range: "positive and finite",
            });
        }
        let soft = self
            .soft
            .bodies()
            .get(body)
            .ok_or(CouplingError::NoBody(body))?;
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
            return Err(CouplingError::Invalid {
                what: "an attachment's point",
                value: f32::NAN,
                range: "finite",
            });
        }
        let near = particles_near(soft, at, radius);
        if near.is_empty() {
            return Err(CouplingError::NoParticles { body, radius });
        }
        let key = soft.key();
        let targets = near
            .iter()
            .map(|&(_, p)| pose.map_or(p, |pose| pose.inverse_transform_point(p)))
            .collect();
        let mut a = Attachment {
            key,
            originals: near.iter().map(|&(o, _)| o).collect(),
            targets,
            anchor,
            stiffness,
            resolved: Vec::new(),
        };
        a.resolve(&self.soft);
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

    /// Removes attachment `index` (the later ones move down); `None` if there is none.
    pub fn detach(&mut self, index: usize) -> Option<Attachment> {
        (index < self.attachments.len()).then(|| self.attachments.remove(index))
    }

    /// One step of both worlds: the soft world's step (`dt` of its clock), with Rapier stepped in
    /// each of its substeps.
    ///
    /// # Errors
    /// As [`World::step`].
    pub fn step(&mut self) -> Result<(), Error> {
        let start = softbody::stats::now();
        if self.mirror || !self.mirrors.is_empty() {
            self.mirrors
                .update(self.mirror, &self.soft, &mut self.rapier);
        }
        let stale = self.colliders_seen != Some(self.rapier.colliders.len());
        self.colliders_seen = Some(self.rapier.colliders.len());
        for a in &mut self.attachments {
            a.resolve(&self.soft);
        }
        let settings = self.soft.settings();
        let mut stage = Stage {
            rapier: &mut self.rapier,
            attachments: &mut self.attachments,
            scratch: &mut self.scratch,
            friction: settings.friction,
            restitution: settings.restitution,
            gravity: <D as Dim>::length_squared(settings.gravity).sqrt(),
            stale,
            rapier_seconds: 0.0,
            coupling_seconds: 0.0,
            contacts: 0,
        };
        let stepped = self.soft.step_with(&mut stage);
        let (rapier, coupling, contacts) =
            (stage.rapier_seconds, stage.coupling_seconds, stage.contacts);
        stepped?;
        let total = (softbody::stats::now() - start).max(0.0);
        let soft = (total - rapier - coupling).max(0.0);
        self.stats.record(soft, rapier, coupling, contacts);
        Ok(())
    }

    /// Runs the steps that `elapsed` seconds of wall time make due on the soft world's clock;
    /// returns how many ran.
    ///
    /// # Errors
    /// As [`World::step`].
    pub fn advance(&mut self, elapsed: f64) -> Result<u32, Error> {
        let n = self.soft.clock_mut().advance(elapsed);
        for _ in 0..n {
            self.step()?;
        }
        Ok(n)
    }

    /// Where the time of the steps went: the soft world's stages, Rapier, the coupling.
    pub fn stats(&self) -> CouplingStats {
        self.stats
    }

    /// The total linear momentum of the soft bodies (continuous mode) and the dynamic rigid
    /// bodies, in f64.
    pub fn momentum(&self) -> [f64; 3] {
        let mut total = [0.0f64; 3];
        for b in self.soft.bodies() {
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
