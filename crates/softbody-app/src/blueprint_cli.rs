//! `softbody blueprint`: print a built-in blueprint, or make one from a drawn outline or an image.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use softbody::Blueprint;
use softbody_render::{Coverage, blueprint_from_image, load_image};
use softbody_scene::write_atomic;

/// Arguments of `softbody blueprint`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct BlueprintArgs {
    #[command(subcommand)]
    from: Option<BlueprintFrom>,
    /// A built-in to print: `rectangle`, `human`, `glass` or `glass_hollow`.
    #[arg(required = true)]
    name: Option<String>,
    /// Rectangle columns.
    #[arg(long, default_value_t = 16)]
    width: usize,
    /// Rectangle rows.
    #[arg(long, default_value_t = 16)]
    height: usize,
}

#[derive(Debug, clap::Subcommand)]
enum BlueprintFrom {
    /// A blueprint from a drawn outline: a JSON file `{"outlines": [[[x, y], …], …]}` of closed
    /// loops in world units (a loop inside another cuts a hole).
    FromOutline {
        /// The outline file.
        outline: PathBuf,
        /// Fill the inside (default: hollow, particles along the outline only).
        #[arg(long)]
        filled: bool,
        /// Particle spacing in the outline's units.
        #[arg(long, default_value_t = 6.0)]
        spacing: f32,
        /// Write the blueprint here (atomically) instead of to standard output.
        #[arg(long, short)]
        out: Option<PathBuf>,
    },
    /// A blueprint from a PNG or JPEG image: its opaque (or dark) pixels become particles.
    FromImage {
        /// The image file.
        image: PathBuf,
        /// Blueprint columns (rows follow the image's aspect).
        #[arg(long, default_value_t = 64)]
        width: usize,
        /// The coverage a cell needs to be a particle, 0 … 1.
        #[arg(long, default_value_t = 0.5)]
        threshold: f32,
        /// What counts: `alpha` (opaque pixels), `dark` (dark pixels), or `auto` (alpha when the
        /// image has transparency, else dark).
        #[arg(long, default_value = "auto")]
        coverage: String,
        /// Write the blueprint here (atomically) instead of to standard output.
        #[arg(long, short)]
        out: Option<PathBuf>,
    },
}

fn emit(bp: &Blueprint, header: &str, out: Option<&Path>) -> Result<(), String> {
    let text = format!(
        "; {header} ({} × {}, {} particles)\n{}",
        bp.width(),
        bp.height(),
        bp.particle_count(),
        bp.to_text()
    );
    match out {
        Some(path) => {
            crate::paths::check_writable(path)?;
            write_atomic(path, text.as_bytes())?;
            eprintln!(
                "{}: {} × {} blueprint, {} particles",
                path.display(),
                bp.width(),
                bp.height(),
                bp.particle_count()
            );
        }
        None => print!("{text}"),
    }
    Ok(())
}

/// Runs `softbody blueprint`.
///
/// # Errors
/// A message for an unknown built-in, an unreadable or malformed outline or image, or an unwritable
/// output; nothing is written then.
pub fn run(args: &BlueprintArgs) -> Result<ExitCode, String> {
    match &args.from {
        None => {
            let name = args.name.as_deref().unwrap_or_default();
            let builtin = softbody::Builtin::from_name(name, args.width, args.height)
                .map_err(|e| e.to_string())?;
            let bp = builtin.blueprint().map_err(|e| e.to_string())?;
            emit(&bp, name, None)?;
        }
        Some(BlueprintFrom::FromOutline {
            outline,
            filled,
            spacing,
            out,
        }) => {
            if let Some(out) = out {
                crate::paths::check_writable(out)?;
            }
            let o = softbody_scene::read_outline_file(outline, &softbody_scene::files::Disk)?;
            let drawn = o
                .to_blueprint(*spacing, *filled)
                .map_err(|e| format!("{}: {e}", outline.display()))?;
            let kind = if *filled { "filled" } else { "hollow" };
            emit(
                &drawn.blueprint,
                &format!("{kind} outline of {}, spacing {spacing}", outline.display()),
                out.as_deref(),
            )?;
        }
        Some(BlueprintFrom::FromImage {
            image,
            width,
            threshold,
            coverage,
            out,
        }) => {
            if let Some(out) = out {
                crate::paths::check_writable(out)?;
            }
            let cov = Coverage::from_name(coverage).ok_or_else(|| {
                format!(
                    "--coverage: unknown {coverage:?} (known: {})",
                    Coverage::NAMES.join(", ")
                )
            })?;
            let img = load_image(image).map_err(|e| format!("{}: {e}", image.display()))?;
            let bp = blueprint_from_image(&img, *width, *threshold, cov)
                .map_err(|e| format!("{}: {e}", image.display()))?;
            emit(
                &bp,
                &format!("{} at {width} columns", image.display()),
                out.as_deref(),
            )?;
        }
    }
    Ok(ExitCode::SUCCESS)
}
