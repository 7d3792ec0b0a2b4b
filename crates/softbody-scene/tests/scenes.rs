//! Every scene in `scenes/` loads and runs; results are deterministic; bad scenes give clear errors.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

use std::path::{Path, PathBuf};

use softbody_scene::{RunOptions, Scene, SceneError};

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

fn all_scenes() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(scenes_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    v.sort();
    assert!(
        v.len() >= 10,
        "the scenes folder has an example per feature"
    );
    v
}

#[test]
fn every_scene_runs_to_its_end_and_settles_at_a_rigid_pose() {
    for path in all_scenes() {
        let mut scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let rigid: Vec<bool> = scene
            .bodies()
            .iter()
            .map(|b| b.deformation() == softbody::Deformation::Rigid)
            .collect();
        let result = scene.run(&RunOptions { trace: true });
        assert!(
            result.at_rest,
            "{}: not at rest after {} steps",
            path.display(),
            result.steps
        );
        for (i, body) in result.bodies.iter().enumerate() {
            assert!(
                body.positions
                    .iter()
                    .all(|p| p[0].is_finite() && p[1].is_finite())
            );
            let trace = body.trace.as_ref().unwrap();
            assert_eq!(trace.kinetic_energy.len() as u64, result.steps);
            let rest_step = body.rest_step.unwrap();
            assert!(rest_step <= result.steps);
            // Rigid bodies end in their rest shape: the distances between particles are the rest
            // distances.
            if rigid[i] {
                let b = &scene.bodies()[i];
                let rest = b.rest().offsets();
                let p = &body.positions;
                for k in (0..p.len()).step_by(7) {
                    let j = (k * 31 + 5) % p.len();
                    let now = ((p[k][0] - p[j][0]).powi(2) + (p[k][1] - p[j][1]).powi(2)).sqrt();
                    let was = (rest[k] - rest[j]).length();
                    assert!(
                        (now - was).abs() < 0.02 * b.spacing(),
                        "{} body {i}: {now} vs {was}",
                        path.display()
                    );
                }
            }
        }
    }
}

#[test]
fn results_are_bit_identical_run_to_run() {
    for path in all_scenes() {
        let a = Scene::load(&path)
            .unwrap()
            .run(&RunOptions { trace: true })
            .to_json();
        let b = Scene::load(&path)
            .unwrap()
            .run(&RunOptions { trace: true })
            .to_json();
        assert_eq!(a, b, "{}", path.display());
    }
}

#[test]
fn a_rigid_release_ends_where_the_fitted_pose_says() {
    let path = scenes_dir().join("thesis-figure4.json");
    let mut scene = Scene::load(&path).unwrap();
    let pose = scene.world.bodies_mut()[0].fit();
    let result = scene.run(&RunOptions::default());
    let body = &result.bodies[0];
    // The goals were fixed at release: the final pose is that pose.
    assert!((body.rotation - f64::from(pose.rotation)).abs() < 1e-4);
    assert!((body.centre_of_mass[0] - pose.centre.x).abs() < 1e-3);
    assert!(
        body.translation[0].abs() > 0.1,
        "the drags moved the centre of mass"
    );
}

fn err(json: &str) -> SceneError {
    Scene::from_json(json, Some(Path::new("bad.json"))).expect_err("this scene must be rejected")
}

const RECT: &str = r#"{"builtin": "rectangle", "width": 4, "height": 3}"#;

fn body_with(extra: &str) -> String {
    format!(r#"{{"bodies": [{{"blueprint": {RECT}{extra}}}], "until_rest": true}}"#)
}

#[test]
fn bad_scenes_name_the_file_and_the_field() {
    let cases: Vec<(String, &str, &str)> = vec![
        ("{\"bodies\": [".into(), "bad.json: line 1 column", "EOF"),
        ("{\"bodies\": [], \"until_rest\": true, \"colour\": 1}".into(), "bad.json: line 1", "unknown field `colour`"),
        (body_with(r#", "stiffness": 1.5"#), "bodies[0].stiffness", "(0, 1]"),
        (body_with(r#", "stiffness": 0"#), "bodies[0].stiffness", "(0, 1]"),
        (body_with(r#", "damping": -0.1"#), "bodies[0].damping", "[0, 1)"),
        (body_with(r#", "damping": 1"#), "bodies[0].damping", "[0, 1)"),
        (body_with(r#", "spacing": -2"#), "bodies[0].spacing", "(0,"),
        (body_with(r#", "deformation": "plastic""#), "bodies[0].deformation", "unknown mode \"plastic\""),
        (body_with(r#", "deformation": "linear", "beta": 2"#), "bodies[0].beta", "[0, 1]"),
        (body_with(r#", "beta": 0.5"#), "bodies[0].beta", "needs `deformation`"),
        (body_with(r#", "rotation": "euler""#), "bodies[0].rotation", "unknown estimator"),
        (body_with(r#", "positions": [[1, 2]]"#), "bodies[0].positions", "has 1 entries but the body has 12"),
        (body_with(r#", "masses": [1, 2]"#), "bodies[0].masses", "has 2 entries"),
        (body_with(r#", "masses": [1, 1, 1, -1, 1, 1, 1, 1, 1, 1, 1, 1]"#), "bodies[0].masses[3]", "positive"),
        (body_with(r#", "origin": [1e40, 0]"#), "bodies[0].origin", "not a finite"),
        (body_with(r#", "drags": [{"at": [500, 500], "by": [1, 1]}]"#), "bodies[0].drags[0].at", "no particle within"),
        (body_with(r#", "drags": [{"at": [0, 0], "by": [1, 1], "falloff": "magnetic"}]"#), "bodies[0].drags[0].falloff", "unknown falloff"),
        (body_with(r#", "drags": [{"at": [0, 0], "by": [1, 1], "falloff": {"gaussian": {"radius": -3}}}]"#), "bodies[0].drags[0].falloff.gaussian.radius", "(0,"),
        (body_with(r#", "drags": [{"at": [0, 0], "by": [1]}]"#), "line 1", "invalid length 1"),
        (body_with(r#", "rest_position_tolerance": 0"#), "bodies[0].rest_position_tolerance", "(0, 1]"),
        (r#"{"bodies": [{"blueprint": {"builtin": "teapot"}}], "until_rest": true}"#.into(), "bodies[0].blueprint.builtin", "unknown built-in \"teapot\""),
        (r#"{"bodies": [{"blueprint": {"builtin": "rectangle", "width": 20000, "height": 2}}], "until_rest": true}"#.into(), "bodies[0].blueprint", "over the limit"),
        (r#"{"bodies": [{"blueprint": {"builtin": "rectangle", "width": 3}}], "until_rest": true}"#.into(), "bodies[0].blueprint.height", "needs `height`"),
        (r#"{"bodies": [{"blueprint": {"builtin": "human", "width": 3}}], "until_rest": true}"#.into(), "bodies[0].blueprint.width", "rectangle"),
        (r#"{"bodies": [{"blueprint": {}}], "until_rest": true}"#.into(), "bodies[0].blueprint", "exactly one of"),
        (r#"{"bodies": [{"blueprint": {"grid": ["11", "1x"]}}], "until_rest": true}"#.into(), "bodies[0].blueprint.grid[1]", "column 2"),
        (r#"{"bodies": [{"blueprint": {"grid": ["000", "..."]}}], "until_rest": true}"#.into(), "bodies[0].blueprint.grid", "no particles"),
        (r#"{"bodies": [{"blueprint": {"points": []}}], "until_rest": true}"#.into(), "bodies[0].blueprint.points", "at least one"),
        (r#"{"bodies": [{"blueprint": {"file": "no/such/file.txt"}}], "until_rest": true}"#.into(), "bodies[0].blueprint.file", "cannot read"),
        (r#"{"bodies": [], "until_rest": true}"#.into(), "bodies", "at least one body"),
        (format!(r#"{{"bodies": [{{"blueprint": {RECT}}}]}}"#), "bad.json", "say how long to run"),
        (format!(r#"{{"bodies": [{{"blueprint": {RECT}}}], "steps": 5, "until_rest": true}}"#), "steps", "not both"),
        (format!(r#"{{"bodies": [{{"blueprint": {RECT}}}], "steps": 1000000000000}}"#), "steps", "over the limit"),
        (format!(r#"{{"bodies": [{{"blueprint": {RECT}}}], "steps": 5, "dt": 0}}"#), "dt", "(0, 10]"),
        (format!(r#"{{"bodies": [{{"blueprint": {RECT}}}], "steps": 5, "mode": "fast"}}"#), "mode", "unknown mode"),
        (format!(r#"{{"bodies": [{{"blueprint": {RECT}}}], "steps": -5}}"#), "line 1", "invalid value"),
        (format!(r#"{{"bodies": [{{"blueprint": {RECT}}}], "steps": 5, "dt": NaN}}"#), "line 1", "expected value"),
    ];
    for (json, place, what) in cases {
        let e = err(&json).to_string();
        assert!(e.starts_with("bad.json: "), "{json}\n  -> {e}");
        assert!(
            e.contains(place),
            "{json}\n  -> {e}\n  (expected the place {place:?})"
        );
        assert!(e.contains(what), "{json}\n  -> {e}\n  (expected {what:?})");
        assert_eq!(e.lines().count(), 1, "one line: {e}");
    }
}

#[test]
fn a_malformed_blueprint_file_names_its_line() {
    let dir = std::env::temp_dir().join(format!("softbody-scene-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("bad.txt"), "; comment\n111\n1?1\n").unwrap();
    std::fs::write(dir.join("empty.txt"), "; nothing here\n\n").unwrap();
    for (file, want) in [
        ("bad.txt", "line 3: column 2"),
        ("empty.txt", "no particles"),
    ] {
        let scene =
            format!(r#"{{"bodies": [{{"blueprint": {{"file": "{file}"}}}}], "until_rest": true}}"#);
        let path = dir.join("scene.json");
        std::fs::write(&path, scene).unwrap();
        let e = Scene::load(&path).unwrap_err().to_string();
        assert!(
            e.contains("bodies[0].blueprint.file") && e.contains(file) && e.contains(want),
            "{e}"
        );
    }
    let e = Scene::load(&dir.join("missing.json"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("missing.json") && e.contains("cannot read"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
