//! The dimension abstraction: everything the solver needs to know about 2D (and later 3D) space.
//!
//! The solver, the bodies and the drag tools are written once, generic over [`Dim`]. Only the files of
//! this module name concrete glam types such as `Vec2`.

mod dim2;
mod dim3;
mod dim_trait;

pub use dim_trait::{Dim, MAX_QUAD_TERMS};
pub use dim2::Dim2;
pub use dim3::Dim3;
