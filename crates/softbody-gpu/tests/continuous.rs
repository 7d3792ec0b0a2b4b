//! The continuous mode on the GPU against the CPU's: the pose fitted every step (rigid, linear and
//! quadratic goals, 2D and 3D), the rigid motion kept, the same bits run to run, and what is refused.
//!
//! These run on whatever GPU wgpu finds, lavapipe (Vulkan on the CPU) where there is none; see
//! `common::gpu`.
#![allow(clippy::unwrap_used)]

use softbody::body::VoxelBlueprint;
use softbody::{
    BodyBuilder, Builtin, Deformation, Dim, Dim2, Dim3, Falloff, Mode, RotationEstimator, World,
};
use softbody_gpu::{GpuBody, GpuError, GpuWorld};

mod common;
use common::{farthest, gpu};

const SPACING: f32 = 6.0;

/// A 2D world of continuous bodies, each deformed by drags: rigid goals; linear goals (β 0.5),
/// thrown and spun; rigid goals with air drag and an acceleration of its own; quadratic goals
/// (β 0.5).
fn world2() -> World<Dim2> {
    let mut world = World::new(1.0 / 60.0).unwrap();
    let setups = [
        (Deformation::Rigid, 0.2, 0.05, 0.0),
        (Deformation::Linear { beta: 0.5 }, 0.4, 0.02, 0.0),
        (Deformation::Rigid, 0.1, 0.1, 0.5),
        (Deformation::Quadratic { beta: 0.5 }, 0.3, 0.05, 0.0),
    ];
    for (k, &(deformation, stiffness, damping, air_drag)) in setups.iter().enumerate() {
        let mut body = BodyBuilder::<Dim2>::builtin(Builtin::Rectangle {
            width: 30,
            height: 20,
        })
        .unwrap()
        .spacing(SPACING)
        .origin([250.0 * k as f32, 100.0])
        .stiffness(stiffness)
        .damping(damping)
        .deformation(deformation)
        .build()
        .unwrap();
        body.set_air_drag(air_drag).unwrap();
        body.set_mode(Mode::Continuous);
        let falloff = Falloff::InverseDistance { length: SPACING };
        body.drag(0, [-40.0, -30.0].into(), falloff).unwrap();
        body.drag(599, [25.0, 10.0].into(), falloff).unwrap();
        if k == 1 {
            // Thrown to the right and spun about its centre.
            let c = body.centre_of_mass();
            let v: Vec<_> = body
                .positions()
                .iter()
                .map(|&p| {
                    let r = p - glam::Vec2::new(c.x as f32, c.y as f32);
                    glam::Vec2::new(30.0, 5.0) + glam::Vec2::new(-r.y, r.x) * 0.8
                })
                .collect();
            body.set_velocities(&v).unwrap();
        }
        if k == 2 {
            body.set_acceleration([0.0, -40.0].into()).unwrap();
        }
        world.add(body);
    }
    world
}

/// A 3D block in the continuous mode with linear goals (β 0.3), squashed, thrown and spun about
/// a tilted axis; a rigid one beside it, squashed; and one with quadratic goals (β 0.4),
/// squashed (spun as well, it is as sensitive to rounding as the spun linear block: 3e-4 from
/// the CPU after 200 steps, as the first is at 2e-4).
fn world3() -> World<Dim3> {
    let mut world = World::new(1.0 / 60.0).unwrap();
    for (k, deformation) in [
        Deformation::Linear { beta: 0.3 },
        Deformation::Rigid,
        Deformation::Quadratic { beta: 0.4 },
    ]
    .into_iter()
    .enumerate()
    {
        let mut body = BodyBuilder::<Dim3>::voxels(&VoxelBlueprint::cuboid(10, 8, 6).unwrap())
            .spacing(2.0)
            .origin([40.0 * k as f32, 0.0, 0.0])
            .stiffness(0.2)
            .damping(0.05)
            .deformation(deformation)
            .build()
            .unwrap();
        body.set_mode(Mode::Continuous);
        body.drag(
            0,
            [-6.0, -3.0, 4.0].into(),
            Falloff::Gaussian { radius: 6.0 },
        )
        .unwrap();
        if k == 0 {
            let c = body.centre_of_mass();
            let c = glam::Vec3::new(c.x as f32, c.y as f32, c.z as f32);
            let axis = glam::Vec3::new(0.3, 1.0, 0.5).normalize() * 0.7;
            let v: Vec<_> = body
                .positions()
                .iter()
                .map(|&p| glam::Vec3::new(4.0, 1.0, -2.0) + axis.cross(p - c))
                .collect();
            body.set_velocities(&v).unwrap();
        }
        world.add(body);
    }
    world
}

/// Σ v over every particle of `body` (uniform masses).
fn momentum<D: Dim>(body: &GpuBody<D>) -> Vec<f64> {
    (0..D::N)
        .map(|k| {
            body.velocities
                .iter()
                .map(|&v| f64::from(D::component(v, k)))
                .sum()
        })
        .collect()
}

/// Each body's largest distance between particles of `a` and `b`.
fn distances<D: Dim>(a: &[Vec<D::Vector>], b: &World<D>) -> Vec<f32> {
    a.iter()
        .zip(b.bodies())
        .map(|(a, b)| {
            a.iter()
                .zip(b.positions())
                .map(|(&p, &q)| D::length_squared(p - q).sqrt())
                .fold(0.0, f32::max)
        })
        .collect()
}

/// `world` with every coordinate one unit in the last place larger.
fn nudged<D: Dim>(world: &World<D>) -> World<D> {
    let mut world = world.clone();
    for b in world.bodies_mut() {
        let p: Vec<D::Vector> = b
            .positions()
            .iter()
            .map(|&p| {
                let c: Vec<f32> = (0..D::N)
                    .map(|k| f32::from_bits(D::component(p, k).to_bits() + 1))
                    .collect();
                D::from_slice(&c)
            })
            .collect();
        b.set_positions(&p).unwrap();
    }
    world
}

/// After 200 steps every body on the GPU is within `1e-4 × spacing` of the CPU's, plus twice
/// what the CPU's own result moves when every starting coordinate is nudged by one unit in the
/// last place. A body thrown and spun far from the origin is sensitive at that level (its
/// orientation has no restoring force, and f32 positions near 500 are 6e-5 apart): there no
/// second implementation can come closer than the CPU comes to itself.
fn matches_after_200_steps<D: Dim>(world: World<D>, spacing: f32) {
    let Some(gpu) = gpu() else { return };
    let mut on_gpu = GpuWorld::upload(&gpu, &world).unwrap();
    let before = on_gpu.read().unwrap();
    let mut itself = nudged(&world);
    itself.step_many(200).unwrap();
    let mut cpu = world;
    cpu.step_many(200).unwrap();
    on_gpu.step_many(200);
    let read = on_gpu.read().unwrap();
    let sensitivity = distances(
        &itself
            .bodies()
            .iter()
            .map(|b| b.positions().to_vec())
            .collect::<Vec<_>>(),
        &cpu,
    );
    let gpu_positions: Vec<Vec<D::Vector>> = read.iter().map(|b| b.positions.clone()).collect();
    for (i, (far, own)) in distances(&gpu_positions, &cpu)
        .into_iter()
        .zip(sensitivity)
        .enumerate()
    {
        eprintln!(
            "body {i}: the GPU is {far:.2e} from the CPU, the CPU nudged {own:.2e} from itself"
        );
        assert!(
            far <= 1e-4 * spacing + 2.0 * own,
            "body {i}: the GPU is {far} from the CPU; the CPU nudged by one ulp {own}"
        );
    }
    assert!(farthest(&read, &cpu) <= 1e-2 * spacing);
    // The pose read back is the one fitted to the positions read back: the CPU's fit of its own
    // positions, the same rotation (in 3D, the quaternion on the same side).
    for (g, c) in read.iter().zip(cpu.bodies()) {
        let pose = g.pose.unwrap();
        let fit = c.clone().fit();
        let (a, b) = (
            D::rotation_components(pose.rotation),
            D::rotation_components(fit.rotation),
        );
        for (a, b) in a.iter().zip(&b) {
            assert!((a - b).abs() < 1e-4, "rotation {a} against the CPU's {b}");
        }
        for k in 0..D::N {
            let (p, q) = (D::dcomponent(pose.centre, k), D::dcomponent(fit.centre, k));
            assert!(
                (p - q).abs() < 1e-4 * f64::from(spacing),
                "centre {p} against {q}"
            );
        }
        assert_eq!(g.goals.len(), g.positions.len());
        // Quadratic goals: the same T̃ as the CPU's fit, every column.
        assert_eq!(pose.quadratic.is_some(), fit.quadratic.is_some());
        if let (Some(a), Some(b)) = (&pose.quadratic, &fit.quadratic) {
            assert_eq!((a.rows(), a.cols()), (b.rows(), b.cols()));
            for r in 0..a.rows() {
                for c in 0..a.cols() {
                    let (x, y) = (a.get(r, c), b.get(r, c));
                    assert!(
                        (x - y).abs() < 1e-3 * (1.0 + y.abs()),
                        "T̃[{r}][{c}] {x} against {y}"
                    );
                }
            }
        }
    }
    for ((g, c), b) in read.iter().zip(cpu.bodies()).zip(&before) {
        assert_eq!(g.state, c.state());
        // The bodies moved a good way: this is no comparison of bodies standing still.
        let moved = g
            .positions
            .iter()
            .zip(&b.positions)
            .map(|(&p, &q)| D::length_squared(p - q).sqrt())
            .fold(0.0, f32::max);
        assert!(moved > spacing, "moved {moved}");
        for (&a, &b) in g.velocities.iter().zip(c.velocities()) {
            assert!(D::length_squared(a - b).sqrt() <= 1e-3 * spacing * 60.0);
        }
    }
}

#[test]
fn continuous_2d_bodies_match_the_cpu_after_200_steps() {
    matches_after_200_steps(world2(), SPACING);
}

#[test]
fn continuous_3d_bodies_match_the_cpu_after_200_steps() {
    matches_after_200_steps(world3(), 2.0);
}

/// Body `i` of `world` keeps its momentum through 300 steps on the GPU, to 1e-4.
fn keeps_momentum<D: Dim>(gpu: &softbody_gpu::Gpu, world: &World<D>, i: usize) {
    let mut on_gpu = GpuWorld::upload(gpu, world).unwrap();
    let before = momentum(&on_gpu.read().unwrap()[i]);
    on_gpu.step_many(300);
    let after = momentum(&on_gpu.read().unwrap()[i]);
    let size = before.iter().map(|p| p.abs()).fold(0.0, f64::max);
    assert!(size > 1.0, "thrown: {before:?}");
    for (a, b) in before.iter().zip(&after) {
        assert!((a - b).abs() <= 1e-4 * size, "{before:?} became {after:?}");
    }
}

#[test]
fn a_thrown_body_keeps_its_momentum_on_the_gpu() {
    let Some(gpu) = gpu() else { return };
    // Body 1 of the 2D world and body 0 of the 3D one: no acceleration, no air drag.
    keeps_momentum(&gpu, &world2(), 1);
    keeps_momentum(&gpu, &world3(), 0);
}

#[test]
fn a_continuous_body_comes_back_to_its_rest_shape_on_the_gpu() {
    let Some(gpu) = gpu() else { return };
    let world = world2();
    let rest = world.bodies()[0].rest().clone();
    let mut on_gpu = GpuWorld::upload(&gpu, &world).unwrap();
    on_gpu.step_many(1500);
    let body = &on_gpu.read().unwrap()[0];
    // The distance of every pair of particles is the rest shape's: compare each particle's
    // offset from the centre, turned by the fitted angle, with its rest offset.
    let n = body.positions.len() as f32;
    let c = body.positions.iter().fold(glam::Vec2::ZERO, |a, &p| a + p) / n;
    let (mut dot, mut cross) = (0.0f32, 0.0f32);
    for (&p, &q) in body.positions.iter().zip(rest.offsets()) {
        let r = p - c;
        dot += r.dot(q);
        cross += q.perp_dot(r);
    }
    let angle = cross.atan2(dot);
    let turn = glam::Mat2::from_angle(angle);
    let worst = body
        .positions
        .iter()
        .zip(rest.offsets())
        .map(|(&p, &q)| (p - c - turn * q).length())
        .fold(0.0, f32::max);
    assert!(worst < 0.01 * SPACING, "{worst} from the rest shape");
    assert!(matches!(body.state, softbody::BodyState::AtRest { .. }));
}

#[test]
fn continuous_results_are_bit_identical_run_to_run() {
    let Some(gpu) = gpu() else { return };
    let run = || {
        let mut w = GpuWorld::upload(&gpu, &world3()).unwrap();
        w.step_many(123);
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
fn what_the_continuous_mode_does_not_run_on_the_gpu_yet_is_refused_by_name() {
    let Some(gpu) = gpu() else { return };
    let refused = |change: &dyn Fn(&mut softbody::Body<Dim2>), what: &str| {
        let mut world = world2();
        change(&mut world.bodies_mut()[2]);
        let e = GpuWorld::upload(&gpu, &world).unwrap_err();
        assert!(matches!(e, GpuError::Unsupported { .. }), "{e:?}");
        let e = e.to_string();
        assert!(e.contains(what) && e.contains("CPU backend"), "{e}");
    };
    refused(
        &|b| b.set_rotation_estimator(RotationEstimator::AverageAngle),
        "body 2's average-angle rotation",
    );
    refused(
        &|b| {
            b.pin(3, [0.0, 0.0].into()).unwrap();
        },
        "body 2's pinned particle",
    );
}
