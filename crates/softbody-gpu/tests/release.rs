//! The release mode on the GPU against the CPU's: the same bodies after 200 steps (to 1e-4 of a
//! spacing), the same rest step (within one), the same bits run to run, and what is refused.
//!
//! These run on whatever GPU wgpu finds, lavapipe (Vulkan on the CPU) where there is none. With no
//! adapter at all they say so and pass, unless `SOFTBODY_REQUIRE_GPU` is set (as `.ci/run` sets it,
//! having installed lavapipe), when that is a failure.
#![allow(clippy::unwrap_used)]

use softbody::body::VoxelBlueprint;
use softbody::{BodyBuilder, BodyState, Builtin, Dim, Dim2, Dim3, Falloff, World};
use softbody_gpu::{Gpu, GpuBody, GpuError, GpuWorld};

mod common;
use common::{farthest, gpu};

/// A 2D world of two released bodies of different stiffness and damping, deformed by drags, and
/// a third left deforming (never released).
fn world2() -> World<Dim2> {
    let mut world = World::new(1.0 / 60.0).unwrap();
    for (k, (stiffness, damping)) in [(0.1, 0.1), (0.4, 0.02), (0.2, 0.05)].iter().enumerate() {
        let mut body = BodyBuilder::<Dim2>::builtin(Builtin::Rectangle {
            width: 30,
            height: 20,
        })
        .unwrap()
        .spacing(6.0)
        .origin([250.0 * k as f32, 100.0])
        .stiffness(*stiffness)
        .damping(*damping)
        .build()
        .unwrap();
        let falloff = Falloff::InverseDistance { length: 6.0 };
        body.drag(0, [-40.0, -30.0].into(), falloff).unwrap();
        body.drag(599, [25.0, 10.0].into(), falloff).unwrap();
        if k < 2 {
            body.release();
        }
        world.add(body);
    }
    world
}

/// A 3D cube, squashed and released.
fn world3() -> World<Dim3> {
    let mut world = World::new(1.0 / 60.0).unwrap();
    let mut body = BodyBuilder::<Dim3>::voxels(&VoxelBlueprint::cuboid(10, 8, 6).unwrap())
        .spacing(2.0)
        .stiffness(0.2)
        .damping(0.05)
        .build()
        .unwrap();
    body.drag(
        0,
        [-6.0, -3.0, 4.0].into(),
        Falloff::Gaussian { radius: 6.0 },
    )
    .unwrap();
    body.release();
    world.add(body);
    world
}

fn matches_after_200_steps<D: Dim>(gpu: &Gpu, world: World<D>, spacing: f32) {
    let mut on_gpu = GpuWorld::upload(gpu, &world).unwrap();
    let before: Vec<Vec<D::Vector>> = world
        .bodies()
        .iter()
        .map(|b| b.positions().to_vec())
        .collect();
    let mut cpu = world;
    cpu.step_many(200).unwrap();
    on_gpu.step_many(200);
    let read = on_gpu.read().unwrap();
    assert_eq!(read.len(), cpu.bodies().len());
    let far = farthest(&read, &cpu);
    assert!(far <= 1e-4 * spacing, "the GPU is {far} from the CPU");
    for ((g, c), before) in read.iter().zip(cpu.bodies()).zip(&before) {
        assert_eq!(g.state, c.state());
        // The bodies moved (the comparison is not of bodies standing still), except the one
        // never released.
        let moved = g
            .positions
            .iter()
            .zip(before)
            .map(|(&a, &b)| D::length_squared(a - b).sqrt())
            .fold(0.0, f32::max);
        if c.state() == BodyState::Deforming {
            assert_eq!(moved, 0.0);
        } else {
            assert!(moved > 10.0 * spacing * 1e-2, "moved {moved}");
        }
        for (&a, &b) in g.velocities.iter().zip(c.velocities()) {
            assert!(D::length_squared(a - b).sqrt() <= 1e-3 * spacing * 60.0);
        }
    }
}

#[test]
fn released_2d_bodies_match_the_cpu_after_200_steps() {
    let Some(gpu) = gpu() else { return };
    matches_after_200_steps(&gpu, world2(), 6.0);
}

#[test]
fn a_released_3d_body_matches_the_cpu_after_200_steps() {
    let Some(gpu) = gpu() else { return };
    matches_after_200_steps(&gpu, world3(), 2.0);
}

/// The step `world`'s body `i` comes to rest at on the CPU.
fn cpu_rest_step<D: Dim>(mut world: World<D>, i: usize) -> u64 {
    for _ in 0..100_000 {
        world.step().unwrap();
        if let BodyState::AtRest { step } = world.bodies()[i].state() {
            return step;
        }
    }
    let b = &world.bodies()[i];
    panic!(
        "never at rest: {:?}, goal distance {}, speed {}",
        b.state(),
        b.max_goal_distance(),
        b.max_speed()
    );
}

fn rests_within_a_step_of_the_cpu<D: Dim>(gpu: &Gpu, world: World<D>, i: usize) {
    let expected = cpu_rest_step(world.clone(), i);
    let mut on_gpu = GpuWorld::upload(gpu, &world).unwrap();
    on_gpu.step_many(expected + 20);
    let read = on_gpu.read().unwrap();
    let BodyState::AtRest { step } = read[i].state else {
        panic!(
            "not at rest after {} steps: {:?}",
            expected + 20,
            read[i].state
        );
    };
    assert!(
        step.abs_diff(expected) <= 1,
        "at rest at {step}, the CPU at {expected}"
    );
    // A body at rest stops, and stays where it stopped.
    assert!(
        read[i]
            .velocities
            .iter()
            .all(|&v| D::length_squared(v) == 0.0)
    );
    on_gpu.step_many(10);
    assert_eq!(on_gpu.read().unwrap()[i].positions, read[i].positions);
}

#[test]
fn the_release_mode_comes_to_rest_within_one_step_of_the_cpus() {
    let Some(gpu) = gpu() else { return };
    // Body 0 (α 0.1, δ 0.1); body 1 (α 0.4, δ 0.02, 250 units from the origin) does not come to
    // rest on the CPU either: rounding at its coordinates keeps the lightly damped settle ringing
    // just above the speed tolerance.
    rests_within_a_step_of_the_cpu(&gpu, world2(), 0);
    rests_within_a_step_of_the_cpu(&gpu, world3(), 0);
}

#[test]
fn results_are_bit_identical_run_to_run() {
    let Some(gpu) = gpu() else { return };
    let run = || {
        let mut w = GpuWorld::upload(&gpu, &world2()).unwrap();
        w.step_many(150);
        w.step_many(157);
        w.read().unwrap()
    };
    let (a, b) = (run(), run());
    let bits = |r: &[GpuBody<Dim2>]| -> Vec<u32> {
        r.iter()
            .flat_map(|b| b.positions.iter().chain(&b.velocities))
            .flat_map(|v| [v.x.to_bits(), v.y.to_bits()])
            .collect()
    };
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(
        a.iter().map(|b| b.state).collect::<Vec<_>>(),
        b.iter().map(|b| b.state).collect::<Vec<_>>()
    );
}

#[test]
fn what_the_gpu_does_not_run_yet_is_refused_by_name() {
    let Some(gpu) = gpu() else { return };
    let mut world = world2();
    world.bodies_mut()[1].pin(3, [0.0, 0.0].into()).unwrap();
    let e = GpuWorld::upload(&gpu, &world).unwrap_err();
    assert!(matches!(e, GpuError::Unsupported { .. }), "{e:?}");
    assert!(e.to_string().contains("body 1's pinned particle"), "{e}");
    let mut world = world2();
    let mut s = world.settings();
    s.particle_collisions = true;
    world.set_settings(s).unwrap();
    let e = GpuWorld::upload(&gpu, &world).unwrap_err().to_string();
    assert!(
        e.contains("collisions between particles") && e.contains("CPU backend"),
        "{e}"
    );
    // Gravity leaves release-mode bodies alone, on the GPU as on the CPU.
    let mut world = world2();
    let mut s = world.settings();
    s.gravity = [0.0, -9.81].into();
    world.set_settings(s).unwrap();
    let mut falling = GpuWorld::upload(&gpu, &world).unwrap();
    let mut plain = GpuWorld::upload(&gpu, &world2()).unwrap();
    falling.step_many(50);
    plain.step_many(50);
    assert_eq!(falling.read().unwrap(), plain.read().unwrap());
    // An empty world is no error: nothing to step.
    let empty = World::<Dim2>::new(1.0 / 60.0).unwrap();
    let mut w = GpuWorld::upload(&gpu, &empty).unwrap();
    w.step_many(5);
    assert!(w.read().unwrap().is_empty());
    assert_eq!(w.steps(), 5);
}

#[test]
fn timed_steps_are_the_same_steps_and_report_the_gpus_time() {
    let Some(gpu) = gpu() else { return };
    let mut plain = GpuWorld::upload(&gpu, &world2()).unwrap();
    let mut timed = GpuWorld::upload(&gpu, &world2()).unwrap();
    plain.step_many(300);
    let seconds = timed.step_many_timed(300).unwrap();
    assert_eq!(timed.steps(), 300);
    assert_eq!(plain.read().unwrap(), timed.read().unwrap());
    match seconds {
        Some(s) => {
            assert!(gpu.has_timestamps());
            assert!(s > 0.0 && s < 60.0, "{s} s");
        }
        None => assert!(!gpu.has_timestamps()),
    }
}
