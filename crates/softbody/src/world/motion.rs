//! Scripted paths of kinematic obstacles.

use crate::dim::Dim;
use crate::error::Error;

/// One key of a [`Motion::Keyframes`] path: where the obstacle is at `time`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Keyframe<D: Dim> {
    /// Seconds from the start of the path.
    pub time: f32,
    /// The obstacle's centre, world units.
    pub position: D::Vector,
    /// The obstacle's turn about the z axis, radians.
    pub angle: f32,
}

/// How an obstacle moves. A static obstacle never moves on its own, but a program (the app's
/// obstacle tool) may move it with [`Obstacle::move_to`](super::Obstacle::move_to); every motion
/// pushes bodies with its velocity.
#[derive(Clone, Debug, PartialEq, Default)]
pub enum Motion<D: Dim> {
    /// Stays where it is put.
    #[default]
    Static,
    /// Back and forth between the obstacle's start position and `to`, easing at both ends
    /// (`x(t) = a + (b − a)(1 − cos 2πt/T)/2`), once every `period` seconds.
    Line {
        /// The far end, world units.
        to: D::Vector,
        /// Seconds for a round trip.
        period: f32,
    },
    /// Around `centre` at the start position's distance from it, counter-clockwise in the x–y plane,
    /// once every `period` seconds (negative: clockwise).
    Circle {
        /// The centre of the circle, world units.
        centre: D::Vector,
        /// Seconds per turn.
        period: f32,
    },
    /// Straight lines between keys (times increasing from 0); after the last key the path holds
    /// still, or starts again when `repeat` is set.
    Keyframes {
        /// The keys, at least one.
        keys: Vec<Keyframe<D>>,
        /// Start again after the last key.
        repeat: bool,
    },
}

/// The most keys a keyframe path may have (each substep looks its segment up among them).
pub const MAX_KEYFRAMES: usize = 1 << 16;

impl<D: Dim> Motion<D> {
    /// Checks the motion's numbers.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming the motion's field: a non-finite point, a period that is zero
    /// or not finite, no keys (or more than [`MAX_KEYFRAMES`]), or key times that are not finite, start below 0 or decrease.
    pub fn validate(&self) -> Result<(), Error> {
        let bad = |what: &str, index: usize, message: &str| {
            Err(Error::InvalidValue {
                what: what.into(),
                index,
                message: message.into(),
            })
        };
        match self {
            Motion::Static => Ok(()),
            Motion::Line { to, period } => {
                if !D::is_finite(*to) {
                    return bad("motion.to", 0, "not a finite point");
                }
                if !(period.is_finite() && *period > 0.0) {
                    return bad("motion.period", 0, "must be a positive number of seconds");
                }
                Ok(())
            }
            Motion::Circle { centre, period } => {
                if !D::is_finite(*centre) {
                    return bad("motion.centre", 0, "not a finite point");
                }
                if !(period.is_finite() && *period != 0.0) {
                    return bad("motion.period", 0, "must be a non-zero number of seconds");
                }
                Ok(())
            }
            Motion::Keyframes { keys, .. } => {
                if keys.is_empty() {
                    return bad("motion.keys", 0, "a keyframe path needs at least one key");
                }
                if keys.len() > MAX_KEYFRAMES {
                    return Err(Error::TooLarge {
                        what: "motion.keys (keyframe count)".into(),
                        size: keys.len(),
                        limit: MAX_KEYFRAMES,
                    });
                }
                let mut last = 0.0f32;
                for (i, k) in keys.iter().enumerate() {
                    if !(k.time.is_finite() && k.time >= last) {
                        return bad(
                            "motion.keys",
                            i,
                            "key times must be finite, start at 0 or later and never decrease",
                        );
                    }
                    if !D::is_finite(k.position) || !k.angle.is_finite() {
                        return bad("motion.keys", i, "not a finite position or angle");
                    }
                    last = k.time;
                }
                Ok(())
            }
        }
    }

    /// Where the path puts an obstacle that starts at (`start`, `angle`), `t` seconds in: the
    /// position and the angle. `None` for [`Motion::Static`].
    pub fn pose_at(&self, start: D::Vector, angle: f32, t: f64) -> Option<(D::Vector, f32)> {
        use std::f64::consts::TAU;
        match self {
            Motion::Static => None,
            Motion::Line { to, period } => {
                let s = 0.5 * (1.0 - libm::cos(TAU * t / f64::from(*period)));
                Some((start + (*to - start) * s as f32, angle))
            }
            Motion::Circle { centre, period } => {
                let turn = (TAU * t / f64::from(*period)) as f32;
                let (r, _) = D::rotation_z(turn);
                Some((*centre + r * (start - *centre), angle))
            }
            Motion::Keyframes { keys, repeat } => {
                let end = f64::from(keys.last().map_or(0.0, |k| k.time));
                let t = if *repeat && end > 0.0 {
                    t.rem_euclid(end)
                } else {
                    t
                };
                let t = t as f32;
                let next = keys.iter().position(|k| k.time > t);
                Some(match next {
                    None => {
                        let k = keys[keys.len() - 1];
                        (k.position, k.angle)
                    }
                    Some(0) => (keys[0].position, keys[0].angle),
                    Some(i) => {
                        let (a, b) = (keys[i - 1], keys[i]);
                        let s = (t - a.time) / (b.time - a.time);
                        (
                            a.position + (b.position - a.position) * s,
                            a.angle + (b.angle - a.angle) * s,
                        )
                    }
                })
            }
        }
    }
}
