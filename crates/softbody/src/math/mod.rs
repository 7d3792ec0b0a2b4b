//! Small dense linear algebra the glam types do not cover.

mod small_matrix;

pub use small_matrix::SmallMatrix;
