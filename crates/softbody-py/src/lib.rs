//! # softbody-py
//!
//! The Python package `softbody`: the extension module `softbody._softbody`, which the package
//! in `python/softbody` re-exports. Bodies, worlds and scenes of the core and the scene crate,
//! with NumPy arrays in and out.
//!
//! Every keyword argument goes through the scene format's reader (`build.rs`), so Python and
//! scene files share names, ranges and messages. Stepping and running release the GIL. Arrays
//! read from a live body are copies (the body keeps moving, and may step on another thread
//! while the array is read); arrays of a finished run take the run's numbers over without a copy.
//!
//! Built by maturin (`pip install ./crates/softbody-py`); tested by pytest (`tests/`).

mod any;
mod body;
mod build;
mod convert;
mod place;
mod render;
mod scene;
mod world;

use pyo3::prelude::*;

/// The parameter table (`softbody params`): one dict per parameter with its key, label, unit,
/// range, default and effect.
#[pyfunction]
fn params(py: Python<'_>) -> PyResult<Vec<Bound<'_, pyo3::types::PyDict>>> {
    softbody::PARAMS
        .iter()
        .map(|p| {
            let d = pyo3::types::PyDict::new(py);
            d.set_item("key", p.key)?;
            d.set_item("label", p.label)?;
            d.set_item("unit", p.unit)?;
            d.set_item("min", p.min)?;
            d.set_item("max", p.max)?;
            d.set_item("default", p.default)?;
            d.set_item("effect", p.effect)?;
            Ok(d)
        })
        .collect()
}

/// The bench's reference (`examples/python/bench.py`): `n` steps of `dt` taken by one plain Rust
/// call, with the GIL held and no stretches, from the same compiled code as `Body.step`; what
/// stepping from Python is compared with, beside the `softbody` binary.
#[pyfunction]
fn _step_in_rust(mut body: PyRefMut<'_, body::Body>, dt: f32, n: u64) -> PyResult<()> {
    match &mut body.place {
        place::Place::Own(any::AnyBody::Two(b)) => b.step_many(dt, n),
        place::Place::Own(any::AnyBody::Three(b)) => b.step_many(dt, n),
        place::Place::InWorld { .. } => {
            return Err(pyo3::exceptions::PyValueError::new_err(
                "a body of its own, not in a world",
            ));
        }
    }
    .map_err(convert::core_error)
}

/// The extension module.
#[pymodule]
fn _softbody(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<body::Body>()?;
    m.add_class::<place::World>()?;
    m.add_class::<scene::Scene>()?;
    m.add_class::<scene::RunOutput>()?;
    m.add_class::<scene::BodyOutput>()?;
    m.add_function(wrap_pyfunction!(render::render, m)?)?;
    m.add_function(wrap_pyfunction!(params, m)?)?;
    m.add_function(wrap_pyfunction!(_step_in_rust, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
