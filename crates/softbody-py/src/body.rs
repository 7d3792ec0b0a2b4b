//! `softbody.Body`: a body of particles, on its own or in a world.

use std::path::PathBuf;

use numpy::{
    AllowTypeChange, PyArray2, PyArrayLike2, PyArrayMethods, PyReadonlyArray3,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::{Map, Value};
use softbody::{Dim, Mode};

use crate::any::{AnyBody, AnyWorld, BodyMut, BodyRef, array_vectors, each, vectors_array};
use crate::build;
use crate::convert::{core_error, scene_error, to_json};
use crate::place::{Place, in_stretches};

/// A body of particles: built from a blueprint, grid, point set or image; dragged, released and
/// stepped; its positions and velocities are NumPy arrays.
///
/// A body is made by one of the static methods (`Body.builtin`, `Body.blueprint`, `Body.grid`,
/// `Body.from_points`, `Body.from_image`, `Body.from_file`, `Body.from_dict`), which take every
/// parameter of the scene format as a keyword argument with the same name, default and range
/// (`spacing`, `origin`, `stiffness`, `damping`, `mode`, `plasticity`, …); a bad value raises
/// `ValueError` naming it. Added to a `World`, the body moves into it: this object then reads
/// and drags the body there, and the world steps it.
#[pyclass(module = "softbody._softbody", name = "Body")]
pub struct Body {
    /// Where the body is.
    pub place: Place,
}

impl Body {
    /// A body of its own.
    pub fn own(body: AnyBody) -> Self {
        Self {
            place: Place::Own(body),
        }
    }

    /// Runs `f` on the body, wherever it is.
    pub fn read<R>(
        &self,
        py: Python<'_>,
        f: impl FnOnce(BodyRef<'_>) -> PyResult<R>,
    ) -> PyResult<R> {
        match &self.place {
            Place::Own(AnyBody::Two(b)) => f(BodyRef::Two(b)),
            Place::Own(AnyBody::Three(b)) => f(BodyRef::Three(b)),
            Place::InWorld { world, key, piece } => {
                let w = world.try_borrow(py).map_err(|_| busy())?;
                let i = w.index_of(*key, *piece)?;
                match &w.world {
                    AnyWorld::Two(w) => f(BodyRef::Two(&w.bodies()[i])),
                    AnyWorld::Three(w) => f(BodyRef::Three(&w.bodies()[i])),
                }
            }
        }
    }

    /// Runs `f` on the body to change it, wherever it is.
    pub fn write<R>(
        &mut self,
        py: Python<'_>,
        f: impl FnOnce(BodyMut<'_>) -> PyResult<R>,
    ) -> PyResult<R> {
        match &mut self.place {
            Place::Own(AnyBody::Two(b)) => f(BodyMut::Two(b)),
            Place::Own(AnyBody::Three(b)) => f(BodyMut::Three(b)),
            Place::InWorld { world, key, piece } => {
                let mut w = world.try_borrow_mut(py).map_err(|_| busy())?;
                let i = w.index_of(*key, *piece)?;
                match &mut w.world {
                    AnyWorld::Two(w) => f(BodyMut::Two(&mut w.bodies_mut()[i])),
                    AnyWorld::Three(w) => f(BodyMut::Three(&mut w.bodies_mut()[i])),
                }
            }
        }
    }

    /// Sets the positions (or with `velocities`, the velocities) from an `(n, D)` array.
    fn assign(
        &mut self,
        py: Python<'_>,
        a: PyArrayLike2<'_, f32, AllowTypeChange>,
        velocities: bool,
    ) -> PyResult<()> {
        let view = a.as_array();
        let what = if velocities {
            "velocities"
        } else {
            "positions"
        };
        self.write(py, |b| {
            each!(BodyMut: b, b => {
                let v = array_vectors_of(b, view, what)?;
                if velocities { b.set_velocities(&v) } else { b.set_positions(&v) }.map_err(core_error)
            })
        })
    }

    /// The body, copied out of wherever it is.
    pub fn snapshot(&self, py: Python<'_>) -> PyResult<AnyBody> {
        self.read(py, |b| {
            Ok(match b {
                BodyRef::Two(b) => AnyBody::Two(Box::new(b.clone())),
                BodyRef::Three(b) => AnyBody::Three(Box::new(b.clone())),
            })
        })
    }
}

fn busy() -> PyErr {
    PyValueError::new_err("the body's world is being stepped on another thread")
}

/// A blueprint object with the given fields.
fn blueprint(fields: &[(&str, Option<Value>)]) -> Map<String, Value> {
    fields
        .iter()
        .filter_map(|(k, v)| v.clone().map(|v| ((*k).to_string(), v)))
        .collect()
}

fn num(v: Option<u64>) -> Option<Value> {
    v.map(|v| Value::Number(v.into()))
}

/// A point of `D` from a Python sequence.
pub fn point<D: Dim>(p: &[f32], what: &str) -> PyResult<D::Vector> {
    if p.len() != D::N {
        return Err(PyValueError::new_err(format!(
            "{what}: {} numbers, where a {}D body needs {}",
            p.len(),
            D::N,
            D::N
        )));
    }
    if p.iter().any(|v| !v.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{what}: {p:?} is not finite"
        )));
    }
    Ok(D::from_slice(p))
}

fn mode_name(b: BodyRef<'_>) -> &'static str {
    each!(BodyRef: b, b => b.mode().name())
}

#[pymethods]
impl Body {
    /// A built-in body: `rectangle`, `human`, `glass`, `glass_hollow` (2D), and in 3D `box`,
    /// `sphere`, `rectangle`, `human`, `glass`, `glass_hollow`. `box` and `sphere` are 3D; the
    /// others are 2D unless `dimensions=3`. `width` and `height` (cells) size a rectangle or box,
    /// `depth` a 3D rectangle, box or human, `radius` (cells) a sphere.
    #[staticmethod]
    #[pyo3(signature = (name, *, width=None, height=None, depth=None, radius=None, dimensions=None, **params))]
    #[allow(clippy::too_many_arguments)]
    fn builtin(
        name: &str,
        width: Option<u64>,
        height: Option<u64>,
        depth: Option<u64>,
        radius: Option<f64>,
        dimensions: Option<u64>,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let dims = dimensions.unwrap_or(if matches!(name, "box" | "sphere") {
            3
        } else {
            2
        });
        let radius = radius
            .map(|r| {
                serde_json::Number::from_f64(r)
                    .map(Value::Number)
                    .ok_or_else(|| PyValueError::new_err(format!("radius: {r} is not finite")))
            })
            .transpose()?;
        let bp = blueprint(&[
            ("builtin", Some(Value::String(name.to_string()))),
            ("width", num(width)),
            ("height", num(height)),
            ("depth", num(depth)),
            ("radius", radius),
        ]);
        build::body(dims, bp, params, "Body.builtin()").map(Self::own)
    }

    /// A body from a 0/1 blueprint: a string of rows (`"0110\n1111"`, or several layers apart by
    /// `---` lines for a 3D body) or a list of row strings. A 2D blueprint with `depth` is
    /// extruded into a 3D body.
    #[staticmethod]
    #[pyo3(signature = (rows, *, depth=None, **params))]
    fn blueprint(
        rows: &Bound<'_, PyAny>,
        depth: Option<u64>,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let rows: Vec<String> = if let Ok(text) = rows.extract::<String>() {
            text.lines().map(str::to_string).collect()
        } else {
            rows.extract().map_err(|_| {
                PyTypeError::new_err("rows: a string of rows or a list of row strings")
            })?
        };
        let layered = rows.iter().any(|r| r.trim() == "---");
        let dims = if layered || depth.is_some() { 3 } else { 2 };
        let grid = Value::Array(rows.into_iter().map(Value::String).collect());
        let bp = blueprint(&[("grid", Some(grid)), ("depth", num(depth))]);
        build::body(dims, bp, params, "Body.blueprint()").map(Self::own)
    }

    /// A full grid of `width × height` particles (× `depth` layers: a 3D box).
    #[staticmethod]
    #[pyo3(signature = (width, height, depth=None, **params))]
    fn grid(
        width: u64,
        height: u64,
        depth: Option<u64>,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let (dims, name) = if depth.is_some() {
            (3, "box")
        } else {
            (2, "rectangle")
        };
        let bp = blueprint(&[
            ("builtin", Some(Value::String(name.into()))),
            ("width", num(Some(width))),
            ("height", num(Some(height))),
            ("depth", num(depth)),
        ]);
        build::body(dims, bp, params, "Body.grid()").map(Self::own)
    }

    /// A body of the given points: an array of shape `(n, 2)` or `(n, 3)`, in world units (not
    /// moved by `origin` or `spacing`; `spacing` is their neighbour distance, for the defaults
    /// it scales).
    #[staticmethod]
    #[pyo3(signature = (points, **params))]
    fn from_points(
        points: PyArrayLike2<'_, f32, AllowTypeChange>,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let a = points.as_array();
        let dims = a.ncols() as u64;
        if !(2..=3).contains(&dims) {
            return Err(PyValueError::new_err(format!(
                "points: an array of shape {:?}, where (n, 2) or (n, 3) is needed",
                a.shape()
            )));
        }
        let mut list = Vec::with_capacity(a.nrows());
        for row in a.rows() {
            let mut c = Vec::with_capacity(row.len());
            for (k, v) in row.iter().enumerate() {
                let n = serde_json::Number::from_f64(f64::from(*v)).ok_or_else(|| {
                    PyValueError::new_err(format!("points[{}][{k}]: {v} is not finite", list.len()))
                })?;
                c.push(Value::Number(n));
            }
            list.push(Value::Array(c));
        }
        let bp = blueprint(&[("points", Some(Value::Array(list)))]);
        build::body(dims, bp, params, "Body.from_points()").map(Self::own)
    }

    /// A body from a blueprint file (`docs/blueprint-format.md`; a file with `---` lines is a 3D
    /// voxel blueprint).
    #[staticmethod]
    #[pyo3(signature = (path, *, depth=None, **params))]
    fn from_file(
        path: PathBuf,
        depth: Option<u64>,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let text = softbody_scene::read_any_blueprint_file(&path, &softbody_scene::files::Disk)
            .map_err(|m| PyValueError::new_err(format!("{}: {m}", path.display())))?;
        let layered = matches!(text, softbody_scene::AnyBlueprint::Voxels(_));
        let dims = if layered || depth.is_some() { 3 } else { 2 };
        let bp = blueprint(&[
            ("file", Some(Value::String(path.display().to_string()))),
            ("depth", num(depth)),
        ]);
        build::body(dims, bp, params, "Body.from_file()").map(Self::own)
    }

    /// A body from a picture: a PNG or JPEG file, or an RGBA (or RGB) array of shape
    /// `(height, width, 4)` of `uint8`. The picture is cut into `columns` cells across; a cell
    /// holds a particle where the picture covers at least `threshold` (0 … 1) of it, coverage
    /// read from the alpha channel where the picture has one (`coverage="auto"`), else from
    /// darkness (or as asked: `"alpha"`, `"dark"`).
    #[staticmethod]
    #[pyo3(signature = (image, *, columns=64, threshold=0.5, coverage="auto", depth=None, **params))]
    fn from_image(
        image: &Bound<'_, PyAny>,
        columns: usize,
        threshold: f32,
        coverage: &str,
        depth: Option<u64>,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let picture = if let Ok(path) = image.extract::<PathBuf>() {
            softbody_render::load_image(&path)
                .map_err(|m| PyValueError::new_err(format!("{}: {m}", path.display())))?
        } else {
            let a: PyReadonlyArray3<'_, u8> = image.extract().map_err(|_| {
                PyTypeError::new_err("image: a file name, or an array (height, width, 4) of uint8")
            })?;
            picture_of(&a)?
        };
        let coverage = softbody_render::Coverage::from_name(coverage).ok_or_else(|| {
            PyValueError::new_err(format!(
                "coverage: {coverage:?} is not one of {}",
                softbody_render::Coverage::NAMES.join(", ")
            ))
        })?;
        let bp = softbody_render::blueprint_from_image(&picture, columns, threshold, coverage)
            .map_err(core_error)?;
        let rows: Vec<Value> = (0..bp.height())
            .map(|r| {
                Value::String(
                    (0..bp.width())
                        .map(|c| if bp.get(r, c) { '1' } else { '0' })
                        .collect(),
                )
            })
            .collect();
        let dims = if depth.is_some() { 3 } else { 2 };
        let bp = blueprint(&[("grid", Some(Value::Array(rows))), ("depth", num(depth))]);
        build::body(dims, bp, params, "Body.from_image()").map(Self::own)
    }

    /// A body from a scene file's body object (a dict: `{"blueprint": {...}, "stiffness": ...}`),
    /// in `dimensions` (2 or 3); `mode` as a keyword.
    #[staticmethod]
    #[pyo3(signature = (spec, *, dimensions=2, mode=None))]
    fn from_dict(
        spec: &Bound<'_, PyDict>,
        dimensions: u64,
        mode: Option<String>,
    ) -> PyResult<Self> {
        let value = to_json(spec.as_any(), "")?;
        let Value::Object(mut fields) = value else {
            return Err(PyTypeError::new_err("spec: a dict"));
        };
        let Some(Value::Object(bp)) = fields.remove("blueprint") else {
            return Err(PyValueError::new_err(
                "blueprint: a body needs a blueprint object",
            ));
        };
        let params = PyDict::new(spec.py());
        for (k, v) in fields {
            params.set_item(k, value_to_py(spec.py(), &v)?)?;
        }
        if let Some(mode) = mode {
            params.set_item("mode", mode)?;
        }
        build::body(dimensions, bp, Some(&params), "Body.from_dict()").map(Self::own)
    }

    /// 2 or 3.
    #[getter]
    fn dimensions(&self, py: Python<'_>) -> PyResult<usize> {
        self.read(py, |b| Ok(each!(BodyRef: b, b => dims_of(b))))
    }

    fn __len__(&self, py: Python<'_>) -> PyResult<usize> {
        self.read(py, |b| Ok(each!(BodyRef: b, b => b.len())))
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let place = if matches!(self.place, Place::InWorld { .. }) {
            ", in a world"
        } else {
            ""
        };
        self.read(py, |b| {
            Ok(each!(BodyRef: b, b => format!(
                "Body({} particles, {}D, {} mode, {}{place})",
                b.len(),
                dims_of(b),
                b.mode().name(),
                if b.is_at_rest() { "at rest" } else { "moving" },
            )))
        })
    }

    /// Particle positions, an array of shape `(n, 2)` or `(n, 3)` of float32, in particle order
    /// (the blueprint read row by row from the top, layer by layer). A copy: it does not follow
    /// the body as it moves (`copy_positions_to` fills an array of your own). Assigning an array
    /// of that shape (any float dtype) moves the particles there.
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        self.read(py, |b| {
            Ok(each!(BodyRef: b, b => vectors_array_of(py, b, b.positions())))
        })
    }

    #[setter]
    fn set_positions(
        &mut self,
        py: Python<'_>,
        a: PyArrayLike2<'_, f32, AllowTypeChange>,
    ) -> PyResult<()> {
        self.assign(py, a, false)
    }

    /// Particle velocities, world units/s: as `positions`.
    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        self.read(py, |b| {
            Ok(each!(BodyRef: b, b => vectors_array_of(py, b, b.velocities())))
        })
    }

    #[setter]
    fn set_velocities(
        &mut self,
        py: Python<'_>,
        a: PyArrayLike2<'_, f32, AllowTypeChange>,
    ) -> PyResult<()> {
        self.assign(py, a, true)
    }

    /// The goal position of each particle (where shape matching pulls it), as `positions`.
    #[getter]
    fn goals<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        self.read(py, |b| {
            Ok(each!(BodyRef: b, b => vectors_array_of(py, b, b.goals())))
        })
    }

    /// The rest shape: each particle's offset from the rest centre of mass, as `positions`.
    #[getter]
    fn rest_offsets<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        self.read(py, |b| {
            Ok(each!(BodyRef: b, b => vectors_array_of(py, b, b.rest().offsets())))
        })
    }

    /// Copies the positions into `out`, a C-contiguous float32 array of shape `(n, 2)` or
    /// `(n, 3)`: no allocation, for reading a body every step.
    fn copy_positions_to(&self, py: Python<'_>, out: &Bound<'_, PyArray2<f32>>) -> PyResult<()> {
        let mut w = out.try_readwrite().map_err(|_| {
            PyValueError::new_err("out: the array is borrowed elsewhere or not writable")
        })?;
        let shape = w.shape().to_vec();
        let slice = w
            .as_slice_mut()
            .map_err(|_| PyValueError::new_err("out: a C-contiguous array is needed"))?;
        self.read(py, |b| {
            each!(BodyRef: b, b => {
                let src: &[f32] = bytemuck::cast_slice(b.positions());
                if slice.len() != src.len() || shape.get(1) != Some(&dims_of(b)) {
                    return Err(PyValueError::new_err(format!(
                        "out: an array of shape {shape:?}, where ({}, {}) is needed",
                        b.len(),
                        dims_of(b)
                    )));
                }
                slice.copy_from_slice(src);
                Ok(())
            })
        })
    }

    /// The particle masses, or `None` when every particle weighs 1.
    #[getter]
    fn masses<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, numpy::PyArray1<f32>>>> {
        self.read(py, |b| {
            Ok(each!(BodyRef: b, b => b.rest().masses().map(|m| numpy::PyArray1::from_slice(py, m))))
        })
    }

    /// Whether the body is at rest (the release mode's settle is over, or the continuous mode's
    /// particles are all still).
    #[getter]
    fn is_at_rest(&self, py: Python<'_>) -> PyResult<bool> {
        self.read(py, |b| Ok(each!(BodyRef: b, b => b.is_at_rest())))
    }

    /// The step at which the body came to rest (counted from 1), or `None`.
    #[getter]
    fn rest_step(&self, py: Python<'_>) -> PyResult<Option<u64>> {
        self.read(py, |b| Ok(each!(BodyRef: b, b => b.rest_step())))
    }

    /// Steps taken.
    #[getter]
    fn steps(&self, py: Python<'_>) -> PyResult<u64> {
        self.read(py, |b| Ok(each!(BodyRef: b, b => b.steps())))
    }

    /// `"release"` or `"continuous"`.
    #[getter]
    fn mode(&self, py: Python<'_>) -> PyResult<&'static str> {
        self.read(py, |b| Ok(mode_name(b)))
    }

    #[setter]
    fn set_mode(&mut self, py: Python<'_>, name: &str) -> PyResult<()> {
        let mode = Mode::from_name(name).ok_or_else(|| {
            PyValueError::new_err(format!(
                "mode: unknown mode {name:?} (known: {})",
                Mode::NAMES.join(", ")
            ))
        })?;
        self.write(py, |b| {
            each!(BodyMut: b, b => b.set_mode(mode));
            Ok(())
        })
    }

    /// The particle spacing, world units.
    #[getter]
    fn spacing(&self, py: Python<'_>) -> PyResult<f32> {
        self.read(py, |b| Ok(each!(BodyRef: b, b => b.spacing())))
    }

    /// Stiffness α, 0 … 1: the fraction of the way to its goal a particle is pulled each step.
    #[getter]
    fn stiffness(&self, py: Python<'_>) -> PyResult<f32> {
        self.read(py, |b| Ok(each!(BodyRef: b, b => b.stiffness())))
    }

    #[setter]
    fn set_stiffness(&mut self, py: Python<'_>, v: f32) -> PyResult<()> {
        self.write(
            py,
            |b| each!(BodyMut: b, b => b.set_stiffness(v).map_err(core_error)),
        )
    }

    /// Damping δ, 0 … 1: the fraction of velocity lost each step.
    #[getter]
    fn damping(&self, py: Python<'_>) -> PyResult<f32> {
        self.read(py, |b| Ok(each!(BodyRef: b, b => b.damping())))
    }

    #[setter]
    fn set_damping(&mut self, py: Python<'_>, v: f32) -> PyResult<()> {
        self.write(
            py,
            |b| each!(BodyMut: b, b => b.set_damping(v).map_err(core_error)),
        )
    }

    /// Air drag, 1/s, in the continuous mode.
    #[getter]
    fn air_drag(&self, py: Python<'_>) -> PyResult<f32> {
        self.read(py, |b| Ok(each!(BodyRef: b, b => b.air_drag())))
    }

    #[setter]
    fn set_air_drag(&mut self, py: Python<'_>, v: f32) -> PyResult<()> {
        self.write(
            py,
            |b| each!(BodyMut: b, b => b.set_air_drag(v).map_err(core_error)),
        )
    }

    /// The index of the particle nearest `point` within `radius` world units, or `None`.
    #[pyo3(signature = (point, radius=12.0))]
    fn pick(&self, py: Python<'_>, point: Vec<f32>, radius: f32) -> PyResult<Option<usize>> {
        if !(radius.is_finite() && radius >= 0.0) {
            return Err(PyValueError::new_err(format!(
                "radius: {radius} is not a distance (finite, ≥ 0)"
            )));
        }
        self.read(
            py,
            |b| each!(BodyRef: b, b => Ok(b.pick(point_of(b, &point, "point")?, radius))),
        )
    }

    /// Drags particle `particle` by `by` (world units); the others follow by `falloff`:
    /// `"inverse_distance"` (the default: factor min(1, L/d)), `"individual"` (it alone, the
    /// thesis's `q`), `"gaussian"`, or a dict with the parameter (`{"gaussian": {"radius": 20}}`,
    /// `{"inverse_distance": {"length": 2}}`), as in a scene's drags.
    #[pyo3(signature = (particle, by, falloff=None))]
    fn drag(
        &mut self,
        py: Python<'_>,
        particle: usize,
        by: Vec<f32>,
        falloff: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let spec = falloff
            .map(|f| {
                let v = to_json(f, "falloff")?;
                serde_json::from_value(v)
                    .map_err(|e| PyValueError::new_err(format!("falloff: {e}")))
            })
            .transpose()?;
        let falloff =
            softbody_scene::falloff_of(spec.as_ref(), "falloff").map_err(|e| scene_error(e, ""))?;
        self.write(py, |b| {
            each!(BodyMut: b, b => {
                let by = point_of(b, &by, "by")?;
                b.drag(particle, by, falloff).map_err(core_error)
            })
        })
    }

    /// Holds particle `particle` at `target` through the steps that follow (until `unpin`).
    fn pin(&mut self, py: Python<'_>, particle: usize, target: Vec<f32>) -> PyResult<()> {
        self.write(py, |b| {
            each!(BodyMut: b, b => {
                let t = point_of(b, &target, "target")?;
                b.pin(particle, t).map_err(core_error)
            })
        })
    }

    /// Lets go of the pinned particle.
    fn unpin(&mut self, py: Python<'_>) -> PyResult<()> {
        self.write(py, |b| {
            each!(BodyMut: b, b => b.unpin());
            Ok(())
        })
    }

    /// The thesis's `s`: fits the rigid pose (centre of mass and rotation) to the deformed
    /// particles, fixes the goals, and lets the body spring back in the steps that follow.
    fn release(&mut self, py: Python<'_>) -> PyResult<()> {
        self.write(py, |b| {
            each!(BodyMut: b, b => b.release());
            Ok(())
        })
    }

    /// Puts the body back in its rest shape, still, at its rest place.
    fn reset(&mut self, py: Python<'_>) -> PyResult<()> {
        self.write(py, |b| {
            each!(BodyMut: b, b => b.reset());
            Ok(())
        })
    }

    /// Advances the body by `n` steps of `dt` seconds (bit for bit `n` single steps), with the
    /// GIL released: other Python threads run meanwhile. A body in a world is stepped by its
    /// world (`World.step`).
    #[pyo3(signature = (dt, n=1))]
    fn step(mut slf: PyRefMut<'_, Self>, dt: f32, n: u64) -> PyResult<()> {
        let py = slf.py();
        let Place::Own(body) = &mut slf.place else {
            return Err(PyValueError::new_err(
                "this body is in a world: step the world (World.step)",
            ));
        };
        let len = each!(AnyBody: &*body, b => b.len());
        let step = |b: &mut AnyBody, k| each!(AnyBody: b, b => b.step_many(dt, k));
        in_stretches(py, body, len, n, None, step, |_| {})
    }

    /// Steps `n` times (as `step`) and returns the positions before the first step and after
    /// every `every`-th: an array `(1 + n // every, particles, 2 or 3)` of float32, made on the
    /// way with the GIL released and handed to NumPy without a copy. A trajectory larger than
    /// 8 GiB is refused before any step.
    #[pyo3(signature = (dt, n, every=1))]
    fn trajectory<'py>(
        mut slf: PyRefMut<'py, Self>,
        dt: f32,
        n: u64,
        every: u64,
    ) -> PyResult<Bound<'py, numpy::PyArray3<f32>>> {
        let py = slf.py();
        let Place::Own(body) = &mut slf.place else {
            return Err(PyValueError::new_err(
                "this body is in a world: record the world (World.trajectory)",
            ));
        };
        let (len, dims) = (each!(AnyBody: &*body, b => b.len()), body.dimensions());
        let frames = crate::any::trajectory_frames(n, every, len, dims)?;
        let mut out: Vec<f32> = Vec::with_capacity(frames * len * dims);
        each!(AnyBody: &*body, b => out.extend_from_slice(bytemuck::cast_slice(b.positions())));
        let step = |b: &mut AnyBody, k| each!(AnyBody: b, b => b.step_many(dt, k));
        in_stretches(py, body, len, n, Some(every), step, |b| {
            each!(AnyBody: b, b => out.extend_from_slice(bytemuck::cast_slice(b.positions())));
        })?;
        crate::any::owned_array3(py, out, frames, dims)
    }

    /// `½ Σ m |v|²`.
    fn kinetic_energy(&self, py: Python<'_>) -> PyResult<f64> {
        self.read(py, |b| Ok(each!(BodyRef: b, b => b.kinetic_energy())))
    }

    /// The largest distance from a particle to its goal, world units.
    fn max_goal_distance(&self, py: Python<'_>) -> PyResult<f32> {
        self.read(py, |b| Ok(each!(BodyRef: b, b => b.max_goal_distance())))
    }

    /// The centre of mass, a tuple of 2 or 3 floats.
    #[getter]
    fn centre_of_mass(&self, py: Python<'_>) -> PyResult<Vec<f64>> {
        self.read(py, |b| {
            Ok(each!(BodyRef: b, b => {
                let c = b.centre_of_mass();
                (0..dims_of(b)).map(|k| dcomponent_of(b, c, k)).collect()
            }))
        })
    }

    /// A copy of this body, of its own (outside any world).
    fn copy(&self, py: Python<'_>) -> PyResult<Self> {
        Ok(Self::own(self.snapshot(py)?))
    }

    fn __copy__(&self, py: Python<'_>) -> PyResult<Self> {
        self.copy(py)
    }

    fn __deepcopy__(&self, py: Python<'_>, _memo: &Bound<'_, PyAny>) -> PyResult<Self> {
        self.copy(py)
    }
}

// Small generic helpers the `each!` arms call: each infers `D` from the body.

fn dims_of<D: Dim>(_: &softbody::Body<D>) -> usize {
    D::N
}

fn dcomponent_of<D: Dim>(_: &softbody::Body<D>, v: D::DVector, k: usize) -> f64 {
    D::dcomponent(v, k)
}

fn point_of<D: Dim>(_: &softbody::Body<D>, p: &[f32], what: &str) -> PyResult<D::Vector> {
    point::<D>(p, what)
}

fn vectors_array_of<'py, D: Dim>(
    py: Python<'py>,
    _: &softbody::Body<D>,
    v: &[D::Vector],
) -> Bound<'py, PyArray2<f32>> {
    vectors_array::<D>(py, v)
}

fn array_vectors_of<D: Dim>(
    b: &softbody::Body<D>,
    a: numpy::ndarray::ArrayView2<'_, f32>,
    what: &str,
) -> PyResult<Vec<D::Vector>> {
    array_vectors::<D>(a, what, Some(b.len()))
}

/// A picture from an RGBA or RGB array.
fn picture_of(a: &PyReadonlyArray3<'_, u8>) -> PyResult<softbody_render::Image> {
    let v = a.as_array();
    let (h, w, c) = v.dim();
    if !(c == 3 || c == 4) || h == 0 || w == 0 {
        return Err(PyValueError::new_err(format!(
            "image: an array of shape ({h}, {w}, {c}), where (height, width, 4) or (height, width, 3) is needed"
        )));
    }
    let pixels_max = softbody_render::MAX_IMAGE_PIXELS;
    if (h as u64) * (w as u64) > pixels_max {
        return Err(PyValueError::new_err(format!(
            "image: {w} × {h} pixels, over the limit of {pixels_max}"
        )));
    }
    let mut pixels = Vec::with_capacity(h * w);
    for y in 0..h {
        for x in 0..w {
            let mut p = [255u8; 4];
            for k in 0..c {
                p[k] = v[[y, x, k]];
            }
            pixels.push(p);
        }
    }
    Ok(softbody_render::Image {
        width: w as u32,
        height: h as u32,
        pixels,
    })
}

/// A JSON value as the Python value it reads as.
pub fn value_to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    let json = py.import("json")?;
    json.call_method1("loads", (v.to_string(),))
}
