//! `softbody simulate --backend gpu`: a scene's bodies stepped on the GPU (`softbody-gpu`), its
//! result reported exactly as the CPU's run reports it.
//!
//! The steps run in batches with nothing read back between them. A scene that runs until rest
//! reads the bodies' states back after each batch, and stops at the step the last body came to
//! rest, as on the CPU: a release-mode body at rest does not move, so the world read is the world
//! of that step; a continuous body at rest still moves (within the tolerances), so a world with
//! one is uploaded again and stepped exactly that far.

use softbody::{BodyState, Dim, Mode};
use softbody_gpu::{Gpu, GpuWorld};
use softbody_scene::{RunResult, SceneDim, SceneOf, Stop};

/// Steps between read-backs of a run until rest.
const BATCH: u64 = 64;

/// Runs `scene` on `gpu` to its stop and returns its result.
///
/// # Errors
/// The GPU's message for a scene it does not run yet (rigid bodies, plasticity, collisions
/// between bodies, …) or a failed read-back.
pub fn run_on_gpu<D: SceneDim>(gpu: &Gpu, scene: &mut SceneOf<D>) -> Result<RunResult, String> {
    if !scene.rigid.is_empty() {
        return Err("not on the GPU yet: rigid bodies; use the CPU backend".into());
    }
    let mut on_gpu = GpuWorld::upload(gpu, &scene.world).map_err(|e| e.to_string())?;
    let steps = match scene.stop {
        Stop::Steps(n) => {
            on_gpu.step_many(n);
            n
        }
        Stop::UntilRest { max_steps } => {
            let steps = until_rest(&mut on_gpu, max_steps)?;
            let continuous = scene
                .world
                .bodies()
                .iter()
                .any(|b| b.mode() == Mode::Continuous);
            if continuous && steps < on_gpu.steps() {
                on_gpu = GpuWorld::upload(gpu, &scene.world).map_err(|e| e.to_string())?;
                on_gpu.step_many(steps);
            }
            steps
        }
    };
    let read = on_gpu.read().map_err(|e| e.to_string())?;
    for (body, r) in scene.world.bodies_mut().iter_mut().zip(read) {
        body.adopt_steps(&r.positions, &r.velocities, r.state, steps)
            .map_err(|e| e.to_string())?;
        body.adopt_calm_steps(r.calm_steps);
        if let Some(sp) = r.plastic {
            body.adopt_plastic_deformation(sp)
                .map_err(|e| e.to_string())?;
        }
        if let Some(pose) = r.pose {
            body.adopt_pose(&r.goals, pose).map_err(|e| e.to_string())?;
        }
    }
    scene.world.adopt_steps(steps);
    scene.world.adopt_substeps(on_gpu.last_substeps());
    Ok(scene.result_after(steps))
}

/// Steps until every body is at rest or `max_steps`; returns the steps the run took: the first
/// step after which every body was at rest.
fn until_rest<D: Dim>(on_gpu: &mut GpuWorld<D>, max_steps: u64) -> Result<u64, String> {
    let read = on_gpu.read().map_err(|e| e.to_string())?;
    if read
        .iter()
        .all(|b| matches!(b.state, BodyState::AtRest { .. }))
    {
        return Ok(0);
    }
    let mut done = 0;
    while done < max_steps {
        let n = BATCH.min(max_steps - done);
        on_gpu.step_many(n);
        done += n;
        if let Some(step) = on_gpu.first_rest().map_err(|e| e.to_string())? {
            return Ok(step);
        }
    }
    Ok(done)
}
