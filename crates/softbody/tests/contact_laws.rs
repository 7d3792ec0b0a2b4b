//! Contact laws measured from outside, as a physics user would: Coulomb friction on slopes for
//! bodies of any height and between bodies, restitution of whole bodies, one damping rule in every
//! path, no silent speed cap, and momentum kept with lattice regions.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

use glam::{DVec2, Vec2};
use softbody::world::{Bounds, MAX_AUTO_SUBSTEPS, WorldSettings};
use softbody::{Body, BodyBuilder, Builtin, Dim2, Falloff, Mode, World};

const SPACING: f32 = 6.0;
const G: f32 = 400.0;
const DT: f64 = 1.0 / 60.0;

/// A continuous-mode block of `width × rows` particles whose lowest row rests just above `floor`,
/// centred at `x`.
fn block(width: usize, rows: usize, x: f32, floor: f32) -> Body<Dim2> {
    let mut b = BodyBuilder::builtin(Builtin::Rectangle {
        width,
        height: rows,
    })
    .unwrap()
    .spacing(SPACING)
    .stiffness(0.9412)
    .damping(0.05)
    .mode(Mode::Continuous)
    .build()
    .unwrap();
    let low = b.positions().iter().map(|p| p.y).fold(f32::MAX, f32::min);
    let mid = b.centre_of_mass().x as f32;
    let shift = Vec2::new(x - mid, floor + SPACING * 0.5 + 0.01 - low);
    let moved: Vec<Vec2> = b.positions().iter().map(|&p| p + shift).collect();
    b.set_positions(&moved).unwrap();
    b
}

/// A world whose floor (y = 0) is a slope of `angle` degrees: gravity is tilted by it, downhill is
/// +x. `right` is a wall across the slope, if any.
fn slope(angle: f32, mu: f32, right: Option<f32>) -> World<Dim2> {
    let a = angle.to_radians();
    let mut w = World::<Dim2>::new(DT).unwrap();
    w.set_settings(WorldSettings {
        gravity: Vec2::new(G * a.sin(), -G * a.cos()),
        bounds: Some(
            Bounds::new(Vec2::new(-1e5, 0.0), Vec2::new(right.unwrap_or(1e5), 1e4)).unwrap(),
        ),
        friction: mu,
        restitution: 0.0,
        substeps: 2,
        ..WorldSettings::default()
    })
    .unwrap();
    w
}

/// The mean x of a body's lowest row of particles.
fn bottom_x(b: &Body<Dim2>) -> f64 {
    let low = b.positions().iter().map(|p| p.y).fold(f32::MAX, f32::min);
    let row: Vec<f64> = b
        .positions()
        .iter()
        .filter(|p| p.y < low + 0.5 * SPACING)
        .map(|p| f64::from(p.x))
        .collect();
    row.iter().sum::<f64>() / row.len() as f64
}

fn run(w: &mut World<Dim2>, steps: usize) {
    for _ in 0..steps {
        w.step().unwrap();
    }
}

/// Coulomb's deceleration on a slope, g (sin θ − μ cos θ).
fn coulomb(angle: f32, mu: f32) -> f64 {
    let a = f64::from(angle).to_radians();
    f64::from(G) * (a.sin() - f64::from(mu) * a.cos())
}

#[test]
fn bodies_of_any_height_stick_below_the_friction_angle_and_slide_by_coulomb_above_it() {
    let mu = 0.4; // tan θ = μ at 21.8°
    for rows in [1, 4, 16] {
        for angle in [5.0f32, 10.0, 15.0, 18.0, 20.0] {
            let mut w = slope(angle, mu, None);
            w.add(block(10, rows, 0.0, 0.0));
            run(&mut w, 30);
            let x0 = bottom_x(&w.bodies()[0]);
            run(&mut w, 120);
            let moved = bottom_x(&w.bodies()[0]) - x0;
            assert!(
                moved.abs() < 0.5,
                "{rows} rows at {angle}° (tan {:.2} < μ {mu}): slid {moved:.3} in 2 s",
                f64::from(angle).to_radians().tan()
            );
        }
        for angle in [25.0f32, 28.0, 32.0, 36.0, 40.0] {
            let mut w = slope(angle, mu, None);
            w.add(block(10, rows, 0.0, 0.0));
            run(&mut w, 30);
            let v0 = w.bodies()[0].rigid_motion().velocity.x;
            run(&mut w, 90);
            let v1 = w.bodies()[0].rigid_motion().velocity.x;
            let a = (v1 - v0) / (90.0 * DT);
            let want = coulomb(angle, mu);
            assert!(
                (a - want).abs() < 0.1 * want,
                "{rows} rows at {angle}°: slides at {a:.2} units/s², Coulomb {want:.2}"
            );
        }
    }
}

#[test]
fn friction_one_holds_a_block_at_thirty_degrees_and_zero_lets_it_slide_freely() {
    let mut w = slope(30.0, 1.0, None);
    w.add(block(10, 4, 0.0, 0.0));
    run(&mut w, 30);
    let x0 = bottom_x(&w.bodies()[0]);
    run(&mut w, 120);
    assert!((bottom_x(&w.bodies()[0]) - x0).abs() < 0.5);
    let mut w = slope(5.0, 0.0, None);
    w.add(block(10, 4, 0.0, 0.0));
    run(&mut w, 30);
    let v0 = w.bodies()[0].rigid_motion().velocity.x;
    run(&mut w, 60);
    let a = (w.bodies()[0].rigid_motion().velocity.x - v0) / (60.0 * DT);
    let want = coulomb(5.0, 0.0);
    assert!((a - want).abs() < 0.05 * want, "{a} vs {want}");
}

#[test]
fn a_block_on_a_block_sticks_to_it_below_the_friction_angle_and_slides_on_it_above() {
    // Particles three spacings wide, so that the two lattices slide over each other as smooth
    // surfaces rather than catch on each other's rows of bumps (with particles half a spacing
    // wide the bumps alone hold the upper block at 25°).
    let radius = 3.0 * SPACING;
    let round = |width: usize, rows: usize, x: f32, floor: f32| {
        let mut b = block(width, rows, x, floor + radius - SPACING * 0.5);
        b.set_collision_radius(radius).unwrap();
        b
    };
    let stack = |angle: f32, mu: f32, wall: Option<f32>| {
        let mut w = slope(angle, mu, wall);
        let mut s = w.settings();
        s.particle_collisions = true;
        w.set_settings(s).unwrap();
        let x = wall.map_or(0.0, |r| r - 29.0 * SPACING * 0.5 - radius - 0.01);
        w.add(round(30, 3, x, 0.0));
        w.add(round(8, 3, x - 40.0, 2.0 * SPACING + 2.0 * radius + 0.2));
        w
    };
    // Both stick: tan 15° = 0.27 < 0.5.
    let mut w = stack(15.0, 0.5, None);
    run(&mut w, 60);
    let (low0, high0) = (bottom_x(&w.bodies()[0]), bottom_x(&w.bodies()[1]));
    run(&mut w, 120);
    let low = bottom_x(&w.bodies()[0]) - low0;
    let high = bottom_x(&w.bodies()[1]) - high0;
    assert!(
        low.abs() < 0.5 && high.abs() < 0.5,
        "stuck: {low:.3}, {high:.3}"
    );
    // The lower block against a wall across the slope, μ 0.2 < tan 25°: the upper one slides on
    // it, slowed by Coulomb friction between the two bodies.
    let mut w = stack(25.0, 0.2, Some(400.0));
    run(&mut w, 20);
    let v0 = w.bodies()[1].rigid_motion().velocity.x;
    let low0 = bottom_x(&w.bodies()[0]);
    run(&mut w, 30);
    let v1 = w.bodies()[1].rigid_motion().velocity.x;
    let a = (v1 - v0) / (30.0 * DT);
    let want = coulomb(25.0, 0.2);
    assert!(
        (a - want).abs() < 0.1 * want,
        "the upper block slides at {a:.2}, Coulomb {want:.2}"
    );
    assert!(
        (bottom_x(&w.bodies()[0]) - low0).abs() < 0.5,
        "the lower one stays at the wall"
    );
}

/// How high a stiff 4 × 4 block dropped from 100 units bounces, as a fraction of the drop.
fn bounce(e: f32) -> f64 {
    let mut w = World::<Dim2>::new(1.0 / 120.0).unwrap();
    w.set_settings(WorldSettings {
        gravity: Vec2::new(0.0, -G),
        bounds: Some(Bounds::new(Vec2::new(-1e4, 0.0), Vec2::new(1e4, 1e5)).unwrap()),
        friction: 0.0,
        restitution: e,
        substeps: 4,
        ..WorldSettings::default()
    })
    .unwrap();
    let mut b = block(4, 4, 0.0, 100.0);
    b.set_stiffness(1.0).unwrap();
    b.set_damping(0.0).unwrap();
    let resting = b.centre_of_mass().y - 100.0 - 0.01;
    let start = b.centre_of_mass().y;
    w.add(b);
    let mut hit = false;
    let mut peak = f64::MIN;
    for _ in 0..600 {
        w.step().unwrap();
        let m = w.bodies()[0].rigid_motion();
        hit |= m.velocity.y > 0.0;
        if hit {
            peak = peak.max(m.centre.y);
            if m.velocity.y < 0.0 {
                break;
            }
        }
    }
    (peak - resting) / (start - resting)
}

#[test]
fn a_stiff_block_bounces_to_about_e_squared_of_its_drop() {
    let mut last = -1.0;
    for e in [0.0f32, 0.25, 0.5, 0.75, 1.0] {
        let h = bounce(e);
        let want = f64::from(e * e);
        assert!(
            h > last,
            "bounce heights rise with e: {h} at e {e} after {last}"
        );
        assert!(
            (h - want).abs() < 0.02 + 0.05 * want,
            "e {e}: bounced to {h:.4} of the drop, e² = {want:.4}"
        );
        last = h;
    }
}

#[test]
fn two_bodies_meeting_head_on_separate_at_e_times_their_approach() {
    let separation = |e: f32| {
        let mut w = World::<Dim2>::new(1.0 / 120.0).unwrap();
        w.set_settings(WorldSettings {
            particle_collisions: true,
            restitution: e,
            friction: 0.0,
            substeps: 4,
            ..WorldSettings::default()
        })
        .unwrap();
        for (x, v) in [(-40.0f32, 60.0f32), (40.0, -60.0)] {
            let mut b = block(4, 4, x, 0.0);
            b.set_stiffness(1.0).unwrap();
            b.set_damping(0.0).unwrap();
            b.set_velocities(&vec![Vec2::new(v, 0.0); b.len()]).unwrap();
            w.add(b);
        }
        run(&mut w, 120);
        let (a, b) = (w.bodies()[0].rigid_motion(), w.bodies()[1].rigid_motion());
        // Momentum is kept in any case.
        assert!((a.velocity + b.velocity).length() < 1e-3, "{a:?} {b:?}");
        (b.velocity.x - a.velocity.x) / 120.0
    };
    let mut last = -1.0;
    for e in [0.0f32, 0.5, 1.0] {
        let s = separation(e);
        assert!(
            s > last,
            "separation rises with e: {s} at e {e} after {last}"
        );
        // With e = 0 the contact stops the two at once, but the bodies are left squeezed a
        // little and spring apart by their own elasticity.
        let slack = if e == 0.0 { 0.25 } else { 0.05 };
        assert!(
            (s - f64::from(e)).abs() < slack,
            "e {e}: they part at {s:.3} of their approach"
        );
        last = s;
    }
}

/// A body thrown at 10 units/s, spinning at 1 rad/s, with its shape disturbed.
fn thrown(damping: f32, air_drag: f32) -> Body<Dim2> {
    let mut b = BodyBuilder::builtin(Builtin::Rectangle {
        width: 8,
        height: 5,
    })
    .unwrap()
    .spacing(SPACING)
    .origin([500.0, 500.0])
    .stiffness(0.3)
    .damping(damping)
    .air_drag(air_drag)
    .mode(Mode::Continuous)
    .build()
    .unwrap();
    b.drag(0, Vec2::new(5.0, 3.0), Falloff::gaussian()).unwrap();
    let c = b.centre_of_mass().as_vec2();
    let v: Vec<Vec2> = b
        .positions()
        .iter()
        .map(|&p| Vec2::new(10.0, 0.0) + (p - c).perp())
        .collect();
    b.set_velocities(&v).unwrap();
    b
}

#[test]
fn damping_calms_the_wobble_but_not_the_flight_or_spin_with_or_without_a_world() {
    let steps = 300;
    let h = 1.0 / 60.0;
    // Alone in the void (the body's own step).
    let mut alone = thrown(0.1, 0.0);
    let start = alone.rigid_motion();
    // How far the particles' velocities stray from the rigid motion: the wobble.
    let wobble = |b: &Body<Dim2>| {
        let m = b.rigid_motion();
        b.positions()
            .iter()
            .zip(b.velocities())
            .map(|(&x, &v)| (v.as_dvec2() - m.velocity_at(x.as_dvec2())).length())
            .fold(0.0, f64::max)
    };
    let mut most = 0.0f64;
    for _ in 0..steps {
        alone.step(h).unwrap();
        most = most.max(wobble(&alone));
    }
    assert!(most > 2.0, "the dragged shape wobbles at first: {most}");
    // In a world whose walls are far away (the physical step).
    let mut world = World::<Dim2>::new(f64::from(h)).unwrap();
    world
        .set_settings(WorldSettings {
            bounds: Some(Bounds::new(Vec2::splat(-1e5), Vec2::splat(1e5)).unwrap()),
            ..WorldSettings::default()
        })
        .unwrap();
    world.add(thrown(0.1, 0.0));
    run(&mut world, steps);
    for (path, b) in [
        ("alone", &alone),
        ("in a far-walled world", &world.bodies()[0]),
    ] {
        let m = b.rigid_motion();
        assert!(
            (m.velocity - start.velocity).length() < 1e-3 * start.velocity.length(),
            "{path}: flies on at {:?}, started at {:?}",
            m.velocity,
            start.velocity
        );
        // The angular momentum is kept (the spin follows it as the body's shape settles). Alone,
        // the body's step takes the inertia from the fitted pose rather than the particles (a
        // pass fewer per step), so a body stretched a little by its own spin keeps it to that
        // stretch.
        let (l, l0) = (m.angular_momentum.col(1).x, start.angular_momentum.col(1).x);
        let slack = if path == "alone" { 5e-3 } else { 1e-3 };
        assert!(
            (l - l0).abs() < slack * l0.abs(),
            "{path}: angular momentum {l}, started at {l0}"
        );
        assert!(m.spin.col(0).y > 0.8, "{path}: still spinning");
        // The wobble is gone: what is left is the rotation's own step-by-step correction.
        let left = wobble(b);
        assert!(left < 0.05 * most, "{path}: wobble {left} left of {most}");
    }
    let a = alone.centre_of_mass();
    let b = world.bodies()[0].centre_of_mass();
    assert!((a - b).length() < 1e-2, "the same flight: {a} vs {b}");
}

#[test]
fn air_drag_slows_the_flight_by_its_exponential_in_every_path() {
    let h = 1.0 / 60.0;
    let seconds = 2.0;
    let steps = (seconds / h) as usize;
    let want = (-1.5f64 * seconds).exp();
    let mut alone = thrown(0.1, 1.5);
    let v0 = alone.rigid_motion().velocity.length();
    for _ in 0..steps {
        alone.step(h as f32).unwrap();
    }
    let mut world = World::<Dim2>::new(h).unwrap();
    world
        .set_settings(WorldSettings {
            gravity: Vec2::ZERO,
            bounds: Some(Bounds::new(Vec2::splat(-1e5), Vec2::splat(1e5)).unwrap()),
            substeps: 3,
            ..WorldSettings::default()
        })
        .unwrap();
    world.add(thrown(0.1, 1.5));
    run(&mut world, steps);
    for (path, b) in [("alone", &alone), ("in a world", &world.bodies()[0])] {
        let ratio = b.rigid_motion().velocity.length() / v0;
        assert!(
            (ratio - want).abs() < 0.01 * want,
            "{path}: {ratio} of the speed left, e^(−k t) = {want}"
        );
    }
}

#[test]
fn free_fall_is_not_capped_the_world_takes_more_substeps_instead() {
    let mut w = World::<Dim2>::new(1.0 / 30.0).unwrap();
    w.set_settings(WorldSettings {
        gravity: Vec2::new(0.0, -2000.0),
        bounds: Some(Bounds::new(Vec2::new(-1e4, -1e6), Vec2::new(1e4, 1e6)).unwrap()),
        substeps: 1,
        ..WorldSettings::default()
    })
    .unwrap();
    let mut b = block(4, 4, 0.0, 0.0);
    b.set_damping(0.0).unwrap();
    let m = b.rest().total_mass();
    w.add(b);
    let mut most = 1;
    for step in 1..=75u32 {
        w.step().unwrap();
        most = most.max(w.last_substeps());
        assert_eq!(w.clipped().particles, 0, "nothing capped at step {step}");
        let t = f64::from(step) / 30.0;
        let ke = w.bodies()[0].kinetic_energy();
        let want = 0.5 * m * (2000.0 * t) * (2000.0 * t);
        assert!(
            (ke - want).abs() < 1e-3 * want,
            "step {step}: kinetic energy {ke}, free fall {want}"
        );
    }
    // 5000 units/s at the end, 167 a step: dozens of substeps of a radius of 3.
    assert!(most > 40 && most <= MAX_AUTO_SUBSTEPS, "{most} substeps");
}

#[test]
fn past_the_most_substeps_the_cap_is_counted_not_hidden() {
    let mut w = World::<Dim2>::new(0.5).unwrap();
    w.set_settings(WorldSettings {
        gravity: Vec2::new(0.0, -1e5),
        bounds: Some(Bounds::new(Vec2::new(-1e4, -1e9), Vec2::new(1e4, 1e9)).unwrap()),
        substeps: 1,
        ..WorldSettings::default()
    })
    .unwrap();
    w.add(block(4, 4, 0.0, 0.0));
    let mut seen = false;
    for _ in 0..10 {
        w.step().unwrap();
        let c = w.clipped();
        if c.particles > 0 {
            seen = true;
            assert_eq!(w.last_substeps(), MAX_AUTO_SUBSTEPS);
            assert!(c.momentum > 0.0);
        }
    }
    assert!(
        seen,
        "a fall of 50 000 units/s per step outruns 64 substeps and is reported"
    );
}

#[test]
fn a_region_body_keeps_its_centre_of_mass_and_does_not_spin_up() {
    for width in [1usize, 2] {
        for in_world in [false, true] {
            let mut b = BodyBuilder::builtin(Builtin::Rectangle {
                width: 14,
                height: 9,
            })
            .unwrap()
            .spacing(SPACING)
            .origin([250.0, 120.0])
            .stiffness(0.5)
            .damping(0.02)
            .mode(Mode::Continuous)
            .build()
            .unwrap();
            b.set_regions(Some(width)).unwrap();
            let corner = b.pick(Vec2::new(250.0 + 40.0, 120.0 + 25.0), 10.0).unwrap();
            b.drag(corner, Vec2::new(25.0, 30.0), Falloff::gaussian())
                .unwrap();
            let size = {
                let (lo, hi) = b.positions().iter().fold(
                    (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN)),
                    |(lo, hi), &p| (lo.min(p), hi.max(p)),
                );
                f64::from((hi - lo).length())
            };
            let c0 = b.centre_of_mass();
            // Round-off is relative to the coordinates: the body's size or its distance from
            // the origin, whichever is larger.
            let scale = size.max(c0.length());
            // At the reference step, where α = 0.5 is the step's own stiffness: a power of two,
            // whose pull rounds least (what is left is the f32 rounding of the positions).
            let mut world = World::<Dim2>::new(f64::from(softbody::body::REFERENCE_STEP)).unwrap();
            if in_world {
                world
                    .set_settings(WorldSettings {
                        bounds: Some(Bounds::new(Vec2::splat(-1e5), Vec2::splat(1e5)).unwrap()),
                        ..WorldSettings::default()
                    })
                    .unwrap();
            }
            world.add(b);
            run(&mut world, 2000);
            let b = &world.bodies()[0];
            let drift: DVec2 = b.centre_of_mass() - c0;
            assert!(
                drift.length() <= 1e-6 * scale,
                "width {width}, world {in_world}: the centre of mass moved {:.3e} ({:.2e} relative)",
                drift.length(),
                drift.length() / scale
            );
            let spin = b.rigid_motion().spin.col(0).y.abs();
            assert!(spin < 1e-4, "width {width}: spun up to {spin} rad/s");
        }
    }
}

/// A block resting on the flat top (10 above the centre line) of a long obstacle slanted by `angle`
/// degrees (downhill +x), in plain gravity: how far it moves along the slope in 2 s once settled,
/// and its acceleration along it meanwhile.
fn slid_on(shape: softbody::world::Shape<Dim2>, angle: f32, mu: f32) -> (f64, f64) {
    use softbody::world::Obstacle;
    let a = angle.to_radians();
    let mut w = World::<Dim2>::new(DT).unwrap();
    w.set_settings(WorldSettings {
        gravity: Vec2::new(0.0, -G),
        friction: mu,
        restitution: 0.0,
        substeps: 2,
        ..WorldSettings::default()
    })
    .unwrap();
    let centre = Vec2::new(0.0, 100.0);
    w.add_obstacle(
        Obstacle::new(shape, centre)
            .unwrap()
            .with_angle(-a)
            .unwrap(),
    );
    // The block turned with the slope, its lowest row (6 below its centre) just above the face.
    let mut b = block(8, 3, 0.0, 0.0);
    let c = b.centre_of_mass().as_vec2();
    let turn = Vec2::from_angle(-a);
    let up = turn.rotate(Vec2::Y);
    let at = centre + up * (10.0 + SPACING * 0.5 + 0.02 + 6.0);
    let placed: Vec<Vec2> = b
        .positions()
        .iter()
        .map(|&p| at + turn.rotate(p - c))
        .collect();
    b.set_positions(&placed).unwrap();
    w.add(b);
    let downhill = turn.rotate(Vec2::X);
    let along = |b: &Body<Dim2>| f64::from(b.centre_of_mass().as_vec2().dot(downhill));
    let speed = |b: &Body<Dim2>| b.rigid_motion().velocity.dot(downhill.as_dvec2());
    run(&mut w, 30);
    let (s0, v0) = (along(&w.bodies()[0]), speed(&w.bodies()[0]));
    run(&mut w, 120);
    let b = &w.bodies()[0];
    (along(b) - s0, (speed(b) - v0) / (120.0 * DT))
}

#[test]
fn friction_holds_and_lets_go_on_every_slanted_obstacle_as_on_walls() {
    use softbody::world::Shape;
    let shapes = || {
        [
            ("box", Shape::cuboid(Vec2::new(200.0, 10.0)).unwrap()),
            ("capsule", Shape::capsule(200.0, 10.0).unwrap()),
            (
                "polygon",
                Shape::convex_polygon(vec![
                    Vec2::new(-200.0, -10.0),
                    Vec2::new(200.0, -10.0),
                    Vec2::new(200.0, 10.0),
                    Vec2::new(-200.0, 10.0),
                ])
                .unwrap(),
            ),
        ]
    };
    for (name, shape) in shapes() {
        let (held, _) = slid_on(shape, 15.0, 0.4);
        assert!(held.abs() < 0.5, "{name} at 15°, μ 0.4: slid {held}");
    }
    for (name, shape) in shapes() {
        let (_, a) = slid_on(shape, 30.0, 0.4);
        let want = coulomb(30.0, 0.4);
        assert!(
            (a - want).abs() < 0.1 * want,
            "{name} at 30°: slides at {a:.2} units/s², Coulomb {want:.2}"
        );
    }
}

#[test]
fn a_moving_platform_carries_a_block_by_friction() {
    use softbody::world::{Motion, Obstacle, Shape};
    let mut w = World::<Dim2>::new(DT).unwrap();
    w.set_settings(WorldSettings {
        gravity: Vec2::new(0.0, -G),
        friction: 0.6,
        restitution: 0.0,
        substeps: 2,
        ..WorldSettings::default()
    })
    .unwrap();
    let platform = Obstacle::new(Shape::cuboid(Vec2::new(80.0, 10.0)).unwrap(), Vec2::ZERO)
        .unwrap()
        .with_motion(Motion::Line {
            to: Vec2::new(60.0, 0.0),
            period: 4.0,
        })
        .unwrap();
    w.add_obstacle(platform);
    w.add(block(8, 3, 0.0, 10.0));
    run(&mut w, 30);
    let block0 = w.bodies()[0].centre_of_mass().x;
    let platform0 = w.obstacles()[0].position().x;
    // Half a period: the platform goes 60 to the right, easing in and out (at most 47 units/s²,
    // well within what friction 0.6 can give).
    run(&mut w, 90);
    let moved = w.bodies()[0].centre_of_mass().x - block0;
    let carried = f64::from(w.obstacles()[0].position().x - platform0);
    assert!(carried > 30.0, "the platform moved {carried}");
    assert!(
        (moved - carried).abs() < 0.05 * carried,
        "the block moved {moved}, the platform {carried}"
    );
}

#[test]
fn a_3d_block_sticks_and_slides_by_coulomb_too() {
    use glam::Vec3;
    use softbody::Dim3;
    use softbody::body::VoxelBlueprint;
    let run3 = |angle: f32| {
        let a = angle.to_radians();
        let mut w = World::<Dim3>::new(DT).unwrap();
        w.set_settings(WorldSettings {
            gravity: Vec3::new(G * a.sin(), -G * a.cos(), 0.0),
            bounds: Some(Bounds::new(Vec3::new(-1e5, 0.0, -1e5), Vec3::splat(1e5)).unwrap()),
            friction: 0.4,
            restitution: 0.0,
            substeps: 2,
            ..WorldSettings::default()
        })
        .unwrap();
        let mut b = BodyBuilder::voxels(&VoxelBlueprint::cuboid(6, 4, 5).unwrap())
            .spacing(SPACING)
            .stiffness(0.8)
            .damping(0.05)
            .mode(Mode::Continuous)
            .build()
            .unwrap();
        let low = b.positions().iter().map(|p| p.y).fold(f32::MAX, f32::min);
        let lift = Vec3::new(0.0, SPACING * 0.5 + 0.01 - low, 0.0);
        let moved: Vec<Vec3> = b.positions().iter().map(|&p| p + lift).collect();
        b.set_positions(&moved).unwrap();
        w.add(b);
        for _ in 0..30 {
            w.step().unwrap();
        }
        let (x0, v0) = {
            let m = w.bodies()[0].rigid_motion();
            (m.centre.x, m.velocity.x)
        };
        for _ in 0..120 {
            w.step().unwrap();
        }
        let m = w.bodies()[0].rigid_motion();
        (m.centre.x - x0, (m.velocity.x - v0) / (120.0 * DT))
    };
    let (held, _) = run3(15.0);
    assert!(held.abs() < 0.5, "15°: slid {held}");
    let (_, a) = run3(30.0);
    let want = coulomb(30.0, 0.4);
    assert!(
        (a - want).abs() < 0.1 * want,
        "30°: {a:.2} vs Coulomb {want:.2}"
    );
}
