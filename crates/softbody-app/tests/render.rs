//! `softbody render` end to end: pixels where the simulation says, GIF frame counts, frame folders,
//! bad input.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

use std::path::Path;

mod common;

use common::{repo, softbody, temp_dir};

fn decode_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgba);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

#[test]
fn a_rendered_frame_has_particles_where_the_simulation_says() {
    let dir = temp_dir("png");
    let scene = repo().join("scenes/points.json");
    let png_path = dir.join("last.png");
    let o = softbody(&[
        "render",
        scene.to_str().unwrap(),
        "--out",
        png_path.to_str().unwrap(),
        "--size",
        "512x400",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (w, h, pixels) = decode_png(&png_path);
    assert_eq!((w, h), (512, 400));
    let o = softbody(&["simulate", scene.to_str().unwrap(), "--quiet"]);
    let result: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let style = softbody_render::Style::default();
    let at = |x: u32, y: u32| {
        let i = ((y * w + x) * 4) as usize;
        [pixels[i], pixels[i + 1], pixels[i + 2]]
    };
    let particle = [
        style.particle.0[0],
        style.particle.0[1],
        style.particle.0[2],
    ];
    let background = [
        style.background.0[0],
        style.background.0[1],
        style.background.0[2],
    ];
    // The scene fits the image at one pixel per world unit, y up.
    let positions = result["bodies"][0]["positions"].as_array().unwrap();
    assert_eq!(positions.len(), 13);
    for p in positions {
        let (x, y) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
        let (px, py) = (x.floor() as u32, (f64::from(h) - y).floor() as u32);
        assert_eq!(
            at(px, py),
            particle,
            "no particle drawn at world ({x}, {y}) = pixel ({px}, {py})"
        );
    }
    // Far from every particle: background.
    for (x, y) in [(5, 5), (500, 390), (256, 30), (30, 200)] {
        assert_eq!(at(x, y), background, "pixel ({x}, {y})");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_animated_gif_decodes_to_the_requested_frame_count() {
    let dir = temp_dir("gif");
    let scene = repo().join("scenes/thesis-figure4.json");
    for (extra, frames) in [(vec![], 7usize), (vec!["--intro"], 12)] {
        let gif_path = dir.join("run.gif");
        let n = frames.to_string();
        let mut args = vec![
            "render",
            scene.to_str().unwrap(),
            "--out",
            gif_path.to_str().unwrap(),
            "--size",
            "128x96",
            "--frames",
            &n,
            "--every",
            "3",
            "--goals",
            "--rest",
            "--centre",
        ];
        args.extend(extra.iter().copied());
        let o = softbody(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::RGBA);
        let mut decoder = options
            .read_info(std::fs::File::open(&gif_path).unwrap())
            .unwrap();
        assert_eq!((decoder.width(), decoder.height()), (128, 96));
        let mut count = 0;
        let mut first: Option<Vec<u8>> = None;
        let mut changed = false;
        while let Some(frame) = decoder.read_next_frame().unwrap() {
            count += 1;
            match &first {
                None => first = Some(frame.buffer.to_vec()),
                Some(f) => changed |= f.as_slice() != &frame.buffer[..],
            }
        }
        assert_eq!(count, frames, "{extra:?}");
        assert!(changed, "the body moves during the animation");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_folder_gets_numbered_png_frames() {
    let dir = temp_dir("frames");
    let out = format!("{}/", dir.join("frames").display());
    let scene = repo().join("scenes/human.json");
    let o = softbody(&[
        "render",
        scene.to_str().unwrap(),
        "--out",
        &out,
        "--frames",
        "5",
        "--size",
        "64x64",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut names: Vec<String> = std::fs::read_dir(dir.join("frames"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "frame-00000.png",
            "frame-00001.png",
            "frame-00002.png",
            "frame-00003.png",
            "frame-00004.png"
        ]
    );
    let (w, h, _) = decode_png(&dir.join("frames/frame-00004.png"));
    assert_eq!((w, h), (64, 64));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_render_input_is_a_clear_error_and_leaves_no_file() {
    let dir = temp_dir("bad");
    let scene = repo().join("scenes/human.json");
    let s = scene.to_str().unwrap();
    let out = |name: &str| dir.join(name).display().to_string();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (vec!["--out".into(), out("x.bmp")], "unknown extension .bmp"),
        (vec!["--out".into(), out("noext")], "no extension"),
        (
            vec!["--out".into(), out("x.png"), "--size".into(), "0x5".into()],
            "not a valid size",
        ),
        (
            vec![
                "--out".into(),
                out("x.png"),
                "--size".into(),
                "99999x5".into(),
            ],
            "not a valid size",
        ),
        (
            vec!["--out".into(), out("x.png"), "--size".into(), "big".into()],
            "WIDTHxHEIGHT",
        ),
        (
            vec!["--out".into(), out("x.gif"), "--frames".into(), "0".into()],
            "--frames",
        ),
        (
            vec!["--out".into(), out("x.gif"), "--every".into(), "0".into()],
            "--every",
        ),
        (
            vec!["--out".into(), out("x.gif"), "--fps=-3".into()],
            "--fps",
        ),
        (
            vec!["--out".into(), out("missing/dir/x.png")],
            "does not exist",
        ),
    ];
    for (extra, want) in cases {
        let mut args = vec!["render", s];
        args.extend(extra.iter().map(String::as_str));
        let o = softbody(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    let bad_scene = dir.join("bad.json");
    std::fs::write(&bad_scene, "{").unwrap();
    let o = softbody(&[
        "render",
        bad_scene.to_str().unwrap(),
        "--out",
        &out("y.png"),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("bad.json: line 1"));
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(
        left,
        vec![std::ffi::OsString::from("bad.json")],
        "nothing else was written"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_3d_scene_renders_with_its_bodies_in_view() {
    let dir = temp_dir("render3d");
    let out = dir.join("drop.png");
    let o = softbody(&[
        "render",
        repo().join("scenes/3d-drop.json").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--size",
        "400x320",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (w, h, pixels) = decode_png(&out);
    assert_eq!((w, h), (400, 320));
    // Shaded spheres: many pixels of the particle hue, lighter and darker.
    let orange: Vec<&[u8]> = pixels
        .chunks(4)
        .filter(|p| {
            u16::from(p[0]) > u16::from(p[2]) + 60 && u16::from(p[1]) > u16::from(p[2]) + 20
        })
        .collect();
    assert!(orange.len() > 400, "{} body pixels", orange.len());
    let lightest = orange.iter().map(|p| p[0]).max().unwrap();
    let darkest = orange.iter().map(|p| p[0]).min().unwrap();
    assert!(
        u16::from(lightest) > u16::from(darkest) + 40,
        "shaded: {darkest}..{lightest}"
    );
    // An animation and bad flags.
    let gif = dir.join("drop.gif");
    let o = softbody(&[
        "render",
        repo().join("scenes/3d-drop.json").to_str().unwrap(),
        "--out",
        gif.to_str().unwrap(),
        "--every",
        "60",
        "--size",
        "64x64",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = softbody(&[
        "render",
        repo().join("scenes/3d-glass.json").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--intro",
    ]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("--intro"));
}

#[test]
fn a_3d_scene_renders_its_goals_and_centre_of_mass_when_asked() {
    let dir = temp_dir("render3d-overlays");
    let count = |path: &Path, rgb: [u8; 3]| {
        let (_, _, pixels) = decode_png(path);
        pixels
            .chunks(4)
            .filter(|p| p[..3].iter().zip(rgb).all(|(&a, b)| a.abs_diff(b) <= 8))
            .count()
    };
    let render = |out: &Path, extra: &[&str]| {
        let mut args: Vec<String> = vec![
            "render".into(),
            repo()
                .join("scenes/3d-drop.json")
                .to_str()
                .unwrap()
                .to_owned(),
            "--out".into(),
            out.to_str().unwrap().to_owned(),
            "--size".into(),
            "320x240".into(),
        ];
        args.extend(extra.iter().map(|s| (*s).to_owned()));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = softbody(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    let (plain, marked) = (dir.join("plain.png"), dir.join("marked.png"));
    render(&plain, &[]);
    render(&marked, &["--goals", "--centre", "--rest"]);
    let (goal, centre) = ([90, 200, 250], [255, 90, 90]);
    assert_eq!(count(&plain, goal), 0, "no goal colour without --goals");
    assert!(
        count(&marked, goal) > 20,
        "{} goal pixels",
        count(&marked, goal)
    );
    assert!(
        count(&marked, centre) > 10,
        "{} centre pixels",
        count(&marked, centre)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn rigid_bodies_are_outlined_and_step_with_the_scene() {
    let dir = temp_dir("rigid");
    // A fixed box far from the body (no contact): the frames differ only by its outline; and a
    // dynamic ball dropped on the floor, which must have fallen in the last frame.
    let scene = |rigid: &str| {
        format!(
            r#"{{ "mode": "continuous", "steps": 60, "dt": 0.016666666666666666,
                 "gravity": [0, -200], "bounds": {{ "min": [0, 0], "max": [200, 100] }},
                 "bodies": [{{ "blueprint": {{ "builtin": "rectangle", "width": 4, "height": 4 }},
                               "spacing": 4, "origin": [30, 20] }}],
                 "rigid_bodies": [{rigid}] }}"#
        )
    };
    let render = |name: &str, json: &str| {
        let path = dir.join(format!("{name}.json"));
        std::fs::write(&path, json).unwrap();
        let png_path = dir.join(format!("{name}.png"));
        let o = softbody(&[
            "render",
            path.to_str().unwrap(),
            "--out",
            png_path.to_str().unwrap(),
            "--size",
            "200x100",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        decode_png(&png_path).2
    };
    let ball = r#"{ "shape": { "type": "circle", "radius": 6 }, "position": [100, 80] }"#;
    let without = render("without", &scene(ball));
    let with = render(
        "with",
        &scene(&format!(
            r#"{ball}, {{ "type": "fixed", "shape": {{ "type": "box", "half_extents": [15, 10] }}, "position": [160, 50] }}"#
        )),
    );
    let differ: Vec<usize> = (0..without.len() / 4)
        .filter(|&i| without[4 * i..4 * i + 4] != with[4 * i..4 * i + 4])
        .collect();
    assert!(!differ.is_empty(), "the fixed box is drawn");
    // Every pixel that differs lies around the box (x 145…175, y 40…60 in world units; the view
    // may scale, so the test only asks for the right half of the image).
    assert!(
        differ.iter().all(|&i| i % 200 > 100),
        "only the box differs"
    );
    // The ball fell: its outline is drawn near the floor, not where it started.
    let o = softbody(&[
        "simulate",
        dir.join("with.json").to_str().unwrap(),
        "--quiet",
    ]);
    let result: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let y = result["rigid_bodies"][0]["position"][1].as_f64().unwrap();
    assert!(y < 10.0, "the ball lies on the floor: {y}");
}
