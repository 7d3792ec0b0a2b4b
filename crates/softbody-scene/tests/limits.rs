//! Any scene a user may open gives a body or a clear error, and a refusal costs next to nothing:
//! sizes from the file are checked before anything in proportion to them is allocated.
//!
//! This test binary counts every allocation (a counting global allocator), so each refusal can
//! be held to the memory budget of a refusal, 200 MB, whatever the numbers in the file. Time is
//! not asserted (speed belongs in benchmarks); the memory budget bounds the work, and the
//! refusals measured by hand take milliseconds.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

mod common;

use common::{BUDGET, peak_bytes_of};
use softbody_scene::files::MemoryFiles;
use softbody_scene::{Scene, Scene3, SceneError};

/// Loads a 2D or 3D scene (by its `dimensions`), returning the error and the peak memory taken.
fn refused(json: &str) -> (SceneError, usize) {
    let three = json.contains("\"dimensions\": 3");
    let (result, peak) = peak_bytes_of(|| {
        if three {
            Scene3::from_json(json, None).map(|_| ())
        } else {
            Scene::from_json(json, None).map(|_| ())
        }
    });
    (result.unwrap_err(), peak)
}

fn bodies(n: usize, body: &str) -> String {
    vec![body; n].join(", ")
}

#[test]
fn every_oversized_input_of_the_table_is_refused_at_once_naming_its_field() {
    let _serial = common::serial();
    let big_bodies = bodies(
        400,
        r#"{"blueprint": {"builtin": "rectangle", "width": 300, "height": 300}}"#,
    );
    let cases: Vec<(String, &str, &str)> = vec![
        (
            r#"{"dimensions": 3, "bodies": [{"blueprint": {"builtin": "rectangle", "width": 1, "height": 1, "depth": 18446744073709551615}}], "steps": 1, "mode": "continuous"}"#.into(),
            "bodies[0].blueprint.depth",
            "over the limit of 16384",
        ),
        (
            r#"{"dimensions": 3, "bodies": [{"blueprint": {"builtin": "rectangle", "width": 1, "height": 1, "depth": 1000000000000}}], "steps": 1, "mode": "continuous"}"#.into(),
            "bodies[0].blueprint.depth",
            "over the limit of 16384",
        ),
        (
            r#"{"dimensions": 3, "bodies": [{"blueprint": {"builtin": "box", "width": 16384, "height": 16384, "depth": 16384}}], "steps": 1, "mode": "continuous"}"#.into(),
            "bodies[0].blueprint",
            "particle count",
        ),
        (
            r#"{"dimensions": 3, "bodies": [{"blueprint": {"builtin": "sphere", "radius": 1000}}], "steps": 1, "mode": "continuous"}"#.into(),
            "bodies[0].blueprint.radius",
            "[0.5, 150]",
        ),
        (
            r#"{"bodies": [{"blueprint": {"builtin": "rectangle", "width": 16384, "height": 16384}}], "steps": 1}"#.into(),
            "bodies[0].blueprint",
            "rectangle particle count",
        ),
        (
            format!(r#"{{"bodies": [{big_bodies}], "steps": 1}}"#),
            "bodies[186].blueprint",
            "over a scene's limit of 16777216",
        ),
        (
            r#"{"bodies": [{"blueprint": {"builtin": "rectangle", "width": 1000, "height": 1000}}], "steps": 100000000}"#.into(),
            "steps",
            "particle-steps, over the limit",
        ),
        (
            format!(
                r#"{{"bodies": [{}], "steps": 1}}"#,
                bodies(5000, r#"{"blueprint": {"builtin": "human"}}"#)
            ),
            "line 1 column",
            "more bodies than the limit of 4096",
        ),
        (
            format!(
                r#"{{"bodies": [{{"blueprint": {{"grid": ["1"{}]}}}}], "steps": 1}}"#,
                r#", "1""#.repeat(20000)
            ),
            "line 1 column",
            "more grid rows than the limit of 16384",
        ),
        (
            // A short text whose rows make a huge, nearly empty grid.
            format!(
                r#"{{"bodies": [{{"blueprint": {{"grid": ["{}"{}]}}}}], "steps": 1}}"#,
                "1".repeat(16000),
                r#", "1""#.repeat(16000)
            ),
            "bodies[0].blueprint.grid",
            "cell count",
        ),
        (
            format!(
                r#"{{"bodies": [{{"blueprint": {{"builtin": "human"}}}}], "steps": 1, "obstacles": [{{"shape": {{"type": "polygon", "vertices": [{}]}}, "position": [0, 0]}}]}}"#,
                vec!["[0, 0]"; 2000].join(", ")
            ),
            "line 1 column",
            "more polygon vertices than the limit of 1024",
        ),
    ];
    for (json, at, says) in cases {
        let (e, peak) = refused(&json);
        let text = e.to_string();
        assert!(
            e.location.starts_with(at) && text.contains(says),
            "expected an error at {at} saying {says:?}, got {text}"
        );
        assert!(
            peak < BUDGET,
            "refusing {at} ({says}) took {peak} bytes, over the budget of {BUDGET}"
        );
    }
}

#[test]
fn the_default_until_rest_cap_shrinks_to_the_work_limit_and_an_explicit_one_is_refused() {
    let _serial = common::serial();
    let body = r#"{"blueprint": {"builtin": "rectangle", "width": 20, "height": 20}}"#;
    let scene = Scene::from_json(
        &format!(r#"{{"bodies": [{body}], "until_rest": true}}"#),
        None,
    )
    .unwrap();
    assert_eq!(
        scene.stop,
        softbody_scene::Stop::UntilRest { max_steps: 100_000 },
        "a small scene keeps the default cap"
    );
    // A million particles may take 10^6 steps, not 10^7; refused before the body is built.
    let big = r#"{"blueprint": {"builtin": "rectangle", "width": 1000, "height": 1000}}"#;
    let (result, peak) = peak_bytes_of(|| {
        Scene::from_json(
            &format!(r#"{{"bodies": [{big}], "until_rest": true, "max_steps": 10000000}}"#),
            None,
        )
        .map(|_| ())
    });
    let e = result.unwrap_err();
    assert_eq!(e.location, "max_steps", "{e}");
    assert!(e.message.contains("at most 1000000 steps"), "{e}");
    assert!(peak < 8 << 20, "the refusal took {peak} bytes");
}

#[test]
fn deeply_nested_json_is_refused_by_the_parser_not_the_stack() {
    let _serial = common::serial();
    let deep = format!(r#"{{"x": {}{}}}"#, "[".repeat(100_000), "]".repeat(100_000));
    let mut files = MemoryFiles::default();
    files.add("limits/deep.json", deep.as_bytes().to_vec());
    // Skipped without recursion where it is ignored, refused where it is read.
    let dims = softbody_scene::scene_dimensions(std::path::Path::new("limits/deep.json"), &files);
    assert_eq!(dims.unwrap(), 2);
    let e = Scene::from_json(&deep, None).unwrap_err();
    assert!(e.to_string().contains("unknown field"), "{e}");
    let deep_body = format!(
        r#"{{"bodies": {}{}}}"#,
        "[".repeat(100_000),
        "]".repeat(100_000)
    );
    let e = Scene::from_json(&deep_body, None).unwrap_err();
    assert!(e.location.starts_with("line 1 column"), "{e}");
}

#[test]
fn a_scene_just_inside_every_limit_loads() {
    let _serial = common::serial();
    // 4096 one-particle bodies: the body limit, exactly.
    let json = format!(
        r#"{{"bodies": [{}], "steps": 1}}"#,
        bodies(4096, r#"{"blueprint": {"points": [[0, 0]]}}"#)
    );
    let scene = Scene::from_json(&json, None).unwrap();
    assert_eq!(scene.bodies().len(), 4096);
    // A sphere at the largest radius is counted, not refused, before it is built: here only
    // its radius check is exercised, through a small one.
    let small = Scene3::from_json(
        r#"{"dimensions": 3, "bodies": [{"blueprint": {"builtin": "sphere", "radius": 3}}], "steps": 1, "mode": "continuous"}"#,
        None,
    )
    .unwrap();
    assert!(small.bodies()[0].len() > 100);
}

#[test]
fn a_bad_body_value_is_refused_before_the_body_is_built() {
    let _serial = common::serial();
    // 16.7 million particles would take seconds and gigabytes to build: a bad texture, a bad
    // collision radius or a wrong count of positions is found first.
    let big = r#""blueprint": {"builtin": "rectangle", "width": 4096, "height": 4096}"#;
    for (extra, at) in [
        (r#""texture": "missing.png""#, "bodies[0].texture"),
        (r#""collision_radius": 9"#, "bodies[0].collision_radius"),
        (
            r#""plasticity": {"creep": -1}"#,
            "bodies[0].plasticity.creep",
        ),
        (r#""positions": [[0, 0]]"#, "bodies[0].positions"),
        (
            &format!(
                r#""drags": [{}]"#,
                vec![r#"{"at": [0, 0], "by": [1, 1]}"#; 100].join(", ")
            ),
            "bodies[0].drags",
        ),
    ] {
        let json =
            format!(r#"{{"mode": "continuous", "steps": 1, "bodies": [{{{big}, {extra}}}]}}"#);
        let (e, peak) = refused(&json);
        assert!(e.location.starts_with(at), "expected {at}, got {e}");
        assert!(peak < BUDGET, "refusing {at} took {peak} bytes");
    }
}

#[test]
fn parameters_fine_alone_but_not_together_are_refused_naming_both() {
    let _serial = common::serial();
    // A motion faster than two steps would alias.
    let e = Scene::from_json(
        r#"{"mode": "continuous", "dt": 0.1, "steps": 1,
            "obstacles": [{"shape": {"type": "circle", "radius": 5}, "position": [0, 0],
                           "motion": {"type": "circle", "centre": [10, 0], "period": 0.15}}],
            "bodies": [{"blueprint": {"builtin": "human"}}]}"#,
        None,
    )
    .unwrap_err();
    assert_eq!(e.location, "obstacles[0].motion.period", "{e}");
    assert!(
        e.message.contains("`dt` 0.1") && e.message.contains("0.2 s"),
        "{e}"
    );
    // Masses a billion times apart.
    let e = Scene::from_json(
        r#"{"steps": 1, "bodies": [{"blueprint": {"points": [[0, 0], [1, 0], [0, 1]]},
            "masses": [1, 1, 1e9]}]}"#,
        None,
    )
    .unwrap_err();
    assert_eq!(e.location, "bodies[0].masses", "{e}");
    assert!(e.message.contains("ratio"), "{e}");
    // The creep per step is capped, not refused: the scene loads and settles (the physics of
    // the cap is tested in the core's world tests).
    let mut scene = Scene::from_json(
        r#"{"mode": "continuous", "dt": 0.01, "until_rest": true, "max_steps": 50000,
            "bodies": [{"blueprint": {"builtin": "rectangle", "width": 10, "height": 10},
                        "plasticity": {"yield": 0.01, "creep": 200, "max": 0.9},
                        "drags": [{"at": [27, 27], "by": [20, 10]}]}]}"#,
        None,
    )
    .unwrap();
    let result = scene.run(&softbody_scene::RunOptions::default());
    assert!(result.at_rest, "settled in {} steps", result.steps);
}

#[test]
fn an_overlong_point_or_falloff_is_refused_as_it_is_read() {
    let _serial = common::serial();
    let zeros = vec!["0"; 2_000_000].join(",");
    for json in [
        format!(
            r#"{{"steps": 1, "bodies": [{{"blueprint": {{"builtin": "human"}}, "origin": [{zeros}]}}]}}"#
        ),
        format!(
            r#"{{"steps": 1, "bodies": [{{"blueprint": {{"builtin": "human"}}, "drags": [{{"at": [0, 0], "by": [1, 1], "falloff": [{zeros}]}}]}}]}}"#
        ),
    ] {
        let (e, peak) = refused(&json);
        assert!(e.location.starts_with("line 1 column"), "{e}");
        // Not buffered: the text itself is 4 MB, the refusal takes little more.
        assert!(peak < 16 << 20, "{peak} bytes to refuse {e}");
    }
    let dims = format!(r#"{{"dimensions": [{zeros}], "bodies": []}}"#);
    let mut files = MemoryFiles::default();
    files.add("limits/dims.json", dims.into_bytes());
    let (d, peak) = peak_bytes_of(|| {
        softbody_scene::scene_dimensions(std::path::Path::new("limits/dims.json"), &files)
    });
    assert_eq!(
        d.unwrap(),
        2,
        "not a whole number: the scene's reading names it"
    );
    assert!(peak < 16 << 20, "{peak} bytes to look at `dimensions`");
}
