//! A step allocates nothing after the first, in every mode and path: counted by a global
//! allocator over many steps of worlds that settle, fall, collide, yield and use regions.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

use peak_alloc::PeakAlloc;
use softbody::body::VoxelBlueprint;
use softbody::world::{Bounds, Motion, Obstacle, Shape};
use softbody::{
    BodyBuilder, Builtin, Deformation, Dim, Dim2, Dim3, Falloff, Mode, Plasticity, World,
    WorldSettings,
};

#[global_allocator]
static ALLOCATOR: PeakAlloc = PeakAlloc;

/// Bytes allocated while `f` ran, at the most, above what was allocated when it started: zero
/// only if `f` allocated nothing at all (an allocation, even one freed at once, raises the peak).
fn allocated(f: impl FnOnce()) -> usize {
    let base = ALLOCATOR.current_usage();
    ALLOCATOR.reset_peak_usage();
    f();
    ALLOCATOR.peak_usage().saturating_sub(base)
}

/// Steps `world` 400 times to warm up (the working arrays grow to what the bodies' contacts
/// need), then measures the allocations of 200 more steps.
fn steady<D: Dim>(world: &mut World<D>) -> usize {
    for _ in 0..400 {
        world.step().unwrap();
    }
    allocated(|| {
        for _ in 0..200 {
            world.step().unwrap();
        }
    })
}

fn rectangle(x: f32, y: f32, mode: Mode) -> softbody::Body<Dim2> {
    BodyBuilder::builtin(Builtin::Rectangle {
        width: 10,
        height: 6,
    })
    .unwrap()
    .origin([x, y])
    .mode(mode)
    .stiffness(0.4)
    .build()
    .unwrap()
}

fn settling_steps_allocate_nothing() {
    for deformation in [
        Deformation::Rigid,
        Deformation::Linear { beta: 0.5 },
        Deformation::Quadratic { beta: 0.5 },
    ] {
        for mode in [Mode::Release, Mode::Continuous] {
            let mut body = rectangle(0.0, 0.0, mode);
            body.set_deformation(deformation).unwrap();
            body.set_damping(0.001).unwrap();
            body.drag(0, [40.0, 10.0].into(), Falloff::default())
                .unwrap();
            body.release();
            let mut world = World::<Dim2>::new(0.01).unwrap();
            world.add(body);
            assert_eq!(steady(&mut world), 0, "{deformation:?}, {mode:?}");
            assert!(
                !world.bodies()[0].is_at_rest(),
                "still moving while counted"
            );
        }
    }
}

fn lone_physical_bodies_allocate_nothing() {
    let mut plastic = rectangle(0.0, 0.0, Mode::Continuous);
    plastic
        .set_plasticity(Some(Plasticity::new(0.01, 5.0, 0.5).unwrap()))
        .unwrap();
    let mut regions = rectangle(0.0, 0.0, Mode::Continuous);
    regions.set_regions(Some(2)).unwrap();
    for (name, mut body) in [("plastic", plastic), ("regions", regions)] {
        body.drag(0, [30.0, 0.0].into(), Falloff::default())
            .unwrap();
        let mut world = World::<Dim2>::new(0.01).unwrap();
        world.add(body);
        assert_eq!(steady(&mut world), 0, "{name}");
    }
}

fn physical_worlds_allocate_nothing() {
    let mut world = World::<Dim2>::new(1.0 / 60.0).unwrap();
    for k in 0..4 {
        world.add(rectangle(
            -60.0 + 40.0 * k as f32,
            40.0 + 25.0 * k as f32,
            Mode::Continuous,
        ));
    }
    world.add(rectangle(0.0, 150.0, Mode::Release));
    world
        .set_settings(WorldSettings {
            gravity: [0.0, -300.0].into(),
            bounds: Some(Bounds::new([-150.0, 0.0].into(), [150.0, 400.0].into()).unwrap()),
            particle_collisions: true,
            substeps: 2,
            ..WorldSettings::default()
        })
        .unwrap();
    let paddle = Obstacle::new(
        Shape::cuboid([30.0, 4.0].into()).unwrap(),
        [0.0, 20.0].into(),
    )
    .unwrap()
    .with_motion(Motion::Line {
        to: [60.0, 20.0].into(),
        period: 2.0,
    })
    .unwrap();
    world.add_obstacle(paddle);
    world.add_obstacle(Obstacle::new(Shape::ball(8.0).unwrap(), [-90.0, 30.0].into()).unwrap());
    assert_eq!(steady(&mut world), 0);
    assert!(world.contact_pairs() > 0, "the bodies are touching");
}

fn physical_worlds_in_3d_allocate_nothing() {
    let mut world = World::<Dim3>::new(1.0 / 60.0).unwrap();
    for k in 0..3 {
        let body = BodyBuilder::<Dim3>::voxels(&VoxelBlueprint::cuboid(5, 4, 3).unwrap())
            .origin([0.0, 10.0 + 25.0 * k as f32, 0.0])
            .mode(Mode::Continuous)
            .stiffness(0.4)
            .build()
            .unwrap();
        world.add(body);
    }
    world
        .set_settings(WorldSettings {
            gravity: [0.0, -300.0, 0.0].into(),
            bounds: Some(
                Bounds::new([-80.0, 0.0, -80.0].into(), [80.0, 300.0, 80.0].into()).unwrap(),
            ),
            particle_collisions: true,
            ..WorldSettings::default()
        })
        .unwrap();
    world.add_obstacle(Obstacle::new(Shape::ball(6.0).unwrap(), [5.0, 6.0, 0.0].into()).unwrap());
    assert_eq!(steady(&mut world), 0);
}

/// One test for every case: the harness's own output, or another test's work, would count if
/// tests overlapped.
#[test]
fn steps_allocate_nothing_after_the_first() {
    settling_steps_allocate_nothing();
    lone_physical_bodies_allocate_nothing();
    physical_worlds_allocate_nothing();
    physical_worlds_in_3d_allocate_nothing();
}
