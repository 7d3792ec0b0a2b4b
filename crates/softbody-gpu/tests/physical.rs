//! The physical world on the GPU against the CPU's: gravity, walls and static obstacles (balls,
//! boxes, capsules), 2D and 3D; contacts with friction and restitution, substeps counted from the
//! fastest particle, the rest rule, the same bits run to run, and what is refused.
//!
//! These run on whatever GPU wgpu finds, lavapipe (Vulkan on the CPU) where there is none; see
//! `common::gpu`.
#![allow(clippy::unwrap_used)]

use softbody::body::VoxelBlueprint;
use softbody::world::{Motion, Obstacle, Shape};
use softbody::{
    BodyBuilder, BodyState, Bounds, Builtin, Deformation, Dim, Dim2, Dim3, Mode, World,
};
use softbody_gpu::{GpuBody, GpuError, GpuWorld};

mod common;
use common::{farthest, gpu};

const SPACING: f32 = 4.0;

/// Walls from `lo` to `hi`, gravity `g` (world units/s², along y), friction, restitution (`None`:
/// the default) and the substeps setting for `world`.
fn room<D: Dim>(
    world: &mut World<D>,
    lo: [f32; 3],
    hi: [f32; 3],
    g: f32,
    friction: f32,
    restitution: Option<f32>,
    substeps: u32,
) {
    let mut settings = world.settings();
    settings.gravity = D::from_slice(&[0.0, g, 0.0][..D::N]);
    settings.bounds =
        Some(Bounds::new(D::from_slice(&lo[..D::N]), D::from_slice(&hi[..D::N])).unwrap());
    settings.friction = friction;
    settings.restitution = restitution.unwrap_or(settings.restitution);
    settings.substeps = substeps;
    world.set_settings(settings).unwrap();
}

/// A busy 2D room (floor, walls, ceiling) with gravity, friction and restitution, a wedge (a
/// convex polygon), a ball, a turned box and a turned capsule in it, and three continuous bodies
/// dropped onto them: rigid goals; linear goals (β 0.5), thrown sideways fast enough to need more
/// substeps than the setting; rigid goals with air drag. And a release-mode body, which the world's forces leave alone.
fn busy2() -> World<Dim2> {
    let mut world = World::new(1.0 / 60.0).unwrap();
    let setups = [
        (Deformation::Rigid, [-90.0, 70.0], 0.0),
        (Deformation::Linear { beta: 0.5 }, [0.0, 120.0], 0.0),
        (Deformation::Rigid, [80.0, 90.0], 0.3),
    ];
    for (k, &(deformation, origin, air_drag)) in setups.iter().enumerate() {
        let mut body = BodyBuilder::<Dim2>::builtin(Builtin::Rectangle {
            width: 12,
            height: 8,
        })
        .unwrap()
        .spacing(SPACING)
        .origin(origin)
        .stiffness(0.3)
        .damping(0.05)
        .deformation(deformation)
        .build()
        .unwrap();
        body.set_mode(Mode::Continuous);
        body.set_air_drag(air_drag).unwrap();
        if k == 1 {
            let v = vec![glam::Vec2::new(400.0, -100.0); body.len()];
            body.set_velocities(&v).unwrap();
        }
        world.add(body);
    }
    let mut settled = BodyBuilder::<Dim2>::builtin(Builtin::Rectangle {
        width: 6,
        height: 4,
    })
    .unwrap()
    .spacing(SPACING)
    .origin([-120.0, 200.0])
    .build()
    .unwrap();
    let falloff = softbody::Falloff::InverseDistance { length: SPACING };
    settled.drag(0, [-6.0, -4.0].into(), falloff).unwrap();
    settled.release();
    world.add(settled);
    let obstacles = [
        (Shape::ball(14.0).unwrap(), [-70.0, 20.0], 0.0),
        (
            Shape::cuboid([20.0, 6.0].into()).unwrap(),
            [20.0, 30.0],
            0.3,
        ),
        (Shape::capsule(25.0, 5.0).unwrap(), [95.0, 25.0], -0.4),
    ];
    let wedge = Shape::convex_polygon(vec![
        [-20.0, -10.0].into(),
        [20.0, -10.0].into(),
        [20.0, 30.0].into(),
    ]);
    world.add_obstacle(Obstacle::new(wedge.unwrap(), [125.0, 10.0].into()).unwrap());
    for (shape, at, angle) in obstacles {
        let o = Obstacle::new(shape, at.into()).unwrap();
        world.add_obstacle(o.with_angle(angle).unwrap());
    }
    room(
        &mut world,
        [-150.0, 0.0, 0.0],
        [150.0, 300.0, 0.0],
        -290.0,
        0.5,
        Some(0.3),
        1,
    );
    world
}

/// A 2D room with friction and restitution, and three continuous bodies that land and settle
/// where small differences stay small: a rigid block dropped flat on a trapezoid (it bounces), a
/// linear one (β 0.5) thrown along the floor (friction stops it; fast enough to take two
/// substeps), a rigid one dropped onto a flat box. And a release-mode body, which the world's
/// forces leave alone. (Contacts that graze the resting threshold, as sliding down a slope does,
/// turn a rounding into a bounce or none: see `busy2` for such a world.)
fn calm2() -> World<Dim2> {
    let mut world = World::new(1.0 / 60.0).unwrap();
    let setups = [
        (Deformation::Rigid, [-120.0, 80.0], [0.0, 0.0]),
        (
            Deformation::Linear { beta: 0.5 },
            [-60.0, 14.0],
            [150.0, 0.0],
        ),
        (Deformation::Rigid, [50.0, 70.0], [0.0, -50.0]),
    ];
    for &(deformation, origin, v) in &setups {
        let mut body = BodyBuilder::<Dim2>::builtin(Builtin::Rectangle {
            width: 10,
            height: 6,
        })
        .unwrap()
        .spacing(SPACING)
        .origin(origin)
        .stiffness(0.3)
        .damping(0.05)
        .deformation(deformation)
        .mode(Mode::Continuous)
        .build()
        .unwrap();
        let vs = vec![glam::Vec2::from(v); body.len()];
        body.set_velocities(&vs).unwrap();
        world.add(body);
    }
    let mut settled = BodyBuilder::<Dim2>::builtin(Builtin::Rectangle {
        width: 6,
        height: 4,
    })
    .unwrap()
    .spacing(SPACING)
    .origin([-120.0, 200.0])
    .build()
    .unwrap();
    let falloff = softbody::Falloff::InverseDistance { length: SPACING };
    settled.drag(0, [-6.0, -4.0].into(), falloff).unwrap();
    settled.release();
    world.add(settled);
    let shelf = Obstacle::new(
        Shape::cuboid([40.0, 10.0].into()).unwrap(),
        [70.0, 20.0].into(),
    );
    world.add_obstacle(shelf.unwrap());
    // A trapezoid under the first block: a convex polygon with a flat top at y = 20.
    let trapezoid = Shape::convex_polygon(vec![
        [-28.0, -10.0].into(),
        [28.0, -10.0].into(),
        [22.0, 10.0].into(),
        [-22.0, 10.0].into(),
    ]);
    world.add_obstacle(Obstacle::new(trapezoid.unwrap(), [-120.0, 10.0].into()).unwrap());
    room(
        &mut world,
        [-150.0, 0.0, 0.0],
        [150.0, 300.0, 0.0],
        -290.0,
        0.6,
        Some(0.4),
        1,
    );
    world
}

/// A 3D room with two substeps a step: a rigid block dropped on the floor, a linear one (β 0.3)
/// dropped on a flat box.
fn calm3() -> World<Dim3> {
    let mut world = World::new(1.0 / 60.0).unwrap();
    for (k, deformation) in [Deformation::Rigid, Deformation::Linear { beta: 0.3 }]
        .into_iter()
        .enumerate()
    {
        let blueprint = VoxelBlueprint::cuboid(5, 4, 4).unwrap();
        let body = BodyBuilder::<Dim3>::voxels(&blueprint)
            .spacing(SPACING)
            .origin([-50.0 + 70.0 * k as f32, 50.0, 0.0])
            .stiffness(0.4)
            .damping(0.05)
            .deformation(deformation)
            .mode(Mode::Continuous)
            .build()
            .unwrap();
        world.add(body);
    }
    let shelf = Obstacle::new(
        Shape::cuboid([25.0, 8.0, 25.0].into()).unwrap(),
        [30.0, 8.0, 0.0].into(),
    );
    world.add_obstacle(shelf.unwrap());
    room(
        &mut world,
        [-100.0, 0.0, -60.0],
        [100.0, 200.0, 60.0],
        -290.0,
        0.6,
        Some(0.3),
        2,
    );
    world
}

/// A busy 3D room with two substeps a step: a rigid block dropped on a ball, a linear one (β 0.3)
/// dropped onto a turned box, both sliding off onto the floor.
fn busy3() -> World<Dim3> {
    let mut world = World::new(1.0 / 60.0).unwrap();
    for (k, deformation) in [Deformation::Rigid, Deformation::Linear { beta: 0.3 }]
        .into_iter()
        .enumerate()
    {
        let blueprint = VoxelBlueprint::cuboid(5, 4, 4).unwrap();
        let mut body = BodyBuilder::<Dim3>::voxels(&blueprint)
            .spacing(SPACING)
            .origin([-40.0 + 70.0 * k as f32, 60.0, 3.0 * k as f32])
            .stiffness(0.4)
            .damping(0.05)
            .deformation(deformation)
            .build()
            .unwrap();
        body.set_mode(Mode::Continuous);
        world.add(body);
    }
    let ball = Obstacle::new(Shape::ball(10.0).unwrap(), [-34.0, 10.0, 2.0].into()).unwrap();
    world.add_obstacle(ball);
    let shelf = Obstacle::new(
        Shape::cuboid([12.0, 4.0, 12.0].into()).unwrap(),
        [36.0, 20.0, 4.0].into(),
    )
    .unwrap();
    world.add_obstacle(shelf.with_angle(0.25).unwrap());
    room(
        &mut world,
        [-100.0, 0.0, -60.0],
        [100.0, 200.0, 60.0],
        -290.0,
        0.6,
        Some(0.2),
        2,
    );
    world
}

/// `cpu` stepped 200 times on the GPU and on the CPU, 20 at a time: the particles and the fitted
/// poses agree within 1e-4 × the spacing at every look and the states agree (at rest within one
/// step of each other). Returns the GPU's bodies and the most substeps a step took on the CPU.
fn matches_the_cpu<D: Dim>(gpu: &softbody_gpu::Gpu, mut cpu: World<D>) -> (Vec<GpuBody<D>>, u32) {
    let mut on_gpu = GpuWorld::upload(gpu, &cpu).unwrap();
    let mut most = 0;
    let mut worst = 0.0f32;
    for _ in 0..10 {
        for _ in 0..20 {
            cpu.step().unwrap();
            most = most.max(cpu.last_substeps());
        }
        on_gpu.step_many(20);
        assert_eq!(
            on_gpu.last_substeps(),
            cpu.last_substeps(),
            "the last step's substeps"
        );
        let read = on_gpu.read().unwrap();
        let d = farthest(&read, &cpu);
        worst = worst.max(d);
        assert!(
            d <= 1e-4 * SPACING,
            "{d} from the CPU after {} steps",
            cpu.steps()
        );
        for (i, (g, c)) in read.iter().zip(cpu.bodies()).enumerate() {
            // At rest within one step of each other: either both are, or one came to rest in the
            // step just taken.
            let same = match (g.state, c.state()) {
                (BodyState::AtRest { step: a }, BodyState::AtRest { step: b }) => {
                    a.abs_diff(b) <= 1
                }
                (BodyState::AtRest { step }, BodyState::Moving)
                | (BodyState::Moving, BodyState::AtRest { step }) => step == cpu.steps(),
                (a, b) => a == b,
            };
            assert!(
                same,
                "body {i} after {} steps: {:?}, {:?}",
                cpu.steps(),
                g.state,
                c.state()
            );
            if c.mode() == Mode::Continuous {
                let pose = g.pose.as_ref().unwrap();
                let d = (0..D::N)
                    .map(|k| {
                        (D::dcomponent(pose.centre, k) - D::dcomponent(c.pose().centre, k)).powi(2)
                    })
                    .sum::<f64>()
                    .sqrt();
                assert!(
                    d <= 1e-4 * f64::from(SPACING),
                    "body {i}'s pose {d} from the CPU's"
                );
            }
        }
    }
    eprintln!("at most {worst} from the CPU; up to {most} substeps a step");
    (on_gpu.read().unwrap(), most)
}

#[test]
fn a_2d_physical_world_matches_the_cpu_after_200_steps() {
    let Some(gpu) = gpu() else { return };
    let start = calm2();
    let (read, most) = matches_the_cpu(&gpu, start.clone());
    // The GPU planned the same extra substeps, or it would not agree.
    assert!(
        most > start.settings().substeps,
        "a step took extra substeps"
    );
    for (k, g) in read.iter().enumerate().take(3) {
        let y0 = start.bodies()[k].centre_of_mass().y as f32;
        let y = g.positions.iter().map(|p| p.y).sum::<f32>() / g.positions.len() as f32;
        assert!(y < y0, "body {k} fell: {y}");
        let lowest = g.positions.iter().map(|p| p.y).fold(f32::MAX, f32::min);
        assert!(
            lowest >= 2.0 - 1e-3,
            "body {k} stays out of the floor: {lowest}"
        );
    }
    // The thrown body slid; the release-mode body settled onto its goals, where it was released,
    // gravity or not.
    let slid = read[1].positions[0].x - start.bodies()[1].positions()[0].x;
    assert!(slid > 10.0, "slid {slid}");
    assert!(matches!(read[3].state, BodyState::AtRest { .. }));
    assert_eq!(read[3].goals, start.bodies()[3].goals());
    for (p, g) in read[3].positions.iter().zip(&read[3].goals) {
        assert!(
            (*p - *g).length() < 0.01 * SPACING,
            "{p} far from its goal {g}"
        );
    }
}

#[test]
fn a_3d_physical_world_matches_the_cpu_after_200_steps() {
    let Some(gpu) = gpu() else { return };
    let (read, _) = matches_the_cpu(&gpu, calm3());
    // The second block rests on the box (top at y = 16), the first on the floor.
    let lowest = |g: &GpuBody<Dim3>| g.positions.iter().map(|p| p.y).fold(f32::MAX, f32::min);
    assert!((lowest(&read[0]) - 2.0).abs() < 0.1, "{}", lowest(&read[0]));
    assert!(
        (lowest(&read[1]) - 18.0).abs() < 0.1,
        "{}",
        lowest(&read[1])
    );
}

/// From `cpu`'s state every 10 steps for 200, one step on the GPU and one on the CPU agree within
/// 1e-5 × the spacing: every stage of the step, whatever the contacts, without the divergence a
/// busy world grows over many steps (the CPU's own does, from a nudge of one unit in the last
/// place).
fn every_step_matches<D: Dim>(gpu: &softbody_gpu::Gpu, mut cpu: World<D>) {
    let mut worst = 0.0f32;
    let mut flips = 0;
    let mut most = 0;
    for k in 0..200 {
        if k % 10 == 3 {
            let mut on_gpu = GpuWorld::upload(gpu, &cpu).unwrap();
            let mut next = cpu.clone();
            next.step().unwrap();
            on_gpu.step_many(1);
            let d = farthest(&on_gpu.read().unwrap(), &next);
            // A contact that comes in at just the resting speed may be a bounce on one side and
            // resting on the other (the threshold is a decision, and the two sides' positions
            // differ in the last places): that moves one body by a step of its restitution, far
            // less than a spacing. At most two of the twenty checkpoints may see that; every
            // other agrees to rounding.
            assert!(
                d <= 0.01 * SPACING,
                "{d} from the CPU at step {}",
                next.steps()
            );
            if d > 1e-5 * SPACING {
                flips += 1;
                assert!(flips <= 2, "{d} from the CPU at step {}", next.steps());
            } else {
                worst = worst.max(d);
            }
        }
        cpu.step().unwrap();
        most = most.max(cpu.last_substeps());
    }
    eprintln!("at most {worst} from the CPU in one step; up to {most} substeps");
}

#[test]
fn every_step_of_a_busy_world_matches_the_cpu() {
    let Some(gpu) = gpu() else { return };
    every_step_matches(&gpu, busy2());
    every_step_matches(&gpu, busy3());
}

#[test]
fn a_body_dropped_on_the_floor_comes_to_rest_on_it_where_the_cpu_does() {
    let Some(gpu) = gpu() else { return };
    let mut world = World::<Dim2>::new(1.0 / 60.0).unwrap();
    let body = BodyBuilder::<Dim2>::builtin(Builtin::Rectangle {
        width: 10,
        height: 6,
    })
    .unwrap()
    .spacing(SPACING)
    .origin([0.0, 40.0])
    .stiffness(0.5)
    .damping(0.1)
    .mode(Mode::Continuous)
    .build()
    .unwrap();
    world.add(body);
    room(
        &mut world,
        [-100.0, 0.0, 0.0],
        [100.0, 100.0, 0.0],
        -200.0,
        0.8,
        None,
        1,
    );
    let mut cpu = world.clone();
    let mut cpu_rest = None;
    for _ in 0..1200 {
        cpu.step().unwrap();
        if cpu_rest.is_none() && cpu.is_at_rest() {
            cpu_rest = Some(cpu.steps());
        }
    }
    let cpu_rest = cpu_rest.expect("the CPU's body comes to rest");
    let mut on_gpu = GpuWorld::upload(&gpu, &world).unwrap();
    on_gpu.step_many(1200);
    let gpu_rest = on_gpu
        .first_rest()
        .unwrap()
        .expect("the GPU's comes to rest");
    assert!(
        gpu_rest.abs_diff(cpu_rest) <= 1,
        "GPU {gpu_rest}, CPU {cpu_rest}"
    );
    let body = &on_gpu.read().unwrap()[0];
    assert!(
        matches!(body.state, BodyState::AtRest { .. }),
        "{:?}",
        body.state
    );
    // On the floor, one collision radius above it, level, and its own shape.
    let lowest = body.positions.iter().map(|p| p.y).fold(f32::MAX, f32::min);
    assert!((lowest - 2.0).abs() < 0.02 * SPACING, "{lowest}");
    let still = body
        .velocities
        .iter()
        .map(|v| v.length())
        .fold(0.0, f32::max);
    assert!(still < 0.01 * SPACING, "{still}");
}

#[test]
fn physical_results_are_bit_identical_run_to_run() {
    let Some(gpu) = gpu() else { return };
    let run = || {
        let mut w = GpuWorld::upload(&gpu, &busy3()).unwrap();
        w.step_many(77);
        w.read().unwrap()
    };
    let bits = |r: &[GpuBody<Dim3>]| -> Vec<u32> {
        r.iter()
            .flat_map(|b| b.positions.iter().chain(&b.velocities))
            .flat_map(|v| v.to_array().map(f32::to_bits))
            .collect()
    };
    assert_eq!(bits(&run()), bits(&run()));
}

#[test]
fn what_the_physical_world_does_not_run_on_the_gpu_yet_is_refused_by_name() {
    let Some(gpu) = gpu() else { return };
    let refused = |world: World<Dim2>, what: &str| {
        let e = GpuWorld::upload(&gpu, &world).unwrap_err();
        assert!(matches!(e, GpuError::Unsupported { .. }), "{e:?}");
        let e = e.to_string();
        assert!(e.contains(what) && e.contains("CPU backend"), "{e}");
    };
    let mut w = busy2();
    let mut s = w.settings();
    s.particle_collisions = true;
    w.set_settings(s).unwrap();
    refused(w, "collisions between particles");
    let mut w = busy2();
    let moving = Obstacle::new(Shape::ball(5.0).unwrap(), [0.0, 200.0].into())
        .unwrap()
        .with_motion(Motion::Line {
            to: [40.0, 200.0].into(),
            period: 2.0,
        })
        .unwrap();
    w.add_obstacle(moving);
    refused(w, "obstacle 4's scripted path");
    let mut w = busy2();
    w.bodies_mut()[0]
        .set_deformation(Deformation::Quadratic { beta: 0.5 })
        .unwrap();
    refused(w, "body 0's quadratic goals");
    // Regions over a point set are clusters, not lattice boxes.
    let mut w = busy2();
    let points: Vec<glam::Vec2> = (0..40)
        .map(|k| {
            glam::Vec2::new(
                (k % 8) as f32 * 4.0 + 0.3 * (k / 8) as f32,
                (k / 8) as f32 * 4.0,
            )
        })
        .collect();
    let mut cloud = BodyBuilder::<Dim2>::points(points)
        .spacing(SPACING)
        .mode(Mode::Continuous)
        .build()
        .unwrap();
    cloud.set_regions(Some(1)).unwrap();
    w.add(cloud);
    refused(w, "body 4's regions over a point set");
}

#[test]
fn timed_physical_steps_are_the_same_steps() {
    let Some(gpu) = gpu() else { return };
    let mut plain = GpuWorld::upload(&gpu, &calm2()).unwrap();
    let mut timed = GpuWorld::upload(&gpu, &calm2()).unwrap();
    plain.step_many(45);
    let seconds = timed.step_many_timed(45).unwrap();
    assert_eq!(timed.steps(), 45);
    assert_eq!(plain.read().unwrap(), timed.read().unwrap());
    assert_eq!(seconds.is_some(), gpu.has_timestamps());
}

/// A plastic block (linear goals, β 0.5) stretched and let go: alone, where the CPU
/// steps it through the physical step of an empty world, or dropped in a room with gravity.
fn plastic2(in_room: bool) -> World<Dim2> {
    let mut world = World::new(1.0 / 60.0).unwrap();
    let mut body = BodyBuilder::<Dim2>::builtin(Builtin::Rectangle {
        width: 12,
        height: 8,
    })
    .unwrap()
    .spacing(SPACING)
    .origin([0.0, 30.0])
    .stiffness(0.3)
    .damping(0.05)
    .deformation(Deformation::Linear { beta: 0.5 })
    .mode(Mode::Continuous)
    .build()
    .unwrap();
    body.set_plasticity(Some(softbody::Plasticity {
        yield_strain: 0.02,
        creep: 20.0,
        max: 0.8,
    }))
    .unwrap();
    // Stretched by 1.3 along x and squashed to keep its area: a strain far past the yield.
    let c = body.centre_of_mass();
    let c = glam::Vec2::new(c.x as f32, c.y as f32);
    let stretched: Vec<_> = body
        .positions()
        .iter()
        .map(|&p| c + (p - c) * glam::Vec2::new(1.3, 1.0 / 1.3))
        .collect();
    body.set_positions(&stretched).unwrap();
    world.add(body);
    if in_room {
        room(
            &mut world,
            [-150.0, 0.0, 0.0],
            [150.0, 300.0, 0.0],
            -290.0,
            0.6,
            None,
            1,
        );
    }
    world
}

#[test]
fn a_plastic_body_keeps_the_cpus_permanent_set_on_the_gpu() {
    let Some(gpu) = gpu() else { return };
    for in_room in [false, true] {
        let start = plastic2(in_room);
        let mut cpu = start.clone();
        let (read, _) = matches_the_cpu(&gpu, start);
        for _ in 0..200 {
            cpu.step().unwrap();
        }
        let c = cpu.bodies()[0].plastic_deformation();
        let g = read[0].plastic.unwrap();
        let id = glam::DMat2::IDENTITY;
        // The squash stayed in the body (a plastic state well away from the identity), and the
        // GPU's state is the CPU's.
        assert!(Dim2::dmat_max_abs(c - id) > 0.02, "{c:?}");
        assert!(Dim2::dmat_max_abs(g - c) < 1e-4, "{g:?} against {c:?}");
    }
}

/// Lattice regions (FastLSM): two towers of half-widths 1 and 3 pushed sideways at the top and
/// let go in a room with gravity.
fn regions2() -> World<Dim2> {
    let mut world = World::new(1.0 / 60.0).unwrap();
    for (k, width) in [1usize, 3].into_iter().enumerate() {
        let mut body = BodyBuilder::<Dim2>::builtin(Builtin::Rectangle {
            width: 5,
            height: 16,
        })
        .unwrap()
        .spacing(SPACING)
        .origin([-60.0 + 90.0 * k as f32, 34.0])
        .stiffness(0.6)
        .damping(0.03)
        .mode(Mode::Continuous)
        .build()
        .unwrap();
        body.set_regions(Some(width)).unwrap();
        let top = body.len() - 3;
        let falloff = softbody::Falloff::Gaussian { radius: 30.0 };
        body.drag(top, [8.0, 0.0].into(), falloff).unwrap();
        world.add(body);
    }
    room(
        &mut world,
        [-150.0, 0.0, 0.0],
        [150.0, 300.0, 0.0],
        -150.0,
        1.0,
        None,
        2,
    );
    world
}

/// A block with regions of half-width 2 alone (no world: the CPU steps it through the physical
/// step of an empty world), stretched and let go.
fn regions_alone() -> World<Dim2> {
    let mut world = World::new(1.0 / 60.0).unwrap();
    let mut body = BodyBuilder::<Dim2>::builtin(Builtin::Rectangle {
        width: 8,
        height: 6,
    })
    .unwrap()
    .spacing(SPACING)
    .stiffness(0.5)
    .damping(0.1)
    .mode(Mode::Continuous)
    .build()
    .unwrap();
    body.set_regions(Some(2)).unwrap();
    let c = body.centre_of_mass();
    let c = glam::Vec2::new(c.x as f32, c.y as f32);
    let stretched: Vec<_> = body
        .positions()
        .iter()
        .map(|&p| c + (p - c) * glam::Vec2::new(1.3, 0.8))
        .collect();
    body.set_positions(&stretched).unwrap();
    world.add(body);
    world
}

/// A 3D block with regions of half-width 1 on the floor of a room, pushed at a corner.
fn regions3() -> World<Dim3> {
    let mut world = World::new(1.0 / 60.0).unwrap();
    let mut body = BodyBuilder::<Dim3>::voxels(&VoxelBlueprint::cuboid(4, 6, 3).unwrap())
        .spacing(SPACING)
        .origin([0.0, 14.0, 0.0])
        .stiffness(0.5)
        .damping(0.05)
        .mode(Mode::Continuous)
        .build()
        .unwrap();
    body.set_regions(Some(1)).unwrap();
    let falloff = softbody::Falloff::Gaussian { radius: 8.0 };
    body.drag(body.len() - 1, [5.0, 0.0, 3.0].into(), falloff)
        .unwrap();
    world.add(body);
    room(
        &mut world,
        [-60.0, 0.0, -60.0],
        [60.0, 100.0, 60.0],
        -150.0,
        1.0,
        None,
        1,
    );
    world
}

#[test]
fn lattice_regions_match_the_cpu_after_200_steps() {
    let Some(gpu) = gpu() else { return };
    let start = regions2();
    let (read, _) = matches_the_cpu(&gpu, start.clone());
    // The towers bend back: from a lean of 8 units at the top to less than a quarter of it.
    for (g, b) in read.iter().zip(start.bodies()) {
        let top = b.len() - 3;
        let lean = |x: &[glam::Vec2]| x[top].x - x[2].x;
        assert!(lean(b.positions()) > 7.0);
        assert!(lean(&g.positions).abs() < 2.0, "{}", lean(&g.positions));
    }
    // Alone, a stretched block comes back to its rest shape's extent.
    let (read, _) = matches_the_cpu(&gpu, regions_alone());
    let xs = read[0].positions.iter().map(|p| p.x);
    let width = xs.clone().fold(f32::MIN, f32::max) - xs.fold(f32::MAX, f32::min);
    assert!((width - 7.0 * SPACING).abs() < 0.05 * SPACING, "{width}");
    matches_the_cpu(&gpu, regions3());
}

/// A plastic 3D block (linear goals, β 0.5) stretched along x and squashed across, dropped on the
/// floor of a room.
fn plastic3() -> World<Dim3> {
    let mut world = World::new(1.0 / 60.0).unwrap();
    let mut body = BodyBuilder::<Dim3>::voxels(&VoxelBlueprint::cuboid(6, 4, 4).unwrap())
        .spacing(SPACING)
        .origin([0.0, 20.0, 0.0])
        .stiffness(0.3)
        .damping(0.05)
        .deformation(Deformation::Linear { beta: 0.5 })
        .mode(Mode::Continuous)
        .build()
        .unwrap();
    body.set_plasticity(Some(softbody::Plasticity {
        yield_strain: 0.02,
        creep: 20.0,
        max: 0.8,
    }))
    .unwrap();
    let c = body.centre_of_mass();
    let c = glam::Vec3::new(c.x as f32, c.y as f32, c.z as f32);
    let across = 1.0 / 1.3f32.sqrt();
    let stretched: Vec<_> = body
        .positions()
        .iter()
        .map(|&p| c + (p - c) * glam::Vec3::new(1.3, across, across))
        .collect();
    body.set_positions(&stretched).unwrap();
    world.add(body);
    room(
        &mut world,
        [-60.0, 0.0, -60.0],
        [60.0, 100.0, 60.0],
        -290.0,
        0.6,
        None,
        1,
    );
    world
}

#[test]
fn a_plastic_3d_body_keeps_the_cpus_permanent_set_on_the_gpu() {
    let Some(gpu) = gpu() else { return };
    let start = plastic3();
    let mut cpu = start.clone();
    let (read, _) = matches_the_cpu(&gpu, start);
    for _ in 0..200 {
        cpu.step().unwrap();
    }
    let c = cpu.bodies()[0].plastic_deformation();
    let g = read[0].plastic.unwrap();
    assert!(
        Dim3::dmat_max_abs(c - glam::DMat3::IDENTITY) > 0.02,
        "{c:?}"
    );
    assert!(Dim3::dmat_max_abs(g - c) < 1e-4, "{g:?} against {c:?}");
    // Its volume is kept: the plastic state has unit determinant.
    assert!((g.determinant() - 1.0).abs() < 1e-4, "{}", g.determinant());
}
