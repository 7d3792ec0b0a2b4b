//! The [`Dim`] trait.
//!
//! # Design
//!
//! Shape matching needs only a handful of operations that differ between 2D and 3D: vectors of `N`
//! components, `N×N` matrices for the moment sums, the extraction of a rotation from the moment matrix
//! `Apq`, an average of per-particle rotations (the thesis's estimator) and the quadratic basis of
//! Müller et al. 2005. Each is one associated type or function here. Everything else — the data layout,
//! the stages of a step, the parallel reductions, dragging, rest detection — is written once over `D:
//! Dim` and never names `Vec2`.
//!
//! Hot per-particle data uses the f32 glam types (`D::Vector`); sums over many particles use the f64
//! types (`D::DVector`, `D::DMatrix`) so that a million particles add up without losing the pose.

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// The largest number of terms of any dimension's quadratic basis (`N` linear + the squares and the
/// cross terms): 5 in 2D, 9 in 3D.
pub const MAX_QUAD_TERMS: usize = 9;

/// A spatial dimension the solver can run in.
///
/// Implemented by [`Dim2`](super::Dim2). A type implementing it is a zero-sized marker; all data lives
/// in its associated types.
pub trait Dim: Copy + Clone + Debug + Default + PartialEq + Send + Sync + 'static {
    /// Number of spatial components (2 or 3).
    const N: usize;
    /// Number of terms of the quadratic basis `q̃` (5 in 2D: x, y, x², y², xy).
    const QUAD_TERMS: usize;
    /// A short name for messages ("2D").
    const NAME: &'static str;

    /// A position, offset or velocity, f32 (`Vec2` in 2D). Plain old data, so slices of it can be
    /// viewed as flat `f32` slices.
    type Vector: bytemuck::Pod
        + Copy
        + Debug
        + Default
        + PartialEq
        + Send
        + Sync
        + Add<Output = Self::Vector>
        + Sub<Output = Self::Vector>
        + Mul<f32, Output = Self::Vector>
        + Neg<Output = Self::Vector>
        + AddAssign
        + SubAssign;
    /// An f32 `N×N` matrix, applied to every particle when goals are computed.
    type Matrix: Copy + Debug + PartialEq + Send + Sync + Mul<Self::Vector, Output = Self::Vector>;
    /// An f64 vector for sums over particles.
    type DVector: Copy
        + Debug
        + Default
        + PartialEq
        + Send
        + Sync
        + Add<Output = Self::DVector>
        + Sub<Output = Self::DVector>
        + Mul<f64, Output = Self::DVector>
        + AddAssign;
    /// An f64 `N×N` matrix for moment sums.
    type DMatrix: Copy
        + Debug
        + PartialEq
        + Send
        + Sync
        + Add<Output = Self::DMatrix>
        + Sub<Output = Self::DMatrix>
        + Mul<Output = Self::DMatrix>
        + Mul<f64, Output = Self::DMatrix>
        + Mul<Self::DVector, Output = Self::DVector>
        + AddAssign;
    /// A proper rotation (an angle in radians in 2D). Never a reflection.
    type Rotation: Copy + Debug + PartialEq + Send + Sync + Default;
    /// The running sum behind [`Dim::mean_rotation`]: per-particle rotations added up.
    type RotationSum: Copy + Debug + Default + Send + Sync + AddAssign;

    /// The zero vector.
    fn zero() -> Self::Vector;
    /// Builds a vector from its components. `c` must hold at least `N` values; extra ones are ignored.
    fn from_slice(c: &[f32]) -> Self::Vector;
    /// Component `i` (`0 ≤ i < N`) of `v`.
    fn component(v: Self::Vector, i: usize) -> f32;
    /// Dot product.
    fn dot(a: Self::Vector, b: Self::Vector) -> f32;
    /// Squared Euclidean length.
    fn length_squared(v: Self::Vector) -> f32 {
        Self::dot(v, v)
    }
    /// True when every component is finite (not NaN, not ±∞).
    fn is_finite(v: Self::Vector) -> bool;

    /// Widens to f64.
    fn widen(v: Self::Vector) -> Self::DVector;
    /// Narrows to f32 (rounding each component).
    fn narrow(v: Self::DVector) -> Self::Vector;
    /// Narrows a matrix to f32.
    fn narrow_matrix(m: Self::DMatrix) -> Self::Matrix;
    /// Builds an f64 vector from its components (at least `N`).
    fn dfrom_slice(c: &[f64]) -> Self::DVector;
    /// Component `i` of an f64 vector.
    fn dcomponent(v: Self::DVector, i: usize) -> f64;

    /// The zero matrix.
    fn dmat_zero() -> Self::DMatrix;
    /// The identity matrix.
    fn dmat_identity() -> Self::DMatrix;
    /// Entry at row `r`, column `c`.
    fn dmat_get(m: Self::DMatrix, r: usize, c: usize) -> f64;
    /// A matrix from a function of (row, column).
    fn dmat_from_fn(f: impl FnMut(usize, usize) -> f64) -> Self::DMatrix;
    /// The outer product `a bᵀ`.
    fn outer(a: Self::DVector, b: Self::DVector) -> Self::DMatrix;
    /// The determinant.
    fn determinant(m: Self::DMatrix) -> f64;
    /// The transpose.
    fn dmat_transpose(m: Self::DMatrix) -> Self::DMatrix;
    /// The inverse, or `None` when the matrix is singular or not finite.
    fn dmat_inverse(m: Self::DMatrix) -> Option<Self::DMatrix> {
        let det = Self::determinant(m);
        if !det.is_finite() || det.abs() < 1e-300 {
            return None;
        }
        let inv = Self::dmat_inverse_unchecked(m);
        (0..Self::N)
            .all(|r| (0..Self::N).all(|c| Self::dmat_get(inv, r, c).is_finite()))
            .then_some(inv)
    }
    /// The inverse of a matrix known to be invertible.
    fn dmat_inverse_unchecked(m: Self::DMatrix) -> Self::DMatrix;
    /// The largest absolute entry (a cheap matrix norm).
    fn dmat_max_abs(m: Self::DMatrix) -> f64 {
        let mut a = 0.0f64;
        for r in 0..Self::N {
            for c in 0..Self::N {
                a = a.max(Self::dmat_get(m, r, c).abs());
            }
        }
        a
    }
    /// The Frobenius norm.
    fn dmat_norm(m: Self::DMatrix) -> f64 {
        let mut a = 0.0f64;
        for r in 0..Self::N {
            for c in 0..Self::N {
                let v = Self::dmat_get(m, r, c);
                a += v * v;
            }
        }
        a.sqrt()
    }
    /// The inverse inertia of a body whose second moment about its centre of mass is
    /// `k = Σ m r rᵀ`, in the form [`Dim::spin`] takes (`1 / tr k` in 2D; `(tr k · 1 − k)⁻¹` in 3D).
    /// Zero about an axis the body has no extent around (a body on one point, a 3D body on a line
    /// about that line), so no impulse spins it there.
    fn inverse_inertia(k: Self::DMatrix) -> Self::DMatrix;
    /// The angular velocity, as the skew matrix `Ω` with `v = Ω r`, of angular momentum `l` (the
    /// skew matrix `Σ m (r vᵀ − v rᵀ)`) under an inverse inertia from [`Dim::inverse_inertia`].
    fn spin(inverse_inertia: Self::DMatrix, l: Self::DMatrix) -> Self::DMatrix;
    /// The rotation by `angle` radians about the z axis (the plane's only rotation in 2D; in 3D the
    /// turn of an obstacle about the axis out of the screen), as an f32 matrix and its transpose.
    fn rotation_z(angle: f32) -> (Self::Matrix, Self::Matrix);

    /// The least-squares rotation of the moment matrix `Apq = Σ m (x − c) qᵀ`: the rotation `R`
    /// minimising `Σ m |R q − (x − c)|²`.
    ///
    /// Never a reflection: a mirrored body gets the proper rotation closest to its mirror image.
    /// Returns `previous` when `Apq` carries no rotational information (every particle at the centre
    /// of mass, or a zero matrix), so a collapsed body keeps its last orientation.
    fn optimal_rotation(apq: Self::DMatrix, previous: Self::Rotation) -> Self::Rotation;
    /// The rotation taking direction `q` onto direction `p` with the least turning, weighted by `w`,
    /// ready to be summed into [`Dim::mean_rotation`]. `None` when either vector is too short to have a
    /// direction (a particle at the centre of mass).
    fn arc_rotation(q: Self::DVector, p: Self::DVector, w: f64) -> Option<Self::RotationSum>;
    /// The mean of summed per-particle rotations (a circular mean in 2D). `None` when they cancel
    /// out or the sum is empty.
    fn mean_rotation(sum: Self::RotationSum) -> Option<Self::Rotation>;
    /// The rotation as a matrix.
    fn rotation_matrix(r: Self::Rotation) -> Self::DMatrix;
    /// The rotation's components for output: the angle in radians in 2D.
    fn rotation_components(r: Self::Rotation) -> Vec<f64>;
    /// The rotation from [`Dim::rotation_components`]' components (missing ones are zero; a
    /// quaternion is normalised, the identity when it is zero).
    fn rotation_from_components(c: &[f64]) -> Self::Rotation;

    /// The quadratic basis `q̃` of a rest offset (Müller et al. 2005, section 4.3): the `N` linear
    /// terms first, then the squares, then the cross terms. Only the first [`Dim::QUAD_TERMS`] entries
    /// are used.
    fn quad_basis(q: Self::Vector) -> [f32; MAX_QUAD_TERMS];
}
