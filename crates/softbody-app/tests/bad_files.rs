//! A file that fails to open — oversized, malformed, junk — leaves the user's body (deformed as
//! they left it) and settings as they were, and the app says why: dropped on the window, opened
//! by path, or handed over as bytes the way the web page does.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

use glam::{Vec2, Vec3};
use softbody_app::app::{BodyChoice, Settings, SoftbodyApp, Solid};

mod common;

/// Files a user might be handed, each of which must be refused.
fn bad_files() -> Vec<(&'static str, Vec<u8>)> {
    let scene3 = |blueprint: &str| {
        format!(
            r#"{{"dimensions": 3, "mode": "continuous", "steps": 1, "bodies": [{{"blueprint": {blueprint}}}]}}"#
        )
        .into_bytes()
    };
    let big = vec![r#"{"blueprint": {"builtin": "rectangle", "width": 300, "height": 300}}"#; 400];
    vec![
        (
            "depth-max.json",
            scene3(
                r#"{"builtin": "rectangle", "width": 1, "height": 1, "depth": 18446744073709551615}"#,
            ),
        ),
        (
            "depth-1e12.json",
            scene3(r#"{"builtin": "rectangle", "width": 1, "height": 1, "depth": 1000000000000}"#),
        ),
        ("sphere-1000.json", scene3(r#"{"builtin": "sphere", "radius": 1000}"#)),
        (
            "rect-16384.json",
            br#"{"bodies": [{"blueprint": {"builtin": "rectangle", "width": 16384, "height": 16384}}], "steps": 1}"#
                .to_vec(),
        ),
        (
            "400-bodies.json",
            format!(r#"{{"bodies": [{}], "steps": 1}}"#, big.join(", ")).into_bytes(),
        ),
        ("truncated.json", br#"{"bodies": [{"blueprint": {"builtin": "hu"#.to_vec()),
        ("junk.png", b"\x89PNG\r\n\x1a\n this is not an image".to_vec()),
        ("empty.txt", b"; only a comment\n".to_vec()),
        (
            "voxels.txt",
            format!("#\n{}#\n", "---\n".repeat(20_000)).into_bytes(),
        ),
        ("binary.txt", vec![0xff, 0xfe, 0x00, 0x12]),
    ]
}

/// Makes a change the user would not want to lose: a drag and a setting.
fn deform(app: &mut SoftbodyApp) {
    app.settings.stiffness = 0.37;
    app.apply_settings();
    if let Some(space) = app.space3_mut() {
        space.world.bodies_mut()[0]
            .drag(0, Vec3::new(4.0, 2.0, -1.0), softbody::Falloff::Individual)
            .unwrap();
    } else {
        app.flat_mut().unwrap().world.bodies_mut()[0]
            .drag(0, Vec2::new(9.0, -4.0), softbody::Falloff::Individual)
            .unwrap();
    }
}

fn snapshot(app: &SoftbodyApp) -> (Vec<f32>, Settings, String) {
    let positions: Vec<f32> = match app.space3() {
        Some(space) => space.world.bodies()[0]
            .positions()
            .iter()
            .flat_map(|p| p.to_array())
            .collect(),
        None => app.world2().unwrap().bodies()[0]
            .positions()
            .iter()
            .flat_map(|p| p.to_array())
            .collect(),
    };
    (positions, app.settings.clone(), app.choice.label())
}

fn check_every_bad_file_keeps(app: SoftbodyApp) {
    let dir = common::temp_dir(&format!("bad-files-{}", app.space3().is_some()));
    let mut h = common::harness(app);
    deform(h.state_mut());
    h.run_steps(1);
    h.state_mut().paused = true;
    for (name, bytes) in bad_files() {
        let path = dir.join(name);
        std::fs::write(&path, &bytes).unwrap();
        let before = snapshot(h.state());
        for how in ["path", "bytes"] {
            match how {
                "path" => h.state_mut().open_path(&path),
                _ => h.state_mut().open_bytes(name, &bytes),
            }
            h.run_steps(1);
            let app = h.state();
            assert_eq!(
                snapshot(app),
                before,
                "{name} ({how}) changed the body or settings"
            );
            let status = app.status().unwrap_or_default();
            assert!(
                status.contains(name),
                "{name} ({how}): the message names the file: {status:?}"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_bad_file_keeps_the_2d_body_and_settings_and_says_why() {
    check_every_bad_file_keeps(
        SoftbodyApp::new(BodyChoice::default(), Settings::default()).unwrap(),
    );
}

#[test]
fn a_bad_file_keeps_the_3d_body_and_settings_and_says_why() {
    check_every_bad_file_keeps(
        SoftbodyApp::new(
            BodyChoice::Solid(Solid::Box {
                width: 4,
                height: 3,
                depth: 2,
            }),
            Settings::default(),
        )
        .unwrap(),
    );
}
