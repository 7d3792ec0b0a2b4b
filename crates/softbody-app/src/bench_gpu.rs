//! `softbody bench --backend gpu`: the bench bodies stepped on the GPU (`softbody-gpu`), timed from
//! the first submission to the GPU having run the last step, nothing read back in between.

use serde::Serialize;
use softbody::{Body, Dim, World};
use softbody_gpu::{Gpu, GpuWorld};
use web_time::Instant;

/// One mode at one size on the GPU.
#[derive(Debug, Serialize)]
pub(crate) struct GpuMeasurement {
    /// The adapter, as its driver names it.
    pub adapter: String,
    /// The graphics API it ran on.
    pub backend: String,
    pub particles: usize,
    pub mode: String,
    pub steps: u64,
    pub repeats: usize,
    /// Median simulation steps per second.
    pub steps_per_second: f64,
    /// Median particle-steps per second.
    pub particle_steps_per_second: f64,
    pub min_particle_steps_per_second: f64,
    pub max_particle_steps_per_second: f64,
    /// GPU / CPU particle-steps per second (the CPU's row with the most threads), when it ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ratio_vs_cpu: Option<f64>,
}

/// Whether `mode` runs on the GPU yet: the release mode and the continuous mode's rigid and
/// linear goals, not its quadratic ones.
pub(crate) fn supports(mode: &str) -> bool {
    matches!(
        mode.trim_end_matches("-3d"),
        "release" | "continuous" | "linear"
    )
}

/// Particle-steps per second of `repeats` timed repetitions (after one warm-up) of `steps` steps of
/// `body` from `displaced`, released, on `gpu`.
pub(crate) fn repetitions<D: Dim>(
    gpu: &Gpu,
    body: &Body<D>,
    displaced: &[D::Vector],
    h: f32,
    steps: u64,
    repeats: usize,
) -> Result<Vec<f64>, String> {
    let mut body = body.clone();
    body.set_positions(displaced).map_err(|e| e.to_string())?;
    body.release();
    let mut world = World::new(f64::from(h)).map_err(|e| e.to_string())?;
    world.add(body);
    let mut rates = Vec::with_capacity(repeats);
    for round in 0..=repeats {
        let mut on_gpu = GpuWorld::upload(gpu, &world).map_err(|e| e.to_string())?;
        on_gpu.finish().map_err(|e| e.to_string())?;
        let t0 = Instant::now();
        on_gpu.step_many(steps);
        on_gpu.finish().map_err(|e| e.to_string())?;
        let secs = t0.elapsed().as_secs_f64().max(1e-9);
        if round == 0 {
            let read = on_gpu.read().map_err(|e| e.to_string())?;
            if read
                .iter()
                .any(|b| matches!(b.state, softbody::BodyState::AtRest { .. }))
            {
                return Err(format!(
                    "{} particles on the GPU: the body came to rest within {steps} steps; use fewer --steps",
                    on_gpu.particle_count()
                ));
            }
        } else {
            rates.push(on_gpu.particle_count() as f64 * steps as f64 / secs);
        }
    }
    Ok(rates)
}
