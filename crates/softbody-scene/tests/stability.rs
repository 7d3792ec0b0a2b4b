//! The stability suite (`scenes/stability/`, whose README gives each scene's expected outcome):
//! small versions of the scenes a physics engine is judged by, run at the defaults.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

use std::path::PathBuf;

use softbody_rapier::CouplingOf;
use softbody_scene::Scene;

fn scene(name: &str) -> Scene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes/stability")
        .join(name);
    Scene::load(&path).unwrap()
}

/// Runs `steps` steps of `scene` (with its rigid bodies, if any), calling `each` after every
/// step with the world and the coupling.
fn run(
    scene: &mut Scene,
    steps: usize,
    mut each: impl FnMut(&softbody::World<softbody::Dim2>, Option<&softbody_rapier::dim2::Coupling>),
) {
    let mut coupling = (!scene.rigid.is_empty()).then(|| scene.coupling().unwrap());
    for _ in 0..steps {
        match &mut coupling {
            Some(c) => c.step(&mut scene.world).unwrap(),
            None => scene.world.step().unwrap(),
        }
        each(&scene.world, coupling.as_ref());
    }
}

fn set_substeps(scene: &mut Scene, n: u32) {
    let mut s = scene.world.settings();
    s.substeps = n;
    scene.world.set_settings(s).unwrap();
}

#[test]
fn a_rigid_body_keeps_every_speed_a_scene_gives_it() {
    let mut s = scene("rigid-fast-ball.json");
    let mut clipped = 0;
    run(&mut s, 180, |w, _| clipped += w.clipped().particles);
    let mut s2 = scene("rigid-fast-ball.json");
    let mut c = s2.coupling().unwrap();
    for _ in 0..180 {
        c.step(&mut s2.world).unwrap();
    }
    let v = c.rigid_state(0).unwrap().velocity;
    // 3 s of free fall at 400 units/s²: (1000, −1200), far past Rapier's default cap of 400.
    assert!((v[0] - 1000.0).abs() < 1.0, "{v:?}");
    assert!((v[1] + 1200.0).abs() < 12.0, "{v:?}");
    assert_eq!(clipped, 0, "nothing capped");
}

/// The centre of mass height of body 0 after every step.
fn heights(scene: &mut Scene, steps: usize) -> Vec<f64> {
    let mut out = Vec::new();
    run(scene, steps, |w, _| {
        out.push(w.bodies()[0].centre_of_mass().y)
    });
    out
}

/// The rebound of a dropped body: the height it climbs back after its first impact, as a
/// fraction of its drop.
fn bounce(ys: &[f64]) -> f64 {
    let low = (1..ys.len() - 1)
        .find(|&k| ys[k] <= ys[k - 1] && ys[k] < ys[k + 1])
        .unwrap();
    let high = (low + 1..ys.len() - 1)
        .find(|&k| ys[k] >= ys[k - 1] && ys[k] > ys[k + 1])
        .unwrap();
    (ys[high] - ys[low]) / (ys[0] - ys[low])
}

#[test]
fn a_block_bounces_off_a_fixed_rigid_box_as_off_the_same_obstacle() {
    let obstacle = heights(&mut scene("bounce-obstacle.json"), 400);
    let rigid = heights(&mut scene("bounce-fixed-rigid.json"), 400);
    let (a, b) = (bounce(&obstacle), bounce(&rigid));
    // Restitution 0.5 for the whole body: it climbs back about e² of its drop.
    assert!((a - 0.25).abs() < 0.05, "off the obstacle: {a}");
    assert!(
        (a - b).abs() < 0.05,
        "off the obstacle {a}, off the rigid box {b}"
    );
    // At rest at the same depth, within a quarter of the spacing (4).
    let (ra, rb) = (obstacle[399], rigid[399]);
    assert!((ra - rb).abs() < 1.0, "rests at {ra} and {rb}");
}

/// The bar's mean swing period, in steps, from its upward zero crossings after the first 300
/// steps (the start's transient).
fn period(substeps: u32) -> f64 {
    let mut s = scene("hinge-bar.json");
    set_substeps(&mut s, substeps);
    let mut angles = Vec::new();
    run(&mut s, 1200, |_, c| {
        angles.push(c.unwrap().rigid_state(0).unwrap().rotation[0]);
    });
    let crossings: Vec<f64> = (300..angles.len())
        .filter(|&k| angles[k - 1] < 0.0 && angles[k] >= 0.0)
        .map(|k| (k - 1) as f64 + f64::from(-angles[k - 1] / (angles[k] - angles[k - 1])))
        .collect();
    assert!(crossings.len() >= 3, "{substeps} substeps: it swings");
    (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
}

#[test]
#[ignore = "does not hold yet (scenes/stability/README.md): the hinge's second mode grows with the substeps"]
fn a_bar_on_a_soft_hinge_swings_with_the_same_period_at_any_substep_count() {
    let periods: Vec<f64> = [1, 2, 4, 8].into_iter().map(period).collect();
    let lo = periods.iter().copied().fold(f64::MAX, f64::min);
    let hi = periods.iter().copied().fold(f64::MIN, f64::max);
    assert!(
        hi / lo < 1.05,
        "periods at 1, 2, 4, 8 substeps: {periods:?}"
    );
}

/// Body 0's positions after 1 s of `drop-convergence.json` at `dt / split` and `substeps`.
fn after_one_second(split: u32, substeps: u32) -> Vec<glam::Vec2> {
    let mut s = scene("drop-convergence.json");
    let dt = s.world.dt() / f64::from(split);
    s.world.clock_mut().set_dt(dt).unwrap();
    set_substeps(&mut s, substeps);
    run(&mut s, 60 * split as usize, |_, _| {});
    s.world.bodies()[0].positions().to_vec()
}

/// The root-mean-square distance between two sets of positions.
fn rms(a: &[glam::Vec2], b: &[glam::Vec2]) -> f64 {
    let sum: f64 = a
        .iter()
        .zip(b)
        .map(|(p, q)| f64::from((*p - *q).length_squared()))
        .sum();
    (sum / a.len() as f64).sqrt()
}

#[test]
#[ignore = "does not hold yet (scenes/stability/README.md): contacts' bounce threshold is not smooth in h"]
fn the_motion_converges_as_the_step_and_the_substeps_shrink() {
    let spacing = 6.0;
    let runs: Vec<_> = [1, 2, 4].iter().map(|&k| after_one_second(k, 1)).collect();
    let (d1, d2) = (rms(&runs[0], &runs[1]), rms(&runs[1], &runs[2]));
    assert!(
        d2 <= 0.6 * d1 && d2 < spacing,
        "dt h vs h/2: {d1}, h/2 vs h/4: {d2}"
    );
    let subs: Vec<_> = [1, 2, 4, 8]
        .iter()
        .map(|&n| after_one_second(1, n))
        .collect();
    let d: Vec<f64> = subs.windows(2).map(|w| rms(&w[0], &w[1])).collect();
    assert!(
        d[1] <= 0.6 * d[0] && d[2] <= 0.6 * d[1] && d[2] < spacing,
        "1 vs 2, 2 vs 4, 4 vs 8 substeps: {d:?}"
    );
}

#[test]
fn soft_blocks_stacked_at_the_defaults_do_not_pass_into_each_other() {
    let mut s = scene("stack-4.json");
    run(&mut s, 3000, |_, _| {});
    let bodies = s.world.bodies();
    let contact = 2.0 * bodies[0].collision_radius();
    let mut closest = f32::MAX;
    for (i, a) in bodies.iter().enumerate() {
        for b in &bodies[i + 1..] {
            for p in a.positions() {
                for q in b.positions() {
                    closest = closest.min(p.distance(*q));
                }
            }
        }
    }
    assert!(
        closest >= 0.9 * contact,
        "particles of two blocks {closest} apart, the contact distance {contact}"
    );
    // Each block on the one below: the centres of mass rise block by block.
    let heights: Vec<f64> = bodies.iter().map(|b| b.centre_of_mass().y).collect();
    assert!(
        heights
            .windows(2)
            .all(|w| w[1] - w[0] > 3.0 * f64::from(contact)),
        "{heights:?}"
    );
}
