//! `softbody.Scene` and its `Result`: scene files run headless, as `softbody simulate` runs them.

use std::path::PathBuf;

use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use softbody_scene::files::Disk;
use softbody_scene::{AnyScene, RunOptions, RunResult};

use crate::any::{AnyBody, AnyWorld, owned_array};
use crate::body::{Body, value_to_py};
use crate::convert::{scene_error, to_json};
use crate::place::World;

/// A scene: bodies, their deformations, a world and a run, as a JSON scene file describes them
/// (`docs/scene-format.md`). `run()` gives what `softbody simulate` writes for the same file, bit
/// for bit.
#[pyclass(module = "softbody._softbody", name = "Scene")]
pub struct Scene {
    scene: AnyScene,
}

impl Scene {
    /// A copy of the scene's world, rigid bodies or not (for a picture).
    pub fn world_snapshot(&self) -> AnyWorld {
        match &self.scene {
            AnyScene::Two(s) => AnyWorld::Two(s.world.clone()),
            AnyScene::Three(s) => AnyWorld::Three(s.world.clone()),
        }
    }
}

#[pymethods]
impl Scene {
    /// Reads a scene file; the blueprint files and textures it names are found beside it.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        softbody_scene::load(&path, &Disk)
            .map(|scene| Self { scene })
            .map_err(|e| scene_error(e, ""))
    }

    /// A scene from JSON text; file names in it are relative to the current folder.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        AnyScene::from_json(text, None, &Disk)
            .map(|scene| Self { scene })
            .map_err(|e| scene_error(e, ""))
    }

    /// A scene from a dict shaped as a scene file (`{"bodies": [...], "steps": 100}`).
    #[staticmethod]
    fn from_dict(spec: &Bound<'_, PyDict>) -> PyResult<Self> {
        let value = to_json(spec.as_any(), "")?;
        // Pretty, so that a message's line and column point into a readable text.
        let text = serde_json::to_string_pretty(&value)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Self::from_json(&text)
    }

    /// 2 or 3.
    #[getter]
    fn dimensions(&self) -> usize {
        self.scene.dimensions()
    }

    /// The scene's description, or `None`.
    #[getter]
    fn description(&self) -> Option<String> {
        match &self.scene {
            AnyScene::Two(s) => s.description.clone(),
            AnyScene::Three(s) => s.description.clone(),
        }
    }

    /// Copies of the scene's bodies as they start the run (deformed by their drags and
    /// released).
    #[getter]
    fn bodies(&self) -> Vec<Body> {
        match &self.scene {
            AnyScene::Two(s) => s
                .bodies()
                .iter()
                .map(|b| Body::own(AnyBody::Two(Box::new(b.clone()))))
                .collect(),
            AnyScene::Three(s) => s
                .bodies()
                .iter()
                .map(|b| Body::own(AnyBody::Three(Box::new(b.clone()))))
                .collect(),
        }
    }

    /// A copy of the scene's world as the run starts, to step by hand (`World.step`). Rigid
    /// bodies are not in it (a scene with them runs with `run()`).
    #[getter]
    fn world(&self) -> PyResult<World> {
        let rigid = match &self.scene {
            AnyScene::Two(s) => !s.rigid.is_empty(),
            AnyScene::Three(s) => !s.rigid.is_empty(),
        };
        if rigid {
            return Err(PyValueError::new_err(
                "the scene has rigid bodies, which run with the coupling: use Scene.run()",
            ));
        }
        Ok(World::of(self.world_snapshot()))
    }

    /// Runs the scene to its stop (`steps`, or `until_rest`) with the GIL released, and returns
    /// the result. The scene itself does not change: each run starts from the beginning. With
    /// `trace`, each body's kinetic energy and largest distance to a goal after every step.
    #[pyo3(signature = (*, trace=false))]
    fn run(&self, py: Python<'_>, trace: bool) -> PyResult<RunOutput> {
        let mut scene = self.scene.clone();
        let options = RunOptions { trace };
        let result = py.detach(move || match &mut scene {
            AnyScene::Two(s) => s.run(&options),
            AnyScene::Three(s) => s.run(&options),
        });
        RunOutput::new(py, result)
    }

    fn __repr__(&self) -> String {
        let (n, d) = match &self.scene {
            AnyScene::Two(s) => (s.bodies().len(), 2),
            AnyScene::Three(s) => (s.bodies().len(), 3),
        };
        format!("Scene({d}D, {n} bodies)")
    }
}

/// The result of `Scene.run()`: what `softbody simulate` writes, with NumPy arrays.
#[pyclass(module = "softbody._softbody", name = "Result")]
pub struct RunOutput {
    result: RunResult,
    bodies: Vec<Py<BodyOutput>>,
}

impl RunOutput {
    fn new(py: Python<'_>, result: RunResult) -> PyResult<Self> {
        let d = if result
            .bodies
            .first()
            .and_then(|b| b.positions.first())
            .is_some_and(|p| p.len() == 3)
        {
            3
        } else {
            2
        };
        let bodies = result
            .bodies
            .iter()
            .map(|b| Py::new(py, BodyOutput::new(py, b, d)))
            .collect::<PyResult<Vec<_>>>()?;
        Ok(Self { result, bodies })
    }
}

#[pymethods]
impl RunOutput {
    /// Steps run.
    #[getter]
    fn steps(&self) -> u64 {
        self.result.steps
    }

    /// `steps × dt`, seconds.
    #[getter]
    fn simulated_seconds(&self) -> f64 {
        self.result.simulated_seconds
    }

    /// Whether every body is at rest at the end.
    #[getter]
    fn at_rest(&self) -> bool {
        self.result.at_rest
    }

    /// One `BodyResult` per body of the scene, in order.
    #[getter]
    fn bodies(&self, py: Python<'_>) -> Vec<Py<BodyOutput>> {
        self.bodies.iter().map(|b| b.clone_ref(py)).collect()
    }

    /// Obstacles, rigid bodies and clipping as `softbody simulate` writes them: the whole result
    /// as a dict (JSON's types: lists, not arrays).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v =
            serde_json::to_value(&self.result).map_err(|e| PyValueError::new_err(e.to_string()))?;
        value_to_py(py, &v)
    }

    /// The result as the compact JSON `softbody simulate` writes (one line and a newline).
    fn to_json(&self) -> String {
        self.result.to_json()
    }

    fn __repr__(&self) -> String {
        format!(
            "Result({} steps, {} bodies, {})",
            self.result.steps,
            self.result.bodies.len(),
            if self.result.at_rest {
                "at rest"
            } else {
                "moving"
            }
        )
    }
}

/// One body's result: its final positions and velocities (NumPy arrays), whether and when it
/// came to rest, its fitted pose, and with `trace` its per-step energy.
#[pyclass(module = "softbody._softbody", name = "BodyResult")]
pub struct BodyOutput {
    positions: Py<PyArray2<f32>>,
    velocities: Py<PyArray2<f32>>,
    kinetic_energy: Option<Py<PyArray1<f64>>>,
    max_goal_distance: Option<Py<PyArray1<f32>>>,
    result: softbody_scene::BodyResult,
}

impl BodyOutput {
    fn new(py: Python<'_>, b: &softbody_scene::BodyResult, d: usize) -> Self {
        let flat = |v: &[Vec<f32>]| -> Vec<f32> { v.iter().flatten().copied().collect() };
        let mut result = b.clone();
        let positions = owned_array(py, flat(&b.positions), d).unbind();
        let velocities = owned_array(py, flat(&b.velocities), d).unbind();
        let trace = result.trace.take();
        result.positions = Vec::new();
        result.velocities = Vec::new();
        Self {
            positions,
            velocities,
            kinetic_energy: trace
                .as_ref()
                .map(|t| PyArray1::from_vec(py, t.kinetic_energy.clone()).unbind()),
            max_goal_distance: trace
                .as_ref()
                .map(|t| PyArray1::from_vec(py, t.max_goal_distance.clone()).unbind()),
            result,
        }
    }
}

#[pymethods]
impl BodyOutput {
    /// Particle count.
    #[getter]
    fn particles(&self) -> usize {
        self.result.particles
    }

    /// Final positions, `(n, 2)` or `(n, 3)` float32, in particle order. The same array each
    /// time it is read (it was made once, from the run's own numbers, without a further copy).
    #[getter]
    fn positions(&self, py: Python<'_>) -> Py<PyArray2<f32>> {
        self.positions.clone_ref(py)
    }

    /// Final velocities, world units/s, as `positions`.
    #[getter]
    fn velocities(&self, py: Python<'_>) -> Py<PyArray2<f32>> {
        self.velocities.clone_ref(py)
    }

    /// Whether the body is at rest at the end.
    #[getter]
    fn at_rest(&self) -> bool {
        self.result.at_rest
    }

    /// The step at which it came to rest (from 1), or `None`.
    #[getter]
    fn rest_step(&self) -> Option<u64> {
        self.result.rest_step
    }

    /// The fitted pose's translation: centre of mass − rest centre of mass.
    #[getter]
    fn translation(&self) -> Vec<f64> {
        self.result.translation.clone()
    }

    /// The fitted pose's rotation, radians (2D: counter-clockwise in (−π, π]; 3D: the angle
    /// about its axis).
    #[getter]
    fn rotation(&self) -> f64 {
        self.result.rotation
    }

    /// 3D: the rotation as a unit quaternion `(w, x, y, z)`; 2D: `None`.
    #[getter]
    fn quaternion(&self) -> Option<[f64; 4]> {
        self.result.quaternion
    }

    /// The final centre of mass.
    #[getter]
    fn centre_of_mass(&self) -> Vec<f64> {
        self.result.centre_of_mass.clone()
    }

    /// A plastic body's plastic state `Sp` (column-major), or `None`.
    #[getter]
    fn plastic(&self) -> Option<Vec<f64>> {
        self.result.plastic.clone()
    }

    /// A body that can break: its pieces' particle indices; else `None`.
    #[getter]
    fn pieces(&self) -> Option<Vec<Vec<usize>>> {
        self.result.pieces.clone()
    }

    /// A body that can break: how many links broke; else `None`.
    #[getter]
    fn broken_links(&self) -> Option<u64> {
        self.result.broken_links
    }

    /// With `run(trace=True)`: kinetic energy after each step (float64); else `None`.
    #[getter]
    fn kinetic_energy(&self, py: Python<'_>) -> Option<Py<PyArray1<f64>>> {
        self.kinetic_energy.as_ref().map(|a| a.clone_ref(py))
    }

    /// With `run(trace=True)`: the largest distance to a goal after each step (float32); else
    /// `None`.
    #[getter]
    fn max_goal_distance(&self, py: Python<'_>) -> Option<Py<PyArray1<f32>>> {
        self.max_goal_distance.as_ref().map(|a| a.clone_ref(py))
    }

    fn __repr__(&self) -> String {
        format!(
            "BodyResult({} particles, {})",
            self.result.particles,
            if self.result.at_rest {
                "at rest"
            } else {
                "moving"
            }
        )
    }
}
