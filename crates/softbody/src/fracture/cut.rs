//! Cuts: a segment in 2D, a rectangular blade in 3D; every link that crosses one breaks.

use crate::dim::Dim;
use crate::error::Error;

/// A cut: in 2D a segment, in 3D a plane limited to a rectangle (a blade). A link breaks when the
/// segment between its two particles crosses it.
///
/// Both are a flat piece of a hyperplane: a point on it, its unit normal, and its half-extents
/// along its own axes within the plane (one axis in 2D, two in 3D).
///
/// ```
/// use softbody::{BodyBuilder, Builtin, Dim2};
/// use softbody::fracture::Cut;
/// let mut body = BodyBuilder::builtin(Builtin::Rectangle { width: 6, height: 3 }).unwrap().build().unwrap();
/// let knife = Cut::<Dim2>::segment([0.0, -50.0].into(), [0.0, 50.0].into()).unwrap();
/// assert_eq!(body.cut(&knife), 3 + 2 * 2); // three across, two diagonals between each two rows
/// let pieces = body.split();
/// assert_eq!((body.len(), pieces.len(), pieces[0].len()), (9, 1, 9));
/// ```
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Cut<D: Dim> {
    point: D::Vector,
    normal: D::Vector,
    axes: [D::Vector; 2],
    half: [f32; 2],
}

fn invalid(what: &str, message: impl Into<String>) -> Error {
    Error::InvalidValue {
        what: what.into(),
        index: 0,
        message: message.into(),
    }
}

fn finite<D: Dim>(what: &str, v: D::Vector) -> Result<(), Error> {
    if D::is_finite(v) {
        Ok(())
    } else {
        Err(invalid(what, "not a finite point"))
    }
}

impl<D: Dim> Cut<D> {
    /// A 2D cut along the segment from `from` to `to`.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] in 3D (give a [`Cut::blade`]), for points that are not finite, or
    /// for a segment of no length.
    pub fn segment(from: D::Vector, to: D::Vector) -> Result<Self, Error> {
        if D::N != 2 {
            return Err(invalid("cut", "a segment cuts in 2D; a 3D cut is a blade"));
        }
        finite::<D>("cut.from", from)?;
        finite::<D>("cut.to", to)?;
        let d = to - from;
        let len = D::length_squared(d).sqrt();
        if !(len > 0.0 && len.is_finite()) {
            return Err(invalid(
                "cut",
                "the segment has no length: `from` and `to` are the same point",
            ));
        }
        let u = d * (1.0 / len);
        let normal = D::from_slice(&[-D::component(u, 1), D::component(u, 0)]);
        Ok(Self {
            point: from + d * 0.5,
            normal,
            axes: [u, D::zero()],
            half: [0.5 * len, 0.0],
        })
    }

    /// A 3D blade: the rectangle through `point` with normal `normal`, of half-extents
    /// `half_size` along its own axes `u` and `v = normal × u`, where `u` is `normal × e` for the
    /// world axis `e` least aligned with the normal (x before y before z in ties).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] in 2D (give a [`Cut::segment`]), for a point or normal that is not
    /// finite, a normal of no length, or half-extents that are not positive and finite.
    pub fn blade(point: D::Vector, normal: D::Vector, half_size: [f32; 2]) -> Result<Self, Error> {
        if D::N != 3 {
            return Err(invalid("cut", "a blade cuts in 3D; a 2D cut is a segment"));
        }
        let n = Self::unit_normal(normal)?;
        let c = |a: usize| D::component(n, a).abs();
        let e = if c(0) <= c(1) && c(0) <= c(2) {
            0
        } else if c(1) <= c(2) {
            1
        } else {
            2
        };
        let mut axis = [0.0f32; 3];
        axis[e] = 1.0;
        Self::blade_along(
            point,
            normal,
            cross::<D>(n, D::from_slice(&axis)),
            half_size,
        )
    }

    /// A 3D blade as [`Cut::blade`], its first axis along `along` (made perpendicular to the
    /// normal): the knife of a view, whose `u` follows the line drawn on the screen.
    ///
    /// # Errors
    /// As [`Cut::blade`]; also when `along` is parallel to the normal.
    pub fn blade_along(
        point: D::Vector,
        normal: D::Vector,
        along: D::Vector,
        half_size: [f32; 2],
    ) -> Result<Self, Error> {
        if D::N != 3 {
            return Err(invalid("cut", "a blade cuts in 3D; a 2D cut is a segment"));
        }
        finite::<D>("cut.point", point)?;
        let n = Self::unit_normal(normal)?;
        if !half_size.iter().all(|h| h.is_finite() && *h > 0.0) {
            return Err(invalid(
                "cut.half_size",
                format!("{half_size:?}: half-extents must be positive and finite"),
            ));
        }
        let along = along - n * D::dot(along, n);
        let len = D::length_squared(along).sqrt();
        if !(len > 1e-6 && len.is_finite()) {
            return Err(invalid("cut", "the blade's axis lies along its normal"));
        }
        let u = along * (1.0 / len);
        let v = cross::<D>(n, u);
        Ok(Self {
            point,
            normal: n,
            axes: [u, v],
            half: half_size,
        })
    }

    fn unit_normal(normal: D::Vector) -> Result<D::Vector, Error> {
        finite::<D>("cut.normal", normal)?;
        let len = D::length_squared(normal).sqrt();
        if !(len > 0.0 && len.is_finite()) {
            return Err(invalid("cut.normal", "the normal has no length"));
        }
        Ok(normal * (1.0 / len))
    }

    /// A point on the cut (its centre).
    pub fn point(&self) -> D::Vector {
        self.point
    }

    /// Its unit normal.
    pub fn normal(&self) -> D::Vector {
        self.normal
    }

    /// Its axes within the plane (the second is zero in 2D) and half-extents along them.
    pub fn extent(&self) -> ([D::Vector; 2], [f32; 2]) {
        (self.axes, self.half)
    }

    /// Whether the segment from `a` to `b` crosses the cut (touching it counts).
    pub fn crosses(&self, a: D::Vector, b: D::Vector) -> bool {
        let sa = D::dot(a - self.point, self.normal);
        let sb = D::dot(b - self.point, self.normal);
        if sa * sb > 0.0 || (sa == 0.0 && sb == 0.0) {
            return false;
        }
        let t = sa / (sa - sb);
        let y = a + (b - a) * t - self.point;
        (0..D::N - 1).all(|k| D::dot(y, self.axes[k]).abs() <= self.half[k])
    }
}

/// `a × b` (3D only).
fn cross<D: Dim>(a: D::Vector, b: D::Vector) -> D::Vector {
    let c = |v: D::Vector, i: usize| D::component(v, i);
    D::from_slice(&[
        c(a, 1) * c(b, 2) - c(a, 2) * c(b, 1),
        c(a, 2) * c(b, 0) - c(a, 0) * c(b, 2),
        c(a, 0) * c(b, 1) - c(a, 1) * c(b, 0),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Dim2, Dim3};
    use glam::{Vec2, Vec3};

    #[test]
    fn a_segment_crosses_what_passes_between_its_ends() {
        let cut = Cut::<Dim2>::segment(Vec2::new(0.0, -1.0), Vec2::new(0.0, 1.0)).unwrap();
        assert!(cut.crosses(Vec2::new(-1.0, 0.0), Vec2::new(1.0, 0.5)));
        assert!(
            !cut.crosses(Vec2::new(-1.0, 3.0), Vec2::new(1.0, 3.0)),
            "past its end"
        );
        assert!(
            !cut.crosses(Vec2::new(0.5, 0.0), Vec2::new(1.0, 0.0)),
            "one side"
        );
        assert!(Cut::<Dim2>::segment(Vec2::ONE, Vec2::ONE).is_err());
        assert!(Cut::<Dim3>::segment(Vec3::ONE, Vec3::ZERO).is_err());
    }

    #[test]
    fn a_blade_crosses_within_its_rectangle() {
        let cut = Cut::<Dim3>::blade(Vec3::ZERO, Vec3::X, [1.0, 2.0]).unwrap();
        let (axes, _) = cut.extent();
        assert!(axes[0].dot(Vec3::X).abs() < 1e-6 && axes[1].dot(Vec3::X).abs() < 1e-6);
        assert!(cut.crosses(Vec3::new(-1.0, 0.1, 0.1), Vec3::new(1.0, 0.1, 0.1)));
        assert!(!cut.crosses(Vec3::new(-1.0, 5.0, 5.0), Vec3::new(1.0, 5.0, 5.0)));
        assert!(Cut::<Dim3>::blade(Vec3::ZERO, Vec3::ZERO, [1.0, 1.0]).is_err());
        assert!(Cut::<Dim3>::blade(Vec3::ZERO, Vec3::X, [0.0, 1.0]).is_err());
        assert!(Cut::<Dim3>::blade(Vec3::NAN, Vec3::X, [1.0, 1.0]).is_err());
    }
}
