//! A rigid body held by a point, as a pointer holds it: picking the body under a point or along
//! a ray, and the drive that pulls the held point to where the pointer is.
//!
//! # Design
//!
//! The drive is a velocity servo on the held point, applied in every substep before Rapier
//! steps: the point's velocity is set towards `(target − point) · rate` (plus what gravity will
//! take off in the substep), by impulses at the point through the body's inverse mass there. Its
//! mass matrix is not inverted: a few impulses along the remaining velocity error each close most
//! of it (the error shrinks geometrically, as the matrix is positive definite), the same in 2D and
//! 3D. The rate is capped at half a substep's worth (`rate · h ≤ ½`), so the drive never
//! overshoots. Contacts see the held body as any moving body: a body dragged into a jelly pushes
//! it, and is pushed back. A kinematic body is moved by its velocity alone; a fixed one cannot be
//! held.

use super::rapier::math::Vector;
use super::rapier::parry::query::Ray;
use super::rapier::prelude::{PhysicsWorld, RigidBodyHandle};
use super::{Coupling, inv_mass_along, spin_at};
use crate::CouplingError;

/// How fast the held point closes its distance to the target, 1/s (capped at `½ / h`).
const HOLD_RATE: f32 = 20.0;

/// How fast a held body's spin dies away, 1/s: a body swung by one point does not spin for ever.
const HOLD_SPIN_DAMPING: f32 = 4.0;

/// Impulses per substep that bring the held point's velocity to the servo's.
const HOLD_ITERATIONS: usize = 4;

/// A rigid body held by a point.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Hold {
    /// The body.
    pub body: RigidBodyHandle,
    /// The held point in the body's frame.
    pub grip: Vector,
    /// Where the held point is pulled to, world coordinates.
    pub target: Vector,
}

impl Hold {
    /// The speed the drive asks of the held point now (for the substeps' travel limit).
    pub(crate) fn speed(&self, rapier: &PhysicsWorld) -> f32 {
        rapier.bodies.get(self.body).map_or(0.0, |rb| {
            (self.target - rb.position().transform_point(self.grip)).length() * HOLD_RATE
        })
    }

    /// Pulls the held point towards the target over a substep of `h` under `gravity`.
    pub(crate) fn drive(&self, rapier: &mut PhysicsWorld, h: f32) {
        let gravity = rapier.gravity;
        let Some(rb) = rapier.bodies.get_mut(self.body) else {
            return;
        };
        let rate = HOLD_RATE.min(0.5 / h);
        let point = rb.position().transform_point(self.grip);
        let want = (self.target - point) * rate;
        if rb.is_kinematic() {
            rb.set_linvel(want, true);
            return;
        }
        if !rb.is_dynamic() {
            return;
        }
        let want = want - gravity * (rb.gravity_scale() * h);
        rb.set_angvel(rb.angvel() * (1.0 - HOLD_SPIN_DAMPING * h).max(0.0), true);
        for _ in 0..HOLD_ITERATIONS {
            let arm = point - rb.mass_properties().world_com;
            let error = want - (rb.linvel() + spin_at(rb.angvel(), arm));
            let length = error.length();
            if length.is_nan() || length <= 1e-9 {
                break;
            }
            let dir = error * (1.0 / length);
            let w = inv_mass_along(rb, arm, dir);
            if !(w > 0.0 && w.is_finite()) {
                break;
            }
            rb.apply_impulse_at_point(dir * (length / w), point, true);
        }
    }
}

impl Coupling {
    /// The rigid body under `origin` and where it is met: along the ray from `origin` in the
    /// direction `dir` (the nearest hit), or for a zero `dir` the body containing `origin` or,
    /// failing that, the nearest within `radius` of it. Fixed colliders without a body and the
    /// mirrors of the soft world's surfaces are not picked.
    pub fn pick(
        &self,
        origin: Vector,
        dir: Vector,
        radius: f32,
    ) -> Option<(RigidBodyHandle, Vector)> {
        let rapier = self.rapier();
        let along = dir.length() > 0.0;
        let ray = Ray::new(origin, dir.normalize_or_zero());
        let mut best: Option<(f32, RigidBodyHandle, Vector)> = None;
        for (_, co) in rapier.colliders.iter() {
            if co.user_data == super::contacts::MIRROR || !co.is_enabled() {
                continue;
            }
            let Some(body) = co.parent() else { continue };
            let found = if along {
                co.shape()
                    .cast_ray(co.position(), &ray, f32::MAX, true)
                    .map(|t| (t, ray.point_at(t)))
            } else {
                let p = co.shape().project_point(co.position(), origin, true);
                let d = if p.is_inside {
                    0.0
                } else {
                    (p.point - origin).length()
                };
                (d <= radius).then_some((d, if p.is_inside { origin } else { p.point }))
            };
            if let Some((d, at)) = found
                && best.is_none_or(|b| d < b.0)
            {
                best = Some((d, body, at));
            }
        }
        best.map(|(_, body, at)| (body, at))
    }

    /// Takes hold of rigid body `body` by the world point `at`; it is pulled to `at` until
    /// [`Coupling::drag_hold`] moves the target.
    ///
    /// # Errors
    /// [`CouplingError::NoRigidBody`] for a handle that is gone; [`CouplingError::Invalid`] for a
    /// fixed body (it cannot move) or a point that is not finite.
    pub fn hold(&mut self, body: RigidBodyHandle, at: Vector) -> Result<(), CouplingError> {
        let rb = self.rapier().bodies.get(body).ok_or_else(|| {
            let (i, g) = body.into_raw_parts();
            CouplingError::NoRigidBody(i, g)
        })?;
        if rb.is_fixed() {
            return Err(CouplingError::invalid(
                "the rigid body held",
                "a fixed body",
                "a dynamic or kinematic body",
            ));
        }
        if !at.is_finite() {
            return Err(CouplingError::invalid("the point held", f32::NAN, "finite"));
        }
        let grip = rb.position().inverse_transform_point(at);
        self.held = Some(Hold {
            body,
            grip,
            target: at,
        });
        Ok(())
    }

    /// Pulls the held point to `target` (world coordinates) from now on; nothing if nothing is
    /// held or `target` is not finite.
    pub fn drag_hold(&mut self, target: Vector) {
        if let Some(h) = &mut self.held
            && target.is_finite()
        {
            h.target = target;
        }
    }

    /// Lets go of the held body: it moves on as it was moving.
    pub fn let_go(&mut self) {
        self.held = None;
    }

    /// The held body, if any: its handle, the held point where it is now and the target.
    pub fn held(&self) -> Option<(RigidBodyHandle, Vector, Vector)> {
        let h = self.held?;
        let rb = self.rapier().bodies.get(h.body)?;
        Some((h.body, rb.position().transform_point(h.grip), h.target))
    }
}
