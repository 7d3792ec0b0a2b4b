//! Authoring and looks: bodies from images, the textured render against a reference image, the
//! drawing tool, saving and loading scenes and blueprints, the last session kept.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

use std::path::Path;

mod common;

use common::{repo, softbody, temp_dir};
use glam::Vec2;
use softbody_app::app::{BodyChoice, Settings, SoftbodyApp};
use softbody_render::{Coverage, blueprint_from_image, decode_image, load_image};
use softbody_scene::Scene;

/// Writes an RGBA PNG of `w × h` whose pixels come from `f(x, y)`.
fn write_png(path: &Path, w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 4]) {
    let mut data = Vec::with_capacity((w * h * 4) as usize);
    for y in 0..h {
        for x in 0..w {
            data.extend_from_slice(&f(x, y));
        }
    }
    let file = std::fs::File::create(path).unwrap();
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header().unwrap().write_image_data(&data).unwrap();
}

#[test]
fn an_image_round_trips_to_a_blueprint_with_the_expected_count() {
    let dir = temp_dir("image");
    // An opaque 40 × 20 block on a transparent 80 × 40 image, and a ring.
    let path = dir.join("block.png");
    write_png(&path, 80, 40, |x, y| {
        let inside = (20..60).contains(&x) && (10..30).contains(&y);
        [200, 40, 40, if inside { 255 } else { 0 }]
    });
    let img = load_image(&path).unwrap();
    let bp = blueprint_from_image(&img, 80, 0.5, Coverage::Auto).unwrap();
    assert_eq!((bp.width(), bp.height()), (80, 40));
    assert_eq!(bp.particle_count(), 40 * 20);
    let half = blueprint_from_image(&img, 40, 0.5, Coverage::Alpha).unwrap();
    assert_eq!(half.particle_count(), 20 * 10);
    // An opaque image uses darkness: black ink on white paper.
    let ink = dir.join("ink.png");
    write_png(&ink, 30, 30, |x, y| {
        let r = ((x as f32 - 14.5).powi(2) + (y as f32 - 14.5).powi(2)).sqrt();
        if r < 10.0 {
            [0, 0, 0, 255]
        } else {
            [255, 255, 255, 255]
        }
    });
    let disc = blueprint_from_image(&load_image(&ink).unwrap(), 30, 0.5, Coverage::Auto).unwrap();
    let area = std::f32::consts::PI * 100.0;
    assert!(
        (disc.particle_count() as f32 - area).abs() < 0.08 * area,
        "{}",
        disc.particle_count()
    );
    // The command line gives the same blueprint.
    let out = dir.join("block.txt");
    let o = softbody(&[
        "blueprint",
        "from-image",
        path.to_str().unwrap(),
        "--width",
        "40",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let read = softbody::Blueprint::parse(&std::fs::read_to_string(&out).unwrap()).unwrap();
    // The text format drops the empty margin: the same 20 × 10 block of particles.
    assert_eq!((read.width(), read.height()), (20, 10));
    assert_eq!(read.particle_count(), half.particle_count());
}

#[test]
fn bad_images_are_clear_errors() {
    let dir = temp_dir("bad-image");
    let good = dir.join("good.png");
    write_png(&good, 16, 16, |_, _| [0, 0, 0, 255]);
    let bytes = std::fs::read(&good).unwrap();
    let e = decode_image(&bytes[..bytes.len() / 2]).unwrap_err();
    assert!(e.contains("truncated or corrupt"), "{e}");
    let e = decode_image(b"this is not an image").unwrap_err();
    assert!(e.contains("not a PNG or JPEG"), "{e}");
    let wide = dir.join("wide.png");
    write_png(&wide, 8193, 1, |_, _| [0, 0, 0, 255]);
    let e = load_image(&wide).unwrap_err();
    assert!(e.contains("over the limit of 8192"), "{e}");
    let e = load_image(&dir.join("missing.png")).unwrap_err();
    assert!(e.contains("cannot read"), "{e}");
    // An image with nothing in it makes no body.
    let blank = dir.join("blank.png");
    write_png(&blank, 10, 10, |_, _| [255, 255, 255, 0]);
    assert!(blueprint_from_image(&load_image(&blank).unwrap(), 10, 0.5, Coverage::Auto).is_err());
    // The command line names the file; no output file is left behind.
    let out = dir.join("out.txt");
    let o = softbody(&[
        "blueprint",
        "from-image",
        wide.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("wide.png"));
    assert!(!out.exists());
    // A JPEG reads too.
    let jpeg = dir.join("photo.jpg");
    let mut buf = Vec::new();
    let img = image::RgbImage::from_fn(32, 16, |x, _| {
        if x < 16 {
            image::Rgb([0, 0, 0])
        } else {
            image::Rgb([255, 255, 255])
        }
    });
    img.write_to(
        &mut std::io::Cursor::new(&mut buf),
        image::ImageFormat::Jpeg,
    )
    .unwrap();
    std::fs::write(&jpeg, &buf).unwrap();
    let bp = blueprint_from_image(&load_image(&jpeg).unwrap(), 32, 0.5, Coverage::Auto).unwrap();
    assert_eq!(bp.particle_count(), 16 * 16);
}

/// The textured render of `scenes/textured-human.json` at 96 × 96 matches
/// `tests/data/textured-human.png` within a tolerance: the mean difference of a channel is at most
/// 2 (of 255) and at most 1 % of the pixels differ by more than 48 in a channel. The render is
/// deterministic on one machine; the tolerance absorbs floating-point differences between CPUs and
/// compilers at triangle edges. Regenerate the reference after a deliberate change of the look with
/// `cargo run --release -- render scenes/textured-human.json --out
/// crates/softbody-app/tests/data/textured-human.png --size 96x96`.
#[test]
fn a_textured_render_matches_the_reference_image() {
    let dir = temp_dir("textured");
    let out = dir.join("human.png");
    let o = softbody(&[
        "render",
        repo().join("scenes/textured-human.json").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--size",
        "96x96",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let got = load_image(&out).unwrap();
    let want =
        load_image(&repo().join("crates/softbody-app/tests/data/textured-human.png")).unwrap();
    assert_eq!((got.width, got.height), (want.width, want.height));
    let mut total = 0u64;
    let mut far = 0usize;
    for (a, b) in got.pixels.iter().zip(&want.pixels) {
        let d = (0..4).map(|k| a[k].abs_diff(b[k])).max().unwrap();
        total += (0..3).map(|k| u64::from(a[k].abs_diff(b[k]))).sum::<u64>();
        if d > 48 {
            far += 1;
        }
    }
    let mean = total as f64 / (got.pixels.len() * 3) as f64;
    assert!(mean <= 2.0, "mean difference {mean}");
    assert!(far * 100 <= got.pixels.len(), "{far} pixels differ a lot");
    // The texture is really there: the face's skin colour and the shirt's blue.
    let skin = got
        .pixels
        .iter()
        .filter(|p| p[0] > 220 && p[1] > 170 && p[2] > 130 && p[2] < 190)
        .count();
    let shirt = got
        .pixels
        .iter()
        .filter(|p| p[2] > 180 && p[0] < 100)
        .count();
    assert!(skin > 20 && shirt > 100, "skin {skin}, shirt {shirt}");
    // The mesh look draws lines, not the texture.
    let mesh = dir.join("mesh.png");
    let o = softbody(&[
        "render",
        repo().join("scenes/textured-human.json").to_str().unwrap(),
        "--out",
        mesh.to_str().unwrap(),
        "--size",
        "96x96",
        "--look",
        "mesh",
    ]);
    assert!(o.status.success());
    let m = load_image(&mesh).unwrap();
    assert_eq!(
        m.pixels.iter().filter(|p| p[2] > 180 && p[0] < 100).count(),
        0
    );
    let o = softbody(&[
        "render",
        repo().join("scenes/textured-human.json").to_str().unwrap(),
        "--out",
        mesh.to_str().unwrap(),
        "--look",
        "shiny",
    ]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("--look"));
}

fn app() -> SoftbodyApp {
    common::default_app()
}

#[test]
fn saving_a_scene_and_loading_it_gives_the_same_scene_bit_for_bit() {
    let dir = temp_dir("save");
    let mut a = app();
    let corner = a.world2().unwrap().bodies()[0].positions()[0];
    assert!(a.press(corner, 1.0));
    a.drag_to(corner + Vec2::new(-25.0, 18.0));
    a.let_go();
    let path = dir.join("deformed.json");
    a.save_scene(&path, true).unwrap();
    let scene = Scene::load(&path).unwrap();
    let bits = |p: &[Vec2]| {
        p.iter()
            .flat_map(|v| [v.x.to_bits(), v.y.to_bits()])
            .collect::<Vec<_>>()
    };
    assert_eq!(
        bits(scene.bodies()[0].positions()),
        bits(a.world2().unwrap().bodies()[0].positions())
    );
    assert_eq!(
        bits(scene.bodies()[0].rest().offsets()),
        bits(a.world2().unwrap().bodies()[0].rest().offsets()),
        "the same rest shape"
    );
    // Opened in the app and saved again: the same file.
    let mut b = SoftbodyApp::new(BodyChoice::Scene(path.clone()), Settings::default()).unwrap();
    let again = dir.join("again.json");
    b.save_scene(&again, true).unwrap();
    assert_eq!(
        std::fs::read(&path).unwrap(),
        std::fs::read(&again).unwrap()
    );
    // Both run to the same result.
    let r1 = Scene::load(&path)
        .unwrap()
        .run(&Default::default())
        .to_json();
    let r2 = Scene::load(&again)
        .unwrap()
        .run(&Default::default())
        .to_json();
    assert_eq!(r1, r2);
    // A physical world with an obstacle saves and loads too.
    a.toggle_physics();
    a.obstacle_size = 20.0;
    a.tool_press(Vec2::new(100.0, 100.0), 1.0);
    a.tool_release();
    let world = dir.join("world.json");
    a.save_scene(&world, false).unwrap();
    let w = Scene::load(&world).unwrap();
    assert_eq!(w.world.obstacles().len(), 1);
    assert_eq!(
        w.world.settings().gravity,
        a.world2().unwrap().settings().gravity
    );
    // The blueprint saves in the text format.
    let bp = dir.join("body.txt");
    a.save_blueprint(&bp).unwrap();
    let read = softbody::Blueprint::parse(&std::fs::read_to_string(&bp).unwrap()).unwrap();
    assert_eq!(read.particle_count(), a.world2().unwrap().bodies()[0].len());
}

#[test]
fn a_failed_save_keeps_the_old_file_and_says_why() {
    let dir = temp_dir("save-fail");
    let mut a = app();
    let path = dir.join("scene.json");
    std::fs::write(&path, "the old file").unwrap();
    // The temporary file cannot be made (a folder is in its place): the save fails.
    std::fs::create_dir_all(dir.join(format!(".scene.json.tmp-{}", std::process::id()))).unwrap();
    let e = a.save_scene(&path, true).unwrap_err();
    assert!(e.contains("scene.json"), "{e}");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "the old file");
    assert!(a.status().unwrap().contains("not saved"));
    let e = a
        .save_scene(&dir.join("no/such/folder/x.json"), true)
        .unwrap_err();
    assert!(e.contains("does not exist"), "{e}");
    let e = a.save_blueprint(&dir).unwrap_err();
    assert!(e.contains("is a directory"), "{e}");
    // A scene has no single blueprint.
    let mut s = SoftbodyApp::new(
        BodyChoice::Scene(repo().join("scenes/stack.json")),
        Settings::default(),
    )
    .unwrap();
    let e = s.save_blueprint(&dir.join("stack.txt")).unwrap_err();
    assert!(e.contains("save the scene instead"), "{e}");
}

#[test]
fn a_drawn_outline_becomes_a_body_where_it_was_drawn() {
    let mut a = app();
    a.toggle_draw_tool();
    // Corners of a 120 × 60 box, clicked, closed by clicking the first corner again.
    for p in [
        [200.0, 200.0],
        [320.0, 200.0],
        [320.0, 260.0],
        [200.0, 260.0],
        [200.0, 200.0],
    ] {
        a.draw_click(Vec2::from(p), 1.0);
    }
    assert_eq!(a.drawing().unwrap().loops.len(), 1);
    // A freehand hole inside it.
    a.draw_start(Vec2::new(250.0, 220.0));
    for k in 0..=40 {
        let t = k as f32 / 40.0 * std::f32::consts::TAU;
        a.draw_move(
            Vec2::new(260.0, 230.0) + Vec2::new(t.cos(), t.sin()) * 15.0,
            1.0,
        );
    }
    a.draw_end();
    assert_eq!(a.drawing().unwrap().loops.len(), 2);
    a.make_drawn_body();
    assert!(
        matches!(a.choice, BodyChoice::Drawn { .. }),
        "{}",
        a.status().unwrap_or_default()
    );
    let body = &a.world2().unwrap().bodies()[0];
    let c = body.centre_of_mass();
    assert!(
        (c.x - 260.0).abs() < 3.0 && (c.y - 230.0).abs() < 3.0,
        "{c}"
    );
    let s = a.settings.spacing;
    let expected = (120.0 * 60.0 - std::f32::consts::PI * 225.0) / (s * s);
    assert!(
        (body.len() as f32 - expected).abs() < 0.15 * expected,
        "{} vs {expected}",
        body.len()
    );
    assert!(
        body.positions()
            .iter()
            .all(|p| p.distance(Vec2::new(260.0, 230.0)) > 15.0 - s)
    );
    // A drawing that is too small says why and leaves the body.
    a.toggle_draw_tool();
    for p in [[10.0, 10.0], [10.5, 10.0], [10.2, 10.4]] {
        a.draw_click(Vec2::from(p), 1.0);
    }
    a.make_drawn_body();
    assert!(
        a.status().unwrap().contains("smaller than one particle"),
        "{:?}",
        a.status()
    );
    assert!(matches!(a.choice, BodyChoice::Drawn { .. }));
}

#[test]
fn the_last_session_is_kept_for_the_next_start() {
    let dir = temp_dir("state");
    let path = dir.join("state.json");
    let mut a = app();
    a.toggle_draw_tool();
    for p in [[100.0, 100.0], [180.0, 110.0], [140.0, 170.0]] {
        a.draw_click(Vec2::from(p), 1.0);
    }
    a.make_drawn_body();
    a.settings.stiffness = 0.37;
    a.settings.gravity_on = true;
    a.save_state(&path).unwrap();
    let b = SoftbodyApp::restore(&path).unwrap();
    assert_eq!(b.choice, a.choice);
    assert_eq!(
        b.world2().unwrap().bodies()[0].positions(),
        a.world2().unwrap().bodies()[0].positions()
    );
    assert!((b.settings.stiffness - 0.37).abs() < 1e-6 && b.settings.gravity_on);
    assert!((b.world2().unwrap().bodies()[0].stiffness() - 0.37).abs() < 1e-6);
    // A body that cannot be had again leaves the settings restored, the default body shown and
    // the reason on screen.
    std::fs::write(
        &path,
        "{\"version\": 1, \"body\": {\"kind\": \"teapot\"}, \"settings\": {\"stiffness\": 0.25}}",
    )
    .unwrap();
    let c = SoftbodyApp::restore(&path).unwrap();
    assert_eq!(c.choice, BodyChoice::default());
    assert!((c.settings.stiffness - 0.25).abs() < 1e-6);
    let said = c.status().unwrap();
    assert!(
        said.contains("state.json") && said.contains("teapot"),
        "{said}"
    );
    // A blueprint file gone since (one dropped on the web page lived in memory) comes back from
    // the cells the state file kept.
    let file = dir.join("gone.txt");
    std::fs::write(&file, "###\n#.#\n").unwrap();
    let mut d = app();
    d.open_path(&file);
    assert_eq!(d.world2().unwrap().bodies()[0].len(), 5);
    d.save_state(&path).unwrap();
    std::fs::remove_file(&file).unwrap();
    let e = SoftbodyApp::restore(&path).unwrap();
    assert_eq!(e.choice, d.choice);
    assert_eq!(e.world2().unwrap().bodies()[0].len(), 5);
    // A broken state file is an error naming it; the file stays.
    std::fs::write(&path, "{\"version\": 1, \"body\": {\"kind\": \"builtin\", \"name\": \"human\"}, \"settings\": {\"stiffness\": 7}}").unwrap();
    let e = SoftbodyApp::restore(&path).err().unwrap();
    assert!(e.contains("settings.stiffness"), "{e}");
}

#[test]
fn an_opened_image_becomes_a_textured_body() {
    let dir = temp_dir("open-image");
    let path = dir.join("shape.png");
    write_png(&path, 60, 30, |x, y| {
        [
            20,
            120,
            220,
            if x > 10 && y > 5 && x < 50 { 255 } else { 0 },
        ]
    });
    let mut a = app();
    a.settings.image_columns = 30;
    a.open_path(&path);
    assert!(
        matches!(a.choice, BodyChoice::Image { .. }),
        "{:?}",
        a.status()
    );
    assert_eq!(a.settings.look, softbody_render::Look::Texture);
    assert!(a.world2().unwrap().bodies()[0].len() > 100);
    // A broken image keeps the body and says why.
    let before = a.world2().unwrap().bodies()[0].len();
    std::fs::write(dir.join("broken.png"), b"\x89PNG\r\n\x1a\nnope").unwrap();
    a.open_path(&dir.join("broken.png"));
    assert!(a.status().unwrap().contains("broken.png"));
    assert_eq!(a.world2().unwrap().bodies()[0].len(), before);
}

#[test]
fn any_loaded_image_can_be_worn_as_a_texture() {
    let dir = temp_dir("wear");
    let path = dir.join("stripes.png");
    write_png(&path, 32, 32, |x, _| {
        if x % 8 < 4 {
            [255, 0, 0, 255]
        } else {
            [0, 0, 255, 255]
        }
    });
    let mut a = app();
    let e = a.use_texture_image(&dir.join("missing.png")).unwrap_err();
    assert!(e.contains("missing.png"));
    assert_eq!(
        a.settings.look,
        softbody_render::Look::Points,
        "unchanged after a bad image"
    );
    a.use_texture_image(&path).unwrap();
    assert_eq!(a.settings.look, softbody_render::Look::Texture);
    assert_eq!(a.settings.texture, softbody_app::app::TextureChoice::Image);
}
