//! Fracture in scenes: `fracture`, `cuts` and blades read and checked, the result's `pieces` and
//! `broken_links`, and the example scenes doing what they say.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

use std::path::{Path, PathBuf};

use softbody_scene::{RunOptions, RunResult, Scene, Scene3, SceneError};

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

fn err(json: &str) -> SceneError {
    Scene::from_json(json, None).expect_err("this scene must be rejected")
}

fn err3(json: &str) -> SceneError {
    Scene3::from_json(json, None).expect_err("this scene must be rejected")
}

/// Every particle index of a body of `n` in exactly one piece, each piece ascending.
fn assert_partition(r: &softbody_scene::BodyResult) {
    let pieces = r.pieces.as_ref().unwrap();
    let mut seen = vec![0; r.particles];
    for p in pieces {
        assert!(p.windows(2).all(|w| w[0] < w[1]), "ascending: {p:?}");
        for &i in p {
            seen[i] += 1;
        }
    }
    assert!(seen.iter().all(|&c| c == 1), "a partition");
    assert_eq!(r.positions.len(), r.particles);
}

fn mean_x(r: &softbody_scene::BodyResult, piece: &[usize]) -> f32 {
    piece.iter().map(|&i| r.positions[i][0]).sum::<f32>() / piece.len() as f32
}

const CUT_SCENE: &str = r#"{
    "bodies": [{
        "blueprint": {"builtin": "rectangle", "width": 10, "height": 4},
        "origin": [100, 100],
        "cuts": [{"from": [101, 0], "to": [99, 200]}]
    }],
    "steps": 3
}"#;

#[test]
fn a_cut_in_a_scene_splits_the_body_into_its_two_sides() {
    let mut scene = Scene::from_json(CUT_SCENE, None).unwrap();
    let rest: Vec<f32> = scene.start[0].iter().map(|p| p.x).collect();
    assert_eq!(scene.world.bodies().len(), 2, "cut as it is read");
    let result = scene.run(&RunOptions { trace: true });
    assert_eq!(result.bodies.len(), 1, "one entry per body of the scene");
    let body = &result.bodies[0];
    assert_partition(body);
    let pieces = body.pieces.as_ref().unwrap();
    assert_eq!(pieces.len(), 2);
    assert_eq!(body.broken_links, Some(4 + 3 * 2));
    for p in pieces {
        let side = rest[p[0]] > 100.0;
        assert!(p.iter().all(|&i| (rest[i] > 100.0) == side));
        assert_eq!(p.len(), 20);
    }
    // At rest and released, nothing moves: the particles are where they were, in their order.
    for (i, x) in body.positions.iter().enumerate() {
        assert!(
            (x[0] - rest[i]).abs() < 1e-3,
            "particle {i} at {x:?}, was {}",
            rest[i]
        );
    }
    assert_eq!(body.trace.as_ref().unwrap().kinetic_energy.len(), 3);
    // A body that cannot break has neither field.
    let mut plain = Scene::from_json(
        &CUT_SCENE.replace(
            r#""cuts": [{"from": [101, 0], "to": [99, 200]}]"#,
            r#""stiffness": 0.5"#,
        ),
        None,
    )
    .unwrap();
    let r = plain.run(&RunOptions::default());
    assert!(r.bodies[0].pieces.is_none() && r.bodies[0].broken_links.is_none());
    let json = r.to_json();
    assert!(!json.contains("pieces"));
    // The written result reads back the same.
    let text = result.to_json();
    let back: RunResult = serde_json::from_str(&text).unwrap();
    assert_eq!(back, result);
}

#[test]
fn a_blade_in_a_3d_scene_cuts_the_slab_along_its_plane() {
    let json = r#"{
        "dimensions": 3,
        "bodies": [{
            "blueprint": {"builtin": "box", "width": 6, "height": 2, "depth": 3},
            "cuts": [{"point": [0, 0, 0.5], "normal": [0, 0, 1], "half_size": [100, 100]}]
        }],
        "steps": 1
    }"#;
    let mut scene = Scene3::from_json(json, None).unwrap();
    let rest: Vec<f32> = scene.start[0].iter().map(|p| p.z).collect();
    let result = scene.run(&RunOptions::default());
    let body = &result.bodies[0];
    assert_partition(body);
    let pieces = body.pieces.as_ref().unwrap();
    // Three layers in z at −6, 0, 6: the blade at z = 0.5 leaves 2 + 1.
    assert_eq!(pieces.len(), 2);
    let mut sizes: Vec<usize> = pieces.iter().map(Vec::len).collect();
    sizes.sort_unstable();
    assert_eq!(sizes, vec![12, 24]);
    for p in pieces {
        let side = rest[p[0]] > 0.5;
        assert!(p.iter().all(|&i| (rest[i] > 0.5) == side));
    }
}

#[test]
fn bad_fracture_and_cuts_are_refused_naming_the_field() {
    let body = |extra: &str| {
        format!(
            r#"{{"mode": "continuous", "bodies": [{{"blueprint": {{"builtin": "rectangle", "width": 4, "height": 3}}{extra}}}], "steps": 5}}"#
        )
    };
    let cases: &[(&str, &str, &str)] = &[
        (
            r#", "fracture": {"strain": 0}"#,
            "bodies[0].fracture.strain",
            "(0, 10]",
        ),
        (r#", "fracture": {"strain": "x"}"#, "line", "expected"),
        (
            r#", "fracture": {"rotation": 4}"#,
            "bodies[0].fracture.rotation",
            "[0, ",
        ),
        (
            r#", "fracture": {"max_breaks_per_step": 2.5}"#,
            "bodies[0].fracture.max_breaks_per_step",
            "whole number",
        ),
        (
            r#", "fracture": {"min_piece": 0}"#,
            "bodies[0].fracture.min_piece",
            "[1, ",
        ),
        (
            r#", "fracture": {"strength": 1}"#,
            "line",
            "unknown field `strength`",
        ),
        (
            r#", "cuts": [{"from": [0, 0]}]"#,
            "bodies[0].cuts[0].to",
            "needs `to`",
        ),
        (
            r#", "cuts": [{"from": [0, 0], "to": [0, 0]}]"#,
            "bodies[0].cuts[0]",
            "no length",
        ),
        (
            r#", "cuts": [{"from": [0, 0], "to": [1, 0], "normal": [0, 1]}]"#,
            "bodies[0].cuts[0].normal",
            "has no `normal`",
        ),
        (
            r#", "cuts": [{"from": [0, 0], "to": [1, 0, 2]}]"#,
            "bodies[0].cuts[0].to",
            "",
        ),
    ];
    for (extra, at, says) in cases {
        let e = err(&body(extra));
        assert!(
            e.location.starts_with(at),
            "{extra}: at {} ({e})",
            e.location
        );
        assert!(e.message.contains(says), "{extra}: {e}");
    }
    let blade = |cut: &str| {
        format!(
            r#"{{"dimensions": 3, "bodies": [{{"blueprint": {{"builtin": "box", "width": 3, "height": 3, "depth": 3}}, "cuts": [{cut}]}}], "steps": 5}}"#
        )
    };
    let cases3: &[(&str, &str, &str)] = &[
        (
            r#"{"from": [0, 0, 0], "to": [1, 0, 0]}"#,
            "bodies[0].cuts[0].from",
            "has no `from`",
        ),
        (
            r#"{"point": [0, 0, 0], "half_size": [1, 1]}"#,
            "bodies[0].cuts[0].normal",
            "needs",
        ),
        (
            r#"{"point": [0, 0, 0], "normal": [0, 0, 0], "half_size": [1, 1]}"#,
            "bodies[0].cuts[0].normal",
            "no length",
        ),
        (
            r#"{"point": [0, 0, 0], "normal": [0, 1, 0], "half_size": [-1, 1]}"#,
            "bodies[0].cuts[0].half_size",
            "positive",
        ),
    ];
    for (cut, at, says) in cases3 {
        let e = err3(&blade(cut));
        assert!(e.location.starts_with(at), "{cut}: at {} ({e})", e.location);
        assert!(e.message.contains(says), "{cut}: {e}");
    }
}

#[test]
fn the_pulled_jelly_tears_into_two_pieces_one_round_each_disc() {
    let mut scene = Scene::load(&scenes_dir().join("fracture-pull.json")).unwrap();
    let result = scene.run(&RunOptions::default());
    let body = &result.bodies[0];
    assert_partition(body);
    let pieces = body.pieces.as_ref().unwrap();
    assert_eq!(
        pieces.len(),
        2,
        "{:?}",
        pieces.iter().map(Vec::len).collect::<Vec<_>>()
    );
    assert!(body.broken_links.unwrap() > 0);
    // Each piece holds one of the discs: the disc is between its particles.
    let discs: Vec<f32> = result.obstacles.iter().map(|o| o.position[0]).collect();
    for p in pieces {
        let xs = p.iter().map(|&i| body.positions[i][0]);
        let (lo, hi) = (
            xs.clone().fold(f32::MAX, f32::min),
            xs.fold(f32::MIN, f32::max),
        );
        let held = discs.iter().filter(|&&d| d > lo && d < hi).count();
        assert_eq!(held, 1, "a piece spanning {lo}..{hi}, discs at {discs:?}");
    }
}

#[test]
fn the_block_dropped_on_the_wedge_splits_and_its_halves_fall_either_side() {
    let mut scene = Scene::load(&scenes_dir().join("fracture-wedge.json")).unwrap();
    let result = scene.run(&RunOptions::default());
    let body = &result.bodies[0];
    assert_partition(body);
    let pieces = body.pieces.as_ref().unwrap();
    let big: Vec<&Vec<usize>> = pieces.iter().filter(|p| p.len() >= 10).collect();
    assert_eq!(big.len(), 2, "two halves");
    let (a, b) = (mean_x(body, big[0]), mean_x(body, big[1]));
    assert!(
        a.min(b) < 256.0 && a.max(b) > 256.0,
        "either side of the edge: {a}, {b}"
    );
}

#[test]
fn the_3d_slab_is_cut_through_by_the_moving_blade() {
    let mut scene = Scene3::load(&scenes_dir().join("fracture-blade-3d.json")).unwrap();
    let result = scene.run(&RunOptions::default());
    let body = &result.bodies[0];
    assert_partition(body);
    let pieces = body.pieces.as_ref().unwrap();
    assert_eq!(pieces.len(), 2);
    let (a, b) = (mean_x(body, &pieces[0]), mean_x(body, &pieces[1]));
    assert!(
        a.min(b) < 0.0 && a.max(b) > 0.0,
        "one each side of the blade: {a}, {b}"
    );
}
