//! Between Python and the scene format: Python values as JSON values, errors as Python's.
//!
//! Every keyword argument of a body or a world goes through the scene format's own reader, so
//! that the names, ranges and messages are the scene file's. A value is turned into JSON here
//! (numbers, strings, lists, dicts, tuples, NumPy arrays and scalars), and the scene crate's
//! error, whose location is a JSON path (`bodies[0].stiffness`), is shown with the path the
//! Python caller wrote (`stiffness`).

use numpy::{PyUntypedArray, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::{Map, Number, Value};
use softbody_scene::SceneError;

/// How deep a value may nest (lists of lists …): deeper is refused rather than recursed into.
const MAX_DEPTH: usize = 32;

/// `obj` as a JSON value; `at` names it in errors (`origin`, `obstacles[2].shape`).
///
/// # Errors
/// `ValueError` for a number JSON cannot hold (NaN, infinity), `TypeError` for a value of a kind
/// the scene format has no place for.
pub fn to_json(obj: &Bound<'_, PyAny>, at: &str) -> PyResult<Value> {
    to_json_at(obj, at, 0)
}

fn to_json_at(obj: &Bound<'_, PyAny>, at: &str, depth: usize) -> PyResult<Value> {
    if depth > MAX_DEPTH {
        return Err(PyValueError::new_err(format!(
            "{at}: nested more than {MAX_DEPTH} levels deep"
        )));
    }
    if obj.is_none() {
        return Ok(Value::Null);
    }
    if obj.is_instance_of::<PyBool>() {
        return Ok(Value::Bool(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        if let Ok(v) = obj.extract::<u64>() {
            return Ok(Value::Number(v.into()));
        }
        if let Ok(v) = obj.extract::<i64>() {
            return Ok(Value::Number(v.into()));
        }
        return Err(PyValueError::new_err(format!(
            "{at}: {} is too large",
            obj.str()?
        )));
    }
    if obj.is_instance_of::<PyFloat>() {
        return float(obj.extract()?, at);
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(Value::String(obj.extract()?));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut map = Map::new();
        for (k, v) in d.iter() {
            let key: String = k.extract().map_err(|_| {
                PyTypeError::new_err(format!("{at}: the keys of a dict are strings"))
            })?;
            let place = if at.is_empty() {
                key.clone()
            } else {
                format!("{at}.{key}")
            };
            map.insert(key, to_json_at(&v, &place, depth + 1)?);
        }
        return Ok(Value::Object(map));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for (i, v) in obj.try_iter()?.enumerate() {
            items.push(to_json_at(&v?, &format!("{at}[{i}]"), depth + 1)?);
        }
        return Ok(Value::Array(items));
    }
    // NumPy arrays and scalars: as the lists and numbers they hold.
    if obj.cast::<PyUntypedArray>().is_ok() || (obj.hasattr("item")? && obj.hasattr("dtype")?) {
        if let Ok(a) = obj.cast::<PyUntypedArray>()
            && a.len() > (1 << 26)
        {
            return Err(PyValueError::new_err(format!(
                "{at}: an array of {} numbers is too large",
                a.len()
            )));
        }
        let plain = obj.call_method0("tolist")?;
        return to_json_at(&plain, at, depth + 1);
    }
    Err(PyTypeError::new_err(format!(
        "{at}: a value of type {} has no place in a scene (numbers, strings, lists, dicts)",
        obj.get_type().name()?
    )))
}

fn float(v: f64, at: &str) -> PyResult<Value> {
    Number::from_f64(v)
        .map(Value::Number)
        .ok_or_else(|| PyValueError::new_err(format!("{at}: {v} is not a finite number")))
}

/// A scene error as `ValueError`, its location shown from `prefix` on: a body's keyword argument
/// is at `bodies[0].stiffness` in the scene it is built through, `stiffness` to the caller.
pub fn scene_error(e: SceneError, prefix: &str) -> PyErr {
    let location = e
        .location
        .strip_prefix(prefix)
        .map(|l| l.trim_start_matches('.').to_string())
        .unwrap_or(e.location.clone());
    let shown = SceneError { location, ..e };
    PyValueError::new_err(shown.to_string())
}

/// The core's error as `ValueError`.
pub fn core_error(e: softbody::Error) -> PyErr {
    PyValueError::new_err(e.to_string())
}
