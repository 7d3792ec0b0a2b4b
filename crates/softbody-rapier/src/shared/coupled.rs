//! [`Coupled`]: a soft world and a Rapier world stepped together.

use super::rapier::prelude::PhysicsWorld;
use super::{Anchor, Coupling, D};
use crate::{CouplingError, CouplingStats};
use softbody::{Dim, Error, World};

/// A softbody [`World`] and a Rapier [`PhysicsWorld`] stepped together, each pushing the other:
/// the soft world and its [`Coupling`] in one value.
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
    coupling: Coupling,
}

impl Coupled {
    /// The soft world with a new, empty Rapier world.
    pub fn new(soft: World<D>) -> Self {
        Self::with_rapier(soft, PhysicsWorld::default())
    }

    /// The soft world with a Rapier world the caller already has (see [`Coupling::new`]).
    pub fn with_rapier(soft: World<D>, rapier: PhysicsWorld) -> Self {
        Self {
            soft,
            coupling: Coupling::new(rapier),
        }
    }

    /// The two worlds back.
    pub fn into_parts(self) -> (World<D>, PhysicsWorld) {
        (self.soft, self.coupling.into_rapier())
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
        self.coupling.rapier()
    }

    /// The Rapier world, to change (see [`Coupling::rapier_mut`]).
    pub fn rapier_mut(&mut self) -> &mut PhysicsWorld {
        self.coupling.rapier_mut()
    }

    /// The coupling: the Rapier world, the attachments.
    pub fn coupling(&self) -> &Coupling {
        &self.coupling
    }

    /// Both parts at once, to change.
    pub fn parts_mut(&mut self) -> (&mut World<D>, &mut Coupling) {
        (&mut self.soft, &mut self.coupling)
    }

    /// See [`Coupling::refresh`].
    pub fn refresh(&mut self) {
        self.coupling.refresh();
    }

    /// See [`Coupling::mirrors_surfaces`].
    pub fn mirrors_surfaces(&self) -> bool {
        self.coupling.mirrors_surfaces()
    }

    /// Mirrors the soft world's walls and obstacles for the rigid bodies, or removes the mirrors
    /// (see [`Coupling::mirror_surfaces`]).
    pub fn mirror_surfaces(&mut self, on: bool) {
        self.coupling.mirror_surfaces(&self.soft, on);
    }

    /// Holds particles of soft body `body` near `at` to `anchor` (see [`Coupling::attach`]).
    ///
    /// # Errors
    /// As [`Coupling::attach`].
    pub fn attach(
        &mut self,
        body: usize,
        at: <D as Dim>::Vector,
        radius: f32,
        anchor: Anchor,
        stiffness: f32,
    ) -> Result<usize, CouplingError> {
        self.coupling
            .attach(&self.soft, body, at, radius, anchor, stiffness)
    }

    /// The attachments, in the order made.
    pub fn attachments(&self) -> &[super::Attachment] {
        self.coupling.attachments()
    }

    /// One step of both worlds (see [`Coupling::step`]).
    ///
    /// # Errors
    /// As [`World::step`].
    pub fn step(&mut self) -> Result<(), Error> {
        self.coupling.step(&mut self.soft)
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

    /// Where the time of the steps went (see [`Coupling::stats`]).
    pub fn stats(&self) -> CouplingStats {
        self.coupling.stats()
    }

    /// The total linear momentum of the soft bodies and the dynamic rigid bodies (see
    /// [`Coupling::momentum`]).
    pub fn momentum(&self) -> [f64; 3] {
        self.coupling.momentum(&self.soft)
    }
}
