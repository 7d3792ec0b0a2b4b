//! Helpers shared by the physics tests.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.
#![allow(dead_code)]

use glam::{DMat2, DVec2, Vec2};
use softbody::{Body, Dim2};

/// Fits the best rigid transform (optimal rotation about the centre of mass) of the body's current
/// positions to its rest shape and returns (angle, centre, largest residual).
///
/// Computed here, independently of the solver: the centre of mass and the 2 × 2 moment matrix
/// `A = Σ m (x − c) qᵀ` in f64, and the rotation maximising `trace(Rᵀ A)` in closed form,
/// `θ = atan2(A₁₀ − A₀₁, A₀₀ + A₁₁)`.
pub fn rigid_residual(body: &Body<Dim2>) -> (f64, DVec2, f64) {
    let rest = body.rest();
    let mass = |i: usize| f64::from(rest.mass(i));
    let total: f64 = (0..body.len()).map(mass).sum();
    let c = body
        .positions()
        .iter()
        .enumerate()
        .fold(DVec2::ZERO, |s, (i, &x)| s + x.as_dvec2() * mass(i))
        / total;
    let (mut a00, mut a01, mut a10, mut a11) = (0.0, 0.0, 0.0, 0.0);
    for (i, (&x, &q)) in body.positions().iter().zip(rest.offsets()).enumerate() {
        let (p, q) = (x.as_dvec2() - c, q.as_dvec2());
        let m = mass(i);
        a00 += m * p.x * q.x;
        a01 += m * p.x * q.y;
        a10 += m * p.y * q.x;
        a11 += m * p.y * q.y;
    }
    let angle = (a10 - a01).atan2(a00 + a11);
    let r = DMat2::from_angle(angle);
    let worst = body
        .positions()
        .iter()
        .zip(rest.offsets())
        .map(|(&x, &q)| (x.as_dvec2() - (r * q.as_dvec2() + c)).length())
        .fold(0.0, f64::max);
    (angle, c, worst)
}

/// Signed area of the triangle of particles a, b, c.
pub fn signed_area(p: &[Vec2], a: usize, b: usize, c: usize) -> f32 {
    (p[b] - p[a]).perp_dot(p[c] - p[a])
}

/// Steps until at rest or `max` steps; returns the steps taken.
pub fn settle(body: &mut Body<Dim2>, h: f32, max: u64) -> u64 {
    let mut n = 0;
    while !body.is_at_rest() && n < max {
        body.step(h).unwrap();
        n += 1;
    }
    n
}

/// Rotates `v` by `angle` radians.
pub fn rotate(v: Vec2, angle: f32) -> Vec2 {
    Vec2::from_angle(angle).rotate(v)
}
