//! `softbody bench`: the thesis's performance test, headless, against the thesis's own C++ loop.
//!
//! Bodies of 2^10 … 2^20 particles on a square lattice, each particle displaced from its goal by the
//! same pseudo-random offsets as `shared/bench/seed_step.cpp` (the thesis's settle loop, restated),
//! stepped with the same constants (`a` = α = 0.02, `fp` = 1 − damping = 0.98, interval = h = 10).
//! Each measurement is repeated after a warm-up; the median and the spread are reported, as
//! particle-steps per second, and — with `--vs-seed` — as a ratio against the C++ loop compiled with
//! `g++ -O2` and run at the same sizes and steps in the same run. Repetitions of every configuration
//! and of the seed loop take turns, so that a busy moment of a shared machine slows all of them alike
//! and the ratios stay fair.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

use glam::Vec2;
use glam::Vec3;
use serde::Serialize;
use softbody::{Body, BodyBuilder, Deformation, Dim, Dim2, Dim3, Mode, RestTolerance};
use softbody_render::{Canvas, Overlays, Style, View, draw_body};
use softbody_scene::write_atomic;

/// Arguments of `softbody bench`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Particle counts, comma-separated; `2^k` is accepted. Default: 2^10, 2^11, …, 2^20.
    #[arg(long, value_delimiter = ',')]
    sizes: Vec<String>,
    /// Modes: release, continuous (rigid), linear, quadratic (continuous, β 0.5); each with `-3d`
    /// for a 3D body (a cubic lattice).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "release,continuous,linear,quadratic,release-3d,continuous-3d"
    )]
    modes: Vec<String>,
    /// Thread counts to measure, comma-separated; `all` is every core. Default: 1 and all.
    #[arg(long, value_delimiter = ',')]
    threads: Vec<String>,
    /// Timed repetitions per measurement (after one warm-up).
    #[arg(long, default_value_t = 5)]
    repeats: usize,
    /// Steps per repetition (default: about 5·10^7 particle-steps, 50 to 500 steps).
    #[arg(long)]
    steps: Option<u64>,
    /// Also build and run the thesis's C++ settle loop (needs g++) and print our/seed ratios.
    #[arg(long)]
    vs_seed: bool,
    /// Where seed_step.cpp is (default: shared/bench/seed_step.cpp beside or above the current folder).
    #[arg(long)]
    seed_source: Option<PathBuf>,
    /// Skip the headless renderer's frame rate.
    #[arg(long)]
    no_render: bool,
    /// Skip the physical world's rows (lattice regions, 20 colliding bodies).
    #[arg(long)]
    no_world: bool,
    /// Only the physical world's rows.
    #[arg(long, conflicts_with = "no_world")]
    world_only: bool,
    /// Where the bodies are stepped: `cpu`, `gpu` (wgpu compute, `softbody-gpu`; the modes it
    /// runs so far: release, continuous, linear, quadratic and their -3d forms) or `both`, side by side with
    /// the GPU/CPU ratio.
    #[arg(long, default_value = "cpu", value_parser = ["cpu", "gpu", "both"])]
    backend: String,
    /// Print JSON instead of the table.
    #[arg(long)]
    json: bool,
    /// Also write the JSON report to this file (atomically).
    #[arg(long)]
    out: Option<PathBuf>,
}

const ALPHA: f32 = 0.02;
const DAMPING: f32 = 0.02;
const H: f32 = 10.0;
const LATTICE: f32 = 8.0;
const MAX_BENCH_PARTICLES: u64 = 1 << 24;

#[derive(Debug, Serialize)]
struct Machine {
    cores: usize,
    cpu: String,
    /// The last-level cache, as the kernel reports it (e.g. "480 MiB").
    cache: Option<String>,
    memory_bytes: Option<u64>,
    os: String,
}

#[derive(Debug, Serialize)]
struct Measurement {
    particles: usize,
    mode: String,
    threads: usize,
    steps: u64,
    repeats: usize,
    /// Median simulation steps per second.
    steps_per_second: f64,
    /// Median particle-steps per second.
    particle_steps_per_second: f64,
    /// Slowest and fastest repetition, particle-steps per second.
    min_particle_steps_per_second: f64,
    max_particle_steps_per_second: f64,
    /// Heap bytes of the body's particle arrays per particle.
    bytes_per_particle: f64,
    /// our / seed particle-steps per second at this size, when the seed ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    ratio_vs_seed: Option<f64>,
}

#[derive(Debug, Serialize)]
struct SeedMeasurement {
    particles: usize,
    steps: u64,
    particle_steps_per_second: f64,
    min_particle_steps_per_second: f64,
    max_particle_steps_per_second: f64,
}

#[derive(Debug, Serialize)]
struct RenderMeasurement {
    particles: usize,
    width: u32,
    height: u32,
    /// Median frames per second: clear, draw every particle, one thread.
    frames_per_second: f64,
    min_frames_per_second: f64,
    max_frames_per_second: f64,
}

#[derive(Debug, Serialize)]
struct Report {
    machine: Machine,
    alpha: f32,
    damping: f32,
    h: f32,
    measurements: Vec<Measurement>,
    render: Vec<RenderMeasurement>,
    seed: Vec<SeedMeasurement>,
    #[serde(skip_serializing_if = "Option::is_none")]
    seed_unavailable: Option<String>,
    /// Lattice regions at w = 1, 2, 4.
    regions: Vec<crate::bench_world::RegionMeasurement>,
    /// 100 000 particles in 20 colliding bodies.
    world: Vec<crate::bench_world::WorldMeasurement>,
    /// Fracture limits on, nothing breaking, against off.
    fracture: Vec<crate::bench_world::FractureMeasurement>,
    /// The world row's pile with 200 of Rapier's rigid bodies on it.
    #[cfg(not(target_arch = "wasm32"))]
    rigid: Vec<crate::bench_rigid::RigidMeasurement>,
    /// The bench bodies on the GPU (`--backend gpu` or `both`).
    #[cfg(not(target_arch = "wasm32"))]
    gpu: Vec<crate::bench_gpu::GpuMeasurement>,
    peak_memory_bytes: Option<u64>,
}

fn parse_size(s: &str) -> Result<usize, String> {
    let s = s.trim();
    let n = if let Some(k) = s.strip_prefix("2^") {
        let k: u32 = k
            .parse()
            .map_err(|_| format!("--sizes: {s:?} is not a size"))?;
        if k >= 63 {
            return Err(format!("--sizes: {s} is too large"));
        }
        1u64 << k
    } else {
        s.parse::<u64>()
            .map_err(|_| format!("--sizes: {s:?} is not a whole number of particles"))?
    };
    if n == 0 {
        return Err("--sizes: 0 particles is not a body".into());
    }
    if n > MAX_BENCH_PARTICLES {
        return Err(format!(
            "--sizes: {n} is over the limit of {MAX_BENCH_PARTICLES} particles"
        ));
    }
    Ok(n as usize)
}

/// The seed's pseudo-random offsets: its LCG, one value in [−10, 10) per call.
fn seed_offsets() -> impl FnMut() -> f32 {
    let mut seed: u32 = 12345;
    move || {
        seed = seed.wrapping_mul(1_103_515_245).wrapping_add(12345);
        ((seed >> 16) % 1000) as f32 / 50.0 - 10.0
    }
}

/// The seed's body: a square lattice of `n` goals, each particle displaced by the seed's LCG offsets.
fn seed_lattice(n: usize) -> (Vec<Vec2>, Vec<Vec2>) {
    let side = (n as f64).sqrt().ceil() as usize;
    let mut next = seed_offsets();
    (0..n)
        .map(|i| {
            let g = Vec2::new((i % side) as f32, (i / side) as f32) * LATTICE;
            (g, g + Vec2::new(next(), next()))
        })
        .unzip()
}

/// The seed's body in 3D: a cubic lattice of `n` goals, each displaced by the same LCG offsets in
/// three components.
fn seed_lattice_3d(n: usize) -> (Vec<Vec3>, Vec<Vec3>) {
    let side = (n as f64).cbrt().ceil() as usize;
    let mut next = seed_offsets();
    (0..n)
        .map(|i| {
            let g = Vec3::new(
                (i % side) as f32,
                ((i / side) % side) as f32,
                (i / (side * side)) as f32,
            ) * LATTICE;
            (g, g + Vec3::new(next(), next(), next()))
        })
        .unzip()
}

/// The modes `--modes` knows: the 2D ones, and each with `-3d` for a 3D body.
const MODES: &str =
    "release, continuous, linear, quadratic, release-3d, continuous-3d, linear-3d, quadratic-3d";

/// A benchmark body in 2D or 3D, with its displaced starting positions.
enum BenchBody {
    Flat(Box<Body<Dim2>>, Vec<Vec2>),
    Deep(Box<Body<Dim3>>, Vec<Vec3>),
}

impl BenchBody {
    fn heap_bytes(&self) -> usize {
        match self {
            BenchBody::Flat(b, _) => b.heap_bytes(),
            BenchBody::Deep(b, _) => b.heap_bytes(),
        }
    }

    /// Timed repetitions on the GPU; see [`crate::bench_gpu::repetitions`].
    #[cfg(not(target_arch = "wasm32"))]
    fn on_gpu(
        &self,
        gpu: &softbody_gpu::Gpu,
        steps: u64,
        repeats: usize,
    ) -> Result<(Vec<f64>, bool), String> {
        match self {
            BenchBody::Flat(b, d) => crate::bench_gpu::repetitions(gpu, b, d, H, steps, repeats),
            BenchBody::Deep(b, d) => crate::bench_gpu::repetitions(gpu, b, d, H, steps, repeats),
        }
    }

    /// One timed repetition; see [`repetition`].
    fn repetition(&mut self, steps: u64, mode: &str) -> Result<f64, String> {
        match self {
            BenchBody::Flat(b, d) => repetition(b, d, steps, mode),
            BenchBody::Deep(b, d) => repetition(b, d, steps, mode),
        }
    }
}

fn builder<D: Dim>(goals: Vec<D::Vector>, mode: &str) -> Result<BodyBuilder<D>, String> {
    let (sim_mode, deformation) = match mode.trim_end_matches("-3d") {
        "release" => (Mode::Release, Deformation::Rigid),
        "continuous" => (Mode::Continuous, Deformation::Rigid),
        "linear" => (Mode::Continuous, Deformation::Linear { beta: 0.5 }),
        "quadratic" => (Mode::Continuous, Deformation::Quadratic { beta: 0.5 }),
        _ => return Err(format!("--modes: unknown mode {mode:?} (known: {MODES})")),
    };
    Ok(BodyBuilder::points(goals)
        .spacing(LATTICE)
        .stiffness(ALPHA)
        .damping(DAMPING)
        .mode(sim_mode)
        .deformation(deformation)
        .rest_tolerance(RestTolerance {
            position: 1e-4,
            velocity: 1e-4,
        }))
}

fn bench_body(n: usize, mode: &str) -> Result<BenchBody, String> {
    if mode.ends_with("-3d") {
        let (goals, displaced) = seed_lattice_3d(n);
        let body = builder::<Dim3>(goals, mode)?
            .build()
            .map_err(|e| e.to_string())?;
        return Ok(BenchBody::Deep(Box::new(body), displaced));
    }
    let (goals, displaced) = seed_lattice(n);
    let body = builder::<Dim2>(goals, mode)?
        .build()
        .map_err(|e| e.to_string())?;
    Ok(BenchBody::Flat(Box::new(body), displaced))
}

/// One timed repetition: reset the body to the displaced lattice, release, step. Returns
/// particle-steps per second.
fn repetition<D: Dim>(
    body: &mut Body<D>,
    displaced: &[D::Vector],
    steps: u64,
    mode: &str,
) -> Result<f64, String> {
    body.set_positions(displaced).map_err(|e| e.to_string())?;
    body.release();
    let t0 = Instant::now();
    body.step_many(H, steps).map_err(|e| e.to_string())?;
    let secs = t0.elapsed().as_secs_f64().max(1e-9);
    if body.is_at_rest() {
        return Err(format!(
            "{} particles, {mode}: the body came to rest within {steps} steps; use fewer --steps",
            body.len()
        ));
    }
    Ok(body.len() as f64 * steps as f64 / secs)
}

fn find_seed_source(explicit: Option<&Path>) -> Option<PathBuf> {
    if let Some(p) = explicit {
        return Some(p.to_path_buf());
    }
    let mut candidates = Vec::new();
    if let Ok(cwd) = std::env::current_dir() {
        for dir in cwd.ancestors().take(4) {
            candidates.push(dir.join("shared/bench/seed_step.cpp"));
            candidates.push(dir.join("../shared/bench/seed_step.cpp"));
        }
    }
    candidates
        .push(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/bench/seed_step.cpp"));
    candidates.into_iter().find(|p| p.is_file())
}

fn build_seed(explicit: Option<&Path>) -> Result<PathBuf, String> {
    let source = find_seed_source(explicit).ok_or(
        "seed_step.cpp not found (looked for shared/bench/seed_step.cpp; pass --seed-source)",
    )?;
    if !source.is_file() {
        return Err(format!("{}: not found", source.display()));
    }
    let exe = std::env::temp_dir().join(format!("softbody-seed-step-{}", std::process::id()));
    let out = Command::new("g++")
        .arg("-O2")
        .arg("-o")
        .arg(&exe)
        .arg(&source)
        .output()
        .map_err(|e| format!("cannot run g++: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "g++ failed on {}: {}",
            source.display(),
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(exe)
}

/// One run of the seed loop; returns its particle-steps per second.
fn run_seed(exe: &Path, n: usize, steps: u64) -> Result<f64, String> {
    let out = Command::new(exe)
        .arg(n.to_string())
        .arg(steps.to_string())
        .output()
        .map_err(|e| format!("cannot run the seed loop: {e}"))?;
    let line = String::from_utf8_lossy(&out.stdout);
    let v: serde_json::Value = serde_json::from_str(line.trim())
        .map_err(|e| format!("the seed loop printed {line:?}: {e}"))?;
    let done = v["steps"].as_u64().unwrap_or(0);
    if done != steps {
        return Err(format!(
            "the seed loop stopped after {done} of {steps} steps"
        ));
    }
    v["particle_steps_per_s"]
        .as_f64()
        .ok_or_else(|| "the seed loop printed no rate".to_string())
}

fn machine() -> Machine {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_string())
        })
        .unwrap_or_else(|| "unknown".into());
    let cache = (0..8)
        .rev()
        .find_map(|i| {
            std::fs::read_to_string(format!("/sys/devices/system/cpu/cpu0/cache/index{i}/size"))
                .ok()
        })
        .map(|s| s.trim().to_string());
    let memory_bytes = std::fs::read_to_string("/proc/meminfo").ok().and_then(|s| {
        let line = s.lines().find(|l| l.starts_with("MemTotal:"))?;
        line.split_whitespace()
            .nth(1)?
            .parse::<u64>()
            .ok()
            .map(|kb| kb * 1024)
    });
    Machine {
        cores: std::thread::available_parallelism().map_or(1, usize::from),
        cpu,
        cache,
        memory_bytes,
        os: std::env::consts::OS.to_string(),
    }
}

fn peak_memory() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

fn fmt_rate(r: f64) -> String {
    if r >= 1e9 {
        format!("{:.2} G", r / 1e9)
    } else if r >= 1e6 {
        format!("{:.1} M", r / 1e6)
    } else {
        format!("{:.0} k", r / 1e3)
    }
}

/// Runs `softbody bench`.
///
/// # Errors
/// A bad argument, an unwritable `--out`, or a failed measurement, as one message.
pub fn run(args: &BenchArgs) -> Result<ExitCode, String> {
    let sizes: Vec<usize> = if args.sizes.is_empty() {
        (10..=20).map(|k| 1usize << k).collect()
    } else {
        args.sizes
            .iter()
            .map(|s| parse_size(s))
            .collect::<Result<_, _>>()?
    };
    if args.repeats == 0 {
        return Err("--repeats: at least 1".into());
    }
    if let Some(out) = &args.out {
        crate::paths::check_writable(out)?;
    }
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    let mut threads: Vec<usize> = Vec::new();
    let thread_args: Vec<String> = if args.threads.is_empty() {
        vec!["1".into(), "all".into()]
    } else {
        args.threads.clone()
    };
    for t in &thread_args {
        let t = if t == "all" {
            cores
        } else {
            t.parse::<usize>()
                .ok()
                .filter(|&t| (1..=1024).contains(&t))
                .ok_or_else(|| {
                    format!("--threads: {t:?} is not a thread count (1 to 1024, or all)")
                })?
        };
        if !threads.contains(&t) {
            threads.push(t);
        }
    }
    for m in &args.modes {
        bench_body(1, m)?;
    }
    let cpu = args.backend != "gpu";
    #[cfg(not(target_arch = "wasm32"))]
    let gpu = if args.backend == "cpu" {
        None
    } else {
        let gpu = softbody_gpu::Gpu::new().map_err(|e| e.to_string())?;
        if !args.json {
            println!("GPU: {} ({})", gpu.name(), gpu.backend());
        }
        Some(gpu)
    };
    #[cfg(target_arch = "wasm32")]
    if args.backend != "cpu" {
        return Err("--backend gpu: not in the web build".into());
    }
    #[cfg(not(target_arch = "wasm32"))]
    let mut gpu_rows = Vec::new();
    let steps_for = |n: usize| {
        args.steps
            .unwrap_or_else(|| (50_000_000 / n as u64).clamp(50, 500))
    };

    let (seed_exe, seed_unavailable) = if args.vs_seed {
        match build_seed(args.seed_source.as_deref()) {
            Ok(exe) => (Some(exe), None),
            Err(e) => {
                eprintln!("bench: cannot run the seed loop: {e}");
                (None, Some(e))
            }
        }
    } else {
        (None, Some("not requested (--vs-seed)".to_string()))
    };
    let mut seed = Vec::new();
    let mut measurements = Vec::new();
    let mut render = Vec::new();
    let pools = threads
        .iter()
        .map(|&t| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .map(|p| (t, p))
                .map_err(|e| format!("cannot start {t} threads: {e}"))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let sizes = if args.world_only { Vec::new() } else { sizes };
    for &n in &sizes {
        let steps = steps_for(n);
        // Every configuration at this size, measured in turns: one repetition of each (the seed loop
        // included) per round, so that a slow moment of the machine hits all of them alike.
        let mut configs = Vec::new();
        for (t, _) in pools.iter().filter(|_| cpu) {
            for mode in &args.modes {
                let body = bench_body(n, mode)?;
                configs.push((*t, mode.clone(), body, Vec::with_capacity(args.repeats)));
            }
        }
        let mut seed_rates = Vec::with_capacity(args.repeats);
        for round in 0..=args.repeats {
            if let Some(exe) = &seed_exe {
                let rate = run_seed(exe, n, steps)?;
                if round > 0 {
                    seed_rates.push(rate);
                }
            }
            for (t, mode, body, rates) in &mut configs {
                let pool = &pools
                    .iter()
                    .find(|(pt, _)| pt == t)
                    .expect("pool per thread count")
                    .1;
                let rate = pool.install(|| body.repetition(steps, mode))?;
                if round > 0 {
                    rates.push(rate);
                }
            }
        }
        let seed_rate = if seed_rates.is_empty() {
            None
        } else {
            let (median, min, max) = crate::measure::median_and_spread(seed_rates);
            seed.push(SeedMeasurement {
                particles: n,
                steps,
                particle_steps_per_second: median,
                min_particle_steps_per_second: min,
                max_particle_steps_per_second: max,
            });
            Some(median)
        };
        for (t, mode, body, rates) in configs {
            let (median, min, max) = crate::measure::median_and_spread(rates);
            let m = Measurement {
                particles: n,
                mode,
                threads: t,
                steps,
                repeats: args.repeats,
                steps_per_second: median / n as f64,
                particle_steps_per_second: median,
                min_particle_steps_per_second: min,
                max_particle_steps_per_second: max,
                bytes_per_particle: body.heap_bytes() as f64 / n as f64,
                ratio_vs_seed: seed_rate.map(|s| median / s),
            };
            if !args.json {
                print_row(&m, seed_rate, measurements.is_empty());
            }
            measurements.push(m);
        }
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(gpu) = &gpu {
            for mode in &args.modes {
                if !crate::bench_gpu::supports(mode) {
                    continue;
                }
                let (rates, stamped) = bench_body(n, mode)?.on_gpu(gpu, steps, args.repeats)?;
                let (median, min, max) = crate::measure::median_and_spread(rates);
                let cpu_rate = measurements
                    .iter()
                    .filter(|m: &&Measurement| m.particles == n && &m.mode == mode)
                    .max_by_key(|m| m.threads)
                    .map(|m| m.particle_steps_per_second);
                let row = crate::bench_gpu::GpuMeasurement {
                    adapter: gpu.name().to_string(),
                    backend: gpu.backend().to_string(),
                    timed_by: if stamped {
                        "gpu timestamps"
                    } else {
                        "wall clock"
                    },
                    particles: n,
                    mode: mode.clone(),
                    steps,
                    repeats: args.repeats,
                    steps_per_second: median / n as f64,
                    particle_steps_per_second: median,
                    min_particle_steps_per_second: min,
                    max_particle_steps_per_second: max,
                    ratio_vs_cpu: cpu_rate.map(|c| median / c),
                    bytes_per_particle_step: crate::bench_gpu::bytes_per_particle_step(mode),
                    gigabytes_per_second: median
                        * crate::bench_gpu::bytes_per_particle_step(mode)
                        * 1e-9,
                };
                if !args.json {
                    println!(
                        "{:>9}  {:<13} gpu  {:>6}  {:>12.1}  {:>14}  {:>19}  {:.1} GB/s  {}",
                        n,
                        mode,
                        steps,
                        row.steps_per_second,
                        fmt_rate(median),
                        format!("{}–{}", fmt_rate(min), fmt_rate(max)),
                        row.gigabytes_per_second,
                        row.ratio_vs_cpu
                            .map_or(String::new(), |r| format!("{r:.2}× the CPU"))
                    );
                }
                gpu_rows.push(row);
            }
        }
        if !args.no_render {
            render.push(measure_render(n, args.repeats)?);
        }
    }
    if let Some(exe) = &seed_exe {
        let _ = std::fs::remove_file(exe);
    }
    let mut regions = Vec::new();
    let mut world = Vec::new();
    let mut fracture = Vec::new();
    #[cfg(not(target_arch = "wasm32"))]
    let mut rigid = Vec::new();
    if !args.no_world {
        for (t, pool) in &pools {
            let rows = crate::bench_world::measure_regions(pool, *t, args.repeats)?;
            let w = crate::bench_world::measure_world(pool, *t, args.repeats)?;
            let f = crate::bench_world::measure_fracture(pool, *t, args.repeats)?;
            if !args.json {
                for r in &rows {
                    println!(
                        "regions   {:>7} particles  w {}  {:>2} thr  {:>8.1} steps/s ({:.1}–{:.1})  cost {:.2}× w=1",
                        r.particles,
                        r.width,
                        r.threads,
                        r.steps_per_second,
                        r.min_steps_per_second,
                        r.max_steps_per_second,
                        r.cost_vs_w1
                    );
                }
                println!(
                    "world     {:>7} particles in {} bodies, collisions, {:>2} thr  {:>8.1} steps/s ({:.1}–{:.1}); {} substep(s), {} particles in the collision stage, {} contact pairs",
                    w.particles,
                    w.bodies,
                    w.threads,
                    w.steps_per_second,
                    w.min_steps_per_second,
                    w.max_steps_per_second,
                    w.substeps,
                    w.contact_candidates,
                    w.contact_pairs
                );
                println!(
                    "          per step (summed over bodies): {}",
                    w.stage_seconds
                        .iter()
                        .map(|(name, s)| format!("{name} {:.2} ms", s * 1e3))
                        .collect::<Vec<_>>()
                        .join(", ")
                );
            }
            if !args.json {
                for r in &f {
                    println!(
                        "fracture  {:>7} particles, {}, {:>2} thr  off {:>8.1} steps/s, on {:>8.1} steps/s: cost {:.3}× ({} broke)",
                        r.particles,
                        r.world,
                        r.threads,
                        r.off_steps_per_second,
                        r.on_steps_per_second,
                        r.cost_ratio,
                        r.broken
                    );
                }
            }
            regions.extend(rows);
            world.push(w);
            fracture.extend(f);
            #[cfg(not(target_arch = "wasm32"))]
            {
                let r = crate::bench_rigid::measure_rigid(pool, *t, args.repeats)?;
                if !args.json {
                    println!(
                        "rigid     {:>7} particles in {} bodies + {} rigid bodies (Rapier), {:>2} thr  {:>8.1} steps/s ({:.1}–{:.1}); {} substep(s), {} contacts",
                        r.particles,
                        r.soft_bodies,
                        r.rigid_bodies,
                        r.threads,
                        r.steps_per_second,
                        r.min_steps_per_second,
                        r.max_steps_per_second,
                        r.substeps,
                        r.contacts
                    );
                    println!(
                        "          per step: our stages {:.2} ms, Rapier {:.2} ms, coupling {:.2} ms",
                        r.soft_seconds * 1e3,
                        r.rapier_seconds * 1e3,
                        r.coupling_seconds * 1e3
                    );
                }
                rigid.push(r);
            }
        }
    }
    let report = Report {
        machine: machine(),
        alpha: ALPHA,
        damping: DAMPING,
        h: H,
        measurements,
        render,
        seed,
        seed_unavailable,
        regions,
        world,
        fracture,
        #[cfg(not(target_arch = "wasm32"))]
        rigid,
        #[cfg(not(target_arch = "wasm32"))]
        gpu: gpu_rows,
        peak_memory_bytes: peak_memory(),
    };
    let json = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())? + "\n";
    if args.json {
        print!("{json}");
    } else {
        print_summary(&report);
        let m = &report.machine;
        println!(
            "\nmachine: {} cores, {}, last-level cache {}, {:.1} GiB memory; peak memory of this run {:.1} MiB",
            m.cores,
            m.cpu,
            m.cache.as_deref().unwrap_or("unknown"),
            m.memory_bytes.unwrap_or(0) as f64 / 1073741824.0,
            report.peak_memory_bytes.unwrap_or(0) as f64 / 1048576.0
        );
        if let Some(why) = &report.seed_unavailable {
            println!("seed loop: {why}");
        }
    }
    if let Some(out) = &args.out {
        write_atomic(out, json.as_bytes())?;
    }
    Ok(ExitCode::SUCCESS)
}

/// Frames per second of the headless renderer drawing the `n`-particle bench body at 512 × 512.
fn measure_render(n: usize, repeats: usize) -> Result<RenderMeasurement, String> {
    let (width, height) = (512, 512);
    let (goals, displaced) = seed_lattice(n);
    let mut body = builder::<Dim2>(goals, "release")?
        .build()
        .map_err(|e| e.to_string())?;
    body.set_positions(&displaced).map_err(|e| e.to_string())?;
    let mut canvas = Canvas::new(width, height)?;
    let style = Style::default();
    let view = View::for_points(body.positions(), width, height);
    let overlays = Overlays::default();
    // Enough frames per repetition to time: about 0.1 s.
    let t0 = Instant::now();
    canvas.clear(style.background);
    draw_body(&mut canvas, &view, &body, &style, &overlays);
    let one = t0.elapsed().as_secs_f64().max(1e-6);
    let frames = ((0.1 / one).ceil() as usize).clamp(1, 1000);
    let mut rates = Vec::with_capacity(repeats);
    for _ in 0..repeats {
        let t0 = Instant::now();
        for _ in 0..frames {
            canvas.clear(style.background);
            draw_body(&mut canvas, &view, &body, &style, &overlays);
        }
        rates.push(frames as f64 / t0.elapsed().as_secs_f64().max(1e-9));
    }
    std::hint::black_box(canvas.pixels());
    let (median, min, max) = crate::measure::median_and_spread(rates);
    Ok(RenderMeasurement {
        particles: n,
        width,
        height,
        frames_per_second: median,
        min_frames_per_second: min,
        max_frames_per_second: max,
    })
}

/// The thesis's table: particles → steps per second (release, all threads) and frames per second.
fn print_summary(report: &Report) {
    // The thesis's table is of its 2D modes; a run of 3D rows alone has nothing to put in it.
    let flat = |m: &&Measurement| m.mode == "release" || m.mode == "continuous";
    if !report.measurements.iter().any(|m| flat(&m)) && report.render.is_empty() {
        return;
    }
    let max_threads = report
        .measurements
        .iter()
        .map(|m| m.threads)
        .max()
        .unwrap_or(1);
    println!("\nlike the thesis's table ({max_threads} threads; render: one thread, 512x512):");
    println!(
        "{:>9}  {:>14}  {:>17}  {:>10}",
        "particles", "release st/s", "continuous st/s", "render fps"
    );
    let sizes: Vec<usize> = {
        let mut v: Vec<usize> = report.measurements.iter().map(|m| m.particles).collect();
        v.dedup();
        v
    };
    for n in sizes {
        let find = |mode: &str| {
            report
                .measurements
                .iter()
                .find(|m| m.particles == n && m.threads == max_threads && m.mode == mode)
                .map_or("–".to_string(), |m| format!("{:.1}", m.steps_per_second))
        };
        let fps = report
            .render
            .iter()
            .find(|r| r.particles == n)
            .map_or("–".to_string(), |r| format!("{:.1}", r.frames_per_second));
        println!(
            "{n:>9}  {:>14}  {:>17}  {fps:>10}",
            find("release"),
            find("continuous")
        );
    }
}

fn print_row(m: &Measurement, seed: Option<f64>, header: bool) {
    if header {
        println!(
            "{:>9}  {:<13} {:>3}  {:>6}  {:>12}  {:>14}  {:>19}  {:>6}  {:>12}  {:>7}",
            "particles",
            "mode",
            "thr",
            "steps",
            "steps/s",
            "particle-st/s",
            "spread (min–max)",
            "B/p",
            "seed p-st/s",
            "ratio"
        );
    }
    println!(
        "{:>9}  {:<13} {:>3}  {:>6}  {:>12.1}  {:>14}  {:>19}  {:>6.1}  {:>12}  {:>7}",
        m.particles,
        m.mode,
        m.threads,
        m.steps,
        m.steps_per_second,
        fmt_rate(m.particle_steps_per_second),
        format!(
            "{}–{}",
            fmt_rate(m.min_particle_steps_per_second),
            fmt_rate(m.max_particle_steps_per_second)
        ),
        m.bytes_per_particle,
        seed.map_or("–".into(), fmt_rate),
        m.ratio_vs_seed.map_or("–".into(), |r| format!("{r:.2}×")),
    );
}
