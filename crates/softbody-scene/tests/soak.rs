//! The soak: every example scene and a set of random valid scenes run for a million steps with no
//! NaN, bounded kinetic energy and bounded positions. Long, so ignored in the normal test run:
//!
//! ```text
//! cargo test --release -p softbody-scene --test soak -- --ignored --nocapture
//! SOAK_STEPS=100000 SOAK_RANDOM=10 cargo test --release …   # shorter
//! SOAK_EXAMPLES=0 cargo test --release …                     # the random scenes only
//! ```
//!
//! It prints one line per scene: particles, steps, the largest kinetic energy against its bound,
//! the largest distance from the origin, and the time taken.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

use std::path::Path;

use softbody::{Dim, World};
use softbody_scene::{Scene, Scene3, scene_dimensions};

fn env_or(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// What a run reached: the largest kinetic energy early (the first tenth, at least 1000 steps:
/// the drop, the drags' release) and late (the rest), and the largest distance from the origin.
struct Soak {
    steps: u64,
    early_energy: f64,
    late_energy: f64,
    max_distance: f64,
}

fn kinetic_energy<D: Dim>(world: &World<D>) -> f64 {
    let mut e = 0.0;
    for b in world.bodies() {
        for (i, &v) in b.velocities().iter().enumerate() {
            e += 0.5 * f64::from(b.rest().mass(i)) * f64::from(D::length_squared(v));
        }
    }
    e
}

fn farthest<D: Dim>(world: &World<D>) -> f64 {
    let mut d = 0.0f64;
    for b in world.bodies() {
        for &p in b.positions() {
            let l = f64::from(D::length_squared(p)).sqrt();
            assert!(l.is_finite(), "a position is not finite");
            d = d.max(l);
        }
    }
    d
}

/// Runs `steps` steps, checking every 100 that nothing is NaN and nothing runs away: late in the
/// run the kinetic energy may not exceed twice its early peak (energy does not grow), and no
/// particle may leave the scene's room (or 10^4 units past where it started, without walls).
fn soak<D: Dim>(world: &mut World<D>, steps: u64, name: &str) -> Soak {
    let mass: f64 = world
        .bodies()
        .iter()
        .map(|b| b.rest().total_mass())
        .sum::<f64>();
    let start = farthest(world);
    let room = world.settings().bounds.map_or(start + 1e4, |b| {
        let corner = |p: D::Vector| f64::from(D::length_squared(p)).sqrt();
        corner(b.min).max(corner(b.max)) + 1.0
    });
    let early_until = (steps / 10).max(1000).min(steps);
    let mut out = Soak {
        steps: 0,
        early_energy: kinetic_energy(world),
        late_energy: 0.0,
        max_distance: start,
    };
    while out.steps < steps {
        let n = (steps - out.steps).min(100);
        world.step_many(n).unwrap_or_else(|e| panic!("{name}: {e}"));
        out.steps += n;
        let e = kinetic_energy(world);
        assert!(
            e.is_finite(),
            "{name}: kinetic energy {e} at step {}",
            out.steps
        );
        if out.steps <= early_until {
            out.early_energy = out.early_energy.max(e);
        } else {
            out.late_energy = out.late_energy.max(e);
        }
        out.max_distance = out.max_distance.max(farthest(world));
    }
    let allowed = 2.0 * out.early_energy + 1e-6 * mass;
    assert!(
        out.late_energy <= allowed,
        "{name}: kinetic energy grew to {} late in the run, over twice its early peak {}",
        out.late_energy,
        out.early_energy
    );
    assert!(
        out.max_distance <= room,
        "{name}: a particle went {} from the origin, outside the room ({room})",
        out.max_distance
    );
    out
}

fn report(name: &str, particles: usize, s: &Soak, seconds: f64) {
    println!(
        "soak: {name:<22} {particles:>6} particles {:>8} steps  KE early {:>9.3e} late {:>9.3e}  max |x| {:>7.1}  {seconds:>6.1} s",
        s.steps, s.early_energy, s.late_energy, s.max_distance
    );
}

/// A random valid scene from a seed: bodies of random size and material in a world of random
/// gravity, walls, obstacles and collisions (every value inside its documented range).
fn random_scene(seed: u64) -> String {
    let mut state = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
    let mut next = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut bodies = Vec::new();
    let n = 1 + (next() * 3.0) as usize;
    for k in 0..n {
        let w = 2 + (next() * 12.0) as usize;
        let h = 2 + (next() * 12.0) as usize;
        let deformation = ["rigid", "linear", "quadratic"][(next() * 3.0) as usize % 3];
        let plastic = next() < 0.3 && deformation != "quadratic";
        let regions = next() < 0.3 && w > 3 && h > 3;
        let mut body = format!(
            r#"{{"blueprint": {{"builtin": "rectangle", "width": {w}, "height": {h}}}, "spacing": 6, "origin": [{}, {}], "stiffness": {:.3}, "damping": {:.3}, "velocity": [{:.1}, {:.1}]"#,
            150.0 + 120.0 * k as f64,
            200.0 + 80.0 * next(),
            0.05 + 0.95 * next(),
            0.5 * next(),
            400.0 * (next() - 0.5),
            400.0 * (next() - 0.5),
        );
        if deformation != "rigid" {
            body.push_str(&format!(
                r#", "deformation": "{deformation}", "beta": {:.2}"#,
                next()
            ));
        }
        if plastic {
            body.push_str(&format!(
                r#", "plasticity": {{"yield": {:.3}, "creep": {:.1}, "max": {:.2}}}"#,
                0.2 * next(),
                500.0 * next(),
                2.0 * next()
            ));
        }
        if regions && deformation == "rigid" {
            body.push_str(r#", "regions": {"width": 1}"#);
        }
        body.push('}');
        bodies.push(body);
    }
    let obstacle = if next() < 0.5 {
        format!(
            r#", "obstacles": [{{"shape": {{"type": "circle", "radius": {:.1}}}, "position": [300, 100], "motion": {{"type": "circle", "centre": [300, 150], "period": {:.2}}}}}]"#,
            10.0 + 40.0 * next(),
            0.5 + 5.0 * next()
        )
    } else {
        String::new()
    };
    format!(
        r#"{{"mode": "continuous", "dt": {:.4}, "substeps": {}, "gravity": [0, {:.1}], "bounds": {{"min": [0, 0], "max": [600, 500]}}, "particle_collisions": {}, "restitution": {:.2}, "friction": {:.2}, "steps": 1{obstacle}, "bodies": [{}]}}"#,
        0.005 + 0.03 * next(),
        1 + (next() * 4.0) as u32,
        -800.0 * next(),
        next() < 0.6,
        next(),
        next(),
        bodies.join(", ")
    )
}

#[test]
#[ignore = "the soak: a million steps of every example scene, run by hand (see the file's docs)"]
fn every_scene_survives_a_million_steps() {
    let steps = env_or("SOAK_STEPS", 1_000_000);
    let randoms = env_or("SOAK_RANDOM", 20);
    let examples = env_or("SOAK_EXAMPLES", 1) != 0;
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    paths.sort();
    if !examples {
        paths.clear();
    }
    for path in paths {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let t = std::time::Instant::now();
        let (particles, s) = if scene_dimensions(&path, &softbody_scene::files::Disk).unwrap() == 3
        {
            let mut scene = Scene3::load(&path).unwrap();
            let n = scene.bodies().iter().map(softbody::Body::len).sum();
            (n, soak(&mut scene.world, steps, &name))
        } else {
            let mut scene = Scene::load(&path).unwrap();
            let n = scene.bodies().iter().map(softbody::Body::len).sum();
            (n, soak(&mut scene.world, steps, &name))
        };
        report(&name, particles, &s, t.elapsed().as_secs_f64());
    }
    for seed in 0..randoms {
        let text = random_scene(seed);
        let name = format!("random #{seed}");
        let mut scene =
            Scene::from_json(&text, None).unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
        let t = std::time::Instant::now();
        let n = scene.bodies().iter().map(softbody::Body::len).sum();
        let s = soak(&mut scene.world, steps, &name);
        report(&name, n, &s, t.elapsed().as_secs_f64());
    }
}

#[test]
fn random_soak_scenes_are_valid() {
    // The generator's scenes must load: the soak would otherwise test nothing.
    for seed in 0..50 {
        let text = random_scene(seed);
        let scene = Scene::from_json(&text, None).unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert!(!scene.bodies().is_empty());
    }
}
