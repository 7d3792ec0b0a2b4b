//! The user's hands on a world of either dimension: the particle held by the pointer and the
//! undo history of drags.
//!
//! One implementation for 2D and 3D: a space finds the particle under the pointer and the point
//! the pointer asks for by its own projection, and hands them here.

use softbody::{BodyState, Dim, Falloff, World};

/// At most this many drags can be undone.
pub(super) const UNDO_DEPTH: usize = 64;

/// A particle held by the pointer.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(super) struct Grab<D: Dim> {
    pub body: usize,
    pub particle: usize,
    /// Where the particle was last dragged to, world units.
    pub last: D::Vector,
}

/// The held particle and the positions before each drag.
#[derive(Clone, Debug)]
pub(super) struct Hands<D: Dim> {
    grab: Option<Grab<D>>,
    undo: Vec<Vec<Vec<D::Vector>>>,
}

impl<D: Dim> Default for Hands<D> {
    fn default() -> Self {
        Self {
            grab: None,
            undo: Vec::new(),
        }
    }
}

/// What a press did to the world.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(super) enum Pressed {
    /// A deformation starts (release mode): a settle that was running stops.
    Deforming,
    /// The particle is pinned to the pointer (live mode).
    Pinned,
}

impl<D: Dim> Hands<D> {
    /// Takes hold of `particle` of `body` with the pointer at `at` (drags move the particle by the
    /// pointer's motion from there). In the release mode the positions are kept for undo, and a
    /// settle in progress stops: a new deformation starts from here. In the live mode the particle
    /// is pinned to `at`. `None` when there is no such particle.
    pub fn press(
        &mut self,
        world: &mut World<D>,
        (body, particle): (usize, usize),
        at: D::Vector,
        live: bool,
    ) -> Option<Pressed> {
        world.bodies().get(body)?.positions().get(particle)?;
        let pressed = if live {
            let _ = world.bodies_mut()[body].pin(particle, at);
            Pressed::Pinned
        } else {
            if self.undo.len() == UNDO_DEPTH {
                self.undo.remove(0);
            }
            self.undo.push(
                world
                    .bodies()
                    .iter()
                    .map(|b| b.positions().to_vec())
                    .collect(),
            );
            let held = &mut world.bodies_mut()[body];
            if held.state() == BodyState::Moving {
                let _ = held.drag(particle, D::zero(), Falloff::Individual);
            }
            Pressed::Deforming
        };
        self.grab = Some(Grab {
            body,
            particle,
            last: at,
        });
        Some(pressed)
    }

    /// Moves the held particle to `target`: pinned there (live), or dragged there with `falloff`.
    ///
    /// # Errors
    /// The body's message for a target it refuses (not finite).
    pub fn drag_to(
        &mut self,
        world: &mut World<D>,
        target: D::Vector,
        falloff: Falloff,
        live: bool,
    ) -> Result<(), String> {
        let Some(grab) = self.grab else {
            return Ok(());
        };
        if !D::is_finite(target) {
            return Ok(());
        }
        let body = &mut world.bodies_mut()[grab.body];
        let result = if live {
            body.pin(grab.particle, target)
        } else {
            body.drag(grab.particle, target - grab.last, falloff)
        };
        self.grab = Some(Grab {
            last: target,
            ..grab
        });
        result.map_err(|e| e.to_string())
    }

    /// Lets go of the held particle (unpinning it).
    pub fn let_go(&mut self, world: &mut World<D>) {
        if let Some(grab) = self.grab.take()
            && let Some(body) = world.bodies_mut().get_mut(grab.body)
        {
            body.unpin();
        }
    }

    /// Forgets the held particle without touching the world (the bodies changed).
    pub fn drop_grab(&mut self) {
        self.grab = None;
    }

    /// The held particle as the body's key and the particle's index in the body as first
    /// built: what survives the body breaking.
    pub fn holding(&self, world: &World<D>) -> Option<(u64, usize)> {
        let g = self.grab?;
        let b = world.bodies().get(g.body)?;
        (g.particle < b.len()).then(|| (b.key(), b.original_index(g.particle)))
    }

    /// Holds on to the particle `held` (see [`Hands::holding`]) in whichever piece it is now, or
    /// lets go when it is gone.
    pub fn follow(&mut self, world: &World<D>, held: Option<(u64, usize)>) {
        let Some(grab) = self.grab else { return };
        let found = held.and_then(|(key, original)| {
            world.bodies().iter().enumerate().find_map(|(b, body)| {
                (body.key() == key)
                    .then(|| (0..body.len()).find(|&i| body.original_index(i) == original))
                    .flatten()
                    .map(|i| (b, i))
            })
        });
        self.grab = found.map(|(body, particle)| Grab {
            body,
            particle,
            ..grab
        });
    }

    /// Forgets the undo history: the bodies changed (one broke), so positions per body no
    /// longer fit them.
    pub fn forget_undo(&mut self) {
        self.undo.clear();
    }

    /// Forgets everything: a new world.
    pub fn clear(&mut self) {
        self.grab = None;
        self.undo.clear();
    }

    /// Puts the positions before the last drag back. Returns whether there was one.
    pub fn undo(&mut self, world: &mut World<D>) -> bool {
        let Some(positions) = self.undo.pop() else {
            return false;
        };
        for (body, p) in world.bodies_mut().iter_mut().zip(&positions) {
            let _ = body.set_positions(p);
        }
        self.grab = None;
        true
    }

    /// Whether a drag can be undone.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// The held particle.
    pub fn grab(&self) -> Option<Grab<D>> {
        self.grab
    }
}
