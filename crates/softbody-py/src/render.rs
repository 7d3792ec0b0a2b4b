//! `softbody.render`: a picture of a body, a world or a scene, as `softbody render` draws it.

use std::path::PathBuf;

use numpy::IntoPyArray;
use numpy::PyArray3;
use numpy::ndarray::Array3;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use softbody::{Dim2, Dim3};
use softbody_render::{
    Camera, Canvas, Overlays, Style, View, draw_body, draw_world, draw_world3d, world_bounds3d,
};

use crate::any::{AnyBody, AnyWorld};
use crate::body::Body;
use crate::place::World;
use crate::scene::Scene;

/// Draws `what` (a `Body`, `World` or `Scene`) in a `width × height` picture: 2D seen whole
/// (at one world unit per pixel when it fits) with its walls and obstacles, 3D through a camera
/// that frames it. With `path`,
/// writes a PNG there (atomically: a file is whole or untouched) and returns `None`; else
/// returns the picture, an array `(height, width, 4)` of `uint8` (RGBA).
#[pyfunction]
#[pyo3(signature = (what, path=None, *, width=512, height=512, point_size=None))]
pub fn render<'py>(
    py: Python<'py>,
    what: &Bound<'py, PyAny>,
    path: Option<PathBuf>,
    width: u32,
    height: u32,
    point_size: Option<f32>,
) -> PyResult<Option<Bound<'py, PyArray3<u8>>>> {
    let world = world_of(py, what)?;
    let mut canvas = Canvas::new(width, height)
        .map_err(|m| PyValueError::new_err(format!("width, height: {m}")))?;
    let mut style = Style::default();
    if let Some(p) = point_size {
        if !(p.is_finite() && p > 0.0 && p <= 64.0) {
            return Err(PyValueError::new_err(format!(
                "point_size: {p}, where a size in (0, 64] pixels is needed"
            )));
        }
        style.point_size = p;
    }
    canvas.clear(style.background);
    py.detach(|| paint(&mut canvas, &world, &style));
    if let Some(path) = path {
        let png = canvas.to_png().map_err(PyValueError::new_err)?;
        softbody_scene::write_atomic(&path, &png).map_err(|m| {
            pyo3::exceptions::PyOSError::new_err(format!("{}: {m}", path.display()))
        })?;
        return Ok(None);
    }
    let bytes = canvas.as_bytes().to_vec();
    let a = Array3::from_shape_vec((height as usize, width as usize, 4), bytes)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(Some(a.into_pyarray(py)))
}

fn paint(canvas: &mut Canvas, world: &AnyWorld, style: &Style) {
    match world {
        AnyWorld::Two(w) => {
            let mut points: Vec<glam::Vec2> = Vec::new();
            for b in w.bodies() {
                points.extend_from_slice(b.positions());
            }
            if let Some(b) = w.settings().bounds {
                points.extend([b.min, b.max]);
            }
            let view = View::for_points(&points, canvas.width(), canvas.height());
            draw_world(canvas, &view, w, style);
            for b in w.bodies() {
                draw_body(canvas, &view, b, style, &Overlays::default());
            }
        }
        AnyWorld::Three(w) => {
            let (lo, hi) = world_bounds3d(w);
            let camera = Camera::looking_at(lo, hi);
            draw_world3d(canvas, &camera, w, style, None);
        }
    }
}

/// The world to draw: a world's own, a scene's, or one holding a lone body.
fn world_of(py: Python<'_>, what: &Bound<'_, PyAny>) -> PyResult<AnyWorld> {
    if let Ok(w) = what.cast::<World>() {
        return Ok(w.try_borrow()?.world.clone());
    }
    if let Ok(s) = what.cast::<Scene>() {
        return Ok(s.try_borrow()?.world_snapshot());
    }
    if let Ok(b) = what.cast::<Body>() {
        let body = b.try_borrow()?.snapshot(py)?;
        let world = match body {
            AnyBody::Two(b) => {
                let mut w =
                    softbody::World::<Dim2>::new(0.1).map_err(crate::convert::core_error)?;
                w.add(*b);
                AnyWorld::Two(w)
            }
            AnyBody::Three(b) => {
                let mut w =
                    softbody::World::<Dim3>::new(0.1).map_err(crate::convert::core_error)?;
                w.add(*b);
                AnyWorld::Three(w)
            }
        };
        return Ok(world);
    }
    Err(PyTypeError::new_err("what: a Body, World or Scene"))
}
