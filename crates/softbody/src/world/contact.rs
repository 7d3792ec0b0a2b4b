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
