//! Contacts of particles with walls and obstacles.
//!
//! # Design
//!
//! Contacts are resolved on the predicted positions, position-based: a particle closer to a
//! surface than its radius is pushed out along the normal. Its displacement over the substep,
//! relative to the surface (which moves with a kinematic obstacle), then gives the rest of the
//! response: the sliding part is cut by Coulomb friction (by up to `μ ×` the push), and a particle
//! that came in faster than a resting contact ever does is sent back out at `e ×` its incoming
//! normal speed (restitution). Velocities follow from positions at the end of the step, so a moving
//! obstacle pushes bodies with its own velocity and a floor holds a resting body without jitter.
//!
//! After the shape-matching goals have pulled the particles, a second pass only pushes them out
//! again (no friction, no bounce), so that nothing ends a step inside a wall or obstacle.

use crate::dim::Dim;

use super::obstacle::{Frame, Obstacle};
use super::settings::Bounds;

/// One obstacle over one substep: where it starts and ends (kept in the pipeline's scratch, one
/// per obstacle, in obstacle order).
#[derive(Copy, Clone, Debug)]
pub(crate) struct ObstacleFrames<D: Dim> {
    pub from: Frame<D>,
    pub to: Frame<D>,
    /// A ball around the shape at the end of the substep, for quick rejection.
    pub centre: D::Vector,
    pub radius: f32,
}

/// The response constants of a substep.
#[derive(Copy, Clone, Debug)]
pub(crate) struct Response {
    pub h: f32,
    pub restitution: f32,
    pub friction: f32,
    /// Incoming normal speeds up to this do not bounce (resting contact).
    pub bounce_threshold: f32,
}

/// Resolves one particle's contact with a surface of normal `n` it penetrates by `pen`: `p` is its
/// predicted position, `x0` where it started the substep, `u` the surface's displacement at the
/// contact over the substep.
#[inline]
fn respond<D: Dim>(
    p: &mut D::Vector,
    x0: D::Vector,
    n: D::Vector,
    pen: f32,
    u: D::Vector,
    k: &Response,
) {
    let incoming = -D::dot(*p - x0 - u, n) / k.h;
    *p += n * pen;
    let rel = *p - x0 - u;
    let tangent = rel - n * D::dot(rel, n);
    let slide = D::length_squared(tangent).sqrt();
    if slide > 0.0 {
        *p -= tangent * (k.friction * pen / slide).min(1.0);
    }
    if k.restitution > 0.0 && incoming > k.bounce_threshold {
        // Leave at e × the incoming normal speed, relative to the surface.
        let out = k.restitution * incoming * k.h - D::dot(*p - x0 - u, n);
        if out > 0.0 {
            *p += n * out;
        }
    }
}

/// The walls and obstacles of one substep.
#[derive(Copy, Clone, Debug)]
pub(crate) struct Surfaces<'a, D: Dim> {
    pub bounds: Option<&'a Bounds<D>>,
    /// The obstacles, and their frames over the substep (one each).
    pub obstacles: &'a [Obstacle<D>],
    pub frames: &'a [ObstacleFrames<D>],
}

impl<D: Dim> Surfaces<'_, D> {
    /// True when there are neither walls nor obstacles.
    pub(crate) fn is_empty(&self) -> bool {
        self.bounds.is_none() && self.obstacles.is_empty()
    }
}

/// Pushes particles of radius `r` out of the walls and obstacles. With `response`, friction and
/// restitution apply; without (the final pass), particles are only moved out.
pub(crate) fn collide_surfaces<D: Dim>(
    positions: &mut [D::Vector],
    previous: &[D::Vector],
    r: f32,
    surfaces: &Surfaces<'_, D>,
    response: Option<&Response>,
) {
    let bounds = surfaces.bounds;
    let zero = D::zero();
    for (p, &x0) in positions.iter_mut().zip(previous) {
        if let Some(b) = bounds {
            for k in 0..D::N {
                let c = D::component(*p, k);
                let lo = D::component(b.min, k) + r;
                let hi = D::component(b.max, k) - r;
                let (pen, s) = if c < lo {
                    (lo - c, 1.0)
                } else if c > hi {
                    (c - hi, -1.0)
                } else {
                    continue;
                };
                let mut comps = [0.0f32; 3];
                comps[k] = s;
                let n = D::from_slice(&comps);
                match response {
                    Some(resp) => respond::<D>(p, x0, n, pen, zero, resp),
                    None => *p += n * pen,
                }
            }
        }
        for (obstacle, o) in surfaces.obstacles.iter().zip(surfaces.frames) {
            let reach = o.radius + r;
            if D::length_squared(*p - o.centre) >= reach * reach {
                continue;
            }
            let (d, n) = o.to.distance(obstacle.shape(), *p);
            if d >= r {
                continue;
            }
            let pen = r - d;
            match response {
                Some(resp) => {
                    // The obstacle's point now at p was at `from`'s image of the same local point.
                    let u = *p - o.from.world_of(o.to.local_of(*p));
                    respond::<D>(p, x0, n, pen, u, resp);
                }
                None => *p += n * pen,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

    use glam::Vec2;

    use super::*;
    use crate::Dim2;
    use crate::world::Shape;

    fn floor() -> Bounds<Dim2> {
        Bounds::new(Vec2::new(-100.0, 0.0), Vec2::new(100.0, 100.0)).unwrap()
    }

    fn response(restitution: f32, friction: f32) -> Response {
        Response {
            h: 0.1,
            restitution,
            friction,
            bounce_threshold: 1.0,
        }
    }

    fn walls<'a>(bounds: &'a Bounds<Dim2>) -> Surfaces<'a, Dim2> {
        Surfaces {
            bounds: Some(bounds),
            obstacles: &[],
            frames: &[],
        }
    }

    #[test]
    fn a_particle_in_a_wall_is_pushed_out_to_its_radius() {
        let bounds = floor();
        let mut x = [Vec2::new(3.0, -0.5)];
        let x0 = [Vec2::new(3.0, 0.5)];
        collide_surfaces::<Dim2>(&mut x, &x0, 1.0, &walls(&bounds), None);
        assert_eq!(x[0], Vec2::new(3.0, 1.0));
    }

    #[test]
    fn restitution_sends_a_fast_particle_back_at_e_times_its_speed() {
        let bounds = floor();
        // Came down 4 units in a substep of 0.1 s: 40 units/s, far above the threshold.
        let x0 = [Vec2::new(0.0, 3.0)];
        for e in [0.0, 0.5, 1.0] {
            let mut x = [Vec2::new(0.0, -1.0)];
            collide_surfaces::<Dim2>(&mut x, &x0, 1.0, &walls(&bounds), Some(&response(e, 0.0)));
            let out = (x[0].y - x0[0].y) / 0.1;
            // Pushed out to the radius (the floor is at 0, the particle's centre at 1), then
            // away at e × 40 relative to where it started the substep.
            let expected = if e > 0.0 { e * 40.0 } else { (1.0 - 3.0) / 0.1 };
            assert!((out - expected).abs() < 1e-3, "e {e}: {out} vs {expected}");
            assert!(x[0].y >= 1.0 - 1e-6, "never left inside");
        }
    }

    #[test]
    fn friction_cuts_sliding_by_at_most_mu_times_the_push() {
        let bounds = floor();
        // Sliding 2 units along the floor while pressed 0.5 into it.
        let x0 = [Vec2::new(0.0, 1.0)];
        let mut slow = [Vec2::new(2.0, 0.5)];
        collide_surfaces::<Dim2>(
            &mut slow,
            &x0,
            1.0,
            &walls(&bounds),
            Some(&response(0.0, 0.4)),
        );
        // Coulomb: the tangential motion shrinks by μ × 0.5 = 0.2.
        assert!((slow[0].x - 1.8).abs() < 1e-5, "{}", slow[0].x);
        assert!((slow[0].y - 1.0).abs() < 1e-6);
        let mut stuck = [Vec2::new(0.1, 0.5)];
        collide_surfaces::<Dim2>(
            &mut stuck,
            &x0,
            1.0,
            &walls(&bounds),
            Some(&response(0.0, 0.4)),
        );
        // Static friction: the slide (0.1) is below the cap (0.2) and is cut entirely.
        assert!(stuck[0].x.abs() < 1e-6, "{}", stuck[0].x);
    }

    #[test]
    fn a_moving_obstacle_carries_a_resting_particle_with_it() {
        let ball = Obstacle::<Dim2>::new(Shape::ball(2.0).unwrap(), Vec2::ZERO).unwrap();
        let frames = [ObstacleFrames {
            from: Frame::new(Vec2::new(-1.0, 0.0), 0.0),
            to: Frame::new(Vec2::ZERO, 0.0),
            centre: Vec2::ZERO,
            radius: 2.0,
        }];
        let surfaces = Surfaces {
            bounds: None,
            obstacles: std::slice::from_ref(&ball),
            frames: &frames,
        };
        // A particle resting against the ball's right side; the ball moved right by 1 into it.
        let x0 = [Vec2::new(2.0, 0.0)];
        let mut x = x0;
        collide_surfaces::<Dim2>(&mut x, &x0, 1.0, &surfaces, Some(&response(0.0, 0.0)));
        assert!((x[0] - Vec2::new(3.0, 0.0)).length() < 1e-5, "{}", x[0]);
        // Far away: untouched.
        let far = [Vec2::new(10.0, 10.0)];
        let mut y = far;
        collide_surfaces::<Dim2>(&mut y, &far, 1.0, &surfaces, Some(&response(0.0, 0.0)));
        assert_eq!(y, far);
    }
}
