//! Rigid bodies in scenes: `rigid_bodies` and `attachments` read and checked, the result's
//! `rigid_bodies`, and the example scenes doing what they say.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

use std::path::{Path, PathBuf};

use softbody_scene::{RunOptions, RunResult, Scene, Scene3, SceneError};

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

fn run2(name: &str) -> RunResult {
    Scene::load(&scenes_dir().join(name))
        .unwrap()
        .run(&RunOptions::default())
}

fn err(json: &str) -> SceneError {
    Scene::from_json(json, None).expect_err("this scene must be rejected")
}

/// A continuous 2D scene with one body and these extra fields.
fn scene(extra: &str) -> String {
    format!(
        r#"{{ "mode": "continuous", "steps": 10, "dt": 0.016666666666666666, "gravity": [0, -100],
             "bodies": [{{ "blueprint": {{ "builtin": "rectangle", "width": 4, "height": 4 }},
                           "spacing": 2, "origin": [0, 20] }}],
             {extra} }}"#
    )
}

#[test]
fn a_thrown_jelly_tips_the_crate_over() {
    let r = run2("rigid-crate.json");
    assert_eq!(r.rigid_bodies.len(), 1);
    let angle = r.rigid_bodies[0].angle.unwrap();
    assert!(angle.abs() > 1.0, "the crate lies on its side: {angle}");
    assert!(
        r.rigid_bodies[0].position[1] < 30.0,
        "on the floor: {:?}",
        r.rigid_bodies[0]
    );
}

#[test]
fn the_ball_lands_on_a_cushion_and_the_cushions_stay_whole() {
    let r = run2("rigid-cushions.json");
    let ball = &r.rigid_bodies[0];
    // It came down from y = 400 and rests on the floor or a cushion, not through either.
    assert!(ball.position[1] >= 24.0 - 0.5, "above the floor: {ball:?}");
    assert!(ball.position[1] < 100.0, "landed: {ball:?}");
    for b in &r.bodies {
        assert!(
            b.centre_of_mass[1] > 10.0,
            "a cushion kept its shape: {:?}",
            b.centre_of_mass
        );
    }
}

#[test]
fn the_pendulum_carries_its_jelly() {
    let r = run2("rigid-pendulum.json");
    let bar = &r.rigid_bodies[0];
    let (x, y) = (bar.position[0], bar.position[1]);
    let angle = bar.angle.unwrap();
    // The bar's lower end, 80 below its centre in its own frame.
    let end = (x + 80.0 * angle.sin(), y - 80.0 * angle.cos());
    let jelly = &r.bodies[1].centre_of_mass;
    let gap =
        ((jelly[0] - f64::from(end.0)).powi(2) + (jelly[1] - f64::from(end.1)).powi(2)).sqrt();
    assert!(
        gap < 60.0,
        "the jelly hangs at the bar's end: {jelly:?}, end {end:?}"
    );
    assert!(jelly[1] < f64::from(end.1), "below it");
    // The hinge holds the bar up: it has not fallen to the floor.
    assert!(y > 300.0, "the bar hangs from the hinge: {bar:?}");
}

#[test]
fn the_3d_stack_stands() {
    let mut s = Scene3::load(&scenes_dir().join("rigid-stack-3d.json")).unwrap();
    let r = s.run(&RunOptions::default());
    let plank = &r.rigid_bodies[0];
    let soft_top = s.bodies()[0]
        .positions()
        .iter()
        .map(|p| p.y)
        .fold(f32::MIN, f32::max);
    assert!(
        plank.position[1] - 4.0 > soft_top - 3.5,
        "the plank rests on the soft box: {plank:?}, top {soft_top}"
    );
    assert!(
        plank.rotation.is_some() && plank.angle.is_none(),
        "3D results give quaternions"
    );
    let cube = &r.bodies[1].centre_of_mass;
    assert!(
        cube[1] > f64::from(plank.position[1]),
        "the cube stands on the plank: {cube:?}"
    );
}

#[test]
fn runs_are_bit_identical() {
    let a = run2("rigid-crate.json").to_json();
    let b = run2("rigid-crate.json").to_json();
    assert_eq!(a, b);
}

#[test]
fn rigid_bodies_need_the_continuous_mode() {
    let e = err(
        r#"{ "steps": 1, "bodies": [{ "blueprint": { "builtin": "human" } }],
                     "rigid_bodies": [{ "shape": { "type": "circle", "radius": 3 } }] }"#,
    );
    assert!(e.to_string().contains("rigid_bodies"), "{e}");
    assert!(e.to_string().contains("continuous"), "{e}");
}

#[test]
fn bad_rigid_bodies_and_attachments_are_refused_where_they_are_wrong() {
    let cases = [
        (
            r#""rigid_bodies": [{ "shape": { "type": "cone", "radius": 1 } }]"#,
            "rigid_bodies[0].shape.type",
        ),
        (
            r#""rigid_bodies": [{ "shape": { "type": "circle" } }]"#,
            "rigid_bodies[0].shape.radius",
        ),
        (
            r#""rigid_bodies": [{ "shape": { "type": "circle", "radius": -1 } }]"#,
            "rigid_bodies[0]",
        ),
        (
            r#""rigid_bodies": [{ "shape": { "type": "circle", "radius": 1, "half_extents": [1, 1] } }]"#,
            "rigid_bodies[0].shape.half_extents",
        ),
        (
            r#""rigid_bodies": [{ "type": "floating", "shape": { "type": "circle", "radius": 1 } }]"#,
            "rigid_bodies[0].type",
        ),
        (
            r#""rigid_bodies": [{ "shape": { "type": "circle", "radius": 1 }, "position": [1e40, 0] }]"#,
            "rigid_bodies[0].position",
        ),
        (
            r#""rigid_bodies": [{ "shape": { "type": "circle", "radius": 1 }, "position": [1, 2, 3] }]"#,
            "rigid_bodies[0].position",
        ),
        (
            r#""rigid_bodies": [{ "shape": { "type": "circle", "radius": 1 }, "rotation": [0, 0, 0, 1] }]"#,
            "rigid_bodies[0].rotation",
        ),
        (
            r#""rigid_bodies": [{ "shape": { "type": "circle", "radius": 1 }, "mass": 2, "density": 1 }]"#,
            "rigid_bodies[0].mass",
        ),
        (
            r#""rigid_bodies": [{ "shape": { "type": "circle", "radius": 1 }, "restitution": 2 }]"#,
            "rigid_bodies[0]",
        ),
        (
            r#""rigid_bodies": [{ "shape": { "type": "convex", "vertices": [[0, 0], [1, 1], [2, 2]] } }]"#,
            "rigid_bodies[0]",
        ),
        (
            r#""rigid_bodies": [{ "shape": { "type": "trimesh", "vertices": [[0, 0], [1, 0], [0, 1]], "triangles": [[0, 1, 7]] } }]"#,
            "rigid_bodies[0]",
        ),
        (
            r#""rigid_bodies": [{ "shape": { "type": "heightfield", "heights": [1], "scale": [10, 1] } }]"#,
            "rigid_bodies[0]",
        ),
        (
            r#""attachments": [{ "body": 3, "at": [0, 20], "radius": 2 }]"#,
            "attachments[0].body",
        ),
        (
            r#""attachments": [{ "body": 0, "at": [0, 20], "radius": 2, "rigid_body": 0 }]"#,
            "attachments[0].rigid_body",
        ),
        (
            r#""attachments": [{ "body": 0, "at": [0, 20], "radius": 0 }]"#,
            "attachments[0].radius",
        ),
        (
            r#""attachments": [{ "body": 0, "at": [0, 20], "radius": 2, "stiffness": 0 }]"#,
            "attachments[0].stiffness",
        ),
        (
            r#""attachments": [{ "body": 0, "at": [500, 20], "radius": 2 }]"#,
            "attachments[0]",
        ),
    ];
    for (extra, at) in cases {
        let e = err(&scene(extra));
        let text = e.to_string();
        assert!(text.contains(at), "{extra}: the error names {at}: {text}");
    }
}

#[test]
fn every_shape_form_runs_and_reports_its_body() {
    let shapes = [
        r#"{ "type": "circle", "radius": 3 }"#,
        r#"{ "type": "box", "half_extents": [3, 2] }"#,
        r#"{ "type": "capsule", "half_length": 3, "radius": 1 }"#,
        r#"{ "type": "polygon", "vertices": [[-3, -2], [3, -2], [0, 3]] }"#,
        r#"{ "type": "trimesh", "vertices": [[-3, -2], [3, -2], [0, 3]], "triangles": [[0, 1, 2]] }"#,
        r#"{ "type": "heightfield", "heights": [0, 1, 0], "scale": [20, 1] }"#,
    ];
    for shape in shapes {
        let json = scene(&format!(
            r#""rigid_bodies": [{{ "type": "fixed", "shape": {shape}, "position": [0, 5] }},
                                {{ "shape": {{ "type": "circle", "radius": 1 }}, "position": [10, 30], "velocity": [1, 0], "angular_velocity": 0.5 }}]"#
        ));
        let r = Scene::from_json(&json, None)
            .unwrap()
            .run(&RunOptions::default());
        assert_eq!(r.rigid_bodies.len(), 2, "{shape}");
        assert_eq!(
            r.rigid_bodies[0].position,
            vec![0.0, 5.0],
            "the fixed body stayed: {shape}"
        );
        assert!(
            r.rigid_bodies[1].position[1] < 30.0,
            "the dynamic one fell: {shape}"
        );
        let json = serde_json::to_value(&r).unwrap();
        assert!(
            json["rigid_bodies"][1]["angular_velocity"].is_array(),
            "{shape}"
        );
    }
}

#[test]
fn an_attachment_holds_a_body_in_place_against_gravity() {
    let json = scene(r#""attachments": [{ "body": 0, "at": [0, 23], "radius": 1.5 }]"#);
    let mut s = Scene::from_json(&json, None).unwrap();
    let before: f32 = s.bodies()[0]
        .positions()
        .iter()
        .map(|p| p.y)
        .fold(f32::MIN, f32::max);
    s.run(&RunOptions::default());
    let after: f32 = s.bodies()[0]
        .positions()
        .iter()
        .map(|p| p.y)
        .fold(f32::MIN, f32::max);
    assert!((after - before).abs() < 1.0, "held: top {before} → {after}");
}
