//! Every scene in `scenes/` loads and runs; results are deterministic; bad scenes give clear errors.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

use std::path::{Path, PathBuf};

use softbody_scene::{RunOptions, Scene, SceneError};

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

/// The 2D scenes (the 3D ones have tests of their own below).
fn all_scenes() -> Vec<PathBuf> {
    all_files()
        .into_iter()
        .filter(|p| softbody_scene::scene_dimensions(p, &softbody_scene::files::Disk).unwrap() == 2)
        .collect()
}

fn all_files() -> Vec<PathBuf> {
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

fn is_physical(scene: &Scene) -> bool {
    scene.world.is_physical() || scene.bodies().iter().any(|b| b.needs_physical_step())
}

#[test]
fn every_scene_runs_to_its_end_and_settles_at_a_rigid_pose() {
    for path in all_scenes() {
        let mut scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        if is_physical(&scene) {
            continue; // see the physical world's tests below
        }
        let rigid: Vec<bool> = scene
            .bodies()
            .iter()
            .map(|b| b.deformation() == softbody::Deformation::Rigid)
            .collect();
        if let softbody_scene::Stop::Steps(n) = scene.stop
            && scene.textures.iter().any(Option::is_some)
        {
            // The textured examples are snapshots mid-motion: they run their steps, finitely.
            let result = scene.run(&RunOptions { trace: true });
            assert_eq!(result.steps, n, "{}", path.display());
            assert!(result.bodies.iter().all(|b| {
                b.positions
                    .iter()
                    .all(|p| p[0].is_finite() && p[1].is_finite())
            }));
            continue;
        }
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

/// The physical scenes: every one runs; at the end no particle is past a wall or inside an
/// obstacle beyond a tolerance, and bodies that collide do not overlap.
#[test]
fn every_physical_scene_keeps_particles_out_of_walls_obstacles_and_each_other() {
    let mut seen = 0;
    for path in all_scenes() {
        let mut scene = Scene::load(&path).unwrap();
        if !is_physical(&scene) {
            continue;
        }
        seen += 1;
        let name = path.display().to_string();
        let result = scene.run(&RunOptions::default());
        let world = &scene.world;
        let tolerance = 0.05;
        // A body that broke is one result, its pieces several bodies of the world.
        let mut particles = vec![0; result.bodies.len()];
        for (i, body) in world.bodies().iter().enumerate() {
            particles[scene.input_of(i).unwrap()] += body.len();
        }
        for (r, n) in result.bodies.iter().zip(particles) {
            assert_eq!(r.velocities.len(), n, "{name}");
        }
        for (i, body) in world.bodies().iter().enumerate() {
            let r = body.collision_radius();
            for &p in body.positions() {
                assert!(p.is_finite(), "{name}");
                if let Some(b) = world.settings().bounds {
                    assert!(
                        b.contains(p, r - tolerance),
                        "{name} body {i}: {p} past a wall"
                    );
                }
                for o in world.obstacles() {
                    let d = o.distance(p).0;
                    assert!(
                        d >= r - tolerance,
                        "{name} body {i}: {p} is {d} from an obstacle"
                    );
                }
            }
        }
        if world.settings().particle_collisions {
            let bodies = world.bodies();
            for a in 0..bodies.len() {
                for b in a + 1..bodies.len() {
                    let reach = bodies[a].collision_radius() + bodies[b].collision_radius();
                    for &p in bodies[a].positions() {
                        for &q in bodies[b].positions() {
                            assert!(
                                p.distance(q) > 0.75 * reach,
                                "{name}: bodies {a} and {b} overlap at {p} / {q}"
                            );
                        }
                    }
                }
            }
        }
    }
    assert!(seen >= 6, "the six physical example scenes");
}

#[test]
fn the_squeeze_scene_leaves_the_plastic_body_squeezed_and_the_elastic_one_not() {
    let mut scene = Scene::load(&scenes_dir().join("squeeze.json")).unwrap();
    // While the walls hold closed (1.5 s to 2.5 s), every particle of both bodies is between
    // them: none slips under a wall.
    let mut closed = scene.clone();
    for _ in 0..120 {
        closed.world.step().unwrap();
    }
    for (b, (lo, hi)) in [(94.0, 170.0), (342.0, 418.0)].into_iter().enumerate() {
        let r = closed.world.bodies()[b].collision_radius();
        for p in closed.world.bodies()[b].positions() {
            assert!(
                p.x > lo + r - 0.5 && p.x < hi - r + 0.5,
                "body {b}: a particle at {p} outside the walls' faces {lo}..{hi}"
            );
        }
    }
    let result = scene.run(&RunOptions::default());
    let width = |i: usize| {
        let xs = result.bodies[i].positions.iter().map(|p| p[0]);
        xs.clone().fold(f32::MIN, f32::max) - xs.fold(f32::MAX, f32::min)
    };
    let rest_width = 19.0 * 6.0;
    assert!((width(0) - rest_width).abs() < 2.0, "elastic: {}", width(0));
    assert!(width(1) < 0.9 * rest_width, "plastic: {}", width(1));
    assert!(result.bodies[0].plastic.is_none());
    let sp = result.bodies[1].plastic.clone().unwrap();
    assert!(
        sp[0] < 0.9 && sp[3] > 1.1,
        "squeezed in x, taller in y: {sp:?}"
    );
}

#[test]
fn the_tower_scene_shows_small_regions_floppier_than_large_ones() {
    let mut scene = Scene::load(&scenes_dir().join("tower.json")).unwrap();
    assert_eq!(scene.bodies()[0].region_width(), Some(1));
    assert_eq!(scene.bodies()[1].region_width(), Some(4));
    let result = scene.run(&RunOptions::default());
    let top = |i: usize| {
        result.bodies[i]
            .positions
            .iter()
            .map(|p| p[1])
            .fold(f32::MIN, f32::max)
    };
    // Both stand on their bases (Coulomb friction and the contact's normal force hold them); the
    // floppy one sags under its own weight, the stiff one stands straighter.
    assert!(
        top(0) > 150.0 && top(1) > 150.0,
        "both stand: {} {}",
        top(0),
        top(1)
    );
    assert!(
        top(0) < top(1) - 3.0,
        "w = 1 sags ({}), w = 4 stands straighter ({})",
        top(0),
        top(1)
    );
}

#[test]
fn the_3d_scenes_run_settle_and_keep_out_of_walls_obstacles_and_each_other() {
    let files: Vec<PathBuf> = all_files()
        .into_iter()
        .filter(|p| softbody_scene::scene_dimensions(p, &softbody_scene::files::Disk).unwrap() == 3)
        .collect();
    assert!(files.len() >= 2, "the 3D example scenes");
    for path in files {
        let name = path.display().to_string();
        let mut scene = softbody_scene::Scene3::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let result = scene.run(&RunOptions::default());
        let again = softbody_scene::Scene3::load(&path)
            .unwrap()
            .run(&RunOptions::default());
        assert_eq!(result.to_json(), again.to_json(), "{name}: deterministic");
        for b in &result.bodies {
            assert!(
                b.positions
                    .iter()
                    .all(|p| p.len() == 3 && p.iter().all(|c| c.is_finite()))
            );
            let q = b.quaternion.unwrap();
            let norm = q.iter().map(|c| c * c).sum::<f64>().sqrt();
            assert!((norm - 1.0).abs() < 1e-9, "{name}: a unit quaternion");
        }
        let world = &scene.world;
        for (i, body) in world.bodies().iter().enumerate() {
            let r = body.collision_radius();
            for &p in body.positions() {
                if let Some(b) = world.settings().bounds {
                    assert!(b.contains(p, r - 0.05), "{name} body {i}: {p} past a wall");
                }
                for o in world.obstacles() {
                    assert!(
                        o.distance(p).0 >= r - 0.05,
                        "{name} body {i}: {p} in an obstacle"
                    );
                }
            }
        }
        if matches!(scene.stop, softbody_scene::Stop::UntilRest { .. }) {
            assert!(result.at_rest, "{name}: at rest");
            // Back in its rest shape.
            for (b, body) in result.bodies.iter().zip(world.bodies()) {
                let rest = body.rest().offsets();
                for k in (0..b.positions.len()).step_by(17) {
                    let j = (k * 31 + 5) % b.positions.len();
                    let now = (0..3)
                        .map(|c| (b.positions[k][c] - b.positions[j][c]).powi(2))
                        .sum::<f32>()
                        .sqrt();
                    let was = (rest[k] - rest[j]).length();
                    assert!(
                        (now - was).abs() < 0.02 * body.spacing(),
                        "{name}: {now} vs {was}"
                    );
                }
            }
        }
    }
}

#[test]
fn bad_3d_scenes_name_the_field() {
    let scene = |body: &str, extra: &str| {
        format!(
            r#"{{"dimensions": 3, "bodies": [{{"blueprint": {body}}}], "steps": 3, "mode": "continuous"{extra}}}"#
        )
    };
    let cases: Vec<(String, &str, &str)> = vec![
        (
            scene(r#"{"builtin": "sphere"}"#, ""),
            "bodies[0].blueprint.radius",
            "needs `radius`",
        ),
        (
            scene(r#"{"builtin": "sphere", "radius": 0.1}"#, ""),
            "bodies[0].blueprint.radius",
            "[0.5, 150]",
        ),
        (
            scene(r#"{"builtin": "box", "width": 2, "height": 2}"#, ""),
            "bodies[0].blueprint.depth",
            "needs `depth`",
        ),
        (
            scene(r#"{"builtin": "teapot"}"#, ""),
            "bodies[0].blueprint.builtin",
            "unknown 3D built-in",
        ),
        (
            scene(r#"{"builtin": "glass", "depth": 3}"#, ""),
            "bodies[0].blueprint.depth",
            "no `depth`",
        ),
        (
            scene(r#"{"points": [[0, 0]]}"#, ""),
            "bodies[0].blueprint.points[0]",
            "2 numbers where a 3D scene has 3",
        ),
        (
            scene(r##"{"grid": ["11", "---", "1x1"]}"##, ""),
            "bodies[0].blueprint.grid[2]",
            "unexpected character",
        ),
        (
            scene(
                r#"{"builtin": "box", "width": 2, "height": 2, "depth": 2}"#,
                r#", "gravity": [0, -9]"#,
            ),
            "gravity",
            "2 numbers where a 3D scene has 3",
        ),
        (
            scene(
                r#"{"builtin": "box", "width": 2, "height": 2, "depth": 2}"#,
                r#", "obstacles": [{"shape": {"type": "polygon", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}}]"#,
            ),
            "obstacles[0].shape.vertices",
            "2D only",
        ),
        (
            scene(
                r#"{"builtin": "box", "width": 2, "height": 2, "depth": 2}"#,
                r#", "obstacles": [{"shape": {"type": "box", "half_extents": [1, 1]}}]"#,
            ),
            "obstacles[0].shape.half_extents",
            "2 numbers",
        ),
    ];
    for (json, place, what) in cases {
        let e = softbody_scene::Scene3::from_json(&json, Some(Path::new("bad.json")))
            .err()
            .unwrap_or_else(|| panic!("{json} should fail"))
            .to_string();
        assert!(
            e.contains(place) && e.contains(what),
            "{json}\n  -> {e}\n  (expected {place:?}, {what:?})"
        );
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

/// A continuous scene with `extra` at the scene level and `body` in its one body.
fn world_with(extra: &str, body: &str) -> String {
    format!(
        r#"{{"bodies": [{{"blueprint": {RECT}{body}}}], "steps": 5, "mode": "continuous"{extra}}}"#
    )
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
        (body_with(r#", "drags": [{"at": [0, 0], "by": [1]}]"#), "line 1", "a point: [x, y]"),
        (body_with(r#", "drags": [{"at": [0, 0, 0], "by": [1, 1]}]"#), "bodies[0].drags[0].at", "3 numbers where a 2D scene has 2"),
        (r#"{"bodies": [{"blueprint": {"builtin": "rectangle", "width": 4, "height": 3, "depth": 2}}], "until_rest": true}"#.into(), "bodies[0].blueprint.depth", "for 3D scenes"),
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
        // The physical world.
        (format!(r#"{{"bodies": [{{"blueprint": {RECT}}}], "steps": 5, "gravity": [0, -10]}}"#), "gravity", "continuous mode"),
        (body_with(r#", "plasticity": {}"#), "bodies[0].plasticity", "continuous mode"),
        (world_with(r#", "gravity": [0, 1e9]"#, ""), "gravity[1]", "[-100000, 100000]"),
        (world_with(r#", "bounds": {"min": [0, 0], "max": [10, -5]}"#, ""), "bounds.max[1]", "greater than"),
        (world_with(r#", "bounds": {"min": [0, 0]}"#, ""), "line 1", "missing field `max`"),
        (world_with(r#", "restitution": 2"#, ""), "restitution", "[0, 1]"),
        (world_with(r#", "friction": -1"#, ""), "friction", "[0, 1]"),
        (world_with(r#", "substeps": 0"#, ""), "substeps", "[1, 64]"),
        (world_with(r#", "collision_iterations": 100"#, ""), "collision_iterations", "[1, 32]"),
        (world_with(r#", "obstacles": [{"shape": {"type": "circle", "radius": -4}}]"#, ""), "obstacles[0].shape.radius", "not a valid size"),
        (world_with(r#", "obstacles": [{"shape": {"type": "box", "half_extents": [3, 0]}}]"#, ""), "obstacles[0].shape.half_extents[1]", "not a valid size"),
        (world_with(r#", "obstacles": [{"shape": {"type": "capsule", "radius": 2}}]"#, ""), "obstacles[0].shape.half_length", "needs this field"),
        (world_with(r#", "obstacles": [{"shape": {"type": "circle", "radius": 2, "vertices": []}}]"#, ""), "obstacles[0].shape.vertices", "no `vertices`"),
        (world_with(r#", "obstacles": [{"shape": {"type": "polygon", "vertices": [[0, 0], [1, 0]]}}]"#, ""), "obstacles[0].shape.vertices[2]", "at least 3"),
        (world_with(r#", "obstacles": [{"shape": {"type": "polygon", "vertices": [[0, 0], [10, 0], [2, 2], [0, 10]]}}]"#, ""), "obstacles[0].shape.vertices", "not convex"),
        (world_with(r#", "obstacles": [{"shape": {"type": "star", "radius": 2}}]"#, ""), "obstacles[0].shape.type", "unknown shape"),
        (world_with(r#", "obstacles": [{"shape": {"type": "circle", "radius": 2}, "position": [1e40, 0]}]"#, ""), "obstacles[0].position", "not a finite"),
        (world_with(r#", "obstacles": [{"shape": {"type": "circle", "radius": 2}, "motion": {"type": "line", "to": [5, 5], "period": 0}}]"#, ""), "obstacles[0].motion.period", "positive"),
        (world_with(r#", "obstacles": [{"shape": {"type": "circle", "radius": 2}, "motion": {"type": "line", "to": [5, 5]}}]"#, ""), "obstacles[0].motion.period", "needs this field"),
        (world_with(r#", "obstacles": [{"shape": {"type": "circle", "radius": 2}, "motion": {"type": "keyframes", "keys": [{"time": 1, "position": [0, 0]}, {"time": 0.5, "position": [1, 1]}]}}]"#, ""), "obstacles[0].motion.keys[1]", "never decrease"),
        (world_with(r#", "obstacles": [{"shape": {"type": "circle", "radius": 2}, "motion": {"type": "spin"}}]"#, ""), "obstacles[0].motion.type", "unknown motion"),
        (world_with("", r#", "regions": {"width": 0}"#), "bodies[0].regions.width", "[1, 5]"),
        (world_with("", r#", "regions": {"width": 4}"#), "bodies[0].regions.width", "covers the whole body"),
        (world_with("", r#", "plasticity": {"yield": -1}"#), "bodies[0].plasticity.yield", "[0, 10]"),
        (world_with("", r#", "plasticity": {"creep": 1e9}"#), "bodies[0].plasticity.creep", "[0, 1000]"),
        (world_with("", r#", "plasticity": {"max": NaN}"#), "line 1", "expected value"),
        (world_with("", r#", "deformation": "quadratic", "plasticity": {}"#), "bodies[0].plasticity", "not quadratic"),
        (world_with("", r#", "collision_radius": 0"#), "bodies[0].collision_radius", "(0, 4]"),
        (world_with("", r#", "velocity": [1e40, 0]"#), "bodies[0].velocity", "not a finite"),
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

#[test]
fn a_wrong_json_type_is_said_in_the_scene_format_s_words() {
    for (text, words) in [
        (
            r#"{"bodies": [{"blueprint": "human"}]}"#,
            "a blueprint object",
        ),
        (r#"{"bounds": 3, "bodies": []}"#, "a bounds object"),
        (r#"{"bodies": [7]}"#, "a body object"),
    ] {
        let e = Scene::from_json(text, None).err().unwrap().to_string();
        assert!(e.contains(words), "{text}: {e}");
        assert!(!e.contains("Spec"), "no internal names: {e}");
        assert!(e.contains("line 1 column"), "{e}");
    }
}
