//! Rigid obstacles: shapes, their placement, and the signed distance a contact needs.
//!
//! # Design
//!
//! A contact needs, for a point, the signed distance to the obstacle's surface (negative inside)
//! and the outward normal there. Each shape computes both in its own frame — centred on the
//! obstacle, turned by its angle — from which the world frame's are one rotation away. Shapes are
//! written over [`Dim`]: a ball is a circle in 2D, a cuboid a box, a capsule a segment with a radius;
//! only the convex polygon is 2D alone.

use crate::dim::Dim;
use crate::error::Error;

use super::motion::Motion;

/// The largest obstacle size (radius, half-extent, half-length), world units.
pub const MAX_OBSTACLE_SIZE: f32 = 1.0e7;

/// The most corners a convex polygon may have (every contact test visits each edge).
pub const MAX_POLYGON_VERTICES: usize = 1024;

/// An obstacle's shape, in its own frame (centred on the obstacle's position, before its turn).
#[derive(Clone, Debug, PartialEq)]
pub enum Shape<D: Dim> {
    /// A circle (a sphere in 3D) of `radius`.
    Ball {
        /// World units, positive.
        radius: f32,
    },
    /// A box of half-extents `half` along the obstacle's own axes (axis-aligned at angle 0, rotated
    /// otherwise).
    Cuboid {
        /// Half the width, height (and depth), world units, each positive.
        half: D::Vector,
    },
    /// The points within `radius` of a segment of length `2 × half_length` along the obstacle's own
    /// x axis.
    Capsule {
        /// Half the segment's length, world units, at least 0.
        half_length: f32,
        /// World units, positive.
        radius: f32,
    },
    /// A convex polygon (2D only), vertices counter-clockwise around the obstacle's position, with
    /// the outward normal of each edge (edge `i` runs from vertex `i` to vertex `i + 1`).
    Convex {
        /// The corners, world units relative to the obstacle's position.
        vertices: Vec<D::Vector>,
        /// Outward unit normals, one per edge.
        normals: Vec<D::Vector>,
    },
}

impl<D: Dim> Shape<D> {
    /// A circle or sphere.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] unless the radius is positive, finite and at most
    /// [`MAX_OBSTACLE_SIZE`].
    pub fn ball(radius: f32) -> Result<Self, Error> {
        check_size("shape.radius", 0, radius, false)?;
        Ok(Shape::Ball { radius })
    }

    /// A box of half-extents `half`.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming the axis of a half-extent that is not positive and finite.
    pub fn cuboid(half: D::Vector) -> Result<Self, Error> {
        for k in 0..D::N {
            check_size("shape.half_extents", k, D::component(half, k), false)?;
        }
        Ok(Shape::Cuboid { half })
    }

    /// A capsule: a segment of half-length `half_length` along the local x axis, thickened by
    /// `radius`.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a negative half-length or a radius that is not positive.
    pub fn capsule(half_length: f32, radius: f32) -> Result<Self, Error> {
        check_size("shape.half_length", 0, half_length, true)?;
        check_size("shape.radius", 0, radius, false)?;
        Ok(Shape::Capsule {
            half_length,
            radius,
        })
    }

    /// A convex polygon from its corners (relative to the obstacle's position), in either turning
    /// order; collinear corners are allowed.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] in 3D, for fewer than 3 corners, a non-finite corner, a repeated
    /// corner, a polygon that is not convex or has no area; [`Error::TooLarge`] past
    /// [`MAX_POLYGON_VERTICES`] corners.
    pub fn convex_polygon(mut vertices: Vec<D::Vector>) -> Result<Self, Error> {
        let bad = |index: usize, message: &str| {
            Err(Error::InvalidValue {
                what: "shape.vertices".into(),
                index,
                message: message.into(),
            })
        };
        if D::N != 2 {
            return bad(0, "convex polygons are 2D only");
        }
        if vertices.len() < 3 {
            return bad(vertices.len(), "a polygon needs at least 3 corners");
        }
        if vertices.len() > MAX_POLYGON_VERTICES {
            return Err(Error::TooLarge {
                what: "shape.vertices (corner count)".into(),
                size: vertices.len(),
                limit: MAX_POLYGON_VERTICES,
            });
        }
        if let Some(i) = vertices.iter().position(|&v| !D::is_finite(v)) {
            return bad(i, "not a finite point");
        }
        let cross = |a: D::Vector, b: D::Vector| {
            D::component(a, 0) * D::component(b, 1) - D::component(a, 1) * D::component(b, 0)
        };
        let n = vertices.len();
        let area: f32 = (0..n)
            .map(|i| cross(vertices[i], vertices[(i + 1) % n]))
            .sum();
        let extent = vertices
            .iter()
            .map(|&v| D::length_squared(v))
            .fold(0.0f32, f32::max);
        if area.is_nan() || area.abs() <= 1e-6 * extent {
            return bad(0, "the polygon has no area");
        }
        if area < 0.0 {
            vertices.reverse();
        }
        let mut normals = Vec::with_capacity(n);
        for i in 0..n {
            let (a, b, c) = (vertices[i], vertices[(i + 1) % n], vertices[(i + 2) % n]);
            let e = b - a;
            let len = D::length_squared(e).sqrt();
            if len.is_nan() || len <= 0.0 {
                return bad((i + 1) % n, "a corner repeats the one before it");
            }
            if cross(e, c - b) < -1e-6 * len * D::length_squared(c - b).sqrt() {
                return bad((i + 1) % n, "the polygon is not convex at this corner");
            }
            let mut comps = [0.0f32; 3];
            comps[0] = D::component(e, 1) / len;
            comps[1] = -D::component(e, 0) / len;
            normals.push(D::from_slice(&comps));
        }
        for &v in &vertices {
            check_size("shape.vertices", 0, D::length_squared(v).sqrt(), true)?;
        }
        Ok(Shape::Convex { vertices, normals })
    }

    /// The radius of a ball around the obstacle's position that holds the whole shape.
    pub fn bounding_radius(&self) -> f32 {
        match self {
            Shape::Ball { radius } => *radius,
            Shape::Cuboid { half } => D::length_squared(*half).sqrt(),
            Shape::Capsule {
                half_length,
                radius,
            } => half_length + radius,
            Shape::Convex { vertices, .. } => vertices
                .iter()
                .map(|&v| D::length_squared(v))
                .fold(0.0f32, f32::max)
                .sqrt(),
        }
    }

    /// A short name: `circle`, `box`, `capsule`, `polygon`.
    pub fn name(&self) -> &'static str {
        match self {
            Shape::Ball { .. } => "circle",
            Shape::Cuboid { .. } => "box",
            Shape::Capsule { .. } => "capsule",
            Shape::Convex { .. } => "polygon",
        }
    }

    /// The signed distance from the surface to `p` (in the shape's frame; negative inside) and the
    /// outward unit normal at the nearest surface point. At the exact centre of a ball or on a
    /// capsule's segment, where no direction is preferred, the normal is the frame's y axis.
    pub fn distance(&self, p: D::Vector) -> (f32, D::Vector) {
        let up = axis::<D>(1, 1.0);
        match self {
            Shape::Ball { radius } => {
                let l = D::length_squared(p).sqrt();
                let n = if l > 0.0 { p * (1.0 / l) } else { up };
                (l - radius, n)
            }
            Shape::Cuboid { half } => {
                let mut outside = [0.0f32; 3];
                let mut any_outside = false;
                let (mut best, mut best_k) = (f32::NEG_INFINITY, 0);
                for (k, o) in outside.iter_mut().enumerate().take(D::N) {
                    let c = D::component(p, k);
                    let q = c.abs() - D::component(*half, k);
                    if q > 0.0 {
                        *o = q.copysign(c);
                        any_outside = true;
                    }
                    if q > best {
                        best = q;
                        best_k = k;
                    }
                }
                if any_outside {
                    let o = D::from_slice(&outside);
                    let l = D::length_squared(o).sqrt();
                    (l, o * (1.0 / l))
                } else {
                    let s = if D::component(p, best_k) < 0.0 {
                        -1.0
                    } else {
                        1.0
                    };
                    (best, axis::<D>(best_k, s))
                }
            }
            Shape::Capsule {
                half_length,
                radius,
            } => {
                let x = D::component(p, 0).clamp(-half_length, *half_length);
                let d = p - axis::<D>(0, x);
                let l = D::length_squared(d).sqrt();
                let n = if l > 0.0 { d * (1.0 / l) } else { up };
                (l - radius, n)
            }
            Shape::Convex { vertices, normals } => {
                let (mut best, mut best_i) = (f32::NEG_INFINITY, 0);
                for (i, (&v, &n)) in vertices.iter().zip(normals).enumerate() {
                    let s = D::dot(n, p - v);
                    if s > best {
                        best = s;
                        best_i = i;
                    }
                }
                if best <= 0.0 {
                    return (best, normals[best_i]);
                }
                // Outside: the nearest point of the boundary.
                let mut nearest = (f32::INFINITY, up);
                for i in 0..vertices.len() {
                    let (a, b) = (vertices[i], vertices[(i + 1) % vertices.len()]);
                    let e = b - a;
                    let t = (D::dot(p - a, e) / D::length_squared(e)).clamp(0.0, 1.0);
                    let d = p - (a + e * t);
                    let l2 = D::length_squared(d);
                    if l2 < nearest.0 {
                        nearest = (l2, d);
                    }
                }
                let l = nearest.0.sqrt();
                if l > 0.0 {
                    (l, nearest.1 * (1.0 / l))
                } else {
                    (0.0, normals[best_i])
                }
            }
        }
    }
}

/// The unit vector along axis `k`, times `s`.
fn axis<D: Dim>(k: usize, s: f32) -> D::Vector {
    let mut c = [0.0f32; 3];
    c[k.min(D::N - 1)] = s;
    D::from_slice(&c)
}

/// `Ok` when `finite`, else [`Error::InvalidValue`] naming `what`.
fn finite_or(what: &str, finite: bool, message: &str) -> Result<(), Error> {
    if finite {
        Ok(())
    } else {
        Err(Error::InvalidValue {
            what: what.into(),
            index: 0,
            message: message.into(),
        })
    }
}

fn check_size(what: &str, index: usize, v: f32, zero_ok: bool) -> Result<(), Error> {
    let ok = v.is_finite() && v <= MAX_OBSTACLE_SIZE && if zero_ok { v >= 0.0 } else { v > 0.0 };
    if ok {
        Ok(())
    } else {
        Err(Error::InvalidValue {
            what: what.into(),
            index,
            message: format!(
                "{v} is not a valid size (expected a finite number {} and at most {MAX_OBSTACLE_SIZE})",
                if zero_ok { "≥ 0" } else { "> 0" }
            ),
        })
    }
}

/// A rigid obstacle: a shape at a position and angle, static or moving along a [`Motion`].
///
/// ```
/// use softbody::{Dim2, world::{Obstacle, Shape}};
/// let floor = Obstacle::<Dim2>::new(Shape::cuboid([200.0, 10.0].into()).unwrap(), [0.0, -10.0].into())
///     .unwrap();
/// let (d, n) = floor.distance([0.0, 5.0].into());
/// assert_eq!((d, n), (5.0, [0.0, 1.0].into()));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Obstacle<D: Dim> {
    shape: Shape<D>,
    /// Where it started (the origin of its motion).
    start: (D::Vector, f32),
    /// Where it is now.
    position: D::Vector,
    angle: f32,
    motion: Motion<D>,
    /// Whether it is a blade: the links of bodies it passes through break.
    cuts: bool,
    /// Where the world's last substep left it (it travels from here to `position`).
    pub(crate) simulated: (D::Vector, f32),
}

impl<D: Dim> Obstacle<D> {
    /// A static obstacle at `position`, not turned.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a non-finite position.
    pub fn new(shape: Shape<D>, position: D::Vector) -> Result<Self, Error> {
        finite_or("position", D::is_finite(position), "not a finite point")?;
        Ok(Self {
            shape,
            start: (position, 0.0),
            position,
            angle: 0.0,
            motion: Motion::Static,
            cuts: false,
            simulated: (position, 0.0),
        })
    }

    /// A blade (`true`): every link of a body that it passes through breaks (see
    /// [`Body::set_fracture`](crate::Body::set_fracture)); it pushes particles like any obstacle.
    pub fn with_cuts(mut self, cuts: bool) -> Self {
        self.cuts = cuts;
        self
    }

    /// Whether it is a blade.
    pub fn cuts(&self) -> bool {
        self.cuts
    }

    /// Makes it a blade or not.
    pub fn set_cuts(&mut self, cuts: bool) {
        self.cuts = cuts;
    }

    /// Whether the segment from `a` to `b` passes through it: the segment's deepest point is
    /// inside and is not one of its ends (a particle pressed a little into a surface does not cut
    /// its own links). Shapes are convex, so their signed distance along a segment has one
    /// minimum, found by golden-section search.
    pub fn separates(&self, a: D::Vector, b: D::Vector) -> bool {
        let d = b - a;
        let c = self.position;
        let len2 = D::length_squared(d);
        let t = if len2 > 0.0 {
            (D::dot(c - a, d) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let r = self.shape.bounding_radius();
        if D::length_squared(a + d * t - c) > r * r {
            return false;
        }
        let sd = |t: f32| self.distance(a + d * t).0;
        const PHI: f32 = 0.618_034;
        let (mut lo, mut hi) = (0.0f32, 1.0f32);
        let mut x1 = hi - PHI * (hi - lo);
        let mut x2 = lo + PHI * (hi - lo);
        let (mut f1, mut f2) = (sd(x1), sd(x2));
        for _ in 0..24 {
            if f1 < f2 {
                hi = x2;
                x2 = x1;
                f2 = f1;
                x1 = hi - PHI * (hi - lo);
                f1 = sd(x1);
            } else {
                lo = x1;
                x1 = x2;
                f1 = f2;
                x2 = lo + PHI * (hi - lo);
                f2 = sd(x2);
            }
        }
        let (t, f) = if f1 < f2 { (x1, f1) } else { (x2, f2) };
        f < 0.0 && f < sd(0.0) && f < sd(1.0) && t > 1e-3 && t < 1.0 - 1e-3
    }

    /// Turned by `angle` radians counter-clockwise.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a non-finite angle.
    pub fn with_angle(mut self, angle: f32) -> Result<Self, Error> {
        finite_or("angle", angle.is_finite(), "not a finite angle")?;
        self.angle = angle;
        self.start.1 = angle;
        self.simulated.1 = angle;
        Ok(self)
    }

    /// Moving along `motion` from its position at time 0.
    ///
    /// # Errors
    /// As [`Motion::validate`].
    pub fn with_motion(mut self, motion: Motion<D>) -> Result<Self, Error> {
        motion.validate()?;
        self.motion = motion;
        Ok(self)
    }

    /// Where its motion starts: the position and angle it was made with.
    pub fn start(&self) -> (D::Vector, f32) {
        self.start
    }

    /// The shape.
    pub fn shape(&self) -> &Shape<D> {
        &self.shape
    }

    /// The centre now, world units.
    pub fn position(&self) -> D::Vector {
        self.position
    }

    /// The angle now, radians.
    pub fn angle(&self) -> f32 {
        self.angle
    }

    /// The motion.
    pub fn motion(&self) -> &Motion<D> {
        &self.motion
    }

    /// True unless it is [`Motion::Static`].
    pub fn is_scripted(&self) -> bool {
        !matches!(self.motion, Motion::Static)
    }

    /// Moves the obstacle to `position` (for an interactive tool). Over the next world step the
    /// obstacle travels there, pushing what is in its way with that velocity. A scripted obstacle
    /// is taken off its path and becomes static.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a non-finite position; the obstacle is unchanged.
    pub fn move_to(&mut self, position: D::Vector) -> Result<(), Error> {
        finite_or("position", D::is_finite(position), "not a finite point")?;
        self.motion = Motion::Static;
        self.position = position;
        Ok(())
    }

    /// Where the obstacle is at time `t` (seconds) on its path; `None` for a static one.
    pub(crate) fn path_pose(&self, t: f64) -> Option<(D::Vector, f32)> {
        self.motion.pose_at(self.start.0, self.start.1, t)
    }

    /// Where it should be after the next substep of `substeps_left`: on its path at `t`, or a
    /// share of the way to where it was put.
    pub(crate) fn next_pose(&self, t: f64, substeps_left: u32) -> (D::Vector, f32) {
        match self.path_pose(t) {
            Some(p) => p,
            None => {
                let (p, a) = self.simulated;
                let s = 1.0 / substeps_left.max(1) as f32;
                (p + (self.position - p) * s, a + (self.angle - a) * s)
            }
        }
    }

    /// How far a point of the obstacle travels from `from` to `to`, at most.
    pub(crate) fn travel(&self, from: (D::Vector, f32), to: (D::Vector, f32)) -> f32 {
        D::length_squared(to.0 - from.0).sqrt()
            + (to.1 - from.1).abs() * self.shape.bounding_radius()
    }

    /// Puts it at `pose` at the end of a substep.
    pub(crate) fn arrive(&mut self, pose: (D::Vector, f32)) {
        self.simulated = pose;
        if self.is_scripted() {
            self.position = pose.0;
            self.angle = pose.1;
        }
    }

    /// Turns the obstacle to `angle` radians (for an interactive tool), like
    /// [`Obstacle::move_to`].
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a non-finite angle; the obstacle is unchanged.
    pub fn turn_to(&mut self, angle: f32) -> Result<(), Error> {
        finite_or("angle", angle.is_finite(), "not a finite angle")?;
        self.motion = Motion::Static;
        self.angle = angle;
        Ok(())
    }

    /// The signed distance of world point `p` from the surface (negative inside) and the outward
    /// normal, at the obstacle's current position.
    pub fn distance(&self, p: D::Vector) -> (f32, D::Vector) {
        let frame = Frame::<D>::new(self.position, self.angle);
        frame.distance(&self.shape, p)
    }

    /// True when world point `p` is inside the shape.
    pub fn contains(&self, p: D::Vector) -> bool {
        self.distance(p).0 < 0.0
    }
}

/// An obstacle's placement for one substep: position and rotation both ways.
#[derive(Copy, Clone, Debug)]
pub(crate) struct Frame<D: Dim> {
    pub position: D::Vector,
    pub rotation: D::Matrix,
    pub inverse: D::Matrix,
}

impl<D: Dim> Frame<D> {
    pub(crate) fn new(position: D::Vector, angle: f32) -> Self {
        let (rotation, inverse) = D::rotation_z(angle);
        Self {
            position,
            rotation,
            inverse,
        }
    }

    /// The obstacle's frame coordinates of world point `p`.
    #[inline]
    pub(crate) fn local_of(&self, p: D::Vector) -> D::Vector {
        self.inverse * (p - self.position)
    }

    /// World coordinates of the frame's point `l`.
    #[inline]
    pub(crate) fn world_of(&self, l: D::Vector) -> D::Vector {
        self.rotation * l + self.position
    }

    #[inline]
    pub(crate) fn distance(&self, shape: &Shape<D>, p: D::Vector) -> (f32, D::Vector) {
        let (d, n) = shape.distance(self.local_of(p));
        (d, self.rotation * n)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

    use glam::{Vec2, Vec3};

    use super::*;
    use crate::{Dim2, Dim3};

    /// The signed distance at `p` is `d` and its normal is a unit vector along `n`.
    fn check<D: Dim>(shape: &Shape<D>, p: D::Vector, d: f32, n: D::Vector) {
        let (got, normal) = shape.distance(p);
        assert!((got - d).abs() < 1e-4, "distance {got}, expected {d}");
        assert!(
            (D::length_squared(normal) - 1.0).abs() < 1e-4,
            "unit normal"
        );
        assert!(
            D::length_squared(normal - n) < 1e-6,
            "normal along the expected one"
        );
    }

    #[test]
    fn signed_distances_of_every_shape_in_2d() {
        let ball = Shape::<Dim2>::ball(2.0).unwrap();
        check(&ball, Vec2::new(5.0, 0.0), 3.0, Vec2::X);
        check(&ball, Vec2::new(0.0, -1.5), -0.5, -Vec2::Y);
        let cuboid = Shape::<Dim2>::cuboid(Vec2::new(3.0, 1.0)).unwrap();
        check(&cuboid, Vec2::new(0.0, 4.0), 3.0, Vec2::Y);
        check(&cuboid, Vec2::new(-5.0, 0.5), 2.0, -Vec2::X);
        // Outside a corner: the distance to the corner, along the diagonal.
        check(&cuboid, Vec2::new(6.0, 5.0), 5.0, Vec2::new(3.0, 4.0) / 5.0);
        // Inside: the nearest face.
        check(&cuboid, Vec2::new(2.5, 0.0), -0.5, Vec2::X);
        let capsule = Shape::<Dim2>::capsule(4.0, 1.0).unwrap();
        check(&capsule, Vec2::new(0.0, 3.0), 2.0, Vec2::Y);
        check(&capsule, Vec2::new(7.0, 0.0), 2.0, Vec2::X);
        check(&capsule, Vec2::new(2.0, -0.25), -0.75, -Vec2::Y);
        let triangle = Shape::<Dim2>::convex_polygon(vec![
            Vec2::new(-2.0, -1.0),
            Vec2::new(2.0, -1.0),
            Vec2::new(0.0, 3.0),
        ])
        .unwrap();
        check(&triangle, Vec2::new(0.0, -4.0), 3.0, -Vec2::Y);
        check(&triangle, Vec2::new(0.0, -0.5), -0.5, -Vec2::Y);
        // Beyond a vertex: the distance to the vertex.
        check(&triangle, Vec2::new(0.0, 5.0), 2.0, Vec2::Y);
    }

    #[test]
    fn signed_distances_in_3d() {
        let ball = Shape::<Dim3>::ball(1.0).unwrap();
        check(&ball, Vec3::new(0.0, 0.0, 3.0), 2.0, Vec3::Z);
        let cuboid = Shape::<Dim3>::cuboid(Vec3::new(1.0, 2.0, 3.0)).unwrap();
        check(&cuboid, Vec3::new(0.0, 0.0, -5.0), 2.0, -Vec3::Z);
        check(&cuboid, Vec3::new(0.0, 1.75, 0.0), -0.25, Vec3::Y);
        let capsule = Shape::<Dim3>::capsule(2.0, 0.5).unwrap();
        check(&capsule, Vec3::new(1.0, 0.0, 2.5), 2.0, Vec3::Z);
    }

    #[test]
    fn a_turned_obstacle_measures_in_its_own_frame() {
        // A long thin box turned upright: a point above its centre is near its end.
        let bar = Obstacle::<Dim2>::new(
            Shape::cuboid(Vec2::new(5.0, 0.5)).unwrap(),
            Vec2::new(10.0, 0.0),
        )
        .unwrap()
        .with_angle(std::f32::consts::FRAC_PI_2)
        .unwrap();
        let (d, n) = bar.distance(Vec2::new(10.0, 7.0));
        assert!((d - 2.0).abs() < 1e-4, "{d}");
        assert!((n - Vec2::Y).length() < 1e-4, "{n}");
        let (d, n) = bar.distance(Vec2::new(12.0, 0.0));
        assert!((d - 1.5).abs() < 1e-4, "{d}");
        assert!((n - Vec2::X).length() < 1e-4, "{n}");
        assert!(bar.contains(Vec2::new(10.2, 4.0)));
        assert!(!bar.contains(Vec2::new(11.0, 0.0)));
    }
}
