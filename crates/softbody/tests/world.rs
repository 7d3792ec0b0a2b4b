//! The physical world: walls, obstacles, particle collisions, momentum, plasticity, lattice
//! regions, tunnelling, determinism and bad input.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

mod common;

use common::rigid_residual;
use glam::{DVec2, Vec2};
use softbody::world::{Bounds, Motion, Obstacle, Shape, WorldSettings};
use softbody::{Body, BodyBuilder, Builtin, Dim2, Falloff, Mode, Plasticity, World};

const SPACING: f32 = 6.0;
const RADIUS: f32 = SPACING * 0.5;
const DT: f64 = 0.02;

fn block(w: usize, h: usize, at: [f32; 2]) -> Body<Dim2> {
    block_damped(w, h, at, 0.02)
}

fn block_damped(w: usize, h: usize, at: [f32; 2], damping: f32) -> Body<Dim2> {
    BodyBuilder::builtin(Builtin::Rectangle {
        width: w,
        height: h,
    })
    .unwrap()
    .spacing(SPACING)
    .origin(at)
    .stiffness(0.5)
    .damping(damping)
    .mode(Mode::Continuous)
    .build()
    .unwrap()
}

fn launch(b: &mut Body<Dim2>, v: Vec2) {
    let vs = vec![v; b.len()];
    b.set_velocities(&vs).unwrap();
}

fn world(gravity: f32, bounds: Option<([f32; 2], [f32; 2])>, particles: bool) -> World<Dim2> {
    let mut w = World::<Dim2>::new(DT).unwrap();
    let settings = WorldSettings {
        gravity: Vec2::new(0.0, gravity),
        bounds: bounds.map(|(a, b)| Bounds::new(a.into(), b.into()).unwrap()),
        particle_collisions: particles,
        substeps: 2,
        ..WorldSettings::default()
    };
    w.set_settings(settings).unwrap();
    w
}

fn run(w: &mut World<Dim2>, steps: usize) {
    for _ in 0..steps {
        w.step().unwrap();
    }
}

fn momentum(w: &World<Dim2>) -> DVec2 {
    let mut p = DVec2::ZERO;
    for b in w.bodies() {
        for (i, v) in b.velocities().iter().enumerate() {
            p += v.as_dvec2() * f64::from(b.rest().mass(i));
        }
    }
    p
}

#[test]
fn a_dropped_body_rests_on_the_floor_inside_the_walls() {
    let mut w = world(-200.0, Some(([-60.0, 0.0], [60.0, 300.0])), false);
    let mut b = block(10, 6, [30.0, 120.0]);
    b.set_acceleration(Vec2::new(-150.0, 0.0)).unwrap(); // pushed into the left wall too
    w.add(b);
    run(&mut w, 600);
    let b = &w.bodies()[0];
    for p in b.positions() {
        assert!(p.y >= RADIUS - 0.05, "below the floor: {p}");
        assert!(p.x >= -60.0 + RADIUS - 0.05, "through the left wall: {p}");
        assert!(p.x <= 60.0 - RADIUS + 0.05 && p.y <= 300.0 - RADIUS + 0.05);
    }
    let lowest = b.positions().iter().map(|p| p.y).fold(f32::MAX, f32::min);
    assert!(lowest < RADIUS + 1.0, "it fell all the way: {lowest}");
    // Elastic and at rest: nearly its rest shape.
    let (_, _, worst) = rigid_residual(b);
    assert!(worst < 0.5 * f64::from(SPACING), "{worst}");
}

#[test]
fn after_settling_no_particle_is_inside_an_obstacle() {
    let mut w = world(-200.0, Some(([-200.0, 0.0], [200.0, 400.0])), false);
    // Friction enough that the blocks stay on the slanted box and capsule (tan 0.4 ≈ 0.42), and
    // no bounce, so that they come to rest on the obstacles they are dropped on.
    let mut s = w.settings();
    s.friction = 0.8;
    s.restitution = 0.0;
    w.set_settings(s).unwrap();
    let obstacles = [
        Obstacle::new(Shape::ball(14.0).unwrap(), Vec2::new(-120.0, 40.0)).unwrap(),
        Obstacle::new(
            Shape::cuboid(Vec2::new(30.0, 6.0)).unwrap(),
            Vec2::new(-40.0, 50.0),
        )
        .unwrap()
        .with_angle(0.4)
        .unwrap(),
        Obstacle::new(Shape::capsule(20.0, 5.0).unwrap(), Vec2::new(40.0, 40.0))
            .unwrap()
            .with_angle(-0.3)
            .unwrap(),
        Obstacle::new(
            Shape::convex_polygon(vec![
                Vec2::new(-20.0, -10.0),
                Vec2::new(20.0, -10.0),
                Vec2::new(0.0, 20.0),
            ])
            .unwrap(),
            Vec2::new(130.0, 30.0),
        )
        .unwrap(),
    ];
    for o in obstacles {
        w.add_obstacle(o);
    }
    for x in [-120.0, -40.0, 40.0, 130.0] {
        w.add(block(6, 4, [x, 100.0]));
    }
    run(&mut w, 700);
    let mut touching = 0;
    for b in w.bodies() {
        for &p in b.positions() {
            for o in w.obstacles() {
                let (d, _) = o.distance(p);
                assert!(
                    d >= RADIUS - 0.05,
                    "particle {p} is {d} from a {}",
                    o.shape().name()
                );
                if d < RADIUS + 0.5 {
                    touching += 1;
                }
            }
        }
    }
    assert!(
        touching >= 4,
        "bodies should come to rest on the obstacles: {touching}"
    );
}

#[test]
fn two_dropped_bodies_do_not_interpenetrate() {
    // Walls just wider than the bodies, so the upper one cannot slide off the lower one.
    let mut w = world(-200.0, Some(([-30.0, 0.0], [30.0, 400.0])), true);
    w.add(block(8, 4, [0.0, 40.0]));
    w.add(block(8, 4, [2.0, 120.0]));
    run(&mut w, 800);
    let (a, b) = (&w.bodies()[0], &w.bodies()[1]);
    let mut closest = f32::MAX;
    for &p in a.positions() {
        for &q in b.positions() {
            closest = closest.min((p - q).length());
        }
    }
    assert!(
        closest >= 2.0 * RADIUS * 0.9,
        "particles overlap: {closest}"
    );
    // The upper body lies on the lower one.
    let top_a = a.positions().iter().map(|p| p.y).fold(f32::MIN, f32::max);
    let low_b = b.positions().iter().map(|p| p.y).fold(f32::MAX, f32::min);
    assert!(low_b > top_a, "{low_b} vs {top_a}");
    assert!(
        low_b < top_a + 2.0 * RADIUS + 1.0,
        "it rests on it: {low_b} vs {top_a}"
    );
    assert!(w.contact_pairs() > 0);
}

#[test]
fn momentum_is_conserved_in_collisions_without_forces_or_walls() {
    let mut w = world(0.0, None, true);
    let mut a = block_damped(6, 6, [-40.0, 3.0], 0.0);
    let mut b = block_damped(4, 5, [40.0, -3.0], 0.0);
    launch(&mut a, Vec2::new(60.0, 5.0));
    launch(&mut b, Vec2::new(-90.0, 0.0));
    w.add(a);
    w.add(b);
    let before = momentum(&w);
    let mut collided = false;
    for _ in 0..200 {
        w.step().unwrap();
        collided |= w.contact_pairs() > 0;
        let now = momentum(&w);
        assert!(
            (now - before).length() < 1e-3 * before.length().max(1.0),
            "momentum {now} vs {before}"
        );
    }
    assert!(collided, "the bodies must meet");
    // They bounced off each other: the second now moves right relative to its start.
    let vb = w.bodies()[1].velocities()[0];
    assert!(vb.x > -90.0 * 0.5, "{vb}");
}

#[test]
fn a_plastic_body_keeps_a_squeeze_and_an_elastic_one_does_not() {
    let aspect = |b: &Body<Dim2>| {
        let (mut lo, mut hi) = (Vec2::MAX, Vec2::MIN);
        for &p in b.positions() {
            lo = lo.min(p);
            hi = hi.max(p);
        }
        let s = hi - lo;
        s.x / s.y
    };
    let squeeze = |plastic: bool| {
        let mut b = block_damped(12, 12, [0.0, 0.0], 0.2);
        if plastic {
            b.set_plasticity(Some(Plasticity::new(0.05, 10.0, 1.0).unwrap()))
                .unwrap();
        }
        let rest: Vec<Vec2> = b.positions().to_vec();
        let squeezed: Vec<Vec2> = rest
            .iter()
            .map(|p| Vec2::new(p.x * 0.6, p.y / 0.6))
            .collect();
        for _ in 0..300 {
            b.set_positions(&squeezed).unwrap();
            b.step(DT as f32).unwrap();
        }
        b.set_positions(&squeezed).unwrap();
        for _ in 0..800 {
            b.step(DT as f32).unwrap();
        }
        (aspect(&b), b)
    };
    let (elastic, _) = squeeze(false);
    let (plastic, body) = squeeze(true);
    assert!(
        (elastic - 1.0).abs() < 0.02,
        "elastic body came back: {elastic}"
    );
    assert!(plastic < 0.8, "plastic body kept the squeeze: {plastic}");
    let sp = body.plastic_deformation();
    assert!((sp.determinant() - 1.0).abs() < 1e-6, "area is kept: {sp}");
    // Its new rest shape is where it settles: at rest it matches the goals.
    assert!(body.max_goal_distance() < 0.05 * SPACING);
}

#[test]
fn a_fast_creep_with_a_long_step_comes_to_rest_without_drifting() {
    // creep × dt = 200 × 0.01 = 2: past Müller et al.'s [0, 1] per step. Uncapped, the plastic
    // state overshot every step and never settled (it drifted to [1.79, −0.26, 0.06, 0.55]).
    let dt = 0.01;
    let mut b = block_damped(10, 10, [0.0, 0.0], 0.1);
    b.set_plasticity(Some(Plasticity::new(0.01, 200.0, 0.9).unwrap()))
        .unwrap();
    let squeezed: Vec<Vec2> = b
        .positions()
        .iter()
        .map(|p| Vec2::new(p.x * 0.6, p.y * 1.5))
        .collect();
    b.set_positions(&squeezed).unwrap();
    let mut steps = 0;
    while !b.is_at_rest() && steps < 50_000 {
        b.step(dt).unwrap();
        steps += 1;
    }
    assert!(b.is_at_rest(), "still moving after {steps} steps");
    assert!(steps > 10, "it moved before it rested: {steps} steps");
    let sp = b.plastic_deformation();
    let off = sp - glam::DMat2::IDENTITY;
    let size = off.x_axis.length_squared() + off.y_axis.length_squared();
    assert!(
        size.sqrt() <= 0.9 + 1e-6,
        "the plastic state is capped at max: {sp}"
    );
    assert!((sp.determinant() - 1.0).abs() < 1e-6, "area is kept: {sp}");
    // It kept a squeeze of the sense it was given: narrower and taller.
    assert!(sp.x_axis.x < 1.0 && sp.y_axis.y > 1.0, "{sp}");
}

#[test]
fn a_squeeze_below_the_yield_is_elastic() {
    let mut b = block(10, 10, [0.0, 0.0]);
    b.set_plasticity(Some(Plasticity::new(0.5, 10.0, 1.0).unwrap()))
        .unwrap();
    let squeezed: Vec<Vec2> = b
        .positions()
        .iter()
        .map(|p| Vec2::new(p.x * 0.9, p.y / 0.9))
        .collect();
    for _ in 0..100 {
        b.set_positions(&squeezed).unwrap();
        b.step(DT as f32).unwrap();
    }
    assert_eq!(b.plastic_deformation(), glam::DMat2::IDENTITY);
}

#[test]
fn bodies_with_lattice_regions_recover_their_shape() {
    for w in [1, 2, 4] {
        let mut b = block(14, 9, [50.0, 20.0]);
        b.set_regions(Some(w)).unwrap();
        assert_eq!(b.regions_on_lattice(), Some(true));
        assert_eq!(b.region_count(), b.len());
        let corner = b.pick(Vec2::new(50.0 + 40.0, 20.0 + 25.0), 10.0).unwrap();
        b.drag(corner, Vec2::new(25.0, 30.0), Falloff::gaussian())
            .unwrap();
        let c0 = b.centre_of_mass();
        for _ in 0..3000 {
            b.step(DT as f32).unwrap();
        }
        let (_, c, worst) = rigid_residual(&b);
        assert!(worst < 0.02 * f64::from(SPACING), "w {w}: residual {worst}");
        // Nothing pulls the body anywhere; damping calms only the wobble, so what is left is f32
        // rounding of the positions over 3000 steps: well under 1 % of the spacing.
        assert!(
            (c - c0).length() < 0.01 * f64::from(SPACING),
            "w {w}: the centre of mass moved {}",
            (c - c0).length()
        );
    }
}

#[test]
fn small_regions_bend_more_than_large_ones() {
    // A tall tower standing on the floor, its top held off to one side: with w = 1 it bends, with
    // w = 4 it stays closer to one rigid piece.
    let bend = |w: usize| {
        let mut world = world(-200.0, Some(([-200.0, 0.0], [200.0, 400.0])), false);
        let mut s = world.settings();
        s.friction = 1.0;
        world.set_settings(s).unwrap();
        let mut b = block(4, 30, [0.0, 90.0]);
        b.set_regions(Some(w)).unwrap();
        let top = b.pick(Vec2::new(9.0, 177.0), 4.0).unwrap();
        b.pin(top, b.positions()[top] + Vec2::new(30.0, 0.0))
            .unwrap();
        world.add(b);
        run(&mut world, 300);
        rigid_residual(&world.bodies()[0]).2
    };
    let (floppy, stiff) = (bend(1), bend(4));
    assert!(
        floppy > 1.5 * stiff,
        "w = 1 bends by {floppy}, w = 4 by {stiff}"
    );
    assert!(
        floppy > 0.5 * f64::from(SPACING),
        "w = 1 bends visibly: {floppy}"
    );
}

#[test]
fn point_set_bodies_use_overlapping_clusters() {
    let points: Vec<Vec2> = (0..60)
        .map(|i| {
            let a = i as f32 * 0.7;
            Vec2::new(
                (i % 10) as f32 * 6.0 + a.sin(),
                (i / 10) as f32 * 6.0 + a.cos(),
            )
        })
        .collect();
    let mut b = BodyBuilder::<Dim2>::points(points)
        .spacing(SPACING)
        .stiffness(0.5)
        .mode(Mode::Continuous)
        .build()
        .unwrap();
    b.set_regions(Some(1)).unwrap();
    assert_eq!(b.regions_on_lattice(), Some(false));
    assert!(b.region_count() > 1);
    b.drag(0, Vec2::new(10.0, -8.0), Falloff::gaussian())
        .unwrap();
    for _ in 0..3000 {
        b.step(DT as f32).unwrap();
    }
    let (_, _, worst) = rigid_residual(&b);
    assert!(worst < 0.02 * f64::from(SPACING), "{worst}");
}

#[test]
fn a_fast_body_does_not_tunnel_through_a_thin_obstacle() {
    let mut w = world(0.0, None, false);
    w.add_obstacle(
        Obstacle::new(
            Shape::cuboid(Vec2::new(1.0, 100.0)).unwrap(),
            Vec2::new(0.0, 0.0),
        )
        .unwrap(),
    );
    let mut b = block(3, 3, [-30.0, 0.0]);
    launch(&mut b, Vec2::new(1.0e5, 0.0)); // 2000 world units per step
    w.add(b);
    run(&mut w, 50);
    for p in w.bodies()[0].positions() {
        assert!(p.x < -1.0 - RADIUS + 0.05, "crossed the wall: {p}");
    }
}

#[test]
fn a_moving_obstacle_pushes_a_body_with_its_velocity() {
    let mut w = world(0.0, None, false);
    let paddle = Obstacle::new(
        Shape::cuboid(Vec2::new(4.0, 40.0)).unwrap(),
        Vec2::new(-60.0, 0.0),
    )
    .unwrap()
    .with_motion(Motion::Line {
        to: Vec2::new(60.0, 0.0),
        period: 4.0,
    })
    .unwrap();
    w.add_obstacle(paddle);
    w.add(block(4, 4, [0.0, 0.0]));
    let x0 = w.bodies()[0].centre_of_mass().x;
    run(&mut w, 60); // 1.2 s: the paddle sweeps through x = 0 at about 90 units/s
    let b = &w.bodies()[0];
    assert!(
        b.centre_of_mass().x > x0 + 10.0,
        "pushed: {}",
        b.centre_of_mass().x
    );
    assert!(
        b.velocities().iter().all(|v| v.x > 0.0),
        "moving away from the paddle"
    );
    for &p in b.positions() {
        assert!(w.obstacles()[0].distance(p).0 >= RADIUS - 0.05);
    }
}

#[test]
fn restitution_sets_the_bounce() {
    let bounce = |e: f32| {
        let mut w = world(-200.0, Some(([-50.0, 0.0], [50.0, 500.0])), false);
        let mut s = w.settings();
        s.restitution = e;
        s.friction = 0.0;
        s.substeps = 8;
        w.set_settings(s).unwrap();
        let mut b = BodyBuilder::<Dim2>::points(vec![Vec2::new(0.0, 100.0)])
            .spacing(SPACING)
            .mode(Mode::Continuous)
            .damping(0.0)
            .build()
            .unwrap();
        b.set_stiffness(1.0).unwrap();
        w.add(b);
        let mut hit = false;
        let mut peak = 0.0f32;
        for _ in 0..300 {
            w.step().unwrap();
            let y = w.bodies()[0].positions()[0].y;
            // The first bounce (or landing) is when it stops falling.
            if w.bodies()[0].velocities()[0].y >= 0.0 {
                hit = true;
            }
            if hit {
                peak = peak.max(y);
            }
        }
        assert!(hit);
        peak - RADIUS
    };
    let (dead, half, full) = (bounce(0.0), bounce(0.5), bounce(1.0));
    let drop = 100.0 - RADIUS;
    assert!(dead < 1.0, "e = 0 does not bounce: {dead}");
    assert!(
        (half / drop - 0.25).abs() < 0.1,
        "e = 0.5 comes back to a quarter: {half}"
    );
    assert!(
        full / drop > 0.85,
        "e = 1 comes back nearly all the way: {full}"
    );
}

#[test]
fn world_results_are_bit_identical_for_any_thread_count() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut w = world(-200.0, Some(([-800.0, 0.0], [800.0, 2000.0])), true);
            // Enough particles (and, with self-collision, contact candidates) that the per-body
            // stages and the pair search run on the thread pool.
            for k in 0..6 {
                let x = -600.0 + 240.0 * k as f32;
                let y = 230.0 + 120.0 * (k % 2) as f32;
                let mut b = BodyBuilder::builtin(Builtin::Rectangle {
                    width: 80,
                    height: 70,
                })
                .unwrap()
                .spacing(3.0)
                .origin([x, y])
                .stiffness(0.5)
                .mode(Mode::Continuous)
                .build()
                .unwrap();
                b.set_self_collision(true);
                if k == 2 {
                    b.set_regions(Some(2)).unwrap();
                }
                if k == 3 {
                    b.set_plasticity(Some(Plasticity::default())).unwrap();
                }
                w.add(b);
            }
            let total: usize = w.bodies().iter().map(Body::len).sum();
            assert!(total >= softbody::parallel::PARALLEL_MIN);
            w.add_obstacle(
                Obstacle::new(Shape::ball(30.0).unwrap(), Vec2::new(0.0, 40.0)).unwrap(),
            );
            run(&mut w, 40);
            assert!(w.contact_candidates() >= softbody::parallel::PARALLEL_MIN);
            w.bodies()
                .iter()
                .flat_map(|b| {
                    b.positions()
                        .iter()
                        .flat_map(|p| [p.x.to_bits(), p.y.to_bits()])
                })
                .collect::<Vec<u32>>()
        })
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
}

#[test]
fn bad_world_input_is_rejected_naming_the_field() {
    let msg = |e: softbody::Error| e.to_string();
    assert!(msg(Shape::<Dim2>::ball(-1.0).unwrap_err()).contains("shape.radius"));
    assert!(
        msg(Shape::<Dim2>::cuboid(Vec2::new(1.0, f32::NAN)).unwrap_err())
            .contains("half_extents[1]")
    );
    assert!(msg(Shape::<Dim2>::capsule(-1.0, 1.0).unwrap_err()).contains("half_length"));
    let concave = vec![
        Vec2::new(0.0, 0.0),
        Vec2::new(10.0, 0.0),
        Vec2::new(2.0, 2.0),
        Vec2::new(0.0, 10.0),
    ];
    assert!(msg(Shape::<Dim2>::convex_polygon(concave).unwrap_err()).contains("not convex"));
    assert!(Shape::<Dim2>::convex_polygon(vec![Vec2::ZERO, Vec2::X]).is_err());
    let ball = Shape::<Dim2>::ball(1.0).unwrap();
    assert!(
        msg(Obstacle::new(ball.clone(), Vec2::new(f32::NAN, 0.0)).unwrap_err())
            .contains("position")
    );
    let o = Obstacle::new(ball, Vec2::ZERO).unwrap();
    assert!(
        o.clone()
            .with_motion(Motion::Line {
                to: Vec2::X,
                period: 0.0
            })
            .is_err()
    );
    assert!(Bounds::<Dim2>::new(Vec2::new(0.0, 0.0), Vec2::new(10.0, -1.0)).is_err());

    let mut b = block(6, 6, [0.0, 0.0]);
    for bad in [0, 6, 9] {
        let e = b.set_regions(Some(bad)).unwrap_err();
        assert!(msg(e).contains("regions.width"), "{bad}");
    }
    assert_eq!(b.region_width(), None);
    assert!(msg(Plasticity::new(0.1, -1.0, 0.5).unwrap_err()).contains("plasticity.creep"));
    assert!(msg(Plasticity::new(0.1, 1.0, f32::NAN).unwrap_err()).contains("plasticity.max"));
    assert!(b.set_collision_radius(0.0).is_err());
    let mut w = world(0.0, None, false);
    let before = w.settings();
    let mut s = w.settings();
    s.gravity = Vec2::new(f32::INFINITY, 0.0);
    assert!(msg(w.set_settings(s).unwrap_err()).contains("gravity"));
    s.gravity = Vec2::ZERO;
    s.restitution = 1.5;
    assert!(msg(w.set_settings(s).unwrap_err()).contains("restitution"));
    assert_eq!(w.settings(), before);
}

#[test]
fn a_release_mode_body_settles_in_a_physical_world_as_it_does_alone() {
    // The thesis's settle: deformed, released, and left to its fixed goals. Gravity, walls, an
    // obstacle and a falling continuous body around it change nothing of it.
    let deformed = || {
        let mut b = block_damped(8, 5, [100.0, 100.0], 0.1);
        b.set_mode(Mode::Release);
        b.drag(0, Vec2::new(-12.0, 7.0), Falloff::Gaussian { radius: 20.0 })
            .unwrap();
        b.release();
        b
    };
    let mut alone = deformed();
    let mut w = world(-400.0, Some(([0.0, 0.0], [300.0, 300.0])), true);
    w.add(deformed());
    w.add(block(6, 3, [200.0, 150.0]));
    w.add_obstacle(Obstacle::new(Shape::ball(10.0).unwrap(), Vec2::new(100.0, 60.0)).unwrap());
    let bits = |b: &Body<Dim2>| -> Vec<u32> {
        b.positions()
            .iter()
            .flat_map(|p| [p.x.to_bits(), p.y.to_bits()])
            .collect()
    };
    for step in 0..1000 {
        alone.step(DT as f32).unwrap();
        w.step().unwrap();
        assert_eq!(
            bits(&w.bodies()[0]),
            bits(&alone),
            "step {step}: the released body moved by its settle alone"
        );
    }
    assert!(alone.is_at_rest(), "it settled");
    // Meanwhile the continuous body fell onto the floor.
    let low = w.bodies()[1]
        .positions()
        .iter()
        .map(|p| p.y)
        .fold(f32::MAX, f32::min);
    assert!(low < 10.0, "the live body fell to the floor: {low}");
}
