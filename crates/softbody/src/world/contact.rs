//! Contacts of particles with walls and obstacles.
//!
//! # Design
//!
//! Contacts are resolved on the predicted positions, position-based: a particle closer to a
//! surface than its radius is pushed out along the normal. Each push is recorded in the body's
//! [`PatchSum`] for that surface (one per wall side, one per obstacle): the normal impulse it
//! stands for, where, along which normal, and how far the surface itself moved there (a kinematic
//! obstacle). Friction and restitution are not applied here, particle by particle, but by the
//! contact response (`world::contact_response`), to the body as a whole: a particle's own push
//! carries only its own weight, while the patch's carries the whole body's.
//!
//! After the shape-matching goals have pulled the particles, a second pass pushes them out again,
//! so that nothing ends a step inside a wall or obstacle; those pushes (the weight of the rows
//! above, passed down through the goals) are recorded too.

use crate::dim::Dim;

use super::contact_patch::{PatchSum, part, parts};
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

/// Which pass over the surfaces this is.
#[derive(Copy, Clone, Debug)]
pub(crate) enum Pass {
    /// The first, on the predicted positions: incoming speeds above `threshold` are recorded for
    /// restitution.
    Predicted {
        /// The substep, seconds.
        h: f32,
        /// Incoming normal speeds up to this are resting contact (world units/s).
        threshold: f32,
    },
    /// The second, after the goals' pull: pushes only.
    Settled,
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

    /// Surfaces a body can touch: the `2N` wall sides (side `2k` the low one of axis `k`, `2k + 1`
    /// the high one), then the obstacles.
    pub(crate) fn count(&self) -> usize {
        2 * D::N + self.obstacles.len()
    }
}

/// Pushes particles of radius `r` out of the walls and obstacles, recording each push in
/// `patches[surface × parts + part]` (see [`Surfaces::count`], [`part`]), the parts taken about
/// `centre`, the body's centre. `masses` are the particles' masses (`None`: 1).
#[allow(clippy::too_many_arguments)]
pub(crate) fn collide_surfaces<D: Dim>(
    positions: &mut [D::Vector],
    previous: &[D::Vector],
    masses: Option<&[f32]>,
    r: f32,
    centre: D::Vector,
    surfaces: &Surfaces<'_, D>,
    pass: Pass,
    patches: &mut [PatchSum<D>],
) {
    let bounds = surfaces.bounds;
    let zero = D::zero();
    let walls = 2 * D::N;
    let parts = parts::<D>();
    for (i, (p, &x0)) in positions.iter_mut().zip(previous).enumerate() {
        let m = masses.map_or(1.0, |m| f64::from(m[i]));
        let mut push = |p: &mut D::Vector, n: D::Vector, pen: f32, u: D::Vector, slot: usize| {
            let (q, reach) = part::<D>(*p - centre, n);
            let patch = &mut patches[slot * parts + q];
            if let Pass::Predicted { h, threshold } = pass {
                let incoming = -D::dot(*p - x0 - u, n) / h;
                if incoming > threshold {
                    patch.add_fast(m, f64::from(incoming));
                }
            }
            *p += n * pen;
            patch.add_push(m * f64::from(pen), *p, reach, n, u);
        };
        if let Some(b) = bounds {
            for k in 0..D::N {
                let c = D::component(*p, k);
                let lo = D::component(b.min, k) + r;
                let hi = D::component(b.max, k) - r;
                let (pen, s, side) = if c < lo {
                    (lo - c, 1.0, 0)
                } else if c > hi {
                    (c - hi, -1.0, 1)
                } else {
                    continue;
                };
                let mut comps = [0.0f32; 3];
                comps[k] = s;
                push(p, D::from_slice(&comps), pen, zero, 2 * k + side);
            }
        }
        for (j, (obstacle, o)) in surfaces.obstacles.iter().zip(surfaces.frames).enumerate() {
            let reach = o.radius + r;
            if D::length_squared(*p - o.centre) >= reach * reach {
                continue;
            }
            let (d, n) = o.to.distance(obstacle.shape(), *p);
            if d >= r {
                continue;
            }
            // The obstacle's point now at p was at `from`'s image of the same local point.
            let u = *p - o.from.world_of(o.to.local_of(*p));
            push(p, n, r - d, u, walls + j);
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

    use glam::{DVec2, Vec2};

    use super::*;
    use crate::Dim2;
    use crate::world::Shape;

    fn floor() -> Bounds<Dim2> {
        Bounds::new(Vec2::new(-100.0, 0.0), Vec2::new(100.0, 100.0)).unwrap()
    }

    fn walls<'a>(bounds: &'a Bounds<Dim2>) -> Surfaces<'a, Dim2> {
        Surfaces {
            bounds: Some(bounds),
            obstacles: &[],
            frames: &[],
        }
    }

    fn patches(s: &Surfaces<'_, Dim2>) -> Vec<PatchSum<Dim2>> {
        vec![PatchSum::default(); s.count() * parts::<Dim2>()]
    }

    const FIRST: Pass = Pass::Predicted {
        h: 0.1,
        threshold: 1.0,
    };

    #[test]
    fn a_particle_in_a_wall_is_pushed_out_to_its_radius_and_the_push_recorded() {
        let bounds = floor();
        let s = walls(&bounds);
        let mut out = patches(&s);
        let mut x = [Vec2::new(3.0, -0.5)];
        let x0 = [Vec2::new(3.0, 0.5)];
        collide_surfaces::<Dim2>(
            &mut x,
            &x0,
            Some(&[2.0]),
            1.0,
            Vec2::ZERO,
            &s,
            Pass::Settled,
            &mut out,
        );
        assert_eq!(x[0], Vec2::new(3.0, 1.0));
        // The floor is the low side of y: surface 2. Mass 2 pushed by 1.5.
        let floor = out[2 * 2 + 1];
        assert!((floor.push - 3.0).abs() < 1e-12);
        assert!((floor.normal / floor.push - DVec2::Y).length() < 1e-12);
        assert!((floor.at / floor.push - DVec2::new(3.0, 1.0)).length() < 1e-6);
        assert_eq!(floor.fast_mass, 0.0, "the settled pass records no speed");
        assert!(out.iter().enumerate().all(|(k, p)| k == 5 || p.is_empty()));
    }

    #[test]
    fn fast_contacts_record_their_incoming_speed_and_slow_ones_do_not() {
        let bounds = floor();
        let s = walls(&bounds);
        let mut out = patches(&s);
        // Came down 4 units in a substep of 0.1 s: 40 units/s, far above the threshold; the other
        // 0.05 units, 0.5 units/s, below it.
        let x0 = [Vec2::new(0.0, 3.0), Vec2::new(5.0, 1.0)];
        let mut x = [Vec2::new(0.0, -1.0), Vec2::new(5.0, 0.95)];
        collide_surfaces::<Dim2>(&mut x, &x0, None, 1.0, Vec2::ZERO, &s, FIRST, &mut out);
        let floor = out[2 * 2 + 1];
        assert!((floor.fast_mass - 1.0).abs() < 1e-12);
        assert!(
            (floor.fast_speed - 40.0).abs() < 1e-4,
            "{}",
            floor.fast_speed
        );
        assert!((floor.push - 2.05).abs() < 1e-5, "{}", floor.push);
        assert!(x.iter().all(|p| p.y >= 1.0 - 1e-6), "never left inside");
    }

    #[test]
    fn a_moving_obstacle_pushes_a_resting_particle_and_records_its_own_motion() {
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
        let mut out = patches(&surfaces);
        // A particle resting against the ball's right side; the ball moved right by 1 into it.
        let x0 = [Vec2::new(2.0, 0.0)];
        let mut x = x0;
        collide_surfaces::<Dim2>(
            &mut x,
            &x0,
            None,
            1.0,
            Vec2::ZERO,
            &surfaces,
            FIRST,
            &mut out,
        );
        assert!((x[0] - Vec2::new(3.0, 0.0)).length() < 1e-5, "{}", x[0]);
        let ball = out[4 * 2 + 1];
        assert!(
            (ball.carried / ball.push - DVec2::X).length() < 1e-5,
            "{:?}",
            ball.carried
        );
        // The particle came in at the ball's speed relative to it: 10 units/s.
        assert!((ball.fast_speed - 10.0).abs() < 1e-3);
        // Far away: untouched.
        let far = [Vec2::new(10.0, 10.0)];
        let mut y = far;
        let mut none = patches(&surfaces);
        collide_surfaces::<Dim2>(
            &mut y,
            &far,
            None,
            1.0,
            Vec2::ZERO,
            &surfaces,
            FIRST,
            &mut none,
        );
        assert_eq!(y, far);
        assert!(none.iter().all(PatchSum::is_empty));
    }
}
