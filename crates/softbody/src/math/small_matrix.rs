//! A dense row-major f64 matrix of at most 9×9, for the quadratic shape-matching moments.
//!
//! # Design
//!
//! The quadratic mode needs `Aq̃q̃⁻¹` (5×5 in 2D, 9×9 in 3D), computed once per body, and the product
//! `Apq̃ · Aq̃q̃⁻¹` (`N × terms`) once per step. Both are tiny, so a fixed-capacity array with runtime
//! sizes keeps one code path for every dimension and never allocates.
//!
//! The inverse is a *pseudo*-inverse through a Jacobi eigen-decomposition: degenerate bodies (a single
//! row of particles has `qy = 0` everywhere, so the moment matrix is singular) get the least-squares
//! fit in the directions they span and zero in the ones they do not, instead of infinities.

use crate::dim::MAX_QUAD_TERMS;

const CAP: usize = MAX_QUAD_TERMS;

/// A dense `rows × cols` f64 matrix with `rows, cols ≤ 9`, stored row-major in a fixed array.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct SmallMatrix {
    rows: usize,
    cols: usize,
    data: [[f64; CAP]; CAP],
}

impl SmallMatrix {
    /// The zero matrix of the given size.
    ///
    /// # Panics
    /// If `rows` or `cols` exceeds 9 (a programming error: sizes come from [`crate::Dim`]).
    pub fn zeros(rows: usize, cols: usize) -> Self {
        assert!(
            rows <= CAP && cols <= CAP,
            "SmallMatrix is at most {CAP}×{CAP}"
        );
        Self {
            rows,
            cols,
            data: [[0.0; CAP]; CAP],
        }
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Entry at (`r`, `c`).
    #[inline]
    pub fn get(&self, r: usize, c: usize) -> f64 {
        self.data[r][c]
    }

    /// Sets the entry at (`r`, `c`).
    #[inline]
    pub fn set(&mut self, r: usize, c: usize, v: f64) {
        self.data[r][c] = v;
    }

    /// Adds `w · a bᵀ` (only the first `rows` entries of `a` and `cols` of `b` are read).
    #[inline]
    pub fn add_outer(&mut self, a: &[f64], b: &[f64], w: f64) {
        for (r, &ar) in a.iter().enumerate().take(self.rows) {
            let wa = w * ar;
            for (c, &bc) in b.iter().enumerate().take(self.cols) {
                self.data[r][c] += wa * bc;
            }
        }
    }

    /// Adds another matrix of the same size.
    pub fn add_assign(&mut self, other: &Self) {
        for r in 0..self.rows {
            for c in 0..self.cols {
                self.data[r][c] += other.data[r][c];
            }
        }
    }

    /// The product `self · other`.
    ///
    /// # Panics
    /// If the inner sizes differ.
    pub fn mul(&self, other: &Self) -> Self {
        assert_eq!(
            self.cols, other.rows,
            "SmallMatrix::mul: inner sizes differ"
        );
        let mut out = Self::zeros(self.rows, other.cols);
        for r in 0..self.rows {
            for c in 0..other.cols {
                let mut s = 0.0;
                for k in 0..self.cols {
                    s += self.data[r][k] * other.data[k][c];
                }
                out.data[r][c] = s;
            }
        }
        out
    }

    /// The Moore–Penrose pseudo-inverse of a symmetric positive semi-definite matrix.
    ///
    /// Eigenvalues below `relative_cutoff × largest eigenvalue` are treated as zero, so a singular or
    /// nearly singular matrix gives finite entries. The zero matrix gives the zero matrix.
    ///
    /// # Panics
    /// If the matrix is not square.
    pub fn pseudo_inverse_symmetric(&self, relative_cutoff: f64) -> Self {
        assert_eq!(
            self.rows, self.cols,
            "pseudo-inverse of a non-square matrix"
        );
        let n = self.rows;
        let (values, vectors) = self.jacobi_eigen();
        let largest = values[..n].iter().fold(0.0f64, |m, &v| m.max(v.abs()));
        let mut out = Self::zeros(n, n);
        if largest.is_nan() || largest <= 0.0 || !largest.is_finite() {
            return out;
        }
        for (k, &lambda) in values.iter().enumerate().take(n) {
            if lambda.abs() <= relative_cutoff * largest {
                continue;
            }
            let inv = 1.0 / lambda;
            for r in 0..n {
                for c in 0..n {
                    out.data[r][c] += vectors.data[r][k] * inv * vectors.data[c][k];
                }
            }
        }
        out
    }

    /// Eigenvalues and eigenvectors (as columns) of a symmetric matrix, by cyclic Jacobi rotations.
    pub(crate) fn jacobi_eigen(&self) -> ([f64; CAP], Self) {
        let n = self.rows;
        let mut a = *self;
        let mut v = Self::zeros(n, n);
        for i in 0..n {
            v.data[i][i] = 1.0;
        }
        for _sweep in 0..64 {
            let mut off = 0.0;
            for r in 0..n {
                for c in (r + 1)..n {
                    off += a.data[r][c] * a.data[r][c];
                }
            }
            let diag: f64 = (0..n).map(|i| a.data[i][i] * a.data[i][i]).sum();
            if off <= 1e-30 * diag.max(f64::MIN_POSITIVE) {
                break;
            }
            for p in 0..n {
                for q in (p + 1)..n {
                    let apq = a.data[p][q];
                    if apq == 0.0 {
                        continue;
                    }
                    let theta = (a.data[q][q] - a.data[p][p]) / (2.0 * apq);
                    let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                    let t = if theta == 0.0 { 1.0 } else { t };
                    let c = 1.0 / (t * t + 1.0).sqrt();
                    let s = t * c;
                    for k in 0..n {
                        let akp = a.data[k][p];
                        let akq = a.data[k][q];
                        a.data[k][p] = c * akp - s * akq;
                        a.data[k][q] = s * akp + c * akq;
                    }
                    for k in 0..n {
                        let apk = a.data[p][k];
                        let aqk = a.data[q][k];
                        a.data[p][k] = c * apk - s * aqk;
                        a.data[q][k] = s * apk + c * aqk;
                    }
                    for k in 0..n {
                        let vkp = v.data[k][p];
                        let vkq = v.data[k][q];
                        v.data[k][p] = c * vkp - s * vkq;
                        v.data[k][q] = s * vkp + c * vkq;
                    }
                }
            }
        }
        let mut values = [0.0; CAP];
        for (i, value) in values.iter_mut().enumerate().take(n) {
            *value = a.data[i][i];
        }
        (values, v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pseudo_inverse_of_a_regular_matrix_is_its_inverse() {
        let mut m = SmallMatrix::zeros(3, 3);
        let entries = [[4.0, 1.0, 0.5], [1.0, 3.0, 0.2], [0.5, 0.2, 2.0]];
        for (r, row) in entries.iter().enumerate() {
            for (c, &v) in row.iter().enumerate() {
                m.set(r, c, v);
            }
        }
        let inv = m.pseudo_inverse_symmetric(1e-12);
        let id = m.mul(&inv);
        for r in 0..3 {
            for c in 0..3 {
                let want = if r == c { 1.0 } else { 0.0 };
                assert!(
                    (id.get(r, c) - want).abs() < 1e-12,
                    "({r},{c}) = {}",
                    id.get(r, c)
                );
            }
        }
    }

    #[test]
    fn pseudo_inverse_of_a_singular_matrix_is_finite_and_inverts_the_span() {
        // diag(2, 0): the pseudo-inverse is diag(0.5, 0).
        let mut m = SmallMatrix::zeros(2, 2);
        m.set(0, 0, 2.0);
        let inv = m.pseudo_inverse_symmetric(1e-9);
        assert!((inv.get(0, 0) - 0.5).abs() < 1e-15);
        assert_eq!(inv.get(1, 1), 0.0);
        assert_eq!(
            SmallMatrix::zeros(4, 4).pseudo_inverse_symmetric(1e-9),
            SmallMatrix::zeros(4, 4)
        );
    }
}
