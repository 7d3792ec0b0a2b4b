//! Bodies and worlds built from keyword arguments, through the scene format.
//!
//! A body made in Python is the one body of a scene built from its keyword arguments: the
//! blueprint, then every parameter under its scene-file name. So the names, defaults, ranges and
//! messages are the scene format's (`docs/scene-format.md`), and a body made here is the body
//! `softbody simulate` would make from the same values, bit for bit.

use std::path::Path;

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::{Map, Value};
use softbody::{Dim2, Dim3};
use softbody_scene::files::{Disk, Folder};
use softbody_scene::{BodySpec, SceneOf, SceneSpec};

use crate::any::{AnyBody, AnyWorld};
use crate::convert::{scene_error, to_json};

/// The keyword arguments a body takes, as the scene format names a body's fields (`mode`, a
/// scene's field, is taken too: it is the body's).
pub const BODY_KEYS: [&str; 19] = [
    "spacing",
    "origin",
    "masses",
    "stiffness",
    "damping",
    "air_drag",
    "deformation",
    "beta",
    "rotation",
    "positions",
    "rest_position_tolerance",
    "rest_velocity_tolerance",
    "velocity",
    "collision_radius",
    "self_collision",
    "plasticity",
    "regions",
    "fracture",
    "mode",
];

/// The keyword arguments a world takes: the scene format's world fields.
pub const WORLD_KEYS: [&str; 9] = [
    "dt",
    "gravity",
    "bounds",
    "obstacles",
    "particle_collisions",
    "restitution",
    "friction",
    "substeps",
    "collision_iterations",
];

/// Builds the body of `blueprint` (a scene's blueprint object) in `dims` dimensions with the
/// keyword arguments `params`; `what` names the constructor in errors (`Body.builtin()`).
///
/// # Errors
/// `TypeError` for an unknown keyword, `ValueError` naming the keyword whose value is wrong.
pub fn body(
    dims: u64,
    blueprint: Map<String, Value>,
    params: Option<&Bound<'_, PyDict>>,
    what: &str,
) -> PyResult<AnyBody> {
    let mut fields = Map::new();
    let mut mode = None;
    if let Some(params) = params {
        for (k, v) in params.iter() {
            let key: String = k.extract()?;
            if !BODY_KEYS.contains(&key.as_str()) {
                return Err(unknown(what, &key, &BODY_KEYS));
            }
            if v.is_none() {
                continue;
            }
            if key == "mode" {
                mode = Some(v.extract::<String>().map_err(|_| {
                    PyTypeError::new_err("mode: a string, \"release\" or \"continuous\"")
                })?);
                continue;
            }
            let mut value = to_json(&v, &key)?;
            if key == "regions"
                && let Value::Number(width) = value
            {
                // `regions=2` for `{"width": 2}`.
                value = Value::Object(Map::from_iter([(
                    "width".to_string(),
                    Value::Number(width),
                )]));
            }
            fields.insert(key, value);
        }
    }
    let spec = body_spec(blueprint, fields)?;
    let scene = SceneSpec {
        bodies: vec![spec],
        dimensions: Some(dims),
        mode,
        until_rest: Some(true),
        ..SceneSpec::default()
    };
    let folder = Folder::new(Path::new(""), &Disk);
    let shown = |e| scene_error(rephrase(e), "bodies[0]");
    Ok(match dims {
        3 => {
            let mut s = SceneOf::<Dim3>::from_spec(&scene, folder).map_err(shown)?;
            AnyBody::Three(Box::new(first(s.world.remove(0))?))
        }
        _ => {
            let mut s = SceneOf::<Dim2>::from_spec(&scene, folder).map_err(shown)?;
            AnyBody::Two(Box::new(first(s.world.remove(0))?))
        }
    })
}

fn first<T>(body: Option<T>) -> PyResult<T> {
    body.ok_or_else(|| PyValueError::new_err("the body was not built"))
}

/// A body object from its fields; a value of the wrong kind is named by its keyword.
fn body_spec(blueprint: Map<String, Value>, fields: Map<String, Value>) -> PyResult<BodySpec> {
    let mut whole = fields.clone();
    whole.insert("blueprint".into(), Value::Object(blueprint.clone()));
    match serde_json::from_value::<BodySpec>(Value::Object(whole)) {
        Ok(spec) => Ok(spec),
        Err(e) => {
            // Find the field at fault: each alone beside the blueprint.
            for (k, v) in fields {
                let one = Map::from_iter([
                    ("blueprint".to_string(), Value::Object(blueprint.clone())),
                    (k.clone(), v),
                ]);
                if let Err(e) = serde_json::from_value::<BodySpec>(Value::Object(one)) {
                    return Err(PyValueError::new_err(format!("{k}: {e}")));
                }
            }
            Err(PyValueError::new_err(format!("blueprint: {e}")))
        }
    }
}

/// The scene's advice in the words of a Python caller.
fn rephrase(mut e: softbody_scene::SceneError) -> softbody_scene::SceneError {
    e.message = e.message.replace(
        "add `\"mode\": \"continuous\"` to the scene",
        "make the body with mode=\"continuous\"",
    );
    e.location = e
        .location
        .strip_prefix("bodies[0].blueprint.")
        .map_or(e.location.clone(), str::to_string);
    e
}

/// `TypeError` for a keyword `what` does not take.
pub fn unknown(what: &str, key: &str, known: &[&str]) -> PyErr {
    PyTypeError::new_err(format!(
        "{what} got an unexpected keyword argument {key:?} (it takes: {})",
        known.join(", ")
    ))
}

/// Builds an empty world in `dims` dimensions from the world keyword arguments `params`.
///
/// # Errors
/// `TypeError` for an unknown keyword, `ValueError` naming the keyword whose value is wrong.
pub fn world(dims: u64, params: Option<&Bound<'_, PyDict>>) -> PyResult<AnyWorld> {
    let mut fields = Map::new();
    if let Some(params) = params {
        for (k, v) in params.iter() {
            let key: String = k.extract()?;
            if !WORLD_KEYS.contains(&key.as_str()) {
                return Err(unknown("World()", &key, &WORLD_KEYS));
            }
            if v.is_none() {
                continue;
            }
            let mut value = to_json(&v, &key)?;
            if key == "bounds"
                && let Value::Array(pair) = &value
                && pair.len() == 2
            {
                // `bounds=((0, 0), (512, 512))` for `{"min": [0, 0], "max": [512, 512]}`.
                value = Value::Object(Map::from_iter([
                    ("min".to_string(), pair[0].clone()),
                    ("max".to_string(), pair[1].clone()),
                ]));
            }
            fields.insert(key, value);
        }
    }
    fields.insert("dimensions".into(), Value::Number(dims.into()));
    // A scene needs a body to be read; the world is built without it.
    fields.insert(
        "bodies".into(),
        serde_json::json!([{ "blueprint": { "builtin": "rectangle", "width": 1, "height": 1 } }]),
    );
    let spec: SceneSpec = match serde_json::from_value(Value::Object(fields.clone())) {
        Ok(s) => s,
        Err(e) => {
            for (k, v) in fields {
                let one = Map::from_iter([
                    (
                        "bodies".to_string(),
                        serde_json::json!([{ "blueprint": { "builtin": "human" } }]),
                    ),
                    (k.clone(), v),
                ]);
                if let Err(e) = serde_json::from_value::<SceneSpec>(Value::Object(one)) {
                    return Err(PyValueError::new_err(format!("{k}: {e}")));
                }
            }
            return Err(PyValueError::new_err(e.to_string()));
        }
    };
    Ok(match dims {
        3 => AnyWorld::Three(
            softbody_scene::world_of::<Dim3>(&spec).map_err(|e| scene_error(e, ""))?,
        ),
        _ => {
            AnyWorld::Two(softbody_scene::world_of::<Dim2>(&spec).map_err(|e| scene_error(e, ""))?)
        }
    })
}
