//! Fracture, cuts and pieces, measured from outside: bodies that break past their limits, cuts
//! that split them where they cross, and pieces that are bodies of their own.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

use glam::{Vec2, Vec3};
use softbody::fracture::{Cut, Fracture};
use softbody::world::{Bounds, Motion, Obstacle, Shape};
use softbody::{BodyBuilder, Builtin, Dim2, Dim3, Falloff, Mode, World};

fn bar(width: usize, height: usize, mode: Mode) -> softbody::Body<Dim2> {
    BodyBuilder::builtin(Builtin::Rectangle { width, height })
        .unwrap()
        .spacing(6.0)
        .stiffness(0.5)
        .mode(mode)
        .build()
        .unwrap()
}

fn limits(strain: f32, max_breaks: u32, min_piece: u32) -> Fracture {
    Fracture::new(strain, 0.0, max_breaks, min_piece).unwrap()
}

/// Total momentum `Σ m v` of the world's bodies.
fn momentum(world: &World<Dim2>) -> glam::DVec2 {
    world
        .bodies()
        .iter()
        .map(|b| {
            (0..b.len())
                .map(|i| b.velocities()[i].as_dvec2() * f64::from(b.rest().mass(i)))
                .sum::<glam::DVec2>()
        })
        .sum()
}

/// A bar whose two halves are pulled apart at `speed` (each half to its own side).
fn pulled_bar(strain: f32, speed: f32) -> World<Dim2> {
    let mut b = bar(16, 3, Mode::Continuous);
    b.set_fracture(Some(limits(strain, 8, 3))).unwrap();
    let v: Vec<Vec2> = b
        .positions()
        .iter()
        .map(|p| Vec2::new(p.x.signum() * speed, 0.0))
        .collect();
    b.set_velocities(&v).unwrap();
    let mut world = World::new(0.02).unwrap();
    world.add(b);
    world
}

#[test]
fn a_bar_pulled_past_its_strain_tears_and_below_it_holds() {
    // The same pull: a weak bar tears, a tough one stretches and springs back whole.
    let mut weak = pulled_bar(0.2, 300.0);
    let mut tough = pulled_bar(3.0, 300.0);
    let mut largest_strain = 0.0f32;
    for _ in 0..200 {
        weak.step().unwrap();
        tough.step().unwrap();
        let b = &tough.bodies()[0];
        let (x, q) = (b.positions(), b.rest().offsets());
        for &[i, j] in b.links().unwrap().pairs() {
            let (i, j) = (i as usize, j as usize);
            largest_strain = largest_strain.max(x[i].distance(x[j]) / q[i].distance(q[j]) - 1.0);
        }
    }
    assert!(
        weak.bodies().len() >= 2,
        "the weak bar is in {} piece(s)",
        weak.bodies().len()
    );
    let broken: u64 = weak.bodies().iter().map(|b| b.broken_links()).sum();
    assert!(broken > 0);
    // Every particle is in exactly one piece.
    let mut seen = vec![0u32; 48];
    for b in weak.bodies() {
        for i in 0..b.len() {
            seen[b.original_index(i)] += 1;
        }
    }
    assert!(seen.iter().all(|&c| c == 1), "{seen:?}");
    assert_eq!(tough.bodies().len(), 1);
    assert_eq!(tough.bodies()[0].broken_links(), 0);
    // Its links did stretch past the weak bar's limit.
    assert!(largest_strain > 0.2, "stretched by {largest_strain}");
}

#[test]
fn the_first_links_to_break_are_the_most_strained_and_at_most_the_limit_per_step() {
    let mut b = bar(10, 2, Mode::Continuous);
    b.set_fracture(Some(limits(0.1, 3, 1))).unwrap();
    // Stretch the gap between columns 6 and 7 most, between 2 and 3 less.
    let x: Vec<Vec2> = b
        .positions()
        .iter()
        .map(|p| {
            let extra = if p.x > 10.0 { 4.0 } else { 0.0 } + if p.x > -14.0 { 1.5 } else { 0.0 };
            Vec2::new(p.x + extra, p.y)
        })
        .collect();
    b.set_positions(&x).unwrap();
    let links = b.links().unwrap().pairs().len();
    assert_eq!(b.break_links(), 3);
    let l = b.links().unwrap();
    assert_eq!(l.pairs().len(), links - 3);
    // The three most strained are the straight link and the diagonals across the wide gap,
    // between the columns at x = 9 and x = 15.
    for &[i, j] in l.broken() {
        let (a, c) = (
            b.rest().position(i as usize).x,
            b.rest().position(j as usize).x,
        );
        assert!(a.min(c) < 10.0 && a.max(c) > 10.0, "broke {a} – {c}");
    }
}

#[test]
fn a_cut_through_the_middle_leaves_two_pieces_one_per_side() {
    for mode in [Mode::Release, Mode::Continuous] {
        let mut world = World::new(0.02).unwrap();
        world.add(bar(12, 5, mode));
        let rest: Vec<Vec2> = world.bodies()[0].positions().to_vec();
        let cut = Cut::<Dim2>::segment(Vec2::new(1.0, -100.0), Vec2::new(-1.0, 100.0)).unwrap();
        let broke = world.cut(&cut);
        assert_eq!(
            broke,
            5 + 4 * 2,
            "five straight links and two diagonals per row gap"
        );
        assert_eq!(world.bodies().len(), 2);
        for b in world.bodies() {
            let side = rest[b.original_index(0)].x.signum();
            assert_eq!(b.len(), 30);
            for i in 0..b.len() {
                let x = rest[b.original_index(i)];
                assert_eq!(x.x.signum(), side, "a particle on the wrong side");
            }
            assert_eq!(b.key(), world.bodies()[0].key());
        }
        assert_eq!(world.pieces_of(world.bodies()[0].key()).count(), 2);
        // A cut that misses cuts nothing.
        let miss = Cut::<Dim2>::segment(Vec2::new(500.0, 0.0), Vec2::new(600.0, 0.0)).unwrap();
        assert_eq!(world.cut(&miss), 0);
    }
}

#[test]
fn a_blade_cuts_a_slab_in_3d_and_so_does_a_knife_obstacle() {
    let slab = || {
        BodyBuilder::<Dim3>::voxels(&softbody::body::VoxelBlueprint::cuboid(8, 3, 4).unwrap())
            .spacing(6.0)
            .mode(Mode::Continuous)
            .build()
            .unwrap()
    };
    let mut world = World::<Dim3>::new(0.02).unwrap();
    world.add(slab());
    let rest: Vec<Vec3> = world.bodies()[0].positions().to_vec();
    let blade = Cut::<Dim3>::blade(Vec3::new(0.5, 0.0, 0.0), Vec3::X, [100.0, 100.0]).unwrap();
    world.cut(&blade);
    assert_eq!(world.bodies().len(), 2);
    for b in world.bodies() {
        let side = rest[b.original_index(0)].x > 0.0;
        assert!((0..b.len()).all(|i| (rest[b.original_index(i)].x > 0.0) == side));
        assert_eq!(b.len(), 48);
    }
    // A blade limited to a rectangle cuts only what it reaches: halfway down, one piece.
    let mut world = World::<Dim3>::new(0.02).unwrap();
    world.add(slab());
    let half = Cut::<Dim3>::blade_along(Vec3::new(0.5, 20.0, 0.0), Vec3::X, Vec3::Y, [20.0, 100.0])
        .unwrap();
    assert!(world.cut(&half) > 0);
    assert_eq!(world.bodies().len(), 1, "a notch, not a cut through");

    // A thin moving box with `cuts` comes down through a 2D bar lying on the floor and leaves it
    // in two.
    let mut world = World::<Dim2>::new(0.01).unwrap();
    let mut s = world.settings();
    s.gravity = Vec2::new(0.0, -100.0);
    s.bounds = Some(Bounds::new(Vec2::new(-200.0, -12.0), Vec2::new(200.0, 200.0)).unwrap());
    world.set_settings(s).unwrap();
    world.add(bar(12, 4, Mode::Continuous));
    let knife = Obstacle::new(
        Shape::cuboid(Vec2::new(1.0, 20.0)).unwrap(),
        Vec2::new(0.0, 60.0),
    )
    .unwrap()
    .with_motion(Motion::Line {
        to: Vec2::new(0.0, -40.0),
        period: 4.0,
    })
    .unwrap()
    .with_cuts(true);
    world.add_obstacle(knife);
    for _ in 0..200 {
        world.step().unwrap();
    }
    assert_eq!(world.bodies().len(), 2, "the knife went through");
    for b in world.bodies() {
        let side = b.positions()[0].x.signum();
        assert!(b.positions().iter().all(|p| p.x.signum() == side));
    }
}

#[test]
fn momentum_passes_through_a_break_unchanged() {
    let mut world = pulled_bar(0.2, 300.0);
    // An uneven pull, so the pieces also turn.
    let v: Vec<Vec2> = world.bodies()[0]
        .positions()
        .iter()
        .map(|p| Vec2::new(p.x.signum() * 300.0 + 7.0, p.x * 2.0 + 11.0))
        .collect();
    world.bodies_mut()[0].set_velocities(&v).unwrap();
    let start = momentum(&world);
    let mut broke = false;
    for _ in 0..100 {
        world.step().unwrap();
        broke |= world.last_broken() > 0;
        let p = momentum(&world);
        assert!(
            (p - start).length() < 1e-4 * start.length(),
            "momentum {p} after a step, {start} before"
        );
    }
    assert!(broke && world.bodies().len() >= 2);
}

fn torn_world() -> World<Dim2> {
    let mut world = World::new(0.02).unwrap();
    let mut s = world.settings();
    s.gravity = Vec2::new(0.0, -300.0);
    s.bounds = Some(Bounds::new(Vec2::new(-600.0, 0.0), Vec2::new(600.0, 1000.0)).unwrap());
    s.particle_collisions = true;
    world.set_settings(s).unwrap();
    // Big enough that the per-body stages and the strain test run on fixed chunks in parallel.
    let mut b = BodyBuilder::builtin(Builtin::Rectangle {
        width: 240,
        height: 160,
    })
    .unwrap()
    .spacing(2.0)
    .origin([0.0, 200.0])
    .stiffness(0.3)
    .mode(Mode::Continuous)
    .build()
    .unwrap();
    b.set_fracture(Some(limits(0.05, 400, 3))).unwrap();
    b.set_regions(Some(2)).unwrap();
    world.add(b);
    world.add_obstacle(Obstacle::new(Shape::ball(30.0).unwrap(), Vec2::new(40.0, 30.0)).unwrap());
    let cut = Cut::<Dim2>::segment(Vec2::new(-300.0, 300.0), Vec2::new(-150.0, 400.0)).unwrap();
    world.cut(&cut);
    world
}

#[test]
fn results_are_bit_identical_for_one_and_two_threads() {
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                let mut w = torn_world();
                for _ in 0..25 {
                    w.step().unwrap();
                }
                let bits: Vec<(u64, Vec<u32>)> = w
                    .bodies()
                    .iter()
                    .map(|b| {
                        (
                            b.broken_links(),
                            b.positions()
                                .iter()
                                .flat_map(|p| [p.x.to_bits(), p.y.to_bits()])
                                .collect(),
                        )
                    })
                    .collect();
                bits
            })
    };
    let one = run(1);
    let two = run(2);
    assert!(
        one.len() >= 2,
        "the cut and the fall broke it: {} pieces",
        one.len()
    );
    assert_eq!(one, two);
}

#[test]
fn pieces_settle_to_rigid_copies_of_their_own_rest_shapes() {
    // The thesis's interaction: drag a corner, cut the body through, release: each piece springs
    // back to its own rest shape, at a rigid pose of its own.
    let mut body = bar(10, 6, Mode::Release);
    let corner = body.pick(Vec2::new(27.0, 15.0), 10.0).unwrap();
    body.drag(
        corner,
        Vec2::new(60.0, 50.0),
        Falloff::InverseDistance { length: 20.0 },
    )
    .unwrap();
    let mut world = World::new(0.05).unwrap();
    world.add(body);
    // Across the deformed body, through its middle.
    let x = world.bodies()[0].positions();
    let mid = x.iter().map(|p| p.x).sum::<f32>() / x.len() as f32;
    let cut = Cut::<Dim2>::segment(Vec2::new(mid, -300.0), Vec2::new(mid + 20.0, 300.0)).unwrap();
    world.cut(&cut);
    assert_eq!(world.bodies().len(), 2);
    for b in world.bodies_mut() {
        b.release();
    }
    for _ in 0..4000 {
        world.step().unwrap();
        if world.is_at_rest() {
            break;
        }
    }
    assert!(world.is_at_rest());
    for b in world.bodies() {
        if b.len() < 3 {
            continue;
        }
        let q = b.rest().offsets();
        let x = b.positions();
        // Rigid: every distance between two particles is its rest distance.
        for i in 0..b.len() {
            for j in (i + 1)..b.len() {
                let (d, r) = (x[i].distance(x[j]), q[i].distance(q[j]));
                assert!(
                    (d - r).abs() < 0.05,
                    "piece of {}: {i}–{j} at {d}, rest {r}",
                    b.len()
                );
            }
        }
    }
}

#[test]
fn small_pieces_become_debris_and_no_particle_is_lost() {
    let mut world = World::new(0.02).unwrap();
    let mut b = bar(6, 3, Mode::Continuous);
    b.set_fracture(Some(limits(0.5, 8, 4))).unwrap();
    world.add(b);
    // Cut off the last column (3 particles, below the smallest piece of 4).
    let cut = Cut::<Dim2>::segment(Vec2::new(10.0, -50.0), Vec2::new(10.0, 50.0)).unwrap();
    world.cut(&cut);
    let sizes: Vec<usize> = world.bodies().iter().map(|b| b.len()).collect();
    assert_eq!(sizes, vec![15, 1, 1, 1]);
    let mut gravity = world.settings();
    gravity.gravity = Vec2::new(0.0, -100.0);
    world.set_settings(gravity).unwrap();
    let before: Vec<f32> = world.bodies().iter().map(|b| b.positions()[0].y).collect();
    for _ in 0..10 {
        world.step().unwrap();
    }
    for (b, y) in world.bodies().iter().zip(before) {
        assert!(b.positions()[0].y < y - 1.0, "debris falls too");
        assert!(b.positions().iter().all(|p| p.is_finite()));
    }
}

#[test]
fn point_sets_split_along_their_clusters() {
    let points: Vec<Vec2> = (0..40)
        .map(|k| Vec2::new((k % 10) as f32 * 6.0 - 27.0, (k / 10) as f32 * 6.0))
        .collect();
    let mut b = BodyBuilder::<Dim2>::points(points)
        .spacing(6.0)
        .mode(Mode::Continuous)
        .build()
        .unwrap();
    b.set_regions(Some(2)).unwrap();
    let mut world = World::new(0.02).unwrap();
    world.add(b);
    let cut = Cut::<Dim2>::segment(Vec2::new(0.0, -10.0), Vec2::new(0.0, 50.0)).unwrap();
    world.cut(&cut);
    assert_eq!(world.bodies().len(), 2);
    for b in world.bodies() {
        assert_eq!(b.len(), 20);
        assert!(b.region_count() > 0, "each piece keeps clusters of its own");
    }
}

#[test]
fn a_sharp_bend_breaks_links_where_the_regions_turn_apart() {
    // Strain alone would never break this bar; its bend limit does, where it is folded.
    let bent = |limit: f32| {
        let mut b = bar(12, 2, Mode::Continuous);
        b.set_regions(Some(1)).unwrap();
        b.set_fracture(Some(Fracture::new(10.0, limit, 1000, 1).unwrap()))
            .unwrap();
        // Fold the right half up by 90° about the bar's middle.
        let x: Vec<Vec2> = b
            .positions()
            .iter()
            .map(|p| if p.x > 0.0 { Vec2::new(-p.y, p.x) } else { *p })
            .collect();
        b.set_positions(&x).unwrap();
        let mut world = World::new(0.02).unwrap();
        world.add(b);
        world.step().unwrap();
        world.bodies().iter().map(|b| b.broken_links()).sum::<u64>()
    };
    assert!(bent(0.6) > 0, "a 90° fold breaks at a limit of 0.6 rad");
    assert_eq!(bent(3.0), 0, "and not at 3 rad");
}

#[test]
fn skipping_the_strain_test_while_nothing_can_break_changes_nothing() {
    // The same pull twice: once as it runs (the test skipped while no particle has moved far
    // enough for a link to reach its limit), once with the test forced every step (setting the
    // limits again forgets what the last test found). The same links break at the same steps.
    let run = |force: bool| {
        let mut world = pulled_bar(0.4, 120.0);
        let limits = world.bodies()[0].fracture();
        let mut trace = Vec::new();
        for _ in 0..150 {
            if force {
                for b in world.bodies_mut() {
                    b.set_fracture(limits).unwrap();
                }
            }
            world.step().unwrap();
            trace.push(world.last_broken());
        }
        let bits: Vec<u32> = world
            .bodies()
            .iter()
            .flat_map(|b| {
                b.positions()
                    .iter()
                    .flat_map(|p| [p.x.to_bits(), p.y.to_bits()])
            })
            .collect();
        (trace, bits)
    };
    let (screened, a) = run(false);
    let (every, b) = run(true);
    assert!(screened.iter().sum::<usize>() > 0, "links broke");
    assert_eq!(screened, every);
    assert_eq!(a, b);
}
