//! # softbody-fuzz
//!
//! The inputs a user may open, each read by the code that reads it in the app and the command
//! line, then — when it is a body — built and stepped a little. One function per fuzz target
//! (`fuzz/fuzz_targets/*.rs`, run with `cargo +nightly fuzz run NAME`, see `fuzz/README.md`); a
//! function panics only where the code under test does, which is what fuzzing looks for. Input
//! that is not UTF-8 where text is expected is skipped, as the readers take text.
//!
//! The tests of this crate (stable Rust, part of CI) replay every input kept in `regressions/`
//! (each crash fuzzing found, after its fix) and the seeds of the corpus.
//!
//! ```
//! // A scene that loads, runs a few steps and ends without a panic.
//! softbody_fuzz::scene_json(br#"{"bodies": [{"blueprint": {"builtin": "human"}}], "steps": 3}"#);
//! // Junk is refused cleanly.
//! softbody_fuzz::scene_json(b"{\"bodies\": [{\"blueprint\": 7}]}");
//! ```

use softbody::body::{Outline, VoxelBlueprint};
use softbody::{Blueprint, BodyBuilder, Dim, Dim2, Dim3, World};
use softbody_scene::{Scene, Scene3};

/// Bodies larger than this are loaded but not stepped (a fuzz case must stay fast).
const STEP_LIMIT: usize = 20_000;

/// A fuzz target's function: it takes the raw input.
pub type Target = fn(&[u8]);

/// The fuzz targets by name, each with its function: what `regressions/NAME/` files replay with.
pub const TARGETS: [(&str, Target); 5] = [
    ("scene_json", scene_json),
    ("blueprint_text", blueprint_text),
    ("voxel_text", voxel_text),
    ("outline_json", outline_json),
    ("image_bytes", image_bytes),
];

fn step_a_little<D: Dim>(world: &mut World<D>) {
    let particles: usize = world.bodies().iter().map(softbody::Body::len).sum();
    if particles <= STEP_LIMIT {
        for _ in 0..3 {
            // A step may refuse (a clock past its range, say): that is an answer, not a crash.
            let _ = world.step();
        }
    }
}

/// A scene file, read as 2D and as 3D (one of them is refused by `dimensions`), built, stepped.
pub fn scene_json(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(mut scene) = Scene::from_json(text, None) {
        step_a_little(&mut scene.world);
    }
    if let Ok(mut scene) = Scene3::from_json(text, None) {
        step_a_little(&mut scene.world);
    }
}

/// A 2D blueprint file, parsed, its outline taken, and built into a body.
pub fn blueprint_text(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(bp) = Blueprint::parse(text) {
        let _ = bp.outline();
        build_and_step::<Dim2>(BodyBuilder::blueprint(&bp));
    }
}

/// A voxel file (layers split by `---`), parsed and built into a 3D body.
pub fn voxel_text(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(v) = VoxelBlueprint::parse(text) {
        let _ = v.to_text();
        build_and_step::<Dim3>(BodyBuilder::voxels(&v));
    }
}

/// An outline file, turned into a hollow and a filled blueprint at a spacing from the first byte.
pub fn outline_json(data: &[u8]) {
    let (spacing, rest) = match data.split_first() {
        Some((&b, rest)) => (0.25 + f32::from(b) / 16.0, rest),
        None => return,
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    if let Ok(outline) = softbody_scene::parse_outline(text) {
        outline_blueprints(&outline, spacing);
    }
}

fn outline_blueprints(outline: &Outline, spacing: f32) {
    for filled in [false, true] {
        if let Ok(drawn) = outline.to_blueprint(spacing, filled) {
            build_and_step::<Dim2>(BodyBuilder::blueprint(&drawn.blueprint).origin(drawn.centre));
        }
    }
}

/// Image bytes (PNG or JPEG), decoded and turned into a blueprint at a column count and threshold
/// from the first two bytes.
pub fn image_bytes(data: &[u8]) {
    let (columns, threshold, rest) = match data {
        [c, t, rest @ ..] => (1 + usize::from(*c), f32::from(*t) / 255.0, rest),
        _ => return,
    };
    if let Ok(image) = softbody_render::decode_image(rest)
        && let Ok(bp) = softbody_render::blueprint_from_image(
            &image,
            columns,
            threshold,
            softbody_render::Coverage::Auto,
        )
    {
        build_and_step::<Dim2>(BodyBuilder::blueprint(&bp));
    }
}

fn build_and_step<D: Dim>(builder: BodyBuilder<D>) {
    if builder.particle_count() > STEP_LIMIT {
        return;
    }
    if let Ok(mut body) = builder.mode(softbody::Mode::Continuous).build() {
        for _ in 0..3 {
            let _ = body.step(0.02);
        }
    }
}
