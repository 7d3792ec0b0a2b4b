//! Helpers shared by the physics tests.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.
#![allow(dead_code)]

use glam::{DMat2, DVec2, Vec2};
use softbody::{Body, Dim, Dim2};

/// Fits the best rigid transform (optimal rotation about the centre of mass) of the body's current
/// positions to its rest shape and returns (angle, centre, largest residual).
pub fn rigid_residual(body: &Body<Dim2>) -> (f64, DVec2, f64) {
    let rest = body.rest();
    let c = body.centre_of_mass();
    let mut apq = DMat2::ZERO;
    for (i, &x) in body.positions().iter().enumerate() {
        let m = f64::from(rest.mass(i));
        apq += Dim2::outer(x.as_dvec2() - c, rest.offsets()[i].as_dvec2()) * m;
    }
    let angle = Dim2::optimal_rotation(apq, 0.0) as f64;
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
