//! `softbody bench --backend gpu`: the bench bodies stepped on the GPU (`softbody-gpu`), nothing
//! read back in between, timed by the GPU's own timestamps where the device has them (the start
//! and end of each submission's pass), else from the first submission to the GPU having run the
//! last step.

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
    /// How the steps were timed: `gpu timestamps` or `wall clock`.
    pub timed_by: &'static str,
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
    /// The memory traffic a step must move per particle, bytes (see [`bytes_per_particle_step`]).
    pub bytes_per_particle_step: f64,
    /// The median rate times those bytes: the memory bandwidth the steps used, GB/s.
    pub gigabytes_per_second: f64,
    /// GPU / CPU particle-steps per second (the CPU's row with the most threads), when it ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ratio_vs_cpu: Option<f64>,
}

/// The bytes a step of `mode` must move per particle, counted from the shader's reads and writes
/// of particle data (`f32` components, the `u32` owner): the release mode reads x, v, g and the
/// owner and writes x, v, and its stopping pass reads the owner again; the continuous mode reads
/// x, v, q and the owner and writes x, v, g. Per-body data (a few hundred bytes) is left out.
pub(crate) fn bytes_per_particle_step(mode: &str) -> f64 {
    let n = if mode.ends_with("-3d") { 3.0 } else { 2.0 };
    if mode.trim_end_matches("-3d") == "release" {
        20.0 * n + 8.0
    } else {
        24.0 * n + 4.0
    }
}

/// Whether `mode` runs on the GPU: the release mode and the continuous mode's rigid, linear and
/// quadratic goals.
pub(crate) fn supports(mode: &str) -> bool {
    matches!(
        mode.trim_end_matches("-3d"),
        "release" | "continuous" | "linear" | "quadratic"
    )
}

/// Particle-steps per second of `repeats` timed repetitions (after one warm-up) of `steps` steps of
/// `body` from `displaced`, released, on `gpu`; and whether the GPU's timestamps timed them.
pub(crate) fn repetitions<D: Dim>(
    gpu: &Gpu,
    body: &Body<D>,
    displaced: &[D::Vector],
    h: f32,
    steps: u64,
    repeats: usize,
) -> Result<(Vec<f64>, bool), String> {
    let mut body = body.clone();
    body.set_positions(displaced).map_err(|e| e.to_string())?;
    body.release();
    let mut world = World::new(f64::from(h)).map_err(|e| e.to_string())?;
    world.add(body);
    let mut rates = Vec::with_capacity(repeats);
    let mut stamped = true;
    for round in 0..=repeats {
        let mut on_gpu = GpuWorld::upload(gpu, &world).map_err(|e| e.to_string())?;
        on_gpu.finish().map_err(|e| e.to_string())?;
        let t0 = Instant::now();
        let gpu_secs = on_gpu.step_many_timed(steps).map_err(|e| e.to_string())?;
        on_gpu.finish().map_err(|e| e.to_string())?;
        let wall = t0.elapsed().as_secs_f64();
        let secs = match gpu_secs {
            Some(s) if s > 0.0 => s,
            _ => {
                stamped = false;
                wall
            }
        }
        .max(1e-9);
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
    Ok((rates, stamped))
}
