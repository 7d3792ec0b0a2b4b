//! A body's rigid motion: the velocity field `v(x) = V + Ω (x − c)` that carries its momentum and
//! angular momentum.
//!
//! # Design
//!
//! The particles of a body move with velocities `vᵢ`. The rigid motion that best describes them is
//! the one with the same momentum and the same angular momentum about the centre of mass `c`:
//!
//! ```text
//! M = Σ m,   c = Σ m x / M,   V = Σ m v / M
//! K = Σ m r rᵀ                        (r = x − c, the second moment)
//! L = Σ m (r vᵀ − v rᵀ)               (the angular momentum, as a skew matrix)
//! Ω = spin(I⁻¹, L)                    (I = tr K in 2D, tr K · 1 − K in 3D)
//! ```
//!
//! Two stages use it. *Damping* takes velocity relative to it, `v ← v_r + (1 − δ)(v − v_r)` with
//! `v_r = V + Ω r`, so it calms the wobble and leaves momentum and angular momentum alone. The
//! *contact response* treats a body's contacts as a rigid body would: an impulse `j` at `p` changes
//! `V` by `j / M` and `Ω` by `spin(I⁻¹, r jᵀ − j rᵀ)`, `r = p − c`, and that rigid change is then
//! given to every particle.
//!
//! The sums are f64, taken per chunk relative to a reference point near the body (so the summands
//! are offsets, not coordinates far from the origin) and added in chunk order: the same bits on any
//! number of threads.

use crate::dim::Dim;

/// The sums behind a [`RigidMotion`] over a run of particles, relative to a reference point `o`:
/// `Σ m`, `Σ m d`, `Σ m v`, `Σ m d vᵀ`, `Σ m d dᵀ` with `d = x − o`.
#[derive(Copy, Clone, Debug)]
pub(crate) struct MotionSums<D: Dim> {
    mass: f64,
    md: D::DVector,
    mv: D::DVector,
    mdv: D::DMatrix,
    mdd: D::DMatrix,
}

impl<D: Dim> Default for MotionSums<D> {
    fn default() -> Self {
        Self {
            mass: 0.0,
            md: D::DVector::default(),
            mv: D::DVector::default(),
            mdv: D::dmat_zero(),
            mdd: D::dmat_zero(),
        }
    }
}

impl<D: Dim> MotionSums<D> {
    /// Adds a particle of mass `m` at offset `d` from the reference, moving at `v`.
    #[inline]
    pub(crate) fn add(&mut self, m: f64, d: D::Vector, v: D::Vector) {
        let (d, v) = (D::widen(d), D::widen(v));
        self.mass += m;
        self.md += d * m;
        self.mv += v * m;
        self.mdv += D::outer(d * m, v);
        self.mdd += D::outer(d * m, d);
    }

    /// Adds the sums of another run of particles (taken relative to the same reference).
    pub(crate) fn merge(&mut self, other: &Self) {
        self.mass += other.mass;
        self.md += other.md;
        self.mv += other.mv;
        self.mdv += other.mdv;
        self.mdd += other.mdd;
    }

    /// The rigid motion of the particles summed, relative to the reference point `origin`.
    pub(crate) fn motion(&self, origin: D::DVector) -> RigidMotion<D> {
        if self.mass <= 0.0 {
            return RigidMotion::still(origin);
        }
        let inv = 1.0 / self.mass;
        let mean = self.md * inv;
        let velocity = self.mv * inv;
        // About the centre of mass: K = Σ m d dᵀ − M d̄ d̄ᵀ, and Σ m r vᵀ = Σ m d vᵀ − M d̄ Vᵀ.
        let k = self.mdd - D::outer(mean * self.mass, mean);
        let rv = self.mdv - D::outer(mean * self.mass, velocity);
        let l = rv - D::dmat_transpose(rv);
        let inverse_inertia = D::inverse_inertia(k);
        RigidMotion {
            mass: self.mass,
            centre: origin + mean,
            velocity,
            spin: D::spin(inverse_inertia, l),
            angular_momentum: l,
            inverse_inertia,
        }
    }
}

/// A rigid motion: the velocity field `v(x) = V + Ω (x − c)` of a body of mass `M` about its centre
/// of mass `c`, with the inverse inertia that turns impulses into changes of `Ω`.
///
/// See [`Body::rigid_motion`](crate::Body::rigid_motion).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct RigidMotion<D: Dim> {
    /// The body's mass, `Σ m`.
    pub mass: f64,
    /// The centre of mass `c`, world units.
    pub centre: D::DVector,
    /// The velocity of the centre of mass `V`, world units/s.
    pub velocity: D::DVector,
    /// The angular velocity as the skew matrix `Ω` (`Ω r = ω × r`), radians/s.
    pub spin: D::DMatrix,
    /// The angular momentum about the centre of mass as the skew matrix `Σ m (r vᵀ − v rᵀ)`
    /// (entry (0, 1) is `L_z`), mass × world units²/s.
    pub angular_momentum: D::DMatrix,
    /// The inverse inertia about the centre of mass, in the form [`Dim::spin`] takes.
    pub inverse_inertia: D::DMatrix,
}

impl<D: Dim> RigidMotion<D> {
    /// No motion at `centre`, of no mass (it takes no impulse).
    pub fn still(centre: D::DVector) -> Self {
        Self {
            mass: 0.0,
            centre,
            velocity: D::DVector::default(),
            spin: D::dmat_zero(),
            angular_momentum: D::dmat_zero(),
            inverse_inertia: D::dmat_zero(),
        }
    }

    /// The velocity of the motion at `x`: `V + Ω (x − c)`.
    pub fn velocity_at(&self, x: D::DVector) -> D::DVector {
        self.velocity + self.spin * (x - self.centre)
    }

    /// The change of `(V, Ω)` that an impulse `j` (mass × world units/s) at `at` makes.
    pub fn impulse_change(&self, j: D::DVector, at: D::DVector) -> (D::DVector, D::DMatrix) {
        if self.mass <= 0.0 {
            return (D::DVector::default(), D::dmat_zero());
        }
        let l = self.torque(j, at);
        (j * (1.0 / self.mass), D::spin(self.inverse_inertia, l))
    }

    /// The angular momentum (a skew matrix) an impulse `j` at `at` gives about the centre.
    pub fn torque(&self, j: D::DVector, at: D::DVector) -> D::DMatrix {
        let r = at - self.centre;
        D::outer(r, j) - D::outer(j, r)
    }

    /// How much the velocity at `at` along the unit direction `d` changes per unit impulse along
    /// `d` there: `1/M + dᵀ (ΔΩ r)`, the inverse of the motion's effective mass.
    pub fn inverse_mass_along(&self, d: D::DVector, at: D::DVector) -> f64 {
        if self.mass <= 0.0 {
            return 0.0;
        }
        let (dv, dw) = self.impulse_change(d, at);
        let change = dv + dw * (at - self.centre);
        dot::<D>(change, d)
    }

    /// Applies an impulse `j` at `at`.
    pub fn apply(&mut self, j: D::DVector, at: D::DVector) {
        let (dv, dw) = self.impulse_change(j, at);
        if self.mass > 0.0 {
            self.angular_momentum += self.torque(j, at);
        }
        self.velocity += dv;
        self.spin += dw;
    }
}

/// The dot product of two f64 vectors.
pub(crate) fn dot<D: Dim>(a: D::DVector, b: D::DVector) -> f64 {
    (0..D::N)
        .map(|k| D::dcomponent(a, k) * D::dcomponent(b, k))
        .sum()
}

#[cfg(test)]
mod tests {
    use glam::{DVec2, DVec3, Vec2, Vec3};

    use super::*;
    use crate::{Dim2, Dim3};

    #[test]
    fn a_spinning_ring_has_its_angular_velocity_and_no_drift() {
        // Eight particles on a circle of radius 2 about (5, 1), turning at 3 rad/s, drifting at (1, 0).
        let mut sums = MotionSums::<Dim2>::default();
        let origin = Vec2::new(4.0, 0.0);
        for k in 0..8 {
            let a = k as f32 * std::f32::consts::TAU / 8.0;
            let r = Vec2::new(a.cos(), a.sin()) * 2.0;
            let x = Vec2::new(5.0, 1.0) + r;
            let v = Vec2::new(1.0, 0.0) + Vec2::new(-r.y, r.x) * 3.0;
            sums.add(1.0, x - origin, v);
        }
        let m = sums.motion(DVec2::new(4.0, 0.0));
        assert!((m.centre - DVec2::new(5.0, 1.0)).length() < 1e-6);
        assert!((m.velocity - DVec2::new(1.0, 0.0)).length() < 1e-6);
        assert!((m.spin.col(0).y - 3.0).abs() < 1e-5, "{:?}", m.spin);
        // The field reproduces a particle's velocity.
        let at = DVec2::new(7.0, 1.0);
        assert!((m.velocity_at(at) - DVec2::new(1.0, 6.0)).length() < 1e-5);
    }

    #[test]
    fn an_impulse_at_the_centre_only_pushes_and_off_centre_also_turns() {
        let mut sums = MotionSums::<Dim3>::default();
        for x in [-1.0f32, 1.0] {
            for y in [-1.0f32, 1.0] {
                for z in [-1.0f32, 1.0] {
                    sums.add(0.5, Vec3::new(x, y, z), Vec3::ZERO);
                }
            }
        }
        let mut m = sums.motion(DVec3::ZERO);
        assert!((m.mass - 4.0).abs() < 1e-12);
        m.apply(DVec3::new(4.0, 0.0, 0.0), DVec3::ZERO);
        assert!((m.velocity - DVec3::new(1.0, 0.0, 0.0)).length() < 1e-12);
        assert!(m.spin.abs_diff_eq(glam::DMat3::ZERO, 1e-12));
        // Pushed along x at y = 1: turns about −z. Each axis of a cube of side 2 with mass 4
        // has inertia Σ m (r² − r_z²) = 4 · 2 = 8.
        m.apply(DVec3::new(8.0, 0.0, 0.0), DVec3::new(0.0, 1.0, 0.0));
        let w = m.spin * DVec3::new(0.0, 1.0, 0.0); // ω × ŷ
        assert!((w - DVec3::new(1.0, 0.0, 0.0)).length() < 1e-9, "{w:?}");
        // The effective mass at a corner along x is below the mass.
        let along = m.inverse_mass_along(DVec3::X, DVec3::new(0.0, 1.0, 0.0));
        assert!((along - (0.25 + 1.0 / 8.0)).abs() < 1e-9, "{along}");
    }

    #[test]
    fn a_body_on_a_line_is_never_spun_about_it() {
        let mut sums = MotionSums::<Dim3>::default();
        for k in 0..5 {
            sums.add(1.0, Vec3::new(k as f32, 0.0, 0.0), Vec3::ZERO);
        }
        let m = sums.motion(DVec3::ZERO);
        // A twist about the line itself has no inertia to act on: no spin, no infinity.
        let (_, dw) = m.impulse_change(DVec3::new(0.0, 0.0, 1.0), DVec3::new(2.0, 1.0, 0.0));
        assert!(dw.is_finite());
        let w = DVec3::new(dw.col(1).z, dw.col(2).x, dw.col(0).y);
        assert!(w.x.abs() < 1e-9, "{w:?}");
    }
}
