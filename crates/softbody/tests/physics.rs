//! Physics properties of shape matching: recovery of shape, rigid invariance, proper rotations,
//! conservation of the centre of mass, damping, rest detection, degenerate bodies, determinism.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

mod common;

use common::{rigid_residual, rotate, settle, signed_area};
use glam::Vec2;
use proptest::prelude::*;
use softbody::{
    Body, BodyBuilder, BodyState, Builtin, Deformation, Dim2, Falloff, Mode, RotationEstimator,
};

const SPACING: f32 = 6.0;
const H: f32 = 0.1;

fn rectangle(w: usize, h: usize) -> BodyBuilder<Dim2> {
    BodyBuilder::builtin(Builtin::Rectangle {
        width: w,
        height: h,
    })
    .unwrap()
    .spacing(SPACING)
    .origin([200.0, 150.0])
}

fn falloff_strategy() -> impl Strategy<Value = Falloff> {
    prop_oneof![
        Just(Falloff::Individual),
        (0.5f32..20.0).prop_map(|length| Falloff::InverseDistance { length }),
        (3.0f32..60.0).prop_map(|radius| Falloff::Gaussian { radius }),
    ]
}

fn drags_strategy() -> impl Strategy<Value = Vec<(usize, (f32, f32), Falloff)>> {
    prop::collection::vec(
        (
            0usize..10_000,
            (-40.0f32..40.0, -40.0f32..40.0),
            falloff_strategy(),
        ),
        1..5,
    )
}

fn apply_drags(body: &mut Body<Dim2>, drags: &[(usize, (f32, f32), Falloff)]) {
    for &(pick, (dx, dy), falloff) in drags {
        let i = pick % body.len();
        body.drag(i, Vec2::new(dx, dy), falloff).unwrap();
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Whatever the deformation, a released rigid body ends at a rigid transform of its rest shape.
    #[test]
    fn random_deformations_recover_the_rest_shape(
        w in 1usize..14, h in 1usize..10,
        drags in drags_strategy(),
        estimator in prop_oneof![Just(RotationEstimator::Optimal), Just(RotationEstimator::AverageAngle)],
        stiffness in 0.05f32..1.0, damping in 0.05f32..0.6,
    ) {
        let mut body = rectangle(w, h).stiffness(stiffness).damping(damping).rotation(estimator).build().unwrap();
        apply_drags(&mut body, &drags);
        body.release();
        let steps = settle(&mut body, H, 50_000);
        prop_assert!(body.is_at_rest(), "not at rest after {steps} steps");
        let (_, _, worst) = rigid_residual(&body);
        prop_assert!(worst < 2e-3 * f64::from(SPACING), "residual {worst}");
    }

    /// In the continuous mode the body recovers its shape too, from any deformation.
    #[test]
    fn continuous_mode_recovers_the_rest_shape(
        w in 2usize..12, h in 2usize..8, drags in drags_strategy(),
    ) {
        let mut body = rectangle(w, h).mode(Mode::Continuous).stiffness(0.3).damping(0.2).build().unwrap();
        apply_drags(&mut body, &drags);
        let steps = settle(&mut body, H, 50_000);
        prop_assert!(body.is_at_rest(), "not at rest after {steps} steps");
        let (_, _, worst) = rigid_residual(&body);
        prop_assert!(worst < 3e-3 * f64::from(SPACING), "residual {worst}");
    }

    /// A rigidly moved body is already at its goal: it stays exactly where it is.
    #[test]
    fn a_rigidly_moved_body_stays_put(
        angle in -std::f32::consts::PI..std::f32::consts::PI, tx in -300.0f32..300.0, ty in -300.0f32..300.0,
        mode in prop_oneof![Just(Mode::Release), Just(Mode::Continuous)],
        estimator in prop_oneof![Just(RotationEstimator::Optimal), Just(RotationEstimator::AverageAngle)],
    ) {
        let mut body = BodyBuilder::builtin(Builtin::Human).unwrap().spacing(SPACING)
            .origin([200.0, 150.0]).mode(mode).rotation(estimator).build().unwrap();
        let c = Vec2::new(200.0, 150.0);
        let moved: Vec<Vec2> = body.rest().offsets().iter()
            .map(|&q| rotate(q, angle) + c + Vec2::new(tx, ty)).collect();
        body.set_positions(&moved).unwrap();
        body.release();
        for _ in 0..200 {
            body.step(H).unwrap();
        }
        prop_assert_eq!(body.rest_step(), Some(1));
        let worst = body.positions().iter().zip(&moved).map(|(a, b)| (*a - *b).length()).fold(0.0, f32::max);
        // The continuous mode refits every step, and the f32 rounding of each particle's pull is
        // the same from step to step at rest, so it does not average out: such a body creeps by
        // a few 1e-5 units/s (3.2e-5 measured for the human at (200, -45), turned by 0.6 rad:
        // 6.4e-4 in these 200 steps). The release mode's goals are fixed: it does not move.
        let bound = match mode {
            Mode::Release => 1e-4 * SPACING,
            Mode::Continuous => 2e-4 * SPACING,
        };
        prop_assert!(worst < bound, "moved by {worst}");
    }

    /// The centre of mass of a released body never moves: shape matching adds no net force.
    #[test]
    fn the_centre_of_mass_never_moves(
        drags in drags_strategy(),
        masses in prop::collection::vec(0.1f32..10.0, 60),
        mode in prop_oneof![Just(Mode::Release), Just(Mode::Continuous)],
        deformation in prop_oneof![Just(Deformation::Rigid), Just(Deformation::Linear { beta: 0.5 }), Just(Deformation::Quadratic { beta: 0.5 })],
    ) {
        let mut body = rectangle(10, 6).masses(masses).mode(mode).deformation(deformation).build().unwrap();
        apply_drags(&mut body, &drags);
        body.release();
        let c0 = body.centre_of_mass();
        for _ in 0..300 {
            body.step(H).unwrap();
            let d = (body.centre_of_mass() - c0).length();
            prop_assert!(d < 1e-4 * f64::from(SPACING), "centre of mass moved by {d}");
        }
    }

    /// The thesis's estimator agrees with the optimal one for small rotations.
    #[test]
    fn average_angle_matches_optimal_for_small_rotations(
        angle in -0.3f32..0.3, noise in prop::collection::vec((-0.05f32..0.05, -0.05f32..0.05), 96),
    ) {
        let mut body = rectangle(12, 8).build().unwrap();
        let c = Vec2::new(200.0, 150.0);
        let moved: Vec<Vec2> = body.rest().offsets().iter().zip(&noise)
            .map(|(&q, &(nx, ny))| rotate(q, angle) + c + Vec2::new(nx, ny)).collect();
        body.set_positions(&moved).unwrap();
        body.set_rotation_estimator(RotationEstimator::Optimal);
        let optimal = body.fit().rotation;
        body.set_rotation_estimator(RotationEstimator::AverageAngle);
        let average = body.fit().rotation;
        prop_assert!((optimal - angle).abs() < 2e-3, "optimal {optimal} vs {angle}");
        prop_assert!((average - optimal).abs() < 2e-3, "average {average} vs optimal {optimal}");
    }
}

#[test]
fn rotations_of_179_degrees_are_recovered_by_optimal() {
    for degrees in [179.0f32, -179.0, 120.0, -90.0, 90.0, 180.0] {
        let mut body = BodyBuilder::builtin(Builtin::Glass)
            .unwrap()
            .spacing(SPACING)
            .build()
            .unwrap();
        let angle = degrees.to_radians();
        let moved: Vec<Vec2> = body
            .rest()
            .offsets()
            .iter()
            .map(|&q| rotate(q, angle))
            .collect();
        body.set_positions(&moved).unwrap();
        let fitted = body.fit().rotation;
        // Compare as angles on the circle.
        let diff = (fitted - angle)
            .sin()
            .abs()
            .max(((fitted - angle).cos() - 1.0).abs());
        assert!(diff < 1e-5, "{degrees}°: fitted {} rad", fitted);
    }
}

#[test]
fn average_angle_handles_vertical_offsets_and_obtuse_angles() {
    // The thesis's slope formula breaks on vertical offsets and angles over 90°; atan2 does not.
    for degrees in [100.0f32, 170.0, -135.0] {
        let mut body = rectangle(1, 9)
            .rotation(RotationEstimator::AverageAngle)
            .build()
            .unwrap();
        let angle = degrees.to_radians();
        let c = Vec2::new(200.0, 150.0);
        let moved: Vec<Vec2> = body
            .rest()
            .offsets()
            .iter()
            .map(|&q| rotate(q, angle) + c)
            .collect();
        body.set_positions(&moved).unwrap();
        let fitted = body.fit().rotation;
        assert!(
            (fitted - angle).sin().abs() < 1e-5 && (fitted - angle).cos() > 0.0,
            "{degrees}°: {fitted}"
        );
    }
}

#[test]
fn a_mirror_flipped_body_returns_to_a_proper_rotation() {
    for estimator in [RotationEstimator::Optimal, RotationEstimator::AverageAngle] {
        for deformation in [Deformation::Rigid, Deformation::Linear { beta: 0.3 }] {
            let mut body = BodyBuilder::builtin(Builtin::Human)
                .unwrap()
                .spacing(SPACING)
                .rotation(estimator)
                .deformation(deformation)
                .stiffness(0.2)
                .damping(0.2)
                .build()
                .unwrap();
            let rest: Vec<Vec2> = body.positions().to_vec();
            let (a, b, c) = (0, body.len() / 2, body.len() - 1);
            let rest_area = signed_area(&rest, a, b, c);
            assert!(rest_area.abs() > 1.0);
            let mirrored: Vec<Vec2> = rest.iter().map(|p| Vec2::new(-p.x, p.y)).collect();
            body.set_positions(&mirrored).unwrap();
            body.release();
            settle(&mut body, H, 50_000);
            assert!(body.is_at_rest(), "{estimator:?} {deformation:?}");
            let area = signed_area(body.positions(), a, b, c);
            assert!(
                area.signum() == rest_area.signum(),
                "{estimator:?} {deformation:?}: still mirrored"
            );
            if deformation == Deformation::Rigid {
                let (_, _, worst) = rigid_residual(&body);
                assert!(
                    worst < 2e-3 * f64::from(SPACING),
                    "{estimator:?}: residual {worst}"
                );
            }
        }
    }
}

#[test]
fn damping_makes_the_oscillation_decay_and_zero_damping_keeps_it() {
    let amplitude_after = |damping: f32, steps: usize| {
        let mut body = rectangle(8, 8)
            .damping(damping)
            .stiffness(0.1)
            .build()
            .unwrap();
        let corner = 0;
        body.drag(
            corner,
            Vec2::new(30.0, -20.0),
            Falloff::InverseDistance { length: 12.0 },
        )
        .unwrap();
        body.release();
        let start = body.max_goal_distance();
        let mut peak = 0.0f32;
        for s in 0..steps {
            body.step(H).unwrap();
            if s + 100 >= steps {
                peak = peak.max(body.max_goal_distance());
            }
        }
        (start, peak)
    };
    let (start, undamped) = amplitude_after(0.0, 2000);
    assert!(
        undamped > 0.5 * start,
        "undamped oscillation lost amplitude: {undamped} of {start}"
    );
    let mut last = f32::INFINITY;
    for damping in [0.02f32, 0.05, 0.2] {
        let (start, peak) = amplitude_after(damping, 400);
        assert!(peak < 0.05 * start, "damping {damping}: {peak} of {start}");
        assert!(peak < last, "more damping decays faster");
        last = peak;
    }
    // The envelope decays monotonically from one oscillation to the next.
    let mut body = rectangle(8, 8).damping(0.05).build().unwrap();
    body.drag(
        0,
        Vec2::new(30.0, -20.0),
        Falloff::InverseDistance { length: 12.0 },
    )
    .unwrap();
    body.release();
    let mut energies = Vec::new();
    let mut window = 0.0f64;
    for s in 1..=600 {
        body.step(H).unwrap();
        window = window.max(body.kinetic_energy());
        if s % 30 == 0 {
            energies.push(window);
            window = 0.0;
        }
    }
    for pair in energies.windows(2).take_while(|p| p[0] > 0.0) {
        assert!(
            pair[1] < pair[0],
            "kinetic energy envelope grew: {energies:?}"
        );
    }
}

#[test]
fn the_rest_step_is_the_first_step_within_both_tolerances() {
    let mut body = rectangle(6, 5)
        .stiffness(0.15)
        .damping(0.12)
        .build()
        .unwrap();
    body.drag(3, Vec2::new(25.0, 14.0), Falloff::default())
        .unwrap();
    body.release();
    let tol = body.rest_tolerance();
    let mut first = None;
    for _ in 0..20_000 {
        body.step(H).unwrap();
        let within = body
            .positions()
            .iter()
            .zip(body.goals())
            .zip(body.velocities())
            .all(|((x, g), v)| (*g - *x).length() <= tol.position && v.length() <= tol.velocity);
        if within && first.is_none() {
            first = Some(body.steps());
        }
        if body.is_at_rest() {
            break;
        }
    }
    assert!(first.is_some());
    assert_eq!(body.rest_step(), first);
    // Once at rest, a release-mode body stops until it is deformed again.
    let frozen = body.positions().to_vec();
    body.step(H).unwrap();
    assert_eq!(body.positions(), &frozen[..]);
    body.drag(0, Vec2::new(5.0, 0.0), Falloff::Individual)
        .unwrap();
    assert_eq!(body.state(), BodyState::Deforming);
    body.release();
    settle(&mut body, H, 20_000);
    assert!(body.rest_step().unwrap() > first.unwrap());
}

#[test]
fn particles_at_the_goal_but_moving_are_not_at_rest() {
    // A particle passing through its goal must not stop the settle (the thesis's velocity check).
    let mut body = BodyBuilder::<Dim2>::points(vec![Vec2::ZERO])
        .build()
        .unwrap();
    body.set_damping(0.0).unwrap();
    body.set_stiffness(0.5).unwrap();
    body.release();
    // Push it: from the goal with a velocity.
    body.set_acceleration(Vec2::new(100.0, 0.0)).unwrap();
    body.step(H).unwrap();
    body.set_acceleration(Vec2::ZERO).unwrap();
    let mut crossings = 0;
    let mut last = body.positions()[0].x - body.goals()[0].x;
    for _ in 0..50 {
        body.step(H).unwrap();
        let now = body.positions()[0].x - body.goals()[0].x;
        if now.signum() != last.signum() {
            crossings += 1;
        }
        last = now;
        assert!(!body.is_at_rest());
    }
    assert!(crossings > 2);
}

#[test]
fn degenerate_bodies_get_finite_sensible_poses() {
    let cases: Vec<(&str, Vec<Vec2>)> = vec![
        ("one particle", vec![Vec2::new(3.0, 4.0)]),
        (
            "a line",
            (0..10).map(|i| Vec2::new(i as f32 * 6.0, 0.0)).collect(),
        ),
        (
            "a diagonal line",
            (0..10).map(|i| Vec2::new(i as f32, i as f32)).collect(),
        ),
        ("one point, many particles", vec![Vec2::new(1.0, 1.0); 7]),
        (
            "two particles",
            vec![Vec2::new(0.0, 0.0), Vec2::new(10.0, 0.0)],
        ),
    ];
    let modes = [
        Deformation::Rigid,
        Deformation::Linear { beta: 1.0 },
        Deformation::Quadratic { beta: 1.0 },
    ];
    for (name, points) in cases {
        for deformation in modes {
            for estimator in [RotationEstimator::Optimal, RotationEstimator::AverageAngle] {
                for mode in [Mode::Release, Mode::Continuous] {
                    let mut body = BodyBuilder::points(points.clone())
                        .deformation(deformation)
                        .rotation(estimator)
                        .mode(mode)
                        .build()
                        .unwrap();
                    // Deform: collapse everything onto one point, then drag one particle away.
                    let c = body.positions()[0];
                    body.set_positions(&vec![c; body.len()]).unwrap();
                    body.drag(0, Vec2::new(7.0, -3.0), Falloff::default())
                        .unwrap();
                    body.release();
                    let pose = body.fit();
                    assert!(pose.is_finite(), "{name} {deformation:?} {estimator:?}");
                    settle(&mut body, H, 30_000);
                    let finite = body.positions().iter().all(|p| p.is_finite());
                    assert!(finite, "{name} {deformation:?} {estimator:?} {mode:?}: NaN");
                    assert!(
                        body.is_at_rest(),
                        "{name} {deformation:?} {estimator:?} {mode:?}"
                    );
                    // Rigid recovery of the shape, where the shape is not itself degenerate to a point.
                    if deformation == Deformation::Rigid {
                        let (_, _, worst) = rigid_residual(&body);
                        assert!(
                            worst < 0.05,
                            "{name} {estimator:?} {mode:?}: residual {worst}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn a_linear_fit_with_beta_one_keeps_an_area_preserving_shear() {
    let mut body = rectangle(8, 6)
        .deformation(Deformation::Linear { beta: 1.0 })
        .build()
        .unwrap();
    let c = Vec2::new(200.0, 150.0);
    let sheared: Vec<Vec2> = body
        .rest()
        .offsets()
        .iter()
        .map(|&q| Vec2::new(q.x + 0.4 * q.y, q.y) + c)
        .collect();
    body.set_positions(&sheared).unwrap();
    body.release();
    let worst = body
        .goals()
        .iter()
        .zip(&sheared)
        .map(|(g, x)| (*g - *x).length())
        .fold(0.0, f32::max);
    assert!(
        worst < 1e-3,
        "a shear of determinant 1 is its own goal (off by {worst})"
    );
    // β = 0 is rigid: the same shear goes back.
    body.set_deformation(Deformation::Linear { beta: 0.0 })
        .unwrap();
    body.set_positions(&sheared).unwrap();
    body.release();
    settle(&mut body, H, 50_000);
    let (_, _, worst) = rigid_residual(&body);
    assert!(worst < 2e-3 * f64::from(SPACING));
}

#[test]
fn a_quadratic_fit_with_beta_one_keeps_a_bend() {
    let mut body = rectangle(12, 4)
        .deformation(Deformation::Quadratic { beta: 1.0 })
        .build()
        .unwrap();
    let c = Vec2::new(200.0, 150.0);
    let bent: Vec<Vec2> = body
        .rest()
        .offsets()
        .iter()
        .map(|&q| Vec2::new(q.x, q.y + 0.01 * q.x * q.x) + c)
        .collect();
    body.set_positions(&bent).unwrap();
    body.release();
    // The bend is quadratic, so the quadratic fit reproduces it up to the centre-of-mass shift.
    let shift = body.goals()[0] - bent[0];
    let worst = body
        .goals()
        .iter()
        .zip(&bent)
        .map(|(g, x)| (*g - *x - shift).length())
        .fold(0.0, f32::max);
    assert!(worst < 1e-2, "bend not kept: {worst}");
    // The linear mode cannot: it straightens it.
    body.set_deformation(Deformation::Linear { beta: 1.0 })
        .unwrap();
    body.set_positions(&bent).unwrap();
    body.release();
    let worst_linear = body
        .goals()
        .iter()
        .zip(&bent)
        .map(|(g, x)| (*g - *x).length())
        .fold(0.0, f32::max);
    assert!(worst_linear > 1.0);
}

#[test]
fn individual_drags_move_one_particle_and_inverse_distance_follows_the_thesis() {
    let mut body = rectangle(5, 5).build().unwrap();
    let before = body.positions().to_vec();
    body.drag(12, Vec2::new(10.0, 0.0), Falloff::Individual)
        .unwrap();
    let moved: Vec<usize> = (0..body.len())
        .filter(|&i| body.positions()[i] != before[i])
        .collect();
    assert_eq!(moved, vec![12]);
    let mut body = rectangle(5, 5).build().unwrap();
    let before = body.positions().to_vec();
    body.drag(
        12,
        Vec2::new(12.0, 0.0),
        Falloff::InverseDistance { length: 1.0 },
    )
    .unwrap();
    for (i, was) in before.iter().enumerate() {
        let d = (body.rest().offsets()[i] - body.rest().offsets()[12]).length();
        let want = if i == 12 { 12.0 } else { 12.0 / d };
        let got = body.positions()[i].x - was.x;
        assert!(
            (got - want).abs() < 1e-4,
            "particle {i}: moved {got}, thesis says {want}"
        );
    }
    assert!(body.drag(99, Vec2::X, Falloff::Individual).is_err());
    assert!(body.drag(0, Vec2::NAN, Falloff::Individual).is_err());
}

#[test]
fn picking_takes_the_nearest_particle_within_the_radius() {
    let body = rectangle(3, 1).build().unwrap();
    let p = body.positions();
    assert_eq!(body.pick(p[2] + Vec2::new(1.0, 1.0), 3.0), Some(2));
    assert_eq!(body.pick(p[1] + Vec2::new(0.0, 10.0), 3.0), None);
}

#[test]
fn results_are_bit_identical_for_any_thread_count() {
    let run = |threads: usize, deformation: Deformation, estimator: RotationEstimator| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut body = BodyBuilder::builtin(Builtin::Rectangle {
                width: 220,
                height: 200,
            })
            .unwrap()
            .spacing(2.0)
            .origin([1000.0, 700.0])
            .mode(Mode::Continuous)
            .deformation(deformation)
            .rotation(estimator)
            .build()
            .unwrap();
            assert!(body.len() >= softbody::parallel::PARALLEL_MIN);
            body.drag(17, Vec2::new(150.0, -60.0), Falloff::gaussian())
                .unwrap();
            for _ in 0..15 {
                body.step(H).unwrap();
            }
            body.positions()
                .iter()
                .flat_map(|p| [p.x.to_bits(), p.y.to_bits()])
                .collect::<Vec<u32>>()
        })
    };
    for (deformation, estimator) in [
        (Deformation::Rigid, RotationEstimator::Optimal),
        (
            Deformation::Quadratic { beta: 0.4 },
            RotationEstimator::AverageAngle,
        ),
        // The fused quadratic step: its fit's sums come from the integration pass.
        (
            Deformation::Quadratic { beta: 0.4 },
            RotationEstimator::Optimal,
        ),
    ] {
        let one = run(1, deformation, estimator);
        assert_eq!(one, run(2, deformation, estimator), "{deformation:?}");
        assert_eq!(one, run(3, deformation, estimator), "{deformation:?}");
    }
}

#[test]
fn bad_parameters_are_rejected_and_leave_the_body_unchanged() {
    let mut body = rectangle(3, 3).build().unwrap();
    assert!(body.set_stiffness(0.0).is_err());
    assert!(body.set_stiffness(f32::NAN).is_err());
    assert!(body.set_damping(1.0).is_err());
    assert!(
        body.set_deformation(Deformation::Linear { beta: 1.5 })
            .is_err()
    );
    assert!(body.step(0.0).is_err());
    assert!(body.step(f32::INFINITY).is_err());
    assert_eq!(body.stiffness(), softbody::params::STIFFNESS.default_f32());
    assert_eq!(body.deformation(), Deformation::Rigid);
    assert!(body.set_positions(&[Vec2::ZERO]).is_err());
    let mut bad = body.positions().to_vec();
    bad[4] = Vec2::new(f32::NAN, 0.0);
    let err = body.set_positions(&bad).unwrap_err().to_string();
    assert!(err.contains("positions[4]"), "{err}");
    assert!(BodyBuilder::<Dim2>::points(vec![]).build().is_err());
    assert!(
        rectangle(2, 2)
            .masses(vec![1.0, 2.0, -1.0, 1.0])
            .build()
            .is_err()
    );
    assert!(rectangle(2, 2).masses(vec![1.0]).build().is_err());
}

#[test]
fn step_many_is_bit_identical_to_single_steps() {
    for (mode, n) in [
        (Mode::Release, 3000u64),
        (Mode::Release, 37),
        (Mode::Continuous, 150),
    ] {
        let build = || {
            let mut body = BodyBuilder::builtin(Builtin::Rectangle {
                width: 190,
                height: 180,
            })
            .unwrap()
            .spacing(2.0)
            .mode(mode)
            .stiffness(0.3)
            .damping(0.15)
            .build()
            .unwrap();
            body.drag(5, Vec2::new(40.0, -25.0), Falloff::gaussian())
                .unwrap();
            body.release();
            body
        };
        let mut one = build();
        let mut many = build();
        for _ in 0..n {
            one.step(H).unwrap();
        }
        many.step_many(H, n).unwrap();
        assert_eq!(one.positions(), many.positions(), "{mode:?} {n}");
        assert_eq!(one.velocities(), many.velocities(), "{mode:?} {n}");
        assert_eq!(one.state(), many.state(), "{mode:?} {n}");
        assert_eq!(one.steps(), many.steps());
        if n == 3000 {
            assert!(
                one.is_at_rest(),
                "the long release run reaches rest inside a batch"
            );
        }
    }
}

#[test]
fn a_pinned_particle_pulls_the_body_along_in_the_continuous_mode() {
    // Damping calms only the wobble: the swing about the pin that the jump of the pin starts is
    // a rigid motion, which air drag slows.
    let mut body = rectangle(10, 6)
        .mode(Mode::Continuous)
        .stiffness(0.3)
        .damping(0.2)
        .air_drag(2.0)
        .build()
        .unwrap();
    let c0 = body.centre_of_mass();
    let corner = 0;
    let target = body.positions()[corner] + Vec2::new(60.0, 0.0);
    body.pin(corner, target).unwrap();
    for _ in 0..400 {
        body.step(H).unwrap();
        assert_eq!(body.positions()[corner], target);
    }
    // The body followed the pinned particle and hangs off it whole: its centre is where the rest
    // shape puts it relative to the held corner.
    let moved = body.centre_of_mass() - c0;
    assert!(moved.length() > 15.0, "the body did not follow: {moved:?}");
    let arm = body.rest().offsets()[corner].length();
    let now = (body.centre_of_mass().as_vec2() - target).length();
    assert!(
        (now - arm).abs() < 0.05 * arm,
        "centre {now} from the pin, rest arm {arm}"
    );
    let (_, _, worst) = rigid_residual(&body);
    assert!(worst < 0.5 * f64::from(SPACING), "the body tore: {worst}");
    body.unpin();
    assert!(body.pinned().is_none());
    assert!(body.pin(999, target).is_err());
}

/// Far from the origin f32 rounding alone can keep particles trembling at their goals by a few
/// grid steps per step for ever; the rest test counts motion below what f32 resolves there as rest.
/// A body of spacing 1 at 250 units stepped at h = 0.01 never came to rest before (2 · 10⁵ steps);
/// near the origin it rests in about 800, and far away it must take no more.
#[test]
fn a_body_far_from_the_origin_comes_to_rest() {
    let settle_at = |origin: f32, h: f32, damping: f32| {
        let mut body = BodyBuilder::builtin(Builtin::Rectangle {
            width: 10,
            height: 10,
        })
        .unwrap()
        .spacing(1.0)
        .origin([origin, origin])
        .stiffness(0.4)
        .damping(damping)
        .build()
        .unwrap();
        let at = body.pick(Vec2::splat(origin), 1.0).unwrap();
        body.drag(at, Vec2::new(3.0, 2.0), Falloff::Gaussian { radius: 5.0 })
            .unwrap();
        body.release();
        let steps = settle(&mut body, h, 40_000);
        assert!(
            body.is_at_rest(),
            "δ {damping} at {origin}, h = {h}: not at rest after {steps} steps"
        );
        // At rest means near the goals, within the tested tolerance.
        let tol = body.tested_tolerance(h).position;
        assert!(body.farthest_from_goal() <= tol);
        steps
    };
    for damping in [0.02, 0.002] {
        let near = settle_at(0.0, 0.01, damping);
        for (origin, h) in [(250.0, 0.01), (2500.0, 0.1), (25_000.0, 0.01)] {
            let far = settle_at(origin, h, damping);
            // Weakly damped, the last stretch of a far body's settle is below what f32 resolves:
            // it may end sooner, never later.
            assert!(
                far <= near + 10,
                "δ {damping} at {origin}: {far} steps against {near}"
            );
        }
    }
    // Near the origin the tolerance is the body's own.
    let body = rectangle(3, 3).build().unwrap();
    assert_eq!(body.tested_tolerance(H), body.rest_tolerance());
}
