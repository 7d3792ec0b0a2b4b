//! Two dimensions, on glam's `Vec2` / `DVec2` / `DMat2`.

use glam::{DMat2, DVec2, Mat2, Vec2};

use super::dim_trait::{Dim, MAX_QUAD_TERMS};

/// The plane. Rotations are angles in radians, counter-clockwise (x towards y).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct Dim2;

/// Below this squared length (in world units²) an offset has no usable direction.
const MIN_DIRECTION_LENGTH_SQUARED: f64 = 1e-18;

impl Dim for Dim2 {
    const N: usize = 2;
    const QUAD_TERMS: usize = 5;
    const NAME: &'static str = "2D";

    type Vector = Vec2;
    type Matrix = Mat2;
    type DVector = DVec2;
    type DMatrix = DMat2;
    type Rotation = f32;
    type RotationSum = DVec2;

    #[inline]
    fn zero() -> Vec2 {
        Vec2::ZERO
    }
    #[inline]
    fn from_slice(c: &[f32]) -> Vec2 {
        Vec2::new(c[0], c[1])
    }
    #[inline]
    fn component(v: Vec2, i: usize) -> f32 {
        v[i]
    }
    #[inline]
    fn dot(a: Vec2, b: Vec2) -> f32 {
        a.dot(b)
    }
    #[inline]
    fn is_finite(v: Vec2) -> bool {
        v.is_finite()
    }
    #[inline]
    fn widen(v: Vec2) -> DVec2 {
        v.as_dvec2()
    }
    #[inline]
    fn narrow(v: DVec2) -> Vec2 {
        v.as_vec2()
    }
    #[inline]
    fn narrow_matrix(m: DMat2) -> Mat2 {
        m.as_mat2()
    }
    #[inline]
    fn dfrom_slice(c: &[f64]) -> DVec2 {
        DVec2::new(c[0], c[1])
    }
    #[inline]
    fn dcomponent(v: DVec2, i: usize) -> f64 {
        v[i]
    }
    fn dmat_zero() -> DMat2 {
        DMat2::ZERO
    }
    fn dmat_identity() -> DMat2 {
        DMat2::IDENTITY
    }
    fn dmat_get(m: DMat2, r: usize, c: usize) -> f64 {
        m.col(c)[r]
    }
    fn dmat_from_fn(mut f: impl FnMut(usize, usize) -> f64) -> DMat2 {
        DMat2::from_cols(DVec2::new(f(0, 0), f(1, 0)), DVec2::new(f(0, 1), f(1, 1)))
    }
    #[inline]
    fn outer(a: DVec2, b: DVec2) -> DMat2 {
        DMat2::from_cols(a * b.x, a * b.y)
    }
    fn determinant(m: DMat2) -> f64 {
        m.determinant()
    }
    fn dmat_transpose(m: DMat2) -> DMat2 {
        m.transpose()
    }
    fn dmat_inverse_unchecked(m: DMat2) -> DMat2 {
        m.inverse()
    }
    fn inverse_inertia(k: DMat2) -> DMat2 {
        let trace = k.x_axis.x + k.y_axis.y;
        if trace > 0.0 && trace.is_finite() {
            DMat2::from_diagonal(DVec2::splat(1.0 / trace))
        } else {
            DMat2::ZERO
        }
    }
    fn spin(inverse_inertia: DMat2, l: DMat2) -> DMat2 {
        // l = [[0, L], [−L, 0]] with L = Σ m (r × v); ω = L / I; Ω = [[0, −ω], [ω, 0]].
        let w = l.y_axis.x * inverse_inertia.x_axis.x;
        DMat2::from_cols(DVec2::new(0.0, w), DVec2::new(-w, 0.0))
    }
    fn rotation_z(angle: f32) -> (Mat2, Mat2) {
        let r = Mat2::from_angle(angle);
        (r, r.transpose())
    }

    fn optimal_rotation(apq: DMat2, previous: f32) -> f32 {
        // With p = x − c, Apq = Σ m p qᵀ. The best angle θ maximises Σ m p·(R q), which is
        // cos θ · Σ m q·p + sin θ · Σ m q×p; so θ = atan2(Σ q×p, Σ q·p). This is a proper rotation
        // by construction, whatever the sign of det(Apq).
        let dot = apq.x_axis.x + apq.y_axis.y; // Σ m (px qx + py qy)
        let cross = apq.x_axis.y - apq.y_axis.x; // Σ m (qx py − qy px)
        let scale = apq
            .x_axis
            .abs()
            .max_element()
            .max(apq.y_axis.abs().max_element());
        if scale.is_nan() || scale <= 0.0 || !dot.is_finite() || !cross.is_finite() {
            return previous;
        }
        // Relative to the matrix's size: when the rotational part is lost in rounding, keep the
        // previous angle rather than pick a random one.
        if dot.abs().max(cross.abs()) <= scale * 1e-12 {
            return previous;
        }
        libm::atan2(cross, dot) as f32
    }

    #[inline]
    fn arc_rotation(q: DVec2, p: DVec2, w: f64) -> Option<DVec2> {
        let lq = q.length_squared();
        let lp = p.length_squared();
        if lq < MIN_DIRECTION_LENGTH_SQUARED || lp < MIN_DIRECTION_LENGTH_SQUARED {
            return None;
        }
        // The unit complex number (cos θ, sin θ) of the angle from q to p.
        let inv = w / (lq * lp).sqrt();
        Some(DVec2::new(q.dot(p), q.perp_dot(p)) * inv)
    }

    fn mean_rotation(sum: DVec2) -> Option<f32> {
        if sum.length_squared() < MIN_DIRECTION_LENGTH_SQUARED || !sum.is_finite() {
            return None;
        }
        Some(libm::atan2(sum.y, sum.x) as f32)
    }

    fn rotation_matrix(r: f32) -> DMat2 {
        DMat2::from_angle(f64::from(r))
    }

    fn rotation_components(r: f32) -> Vec<f64> {
        vec![f64::from(r)]
    }

    fn rotation_from_components(c: &[f64]) -> f32 {
        c.first().copied().unwrap_or(0.0) as f32
    }

    #[inline]
    fn quad_basis(q: Vec2) -> [f32; MAX_QUAD_TERMS] {
        [
            q.x,
            q.y,
            q.x * q.x,
            q.y * q.y,
            q.x * q.y,
            0.0,
            0.0,
            0.0,
            0.0,
        ]
    }
}
