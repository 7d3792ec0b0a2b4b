//! The coupling's physics: momentum through collisions, resting contact, attachments, every
//! shape, determinism.
#![allow(clippy::unwrap_used)]

use softbody::body::VoxelBlueprint;
use softbody::{BodyBuilder, Builtin, Mode, World};
use softbody_rapier::dim2::{self, Anchor, Coupled};
use softbody_rapier::dim3;

/// A continuous-mode jelly block of `w × h` particles centred on `origin`.
fn block(w: usize, h: usize, spacing: f32, origin: [f32; 2]) -> softbody::Body<softbody::Dim2> {
    BodyBuilder::builtin(Builtin::Rectangle {
        width: w,
        height: h,
    })
    .unwrap()
    .spacing(spacing)
    .origin(origin)
    .mode(Mode::Continuous)
    .stiffness(0.4)
    .damping(0.02)
    .build()
    .unwrap()
}

/// A 2D soft world with gravity `g` (downwards).
fn soft2(g: f32) -> World<softbody::Dim2> {
    let mut soft = World::new(1.0 / 60.0).unwrap();
    let mut s = soft.settings();
    s.gravity = [0.0, -g].into();
    s.friction = 0.5;
    soft.set_settings(s).unwrap();
    soft
}

fn lowest(positions: &[glam::Vec2]) -> f32 {
    positions.iter().map(|p| p.y).fold(f32::MAX, f32::min)
}

#[test]
fn momentum_is_kept_through_a_collision_without_gravity() {
    use dim2::rapier::prelude::*;
    let mut soft = soft2(0.0);
    let i = soft.add(block(8, 6, 1.0, [-8.0, 0.0]));
    soft.bodies_mut()[i]
        .set_velocities(&vec![glam::Vec2::new(8.0, 0.5); 48])
        .unwrap();
    let mut world = Coupled::new(soft);
    let r = world.rapier_mut();
    let crate_ = r
        .bodies
        .insert(RigidBodyBuilder::dynamic().translation(Vector::new(2.0, 0.0)));
    r.colliders.insert_with_parent(
        ColliderBuilder::cuboid(1.5, 1.5).density(4.0).friction(0.6),
        crate_,
        &mut r.bodies,
    );
    let before = world.momentum();
    let mut touched = 0;
    for _ in 0..180 {
        world.step().unwrap();
        touched += world.stats().contacts;
    }
    let after = world.momentum();
    assert!(touched > 0, "the block hit the crate: {touched} contacts");
    let v = world.rapier().bodies[crate_].linvel();
    assert!(v.x > 1.0, "the crate was pushed: {v:?}");
    let scale = (before[0].powi(2) + before[1].powi(2)).sqrt();
    for k in 0..2 {
        let err = (after[k] - before[k]).abs() / scale;
        assert!(
            err < 1e-4,
            "momentum {k}: {} → {} ({err:e} relative)",
            before[k],
            after[k]
        );
    }
}

#[test]
fn a_box_on_a_soft_block_settles_without_sinking_in() {
    use dim2::rapier::prelude::*;
    let mut soft = soft2(100.0);
    let mut s = soft.settings();
    s.bounds = Some(softbody::Bounds::new([-40.0, 0.0].into(), [40.0, 60.0].into()).unwrap());
    soft.set_settings(s).unwrap();
    // A block 16 wide and 6 high (its top particles at y = 5.5) on the floor.
    soft.add(block(16, 6, 1.0, [0.0, 3.0]));
    let mut world = Coupled::new(soft);
    world.mirror_surfaces(true);
    let r = world.rapier_mut();
    let b = r
        .bodies
        .insert(RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 9.0)));
    r.colliders.insert_with_parent(
        ColliderBuilder::cuboid(3.0, 1.5).density(0.5),
        b,
        &mut r.bodies,
    );
    for _ in 0..400 {
        world.step().unwrap();
    }
    let rb = &world.rapier().bodies[b];
    let bottom = rb.translation().y - 1.5;
    let top = world.soft().bodies()[0]
        .positions()
        .iter()
        .map(|p| p.y)
        .fold(f32::MIN, f32::max);
    assert!(rb.linvel().length() < 0.5, "settled: {:?}", rb.linvel());
    // The box rests on the block's top layer: above the particles' centres, no deeper than a
    // particle's radius into them.
    let radius = world.soft().bodies()[0].collision_radius();
    assert!(
        bottom > top - radius - 0.1,
        "not sunk in: box bottom {bottom}, block top {top}"
    );
    assert!(
        bottom < top + radius + 0.2,
        "resting on the block: bottom {bottom}, top {top}"
    );
    // The block carries the box: squashed a little, not flattened.
    assert!(top > 4.5, "block top {top}");
}

#[test]
fn a_heavy_ball_dropped_on_a_soft_cushion_rests_on_top_3d() {
    use dim3::rapier::prelude::*;
    let mut soft = World::<softbody::Dim3>::new(1.0 / 60.0).unwrap();
    let mut s = soft.settings();
    s.gravity = [0.0, -100.0, 0.0].into();
    s.friction = 0.5;
    s.bounds =
        Some(softbody::Bounds::new([-20.0, 0.0, -20.0].into(), [20.0, 60.0, 20.0].into()).unwrap());
    soft.set_settings(s).unwrap();
    let cushion = BodyBuilder::voxels(&VoxelBlueprint::cuboid(10, 4, 10).unwrap())
        .spacing(1.0)
        .origin([0.0, 2.0, 0.0])
        .mode(Mode::Continuous)
        .stiffness(0.5)
        .damping(0.05)
        .build()
        .unwrap();
    soft.add(cushion);
    let mut world = dim3::Coupled::new(soft);
    world.mirror_surfaces(true);
    let r = world.rapier_mut();
    let ball = r
        .bodies
        .insert(RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 12.0, 0.0)));
    r.colliders
        .insert_with_parent(ColliderBuilder::ball(2.0).density(1.0), ball, &mut r.bodies);
    let mass = r.bodies[ball].mass();
    assert!(
        mass > 30.0,
        "the ball weighs 30 particles of the cushion: {mass}"
    );
    for _ in 0..360 {
        world.step().unwrap();
    }
    let rb = &world.rapier().bodies[ball];
    let c = rb.translation();
    let top = world.soft().bodies()[0]
        .positions()
        .iter()
        .map(|p| p.y)
        .fold(f32::MIN, f32::max);
    assert!(rb.linvel().length() < 0.5, "at rest: {:?}", rb.linvel());
    assert!(
        c.y - 2.0 > 0.5 + 0.5,
        "on the cushion, not through it to the floor: {c:?}"
    );
    assert!(
        c.y - 2.0 < top + 1.0,
        "sitting in or on the cushion: {c:?}, top {top}"
    );
    assert!(c.x.abs() < 1.5 && c.z.abs() < 1.5, "stayed over it: {c:?}");
}

#[test]
fn an_attached_body_follows_its_rigid_body_and_pulls_it() {
    use dim2::rapier::prelude::*;
    let mut soft = soft2(0.0);
    let i = soft.add(block(6, 6, 1.0, [0.0, -5.5]));
    let mut world = Coupled::new(soft);
    let r = world.rapier_mut();
    let arm = r
        .bodies
        .insert(RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0)));
    r.colliders.insert_with_parent(
        ColliderBuilder::cuboid(3.0, 0.5)
            .density(2.0)
            .collision_groups(InteractionGroups::none()),
        arm,
        &mut r.bodies,
    );
    let big = r.bodies[arm].mass();
    // The block's top row (y = −3) held to the arm.
    world
        .attach(i, glam::Vec2::new(0.0, -3.0), 2.6, Anchor::Rigid(arm), 0.5)
        .unwrap();
    assert!(world.attachments()[0].len() >= 6);
    // The arm is kicked sideways; the block must come along and hold it back.
    world.rapier_mut().bodies[arm].set_linvel(Vector::new(6.0, 0.0), true);
    let start = world.soft().bodies()[0].centre_of_mass();
    let before = world.momentum();
    let gap = |w: &Coupled| {
        let c = w.soft().bodies()[0].centre_of_mass();
        let a = w.rapier().bodies[arm].translation();
        glam::Vec2::new(c.x as f32 - a.x, c.y as f32 - a.y).length()
    };
    let first = gap(&world);
    for _ in 0..240 {
        world.step().unwrap();
        let g = gap(&world);
        assert!((g - first).abs() < 1.5, "held together: {g} from {first}");
    }
    let after = world.momentum();
    assert!(
        (after[0] - before[0]).abs() < 1e-4 * before[0],
        "{before:?} → {after:?}"
    );
    // The block was dragged along, the arm held back: the pair moves on at the shared velocity
    // (swinging about it).
    let moved = (world.soft().bodies()[0].centre_of_mass() - start).x;
    let shared = 6.0 * f64::from(big) / (f64::from(big) + 36.0);
    assert!(
        moved > 0.5 * shared * 4.0,
        "the block follows the arm: moved {moved}"
    );
    let v = world.rapier().bodies[arm].linvel().length();
    assert!(v < 4.0, "the block pulls the arm back: {v}");
}

#[test]
fn a_hanging_body_pulls_a_balanced_arm_down() {
    use dim2::rapier::prelude::*;
    // A rigid arm hinged at its middle, balanced; a block hanging from its right end.
    let run = |with_block: bool| {
        let mut soft = soft2(50.0);
        let i = soft.add(block(4, 4, 1.0, [4.0, -3.0]));
        let mut world = Coupled::new(soft);
        let r = world.rapier_mut();
        let pivot = r.bodies.insert(RigidBodyBuilder::fixed());
        let arm = r.bodies.insert(RigidBodyBuilder::dynamic());
        r.colliders.insert_with_parent(
            ColliderBuilder::cuboid(4.0, 0.25)
                .density(1.0)
                .collision_groups(InteractionGroups::none()),
            arm,
            &mut r.bodies,
        );
        r.impulse_joints
            .insert(pivot, arm, RevoluteJointBuilder::new(), true);
        if with_block {
            world
                .attach(i, glam::Vec2::new(4.0, -1.5), 1.6, Anchor::Rigid(arm), 1.0)
                .unwrap();
        } else {
            world.soft_mut().remove(i);
        }
        for _ in 0..40 {
            world.step().unwrap();
        }
        let angle = world.rapier().bodies[arm].rotation().angle();
        (angle, world, arm)
    };
    let (alone, _, _) = run(false);
    assert!(alone.abs() < 1e-3, "balanced alone: {alone}");
    let (loaded, world, arm) = run(true);
    assert!(
        loaded < -0.2,
        "the block pulls the arm's right end down: {loaded}"
    );
    // And the block came down with the arm's end, hanging below it.
    let end = world.rapier().bodies[arm]
        .position()
        .transform_point(dim2::rapier::math::Vector::new(4.0, 0.0));
    let c = world.soft().bodies()[0].centre_of_mass();
    let gap = glam::Vec2::new(c.x as f32 - end.x, c.y as f32 - end.y).length();
    assert!(
        gap < 3.5 && (c.y as f32) < end.y,
        "hanging from the arm: {c:?}, end {end:?}"
    );
}

#[test]
fn particles_meet_every_shape_parry_has() {
    use dim2::rapier::prelude::*;
    let shapes: Vec<(&str, ColliderBuilder)> = vec![
        ("ball", ColliderBuilder::ball(6.0)),
        ("cuboid", ColliderBuilder::cuboid(8.0, 3.0)),
        ("capsule", ColliderBuilder::capsule_x(5.0, 3.0)),
        (
            "convex",
            ColliderBuilder::convex_hull(&[
                Vector::new(-8.0, -3.0),
                Vector::new(8.0, -3.0),
                Vector::new(0.0, 3.0),
            ])
            .unwrap(),
        ),
        (
            "polyline",
            ColliderBuilder::polyline(vec![Vector::new(-9.0, 3.0), Vector::new(9.0, 3.0)], None),
        ),
        (
            "heightfield",
            ColliderBuilder::heightfield(vec![3.0, 3.0, 3.0, 3.0], Vector::new(18.0, 1.0)),
        ),
    ];
    for (name, shape) in shapes {
        let mut soft = soft2(60.0);
        soft.add(block(4, 3, 1.0, [0.0, 9.0]));
        let mut world = Coupled::new(soft);
        let r = world.rapier_mut();
        r.colliders.insert(shape);
        for _ in 0..180 {
            world.step().unwrap();
        }
        let low = lowest(world.soft().bodies()[0].positions());
        assert!(
            low > 2.0,
            "{name}: the block rests on it, not through it: {low}"
        );
        assert!(low < 12.0, "{name}: the block fell onto it: {low}");
    }
}

#[test]
fn a_3d_body_rests_on_a_triangle_mesh() {
    use dim3::rapier::prelude::*;
    let mut soft = World::<softbody::Dim3>::new(1.0 / 60.0).unwrap();
    let mut s = soft.settings();
    s.gravity = [0.0, -60.0, 0.0].into();
    soft.set_settings(s).unwrap();
    let body = BodyBuilder::voxels(&VoxelBlueprint::cuboid(3, 3, 3).unwrap())
        .spacing(1.0)
        .origin([0.0, 6.0, 0.0])
        .mode(Mode::Continuous)
        .stiffness(0.4)
        .build()
        .unwrap();
    soft.add(body);
    let mut world = dim3::Coupled::new(soft);
    let v = |x: f32, z: f32| Vector::new(x, 0.0, z);
    let ground = ColliderBuilder::trimesh(
        vec![
            v(-10.0, -10.0),
            v(10.0, -10.0),
            v(10.0, 10.0),
            v(-10.0, 10.0),
        ],
        vec![[0, 2, 1], [0, 3, 2]],
    )
    .unwrap();
    world.rapier_mut().colliders.insert(ground);
    for _ in 0..150 {
        world.step().unwrap();
    }
    let low = world.soft().bodies()[0]
        .positions()
        .iter()
        .map(|p| p.y)
        .fold(f32::MAX, f32::min);
    assert!(low > 0.0 && low < 1.0, "on the mesh: {low}");
}

/// A pile of soft blocks and rigid boxes and balls: every bit of both worlds after `steps`.
fn pile(steps: usize) -> (Vec<u32>, Vec<u32>) {
    use dim2::rapier::prelude::*;
    let mut soft = soft2(80.0);
    let mut s = soft.settings();
    s.bounds = Some(softbody::Bounds::new([-80.0, 0.0].into(), [80.0, 200.0].into()).unwrap());
    s.particle_collisions = true;
    soft.set_settings(s).unwrap();
    for k in 0..8 {
        soft.add(block(
            64,
            64,
            0.25,
            [-70.0 + 20.0 * k as f32, 10.0 + 3.0 * (k % 2) as f32],
        ));
    }
    let mut world = Coupled::new(soft);
    world.mirror_surfaces(true);
    let r = world.rapier_mut();
    for k in 0..12 {
        let b = r.bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(-70.0 + 12.0 * k as f32, 21.0 + 0.5 * k as f32))
                .rotation(0.3 * k as f32),
        );
        let shape = if k % 2 == 0 {
            ColliderBuilder::cuboid(2.0, 1.5)
        } else {
            ColliderBuilder::ball(2.0)
        };
        r.colliders.insert_with_parent(shape, b, &mut r.bodies);
    }
    let mut contacts = 0;
    for _ in 0..steps {
        world.step().unwrap();
        contacts += world.stats().contacts;
    }
    assert!(contacts > 0, "rigid bodies landed on the blocks");
    let soft_bits = world
        .soft()
        .bodies()
        .iter()
        .flat_map(|b| b.positions().iter().chain(b.velocities()))
        .flat_map(|p| [p.x.to_bits(), p.y.to_bits()])
        .collect();
    let rigid_bits = world
        .rapier()
        .bodies
        .iter()
        .flat_map(|(_, rb)| {
            let t = rb.translation();
            let v = rb.linvel();
            [t.x, t.y, rb.rotation().angle(), v.x, v.y, rb.angvel()].map(f32::to_bits)
        })
        .collect();
    (soft_bits, rigid_bits)
}

#[test]
fn results_are_bit_identical_run_to_run_and_for_any_thread_count() {
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    let one = pool(1).install(|| pile(30));
    let two = pool(2).install(|| pile(30));
    let again = pool(2).install(|| pile(30));
    // Positions and velocities, 2 components each: at least 32 768 particles, so the search for
    // contacts runs on the thread pool.
    assert!(
        one.0.len() / 4 >= 32_768,
        "the parallel search runs: {}",
        one.0.len() / 4
    );
    assert_eq!(one, two, "1 and 2 threads");
    assert_eq!(two, again, "run to run");
}

#[test]
fn attachments_refuse_what_cannot_be_held() {
    use dim2::rapier::prelude::*;
    use softbody_rapier::CouplingError;
    let mut soft = soft2(0.0);
    soft.add(block(3, 3, 1.0, [0.0, 0.0]));
    let mut world = Coupled::new(soft);
    let p = glam::Vec2::new(1.0, 1.0);
    assert_eq!(
        world.attach(5, p, 1.0, Anchor::Fixed, 0.5),
        Err(CouplingError::NoBody(5))
    );
    assert!(matches!(
        world.attach(0, p, 1.0, Anchor::Fixed, 1.5),
        Err(CouplingError::Invalid { .. })
    ));
    assert!(matches!(
        world.attach(0, p, f32::NAN, Anchor::Fixed, 0.5),
        Err(CouplingError::Invalid { .. })
    ));
    assert!(matches!(
        world.attach(0, glam::Vec2::new(50.0, 0.0), 1.0, Anchor::Fixed, 0.5),
        Err(CouplingError::NoParticles { .. })
    ));
    let gone = world
        .rapier_mut()
        .bodies
        .insert(RigidBodyBuilder::dynamic());
    let r = world.rapier_mut();
    r.bodies.remove(
        gone,
        &mut r.islands,
        &mut r.colliders,
        &mut r.impulse_joints,
        &mut r.multibody_joints,
        &mut r.soft_bodies,
        true,
    );
    assert!(matches!(
        world.attach(0, p, 1.0, Anchor::Rigid(gone), 0.5),
        Err(CouplingError::NoRigidBody(..))
    ));
    assert!(world.attachments().is_empty(), "nothing was made");
    // A fixed pin holds its particles where they were against gravity.
    let mut s = world.soft().settings();
    s.gravity = [0.0, -50.0].into();
    world.soft_mut().set_settings(s).unwrap();
    // The top-right particle, at (1, 1).
    let pin = glam::Vec2::new(1.0, 1.0);
    let k = world.soft().bodies()[0]
        .positions()
        .iter()
        .position(|p| (*p - pin).length() < 1e-4);
    let k = k.unwrap();
    world.attach(0, pin, 0.1, Anchor::Fixed, 1.0).unwrap();
    assert_eq!(world.attachments()[0].len(), 1);
    for _ in 0..120 {
        world.step().unwrap();
    }
    let body = &world.soft().bodies()[0];
    let held = body.positions()[k];
    // Held (the pull acts before the shape's own pull, so a loaded particle yields a little, as
    // from a stiff spring).
    assert!((held - pin).length() < 0.25, "pinned: {held:?}");
    assert!(
        body.centre_of_mass().y < -0.5,
        "the rest hangs from it: {:?}",
        body.centre_of_mass()
    );
}

/// A box of `half` at `at` in a coupling, through the generic interface, with `density`.
fn described_box<C: softbody_rapier::CouplingOf<D>, D: softbody::Dim>(
    c: &mut C,
    kind: softbody_rapier::RigidKind,
    half: &[f32],
    at: &[f32],
    density: f32,
) -> usize {
    let mut desc = softbody_rapier::RigidBodyDesc::new(
        kind,
        softbody_rapier::RigidShape::Cuboid {
            half: half.to_vec(),
        },
        half.len(),
    );
    desc.position = at.to_vec();
    desc.density = Some(density);
    c.add_rigid(&desc).unwrap()
}

#[test]
fn a_held_box_follows_the_pointer_and_pushes_a_jelly() {
    use softbody_rapier::{CouplingOf, RigidKind};
    let mut soft = soft2(9.81);
    // Firm enough for the box's fastest swings, which the world takes in up to 8 substeps: the
    // stiffness is per 1/60 s, so each substep closes less of the gap than a step does.
    let mut firm = block(6, 6, 0.5, [4.0, 1.5]);
    firm.set_stiffness(0.8).unwrap();
    let jelly = soft.add(firm);
    let floor = softbody::world::Obstacle::new(
        softbody::world::Shape::Cuboid {
            half: [50.0, 1.0].into(),
        },
        [0.0, -1.0].into(),
    )
    .unwrap();
    soft.add_obstacle(floor);
    let mut c = dim2::Coupling::default();
    c.mirror(&soft, true);
    let b = described_box(&mut c, RigidKind::Dynamic, &[0.5, 0.5], &[0.0, 0.5], 2.0);
    for _ in 0..30 {
        c.step(&mut soft).unwrap();
    }
    // Picked by a point inside it, and by one near it within the radius only.
    let inside = c.rigid_state(b).unwrap().position;
    let at = glam::Vec2::new(inside[0] + 0.4, inside[1] + 0.4);
    let (picked, grip) = c.pick_rigid(at, glam::Vec2::ZERO, 0.0).unwrap();
    assert_eq!((picked, grip), (b, at));
    let beside = glam::Vec2::new(inside[0], inside[1] + 0.8);
    assert!(c.pick_rigid(beside, glam::Vec2::ZERO, 0.1).is_none());
    assert_eq!(
        c.pick_rigid(beside, glam::Vec2::ZERO, 0.4).map(|p| p.0),
        Some(b)
    );
    // Held by a corner and lifted: the corner comes to the pointer and stays there against
    // gravity.
    c.hold_rigid(b, at).unwrap();
    let target = glam::Vec2::new(at.x, at.y + 2.0);
    c.drag_rigid(target);
    for _ in 0..120 {
        c.step(&mut soft).unwrap();
    }
    let (held, point, to) = c.held_rigid().unwrap();
    assert_eq!((held, to), (b, target));
    assert!((point - target).length() < 0.02, "{point} → {target}");
    // Swung into the jelly: the jelly is pushed right and kept out of the box.
    let before = soft.bodies()[jelly].centre_of_mass().x;
    c.drag_rigid(glam::Vec2::new(4.0, 1.5));
    for _ in 0..60 {
        c.step(&mut soft).unwrap();
        let s = c.rigid_state(b).unwrap();
        let (centre, turn) = (glam::Vec2::new(s.position[0], s.position[1]), s.rotation[0]);
        for &p in soft.bodies()[jelly].positions() {
            let local = glam::Vec2::from_angle(-turn).rotate(p - centre);
            assert!(
                local.abs().max_element() > 0.4,
                "a particle at {p} is deep in the box at {centre}"
            );
        }
    }
    let after = soft.bodies()[jelly].centre_of_mass().x;
    assert!(
        after > before + 0.1,
        "the jelly moved from {before} to {after}"
    );
    // Let go, it falls back to the floor and rests.
    c.let_go_rigid();
    assert!(c.held_rigid().is_none());
    for _ in 0..240 {
        c.step(&mut soft).unwrap();
    }
    let y = c.rigid_state(b).unwrap().position[1];
    assert!((y - 0.5).abs() < 0.05, "rests at {y}");
}

#[test]
fn a_ray_picks_the_nearest_body_and_fixed_bodies_are_not_held_3d() {
    use softbody_rapier::{CouplingOf, RigidKind};
    let mut c = dim3::Coupling::default();
    let near = described_box(&mut c, RigidKind::Dynamic, &[1.0; 3], &[0.0, 0.0, 0.0], 1.0);
    let far = described_box(&mut c, RigidKind::Fixed, &[1.0; 3], &[0.0, 0.0, -5.0], 1.0);
    let eye = glam::Vec3::new(0.2, 0.1, 10.0);
    let (picked, at) = c.pick_rigid(eye, glam::Vec3::NEG_Z, 0.0).unwrap();
    assert_eq!(picked, near);
    assert!(
        (at - glam::Vec3::new(0.2, 0.1, 1.0)).length() < 1e-4,
        "{at}"
    );
    let behind = glam::Vec3::new(0.0, 0.0, -10.0);
    let (picked, at) = c.pick_rigid(behind, glam::Vec3::Z, 0.0).unwrap();
    assert_eq!(picked, far);
    assert!((at.z + 6.0).abs() < 1e-4, "{at}");
    assert!(c.pick_rigid(eye, glam::Vec3::X, 0.0).is_none());
    let refused = c.hold_rigid(far, at).unwrap_err().to_string();
    assert!(refused.contains("fixed"), "{refused}");
    assert!(c.hold_rigid(near, glam::Vec3::NAN).is_err());
    assert!(c.hold_rigid(7, glam::Vec3::ZERO).is_err());
    assert!(c.held_rigid().is_none());
}

#[test]
fn density_and_friction_change_a_body_and_removal_takes_its_attachments() {
    use softbody_rapier::{CouplingOf, RigidKind};
    let mut soft = soft2(0.0);
    soft.add(block(4, 4, 0.5, [0.0, 0.0]));
    let mut c = dim2::Coupling::default();
    let b = described_box(&mut c, RigidKind::Dynamic, &[0.5, 0.5], &[0.0, 3.0], 2.0);
    let other = described_box(&mut c, RigidKind::Dynamic, &[0.5, 0.5], &[5.0, 3.0], 2.0);
    c.step(&mut soft).unwrap();
    let mass = |c: &dim2::Coupling, i: usize| c.rapier().bodies[c.described()[i]].mass();
    assert!((mass(&c, b) - 2.0).abs() < 1e-4);
    c.set_rigid_material(b, Some(6.0), Some(0.9)).unwrap();
    c.step(&mut soft).unwrap();
    assert!((mass(&c, b) - 6.0).abs() < 1e-4, "{}", mass(&c, b));
    let co = c.rapier().bodies[c.described()[b]].colliders()[0];
    assert_eq!(c.rapier().colliders[co].friction(), 0.9);
    // Bad values are refused and change nothing.
    assert!(c.set_rigid_material(b, Some(-1.0), Some(0.1)).is_err());
    assert!(c.set_rigid_material(b, None, Some(f32::NAN)).is_err());
    assert_eq!(c.rapier().colliders[co].friction(), 0.9);
    assert!(c.set_rigid_material(9, Some(1.0), None).is_err());
    c.attach_to(&soft, 0, glam::Vec2::new(0.0, 0.75), 0.3, Some(b), 0.5)
        .unwrap();
    c.hold_rigid(b, glam::Vec2::new(0.0, 3.0)).unwrap();
    assert_eq!(c.attachments().len(), 1);
    assert!(c.remove_rigid(b));
    assert!(!c.remove_rigid(5));
    assert_eq!(c.attachments().len(), 0);
    assert!(c.held_rigid().is_none());
    assert_eq!(c.rigid_count(), 1);
    assert_eq!(c.rigid_state(0).unwrap().position, vec![5.0, 3.0]);
    let _ = other;
    c.step(&mut soft).unwrap();
}
