//! The world's physical settings.

use crate::dim::Dim;
use crate::error::Error;
use crate::params::{COLLISION_ITERATIONS, FRICTION, GRAVITY, RESTITUTION, SUBSTEPS};

/// The walls of the world: an axis-aligned box that particles stay inside.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Bounds<D: Dim> {
    /// The lowest corner (left, bottom), world units.
    pub min: D::Vector,
    /// The highest corner (right, top), world units.
    pub max: D::Vector,
}

impl<D: Dim> Bounds<D> {
    /// A box from its corners.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming `min` or `max` for a non-finite corner, or `max` when a side is
    /// not longer than zero.
    pub fn new(min: D::Vector, max: D::Vector) -> Result<Self, Error> {
        for (what, v) in [("bounds.min", min), ("bounds.max", max)] {
            if !D::is_finite(v) {
                return Err(Error::InvalidValue {
                    what: what.into(),
                    index: 0,
                    message: "not a finite point".into(),
                });
            }
        }
        for k in 0..D::N {
            if D::component(max, k).partial_cmp(&D::component(min, k))
                != Some(std::cmp::Ordering::Greater)
            {
                return Err(Error::InvalidValue {
                    what: "bounds.max".into(),
                    index: k,
                    message: format!(
                        "must be greater than bounds.min[{k}] ({} ≤ {})",
                        D::component(max, k),
                        D::component(min, k)
                    ),
                });
            }
        }
        Ok(Self { min, max })
    }

    /// True when `p` is inside the box, shrunk by `margin` on every side.
    pub fn contains(&self, p: D::Vector, margin: f32) -> bool {
        (0..D::N).all(|k| {
            let c = D::component(p, k);
            c >= D::component(self.min, k) + margin && c <= D::component(self.max, k) - margin
        })
    }
}

/// Everything about a world that is not its bodies or obstacles. The defaults are the thesis's
/// void: no gravity, no walls, no particle collisions.
///
/// See [`World`](super::World) for what each setting does in a step.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct WorldSettings<D: Dim> {
    /// Acceleration of every particle, world units/s² ([`GRAVITY`] per component). Falling is −y.
    pub gravity: D::Vector,
    /// Walls, if any.
    pub bounds: Option<Bounds<D>>,
    /// Bounce of walls and obstacles ([`RESTITUTION`]).
    pub restitution: f32,
    /// Friction of walls, obstacles and particle contacts ([`FRICTION`]).
    pub friction: f32,
    /// Whether particles of different bodies collide (and of one body, where the body asks for it).
    pub particle_collisions: bool,
    /// Substeps per step ([`SUBSTEPS`]).
    pub substeps: u32,
    /// Projection passes over particle contacts per substep ([`COLLISION_ITERATIONS`]).
    pub collision_iterations: u32,
}

impl<D: Dim> Default for WorldSettings<D> {
    fn default() -> Self {
        Self {
            gravity: D::zero(),
            bounds: None,
            restitution: RESTITUTION.default_f32(),
            friction: FRICTION.default_f32(),
            particle_collisions: false,
            substeps: SUBSTEPS.default as u32,
            collision_iterations: COLLISION_ITERATIONS.default as u32,
        }
    }
}

impl<D: Dim> WorldSettings<D> {
    /// Checks every value against the parameter table.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the first setting out of range (a gravity component, the
    /// restitution, …), or the bounds' own error.
    pub fn validate(&self) -> Result<(), Error> {
        for k in 0..D::N {
            GRAVITY.check(f64::from(D::component(self.gravity, k)))?;
        }
        if let Some(b) = self.bounds {
            Bounds::<D>::new(b.min, b.max)?;
        }
        RESTITUTION.check(f64::from(self.restitution))?;
        FRICTION.check(f64::from(self.friction))?;
        SUBSTEPS.check(f64::from(self.substeps))?;
        COLLISION_ITERATIONS.check(f64::from(self.collision_iterations))?;
        Ok(())
    }

    /// True when anything here makes a step physical: gravity, walls or particle collisions.
    pub fn is_physical(&self) -> bool {
        D::length_squared(self.gravity) > 0.0 || self.bounds.is_some() || self.particle_collisions
    }
}
