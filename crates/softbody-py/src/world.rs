//! `softbody.World`: bodies in a world of gravity, walls, obstacles and collisions.

use numpy::PyArray2;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use softbody::{Dim, Mode};

use crate::any::{AnyBody, AnyWorld, each};
use crate::body::Body;
use crate::build;
use crate::place::{Place, World, in_stretches};

#[pymethods]
impl World {
    /// An empty world in `dimensions` (2 or 3), with the scene format's world fields as keyword
    /// arguments: `dt` (s, default 0.1), `gravity`, `bounds` (`((min…), (max…))` or
    /// `{"min": …, "max": …}`), `obstacles` (a list of obstacle objects), `particle_collisions`,
    /// `restitution`, `friction`, `substeps`, `collision_iterations`.
    #[new]
    #[pyo3(signature = (*, dimensions=2, **params))]
    fn new(dimensions: u64, params: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        if !(2..=3).contains(&dimensions) {
            return Err(PyValueError::new_err(format!(
                "dimensions: {dimensions}, where 2 or 3 is needed"
            )));
        }
        Ok(Self {
            world: build::world(dimensions, params)?,
        })
    }

    /// Moves `body` into the world and returns it: the object now reads and drags the body in
    /// the world, and the world steps it.
    fn add<'py>(slf: &Bound<'py, Self>, body: &Bound<'py, Body>) -> PyResult<Bound<'py, Body>> {
        let py = slf.py();
        let mut b = body.try_borrow_mut()?;
        let Place::Own(own) = &b.place else {
            return Err(PyValueError::new_err("the body is in a world already"));
        };
        let mut w = slf.try_borrow_mut()?;
        if own.dimensions() != w.world.dimensions() {
            return Err(PyValueError::new_err(format!(
                "a {}D body cannot go into a {}D world",
                own.dimensions(),
                w.world.dimensions()
            )));
        }
        let release = each!(AnyBody: own, b => b.mode() == Mode::Release);
        if release && each!(AnyWorld: &w.world, w => w.is_physical()) {
            return Err(PyValueError::new_err(
                "the body is in the release mode, and this world has gravity, walls, obstacles or collisions, which act in the continuous mode only: make the body with mode=\"continuous\"",
            ));
        }
        let key = match (own.clone(), &mut w.world) {
            (AnyBody::Two(b), AnyWorld::Two(w)) => {
                let i = w.add(*b);
                w.bodies()[i].key()
            }
            (AnyBody::Three(b), AnyWorld::Three(w)) => {
                let i = w.add(*b);
                w.bodies()[i].key()
            }
            _ => return Err(PyValueError::new_err("dimensions differ")),
        };
        drop(w);
        b.place = Place::InWorld {
            world: slf.clone().unbind(),
            key,
            piece: 0,
        };
        drop(b);
        let _ = py;
        Ok(body.clone())
    }

    /// The bodies in the world, in order (a body that broke is several, each piece one).
    #[getter]
    fn bodies(slf: &Bound<'_, Self>) -> PyResult<Vec<Body>> {
        let w = slf.try_borrow()?;
        let keys: Vec<u64> =
            each!(AnyWorld: &w.world, w => w.bodies().iter().map(|b| b.key()).collect());
        let mut seen: Vec<u64> = Vec::new();
        let mut out = Vec::with_capacity(keys.len());
        for key in keys {
            let piece = seen.iter().filter(|&&k| k == key).count();
            seen.push(key);
            out.push(Body {
                place: Place::InWorld {
                    world: slf.clone().unbind(),
                    key,
                    piece,
                },
            });
        }
        Ok(out)
    }

    fn __len__(&self) -> usize {
        each!(AnyWorld: &self.world, w => w.bodies().len())
    }

    /// 2 or 3.
    #[getter]
    fn dimensions(&self) -> usize {
        self.world.dimensions()
    }

    /// The step, seconds.
    #[getter]
    fn dt(&self) -> f64 {
        each!(AnyWorld: &self.world, w => w.dt())
    }

    /// Steps taken.
    #[getter]
    fn steps(&self) -> u64 {
        each!(AnyWorld: &self.world, w => w.steps())
    }

    /// Simulated time, seconds.
    #[getter]
    fn time(&self) -> f64 {
        each!(AnyWorld: &self.world, w => w.time())
    }

    /// Whether every body is at rest.
    #[getter]
    fn is_at_rest(&self) -> bool {
        each!(AnyWorld: &self.world, w => w.is_at_rest())
    }

    /// Advances the world by `n` steps of its `dt`, with the GIL released.
    #[pyo3(signature = (n=1))]
    fn step(mut slf: PyRefMut<'_, Self>, n: u64) -> PyResult<()> {
        let py = slf.py();
        let world = &mut slf.world;
        let particles: usize =
            each!(AnyWorld: &*world, w => w.bodies().iter().map(|b| b.len()).sum());
        let step = |w: &mut AnyWorld, k| each!(AnyWorld: w, w => w.step_many(k));
        in_stretches(py, world, particles, n, None, step, |_| {})
    }

    /// Steps `n` times (as `step`) and returns every body's positions, in body order, before the
    /// first step and after every `every`-th: an array `(1 + n // every, particles, 2 or 3)` of
    /// float32, made with the GIL released and handed to NumPy without a copy. A body that breaks
    /// adds its pieces at the end of the bodies, so a frame after a break lists its particles in
    /// that order. A trajectory larger than 8 GiB is refused before any step.
    #[pyo3(signature = (n, every=1))]
    fn trajectory<'py>(
        mut slf: PyRefMut<'py, Self>,
        n: u64,
        every: u64,
    ) -> PyResult<Bound<'py, numpy::PyArray3<f32>>> {
        let py = slf.py();
        let dims = slf.world.dimensions();
        let world = &mut slf.world;
        let particles: usize =
            each!(AnyWorld: &*world, w => w.bodies().iter().map(|b| b.len()).sum());
        let frames = crate::any::trajectory_frames(n, every, particles, dims)?;
        let mut out: Vec<f32> = Vec::with_capacity(frames * particles * dims);
        let record = |w: &AnyWorld, out: &mut Vec<f32>| {
            each!(AnyWorld: w, w => {
                for b in w.bodies() {
                    out.extend_from_slice(bytemuck::cast_slice(b.positions()));
                }
            });
        };
        record(world, &mut out);
        let step = |w: &mut AnyWorld, k| each!(AnyWorld: w, w => w.step_many(k));
        in_stretches(py, world, particles, n, Some(every), step, |w| {
            record(w, &mut out);
        })?;
        crate::any::owned_array3(py, out, frames, dims)
    }

    /// Where each obstacle is now: a list of `(position, angle)`.
    #[getter]
    fn obstacles(&self) -> Vec<(Vec<f32>, f32)> {
        each!(AnyWorld: &self.world, w => w
            .obstacles()
            .iter()
            .map(|o| (components(o.position()), o.angle()))
            .collect())
    }

    /// All the particles of all the bodies, one array `(n, 2)` or `(n, 3)` in body order.
    fn all_positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        each!(AnyWorld: &self.world, w => {
            let mut flat: Vec<f32> = Vec::new();
            for b in w.bodies() {
                flat.extend_from_slice(bytemuck::cast_slice(b.positions()));
            }
            crate::any::owned_array(py, flat, dims_of_world(w))
        })
    }

    fn __repr__(&self) -> String {
        each!(AnyWorld: &self.world, w => format!(
            "World({}D, {} bodies, dt={}, {} steps)",
            dims_of_world(w),
            w.bodies().len(),
            w.dt(),
            w.steps()
        ))
    }
}

fn components<V: bytemuck::Pod>(v: V) -> Vec<f32> {
    bytemuck::cast_slice(&[v]).to_vec()
}

fn dims_of_world<D: Dim>(_: &softbody::World<D>) -> usize {
    D::N
}
