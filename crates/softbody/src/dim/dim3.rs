//! Three dimensions, on glam's `Vec3` / `DVec3` / `DMat3`, rotations as unit quaternions.
//!
//! # The rotation of `Apq`
//!
//! The least-squares rotation is found by Horn's closed form (1987): with `S = Σ m q pᵀ`, the unit
//! quaternion of the best rotation is the eigenvector of the largest eigenvalue of a symmetric 4 × 4
//! matrix built from `S`. It is exact for any rotation — 179° as well as 1° —, it is a proper rotation
//! by construction (a mirrored body gets the proper rotation closest to its mirror image), and it needs
//! no starting guess. Where the answer is not unique (a body collapsed onto a line or a point, whose
//! turn about that line is undefined), the eigenvectors of the tied eigenvalues span the candidates
//! and the one nearest the previous rotation is taken, so a degenerate body keeps its orientation
//! instead of flipping. The eigenvectors come from cyclic Jacobi sweeps in f64, deterministic.
//!
//! # The average-angle estimator
//!
//! The thesis's estimator averages each particle's own turn. In 3D a particle's offset only says how
//! its direction *swung* (the shortest arc from `q` to `p`), not how the body twisted about it, so the
//! mean of the arcs (a normalised quaternion sum) underestimates rotations about axes the offsets lie
//! close to. It is kept for comparison and for small rotations; `optimal` is the estimator to use.

use glam::{DMat3, DQuat, DVec3, DVec4, Mat3, Vec3};

use super::dim_trait::{Dim, MAX_QUAD_TERMS};
use crate::math::SmallMatrix;

/// Space. Rotations are unit quaternions.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct Dim3;

/// Below this squared length (in world units²) an offset has no usable direction.
const MIN_DIRECTION_LENGTH_SQUARED: f64 = 1e-18;

/// Horn's matrix of `apq = Σ m p qᵀ`, and its eigen-decomposition.
fn horn(apq: DMat3) -> ([f64; 4], [DVec4; 4]) {
    // S = Σ q pᵀ, S[a][b] = Σ q_a p_b = apq[b][a].
    let s = |a: usize, b: usize| apq.col(a)[b];
    let (sxx, sxy, sxz) = (s(0, 0), s(0, 1), s(0, 2));
    let (syx, syy, syz) = (s(1, 0), s(1, 1), s(1, 2));
    let (szx, szy, szz) = (s(2, 0), s(2, 1), s(2, 2));
    let n = [
        [sxx + syy + szz, syz - szy, szx - sxz, sxy - syx],
        [syz - szy, sxx - syy - szz, sxy + syx, szx + sxz],
        [szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy],
        [sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz],
    ];
    let mut m = SmallMatrix::zeros(4, 4);
    for (r, row) in n.iter().enumerate() {
        for (c, &v) in row.iter().enumerate() {
            m.set(r, c, v);
        }
    }
    let (values, vectors) = m.jacobi_eigen();
    let mut out = [DVec4::ZERO; 4];
    for (k, o) in out.iter_mut().enumerate() {
        // (w, x, y, z) as glam's (x, y, z, w).
        *o = DVec4::new(
            vectors.get(1, k),
            vectors.get(2, k),
            vectors.get(3, k),
            vectors.get(0, k),
        );
    }
    ([values[0], values[1], values[2], values[3]], out)
}

impl Dim for Dim3 {
    const N: usize = 3;
    const QUAD_TERMS: usize = 9;
    const NAME: &'static str = "3D";

    type Vector = Vec3;
    type Matrix = Mat3;
    type DVector = DVec3;
    type DMatrix = DMat3;
    type Rotation = DQuat;
    type RotationSum = DVec4;

    #[inline]
    fn zero() -> Vec3 {
        Vec3::ZERO
    }
    #[inline]
    fn from_slice(c: &[f32]) -> Vec3 {
        Vec3::new(c[0], c[1], c[2])
    }
    #[inline]
    fn component(v: Vec3, i: usize) -> f32 {
        v[i]
    }
    #[inline]
    fn dot(a: Vec3, b: Vec3) -> f32 {
        a.dot(b)
    }
    #[inline]
    fn is_finite(v: Vec3) -> bool {
        v.is_finite()
    }
    #[inline]
    fn widen(v: Vec3) -> DVec3 {
        v.as_dvec3()
    }
    #[inline]
    fn narrow(v: DVec3) -> Vec3 {
        v.as_vec3()
    }
    #[inline]
    fn narrow_matrix(m: DMat3) -> Mat3 {
        m.as_mat3()
    }
    #[inline]
    fn dfrom_slice(c: &[f64]) -> DVec3 {
        DVec3::new(c[0], c[1], c[2])
    }
    #[inline]
    fn dcomponent(v: DVec3, i: usize) -> f64 {
        v[i]
    }
    fn dmat_zero() -> DMat3 {
        DMat3::ZERO
    }
    fn dmat_identity() -> DMat3 {
        DMat3::IDENTITY
    }
    fn dmat_get(m: DMat3, r: usize, c: usize) -> f64 {
        m.col(c)[r]
    }
    fn dmat_from_fn(mut f: impl FnMut(usize, usize) -> f64) -> DMat3 {
        DMat3::from_cols(
            DVec3::new(f(0, 0), f(1, 0), f(2, 0)),
            DVec3::new(f(0, 1), f(1, 1), f(2, 1)),
            DVec3::new(f(0, 2), f(1, 2), f(2, 2)),
        )
    }
    #[inline]
    fn outer(a: DVec3, b: DVec3) -> DMat3 {
        DMat3::from_cols(a * b.x, a * b.y, a * b.z)
    }
    fn determinant(m: DMat3) -> f64 {
        m.determinant()
    }
    fn dmat_transpose(m: DMat3) -> DMat3 {
        m.transpose()
    }
    fn dmat_inverse_unchecked(m: DMat3) -> DMat3 {
        m.inverse()
    }
    fn inverse_inertia(k: DMat3) -> DMat3 {
        let trace = k.x_axis.x + k.y_axis.y + k.z_axis.z;
        if !(trace > 0.0 && trace.is_finite()) {
            return DMat3::ZERO;
        }
        let inertia = DMat3::from_diagonal(DVec3::splat(trace)) - k;
        // Symmetric and positive semi-definite: its pseudo-inverse leaves out an axis of (almost)
        // no inertia rather than inverting it, so a body on a line is never spun about that line.
        let mut m = SmallMatrix::zeros(3, 3);
        for r in 0..3 {
            for c in 0..3 {
                m.set(r, c, inertia.col(c)[r]);
            }
        }
        let inv = m.pseudo_inverse_symmetric(1e-9);
        let col = |c: usize| DVec3::new(inv.get(0, c), inv.get(1, c), inv.get(2, c));
        DMat3::from_cols(col(0), col(1), col(2))
    }
    fn spin(inverse_inertia: DMat3, l: DMat3) -> DMat3 {
        // l(0,1) = L_z, l(1,2) = L_x, l(2,0) = L_y; ω = I⁻¹ L; Ω r = ω × r.
        let momentum = DVec3::new(l.z_axis.y, l.x_axis.z, l.y_axis.x);
        let w = inverse_inertia * momentum;
        DMat3::from_cols(
            DVec3::new(0.0, w.z, -w.y),
            DVec3::new(-w.z, 0.0, w.x),
            DVec3::new(w.y, -w.x, 0.0),
        )
    }
    fn rotation_z(angle: f32) -> (Mat3, Mat3) {
        let r = Mat3::from_rotation_z(angle);
        (r, r.transpose())
    }

    fn optimal_rotation(apq: DMat3, previous: DQuat) -> DQuat {
        let scale = (0..3)
            .map(|c| apq.col(c).abs().max_element())
            .fold(0.0f64, f64::max);
        if !(scale.is_finite() && scale > 0.0) {
            return previous;
        }
        let (values, vectors) = horn(apq * (1.0 / scale));
        let mut order = [0usize, 1, 2, 3];
        order.sort_by(|&a, &b| values[b].total_cmp(&values[a]));
        let top = values[order[0]];
        let prev = DVec4::from(previous.normalize().to_array());
        // Every eigenvector whose eigenvalue ties with the largest is as good: take the combination
        // nearest the previous rotation.
        let tie = 1e-9
            * values
                .iter()
                .map(|v| v.abs())
                .fold(0.0, f64::max)
                .max(1e-300);
        let mut q = DVec4::ZERO;
        for &k in &order {
            if top - values[k] <= tie {
                let v = vectors[k];
                q += v * v.dot(prev);
            }
        }
        if q.length_squared() < 1e-24 {
            q = vectors[order[0]];
        }
        let q = q.normalize();
        // q and −q are one rotation: keep the one on the previous one's side.
        let q = if q.dot(prev) < 0.0 { -q } else { q };
        if !q.is_finite() {
            return previous;
        }
        DQuat::from_vec4(q)
    }

    #[inline]
    fn arc_rotation(q: DVec3, p: DVec3, w: f64) -> Option<DVec4> {
        let lq = q.length_squared();
        let lp = p.length_squared();
        if lq < MIN_DIRECTION_LENGTH_SQUARED || lp < MIN_DIRECTION_LENGTH_SQUARED {
            return None;
        }
        let r = DQuat::from_rotation_arc(q / lq.sqrt(), p / lp.sqrt());
        Some(DVec4::from(r.to_array()) * w)
    }

    fn mean_rotation(sum: DVec4) -> Option<DQuat> {
        if sum.length_squared() < MIN_DIRECTION_LENGTH_SQUARED || !sum.is_finite() {
            return None;
        }
        Some(DQuat::from_vec4(sum.normalize()))
    }

    fn rotation_matrix(r: DQuat) -> DMat3 {
        DMat3::from_quat(r.normalize())
    }

    fn rotation_components(r: DQuat) -> Vec<f64> {
        vec![r.w, r.x, r.y, r.z]
    }

    fn rotation_from_components(c: &[f64]) -> DQuat {
        let at = |k: usize| c.get(k).copied().unwrap_or(0.0);
        let q = DQuat::from_xyzw(at(1), at(2), at(3), at(0));
        if q.length_squared() > 0.0 && q.is_finite() {
            q.normalize()
        } else {
            DQuat::IDENTITY
        }
    }

    #[inline]
    fn quad_basis(q: Vec3) -> [f32; MAX_QUAD_TERMS] {
        [
            q.x,
            q.y,
            q.z,
            q.x * q.x,
            q.y * q.y,
            q.z * q.z,
            q.x * q.y,
            q.y * q.z,
            q.z * q.x,
        ]
    }
}
