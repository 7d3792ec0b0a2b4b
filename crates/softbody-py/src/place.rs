//! Where a Python `Body` is: its own, or a handle into a `World`; and the `World`'s data, which
//! both sides reach (the methods of each are in `body.rs` and `world.rs`).

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::any::{AnyBody, AnyWorld, each};

/// Particle-steps per stretch of stepping with the GIL released: between stretches, Ctrl-C is
/// looked at (about 50 ms of work on two cores).
const STEPS_BETWEEN_SIGNALS: u64 = 1 << 26;

/// Steps per stretch for a body of `particles`: a multiple of 64, the release mode's block of
/// steps taken together (a stretch cut shorter would cost it speed, never bits).
fn stretch(particles: usize) -> u64 {
    (STEPS_BETWEEN_SIGNALS / (particles as u64).max(1)).div_ceil(64) * 64
}

/// Takes `n` steps of `target` (`advance(target, k)` takes `k`), of `particles` particles, in
/// stretches with the GIL released, looking at Ctrl-C between them; with `every`, calls
/// `frame(target)` after each multiple of that many steps (a stretch ends there).
///
/// # Errors
/// The core's error as `ValueError`, or the `KeyboardInterrupt` of a Ctrl-C.
pub fn in_stretches<T: Send>(
    py: Python<'_>,
    target: &mut T,
    particles: usize,
    n: u64,
    every: Option<u64>,
    advance: impl Fn(&mut T, u64) -> Result<(), softbody::Error> + Sync,
    mut frame: impl FnMut(&T),
) -> PyResult<()> {
    let per = stretch(particles);
    let every = every.unwrap_or(u64::MAX).max(1);
    let mut done = 0u64;
    while done < n {
        let next = (done / every).saturating_add(1).saturating_mul(every);
        let k = (next.min(n) - done).min(per);
        py.detach(|| advance(&mut *target, k))
            .map_err(crate::convert::core_error)?;
        done += k;
        if done.is_multiple_of(every) {
            frame(target);
        }
        py.check_signals()?;
    }
    Ok(())
}

/// Where a `Body`'s body is.
pub enum Place {
    /// Its own.
    Own(AnyBody),
    /// In a world: the `piece`-th of the world's bodies with key `key` (a body that broke is
    /// several, its first piece first).
    InWorld {
        /// The world.
        world: Py<World>,
        /// The key the world gave the body.
        key: u64,
        /// Which of its pieces.
        piece: usize,
    },
}

/// A world: bodies on one clock, with gravity, walls (`bounds`), obstacles, particle collisions,
/// restitution and friction, as a scene file's world fields (`docs/scene-format.md`), each a
/// keyword argument of the same name: `World(gravity=(0, -98), bounds=((0, 0), (512, 512)),
/// obstacles=[{"shape": {"type": "ball", "radius": 20}, "position": [256, 100]}])`.
///
/// Bodies in a world with gravity, walls, obstacles or collisions take the physical step, which
/// is the continuous mode's: make them with `mode="continuous"`.
#[pyclass(module = "softbody._softbody", name = "World")]
pub struct World {
    /// The world.
    pub world: AnyWorld,
}

impl World {
    /// The index of the `piece`-th body with key `key`.
    pub fn index_of(&self, key: u64, piece: usize) -> PyResult<usize> {
        each!(AnyWorld: &self.world, w => w.pieces_of(key).nth(piece))
            .ok_or_else(|| PyValueError::new_err("the body is no longer in its world"))
    }

    /// A world of the scene's (for `Scene.world`).
    pub fn of(world: AnyWorld) -> Self {
        Self { world }
    }
}
