//! Command-line parsing and the subcommands.

use std::ffi::OsString;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use softbody::params::{PARAMS, markdown_table};
use softbody_scene::files::Disk;
use softbody_scene::{AnyScene, RunOptions, write_atomic};

use crate::bench::{self, BenchArgs};
pub use crate::paths::check_writable;
use crate::render::{self, RenderArgs};

/// Real-time elastic bodies made of particles, by meshless shape matching.
///
/// With no subcommand, opens the window on a body: drag particles with the mouse, press s to release,
/// h for every key.
#[derive(Debug, Parser)]
#[command(name = "softbody", version, about, long_about = None, after_help = crate::keys::help_footer())]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Open the window on this blueprint file (docs/blueprint-format.md).
    #[arg(long, conflicts_with = "scene")]
    blueprint: Option<PathBuf>,
    /// Open the window on this scene file (docs/scene-format.md): its bodies, deformed and released.
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Drawing benchmark: run the window for this many seconds, print frame statistics
    /// (fps, frame times) to standard output, and close. With --particles, on a rectangle of about
    /// that many particles, deformed and settling.
    #[arg(long, value_name = "SECONDS")]
    measure_frames: Option<f64>,
    /// With --measure-frames: the body's particle count.
    #[arg(long, value_name = "N", requires = "measure_frames")]
    particles: Option<usize>,
    /// Window size in points, WIDTHxHEIGHT (default 512x512).
    #[arg(long, value_name = "WxH")]
    window: Option<String>,
    /// Open the window on a 3D body (a sphere; with --measure-frames --particles N, a box of about
    /// N particles). 3D scenes open in 3D by themselves.
    #[arg(long = "3d", conflicts_with_all = ["scene", "blueprint"])]
    three_d: bool,
    /// Where the window's world is stepped: `cpu`, or `gpu` (wgpu compute, the bodies read back
    /// each frame for drawing). A world the GPU does not run yet, or a missing GPU, steps on the
    /// CPU, and the HUD says why.
    #[arg(long, default_value = "cpu", value_parser = ["cpu", "gpu"])]
    backend: String,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scene headless and write the result as JSON.
    Simulate {
        /// The scene file.
        scene: PathBuf,
        /// Write the result here (atomically) instead of to standard output.
        #[arg(long, short)]
        out: Option<PathBuf>,
        /// Add per-step kinetic energy and largest distance to goal of every body.
        #[arg(long)]
        trace: bool,
        /// Print nothing but errors.
        #[arg(long, short)]
        quiet: bool,
        /// Indent the JSON (one value per line) instead of one compact line.
        #[arg(long)]
        pretty: bool,
        /// Where the bodies are stepped: `cpu`, or `gpu` (wgpu compute: the release mode, the
        /// continuous mode with rigid, linear or quadratic goals, the physical world with gravity,
        /// walls and obstacles that stand still, plasticity, lattice regions; anything else
        /// refused with what it needs).
        #[arg(long, default_value = "cpu", value_parser = ["cpu", "gpu"])]
        backend: String,
    },
    /// Run a scene and draw it: the last frame as PNG, the run as a GIF, or PNG frames in a folder.
    Render(RenderArgs),
    /// Measure simulation speed on bodies of 2^10 … 2^20 particles, optionally against the thesis's
    /// own C++ settle loop.
    Bench(BenchArgs),
    /// Print every simulation parameter: unit, range, default, effect.
    Params {
        /// As the Markdown table of docs/parameters.md.
        #[arg(long)]
        markdown: bool,
    },
    /// Print a built-in blueprint in the text format, or make one from an outline
    /// (`from-outline`) or an image (`from-image`).
    Blueprint(crate::blueprint_cli::BlueprintArgs),
}

/// Parses the command line and runs the window or a subcommand; returns the exit code, or the one
/// error message to print.
///
/// # Errors
/// Any subcommand's error, as one message.
pub fn run(args: Vec<OsString>) -> Result<ExitCode, String> {
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return Ok(if e.use_stderr() {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            });
        }
    };
    match cli.command {
        None => {
            let size = match &cli.window {
                None => None,
                Some(s) => {
                    let (w, h) = s
                        .split_once(['x', 'X'])
                        .and_then(|(w, h)| {
                            Some((w.trim().parse::<f32>().ok()?, h.trim().parse::<f32>().ok()?))
                        })
                        .filter(|&(w, h)| {
                            (64.0..=8192.0).contains(&w) && (64.0..=8192.0).contains(&h)
                        })
                        .ok_or_else(|| {
                            format!("--window: {s:?} is not WIDTHxHEIGHT with sides of 64 to 8192")
                        })?;
                    Some((w, h))
                }
            };
            if let Some(s) = cli.measure_frames
                && !(s.is_finite() && s > 0.0 && s <= 3600.0)
            {
                return Err(format!(
                    "--measure-frames: {s} is not a number of seconds (above 0, at most 3600)"
                ));
            }
            if let Some(n) = cli.particles
                && !(1..=softbody::body::MAX_PARTICLES).contains(&n)
            {
                return Err(format!(
                    "--particles: {n} is not a particle count (1 to {})",
                    softbody::body::MAX_PARTICLES
                ));
            }
            let options = crate::app::WindowOptions {
                blueprint: cli.blueprint,
                scene: cli.scene,
                measure_frames: cli.measure_frames,
                particles: cli.particles,
                size,
                three_d: cli.three_d,
                gpu: cli.backend == "gpu",
            };
            crate::app::run_window(&options)?;
            Ok(ExitCode::SUCCESS)
        }
        Some(Command::Simulate {
            scene,
            out,
            trace,
            quiet,
            pretty,
            backend,
        }) => simulate(
            &scene,
            out.as_deref(),
            trace,
            quiet,
            pretty,
            backend == "gpu",
        ),
        Some(Command::Bench(args)) => bench::run(&args),
        Some(Command::Render(args)) => render::run(&args),
        Some(Command::Params { markdown }) => {
            let images = image_limits();
            if markdown {
                print!(
                    "# Parameters\n\nGenerated by `softbody params --markdown` from the table in `crates/softbody/src/params.rs` and the limits in `crates/softbody-scene/src/limits.rs`.\n\n{}\n{}",
                    markdown_table(),
                    softbody_scene::limits_markdown(&images)
                );
            } else {
                for p in PARAMS {
                    println!("{p}");
                    if !p.thesis.is_empty() {
                        println!("    thesis: {}", p.thesis);
                    }
                }
                println!("\nlimits (checked before anything in proportion is allocated):");
                for l in softbody_scene::limits().iter().chain(&images) {
                    println!("  {:<28} {:>16}  {}", l.what, l.value, l.applies);
                }
                println!("\nparameters that act together:");
                for (pair, rule) in softbody_scene::PAIRS {
                    println!("  {pair}: {rule}");
                }
            }
            Ok(ExitCode::SUCCESS)
        }
        Some(Command::Blueprint(args)) => crate::blueprint_cli::run(&args),
    }
}

/// The renderer's limits on images, beside the scene crate's.
fn image_limits() -> Vec<softbody_scene::Limit> {
    vec![
        softbody_scene::Limit {
            what: "image side",
            value: format!("{} pixels", softbody_render::MAX_IMAGE_SIDE),
            applies: "width and height of a PNG or JPEG, read from its header before decoding",
        },
        softbody_scene::Limit {
            what: "image pixels",
            value: softbody_render::MAX_IMAGE_PIXELS.to_string(),
            applies: "width × height, before decoding",
        },
        softbody_scene::Limit {
            what: "image file",
            value: format!("{} MiB", softbody_render::MAX_IMAGE_BYTES >> 20),
            applies: "a PNG or JPEG opened, dropped or named as a texture",
        },
        softbody_scene::Limit {
            what: "image columns",
            value: softbody_render::MAX_IMAGE_COLUMNS.to_string(),
            applies: "cells across a blueprint made from an image",
        },
    ]
}

fn simulate(
    scene: &std::path::Path,
    out: Option<&std::path::Path>,
    trace: bool,
    quiet: bool,
    pretty: bool,
    gpu: bool,
) -> Result<ExitCode, String> {
    if let Some(out) = out {
        // Fail before the run, not after it, when the result cannot be written.
        check_writable(out)?;
    }
    if gpu {
        return simulate_on_gpu(scene, out, trace, quiet, pretty);
    }
    // A 3D scene says so with "dimensions": 3.
    let traced = |e: softbody_scene::SceneError| e.in_file(Some(&scene.display().to_string()));
    let result = match softbody_scene::load(scene, &Disk).map_err(|e| e.to_string())? {
        AnyScene::Three(mut s) => {
            if trace {
                s.check_trace().map_err(|e| traced(e).to_string())?;
            }
            s.run(&RunOptions { trace })
        }
        AnyScene::Two(mut s) => {
            if trace {
                s.check_trace().map_err(|e| traced(e).to_string())?;
            }
            s.run(&RunOptions { trace })
        }
    };
    write_result(scene, &result, out, quiet, pretty)
}

/// `simulate --backend gpu`.
#[cfg(not(target_arch = "wasm32"))]
fn simulate_on_gpu(
    scene: &std::path::Path,
    out: Option<&std::path::Path>,
    trace: bool,
    quiet: bool,
    pretty: bool,
) -> Result<ExitCode, String> {
    if trace {
        return Err("--trace with --backend gpu: not on the GPU yet (it reads every step back); use the CPU backend".into());
    }
    let loaded = softbody_scene::load(scene, &Disk).map_err(|e| e.to_string())?;
    let gpu = softbody_gpu::Gpu::new().map_err(|e| e.to_string())?;
    let in_file = |e: String| format!("{}: {e}", scene.display());
    let result = match loaded {
        AnyScene::Three(mut s) => crate::gpu_run::run_on_gpu(&gpu, &mut s).map_err(in_file)?,
        AnyScene::Two(mut s) => crate::gpu_run::run_on_gpu(&gpu, &mut s).map_err(in_file)?,
    };
    if !quiet {
        eprintln!("GPU: {} ({})", gpu.name(), gpu.backend());
    }
    write_result(scene, &result, out, quiet, pretty)
}

/// `simulate --backend gpu` in the web build: there is none.
#[cfg(target_arch = "wasm32")]
fn simulate_on_gpu(
    _: &std::path::Path,
    _: Option<&std::path::Path>,
    _: bool,
    _: bool,
    _: bool,
) -> Result<ExitCode, String> {
    Err("--backend gpu: not in the web build".into())
}

/// Writes a run's result (to `out`, atomically, or standard output) and, unless `quiet`, says
/// how it ended.
fn write_result(
    scene: &std::path::Path,
    result: &softbody_scene::RunResult,
    out: Option<&std::path::Path>,
    quiet: bool,
    pretty: bool,
) -> Result<ExitCode, String> {
    let json = if pretty {
        result.to_json_pretty()
    } else {
        result.to_json()
    };
    match out {
        Some(path) => write_atomic(path, json.as_bytes())?,
        None => {
            let mut stdout = std::io::stdout().lock();
            stdout
                .write_all(json.as_bytes())
                .and_then(|()| stdout.flush())
                .map_err(|e| format!("cannot write the result: {e}"))?;
        }
    }
    if !quiet {
        let rest = if result.at_rest {
            "at rest"
        } else {
            "not at rest"
        };
        eprintln!(
            "{}: {} steps ({:.3} s simulated), {rest}",
            scene.display(),
            result.steps,
            result.simulated_seconds
        );
        if let Some(c) = &result.clipped {
            eprintln!(
                "  warning: in {} steps the world needed more than {} substeps and capped {} \
                 particle speeds at the travel limit, taking {:.4} of momentum \
                 (raise substeps or lower dt)",
                c.steps,
                softbody::world::MAX_AUTO_SUBSTEPS,
                c.particles,
                c.momentum
            );
        }
        for (i, b) in result.bodies.iter().enumerate() {
            let when = b
                .rest_step
                .map_or("moving".to_string(), |s| format!("at rest since step {s}"));
            let t: Vec<String> = b.translation.iter().map(|c| format!("{c:.4}")).collect();
            eprintln!(
                "  body {i}: {} particles, {when}, translation [{}], rotation {:.6} rad",
                b.particles,
                t.join(", "),
                b.rotation
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
