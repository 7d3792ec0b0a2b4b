//! `softbody simulate --backend gpu`: a scene's bodies stepped on the GPU (`softbody-gpu`), its
//! result reported exactly as the CPU's run reports it.
//!
//! The steps run in batches with nothing read back between them. A scene that runs until rest
//! reads the bodies back after each batch; since a release-mode body at rest does not move, the
//! world is as it was at the step the last body came to rest, and that is where the run stops,
//! as on the CPU.

use softbody::{BodyState, Dim};
use softbody_gpu::{Gpu, GpuWorld};
use softbody_scene::{RunResult, SceneDim, SceneOf, Stop};

/// Steps between read-backs of a run until rest.
const BATCH: u64 = 64;

/// Runs `scene` on `gpu` to its stop and returns its result.
///
/// # Errors
/// The GPU's message for a scene it does not run yet (rigid bodies, the continuous mode, the
/// physical world, …) or a failed read-back.
pub fn run_on_gpu<D: SceneDim>(gpu: &Gpu, scene: &mut SceneOf<D>) -> Result<RunResult, String> {
    if !scene.rigid.is_empty() {
        return Err("not on the GPU yet: rigid bodies; use the CPU backend".into());
    }
    let mut on_gpu = GpuWorld::upload(gpu, &scene.world).map_err(|e| e.to_string())?;
    let base: Vec<u64> = scene.world.bodies().iter().map(|b| b.steps()).collect();
    let steps = match scene.stop {
        Stop::Steps(n) => {
            on_gpu.step_many(n);
            n
        }
        Stop::UntilRest { max_steps } => until_rest(&mut on_gpu, &base, max_steps)?,
    };
    let read = on_gpu.read().map_err(|e| e.to_string())?;
    for (body, r) in scene.world.bodies_mut().iter_mut().zip(read) {
        body.adopt_release_steps(&r.positions, &r.velocities, r.state, steps)
            .map_err(|e| e.to_string())?;
    }
    scene.world.adopt_steps(steps);
    Ok(scene.result_after(steps))
}

/// Steps until every body is at rest or `max_steps`; returns the steps the run took. `base` is
/// each body's step count at the start (the steps its rest step is counted in).
fn until_rest<D: Dim>(
    on_gpu: &mut GpuWorld<D>,
    base: &[u64],
    max_steps: u64,
) -> Result<u64, String> {
    // The run's step at which the last body came to rest, once all are.
    let at_rest = |on_gpu: &GpuWorld<D>| -> Result<Option<u64>, String> {
        let read = on_gpu.read().map_err(|e| e.to_string())?;
        Ok(read
            .iter()
            .zip(base)
            .map(|(b, &base)| match b.state {
                BodyState::AtRest { step } => Some(step.saturating_sub(base)),
                _ => None,
            })
            .try_fold(0u64, |last, s| s.map(|s| last.max(s))))
    };
    if at_rest(on_gpu)?.is_some() {
        return Ok(0);
    }
    let mut done = 0;
    while done < max_steps {
        let n = BATCH.min(max_steps - done);
        on_gpu.step_many(n);
        done += n;
        if let Some(step) = at_rest(on_gpu)? {
            return Ok(step.min(done));
        }
    }
    Ok(done)
}
