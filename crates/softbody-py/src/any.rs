//! One Python class for both dimensions: the core's 2D and 3D types behind one enum each.
//!
//! The core is generic over [`Dim`](softbody::Dim); Python has one `Body` and one `World`. Each
//! method matches once on the dimension and runs the same generic code in both arms ([`each!`]).

use numpy::ndarray::{Array2, ArrayView2};
use numpy::{IntoPyArray, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use softbody::{Dim, Dim2, Dim3};

/// A body of either dimension (boxed: a body's own fields take kilobytes).
#[derive(Clone, Debug)]
pub enum AnyBody {
    /// A 2D body.
    Two(Box<softbody::Body<Dim2>>),
    /// A 3D body.
    Three(Box<softbody::Body<Dim3>>),
}

/// A world of either dimension.
#[derive(Clone, Debug)]
pub enum AnyWorld {
    /// A 2D world.
    Two(softbody::World<Dim2>),
    /// A 3D world.
    Three(softbody::World<Dim3>),
}

/// A body of either dimension, borrowed.
pub enum BodyRef<'a> {
    /// A 2D body.
    Two(&'a softbody::Body<Dim2>),
    /// A 3D body.
    Three(&'a softbody::Body<Dim3>),
}

/// A body of either dimension, borrowed to change.
pub enum BodyMut<'a> {
    /// A 2D body.
    Two(&'a mut softbody::Body<Dim2>),
    /// A 3D body.
    Three(&'a mut softbody::Body<Dim3>),
}

/// Runs `$e` with `$b` bound to the value inside either arm of an enum of this file
/// (`each!(AnyBody: x, b => b.len())`): the same generic code for both dimensions.
macro_rules! each {
    ($kind:ident : $any:expr, $b:ident => $e:expr) => {
        match $any {
            $crate::any::$kind::Two($b) => $e,
            $crate::any::$kind::Three($b) => $e,
        }
    };
}
pub(crate) use each;

impl AnyBody {
    /// 2 or 3.
    pub fn dimensions(&self) -> usize {
        match self {
            AnyBody::Two(_) => 2,
            AnyBody::Three(_) => 3,
        }
    }
}

impl AnyWorld {
    /// 2 or 3.
    pub fn dimensions(&self) -> usize {
        match self {
            AnyWorld::Two(_) => 2,
            AnyWorld::Three(_) => 3,
        }
    }
}

/// Vectors as a new `(n, D)` float32 array (a copy: the body goes on changing, the array does
/// not).
pub fn vectors_array<'py, D: Dim>(py: Python<'py>, v: &[D::Vector]) -> Bound<'py, PyArray2<f32>> {
    let flat: Vec<f32> = bytemuck::cast_slice(v).to_vec();
    owned_array(py, flat, D::N)
}

/// A flat vector of `columns`-wide rows as an `(n, columns)` array that takes the vector over:
/// no copy.
pub fn owned_array(py: Python<'_>, flat: Vec<f32>, columns: usize) -> Bound<'_, PyArray2<f32>> {
    let rows = flat.len() / columns.max(1);
    match Array2::from_shape_vec((rows, columns), flat) {
        Ok(a) => a.into_pyarray(py),
        // `rows × columns` is the vector's length by construction.
        Err(_) => PyArray2::zeros(py, [0, columns], false),
    }
}

/// The most bytes a trajectory may take (`Body.trajectory`, `World.trajectory`): 8 GiB.
pub const MAX_TRAJECTORY_BYTES: u64 = 8 << 30;

/// Checks a trajectory's size: `frames` frames of `particles` particles in `dims` dimensions.
///
/// # Errors
/// `ValueError` past [`MAX_TRAJECTORY_BYTES`] or for `every` of 0.
pub fn trajectory_frames(n: u64, every: u64, particles: usize, dims: usize) -> PyResult<usize> {
    if every == 0 {
        return Err(PyValueError::new_err(
            "every: at least 1 (record every step)",
        ));
    }
    let frames = n / every + 1;
    let bytes = frames
        .saturating_mul(particles as u64)
        .saturating_mul(dims as u64 * 4);
    if bytes > MAX_TRAJECTORY_BYTES {
        return Err(PyValueError::new_err(format!(
            "n, every: {frames} frames of {particles} particles take {bytes} bytes, over the limit of {MAX_TRAJECTORY_BYTES}: record fewer (a larger `every`)"
        )));
    }
    Ok(frames as usize)
}

/// A flat vector of `frames × particles × dims` floats as an array of that shape that takes the
/// vector over: no copy.
pub fn owned_array3(
    py: Python<'_>,
    flat: Vec<f32>,
    frames: usize,
    dims: usize,
) -> PyResult<Bound<'_, numpy::PyArray3<f32>>> {
    let particles = flat.len() / (frames * dims).max(1);
    numpy::ndarray::Array3::from_shape_vec((frames, particles, dims), flat)
        .map(|a| a.into_pyarray(py))
        .map_err(|e| PyValueError::new_err(e.to_string()))
}

/// The rows of an `(n, D)` array as vectors: `what` names it in errors, `n` is the count wanted
/// (any when `None`).
///
/// # Errors
/// `ValueError` for another shape.
pub fn array_vectors<D: Dim>(
    a: ArrayView2<'_, f32>,
    what: &str,
    n: Option<usize>,
) -> PyResult<Vec<D::Vector>> {
    let (rows, cols) = a.dim();
    if cols != D::N || n.is_some_and(|n| n != rows) {
        let want = n.map_or("n".to_string(), |n| n.to_string());
        return Err(PyValueError::new_err(format!(
            "{what}: an array of shape ({rows}, {cols}), where a {}D body of {want} particles needs shape ({want}, {})",
            D::N,
            D::N
        )));
    }
    let mut out = Vec::with_capacity(rows);
    let mut c = [0.0f32; 3];
    for row in a.rows() {
        for (k, v) in row.iter().enumerate() {
            c[k] = *v;
        }
        out.push(D::from_slice(&c[..D::N]));
    }
    Ok(out)
}
