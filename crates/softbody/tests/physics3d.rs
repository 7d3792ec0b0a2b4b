//! Shape matching in 3D: exact recovery of any rotation (near 180° too), proper rotations from
//! mirrored bodies, the centre of mass kept, a 2D body extruded to depth 1 moving like the 2D
//! original, voxel blueprints, and the physical world in 3D.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

use glam::{DMat3, DQuat, DVec3, Vec2, Vec3};
use proptest::prelude::*;
use softbody::body::VoxelBlueprint;
use softbody::world::{Bounds, WorldSettings};
use softbody::{
    Body, BodyBuilder, Builtin, Deformation, Dim, Dim2, Dim3, Falloff, Mode, Plasticity,
    RotationEstimator, World,
};

const S: f32 = 4.0;

fn block(mode: Mode) -> Body<Dim3> {
    BodyBuilder::voxels(&VoxelBlueprint::cuboid(6, 4, 3).unwrap())
        .spacing(S)
        .origin([10.0, 20.0, -5.0])
        .stiffness(0.3)
        .damping(0.05)
        .mode(mode)
        .build()
        .unwrap()
}

/// The rotation of the pose fitted to `body`'s positions.
fn fitted(body: &mut Body<Dim3>) -> DMat3 {
    let pose = body.fit();
    Dim3::rotation_matrix(pose.rotation)
}

fn random_rotation(axis: [f64; 3], angle: f64) -> DQuat {
    let a = DVec3::from(axis);
    let a = if a.length() > 1e-6 {
        a.normalize()
    } else {
        DVec3::Z
    };
    DQuat::from_axis_angle(a, angle)
}

fn place(body: &mut Body<Dim3>, r: DQuat, t: DVec3) {
    let rest = body.rest();
    let c = rest.centre();
    let positions: Vec<Vec3> = rest
        .offsets()
        .iter()
        .map(|q| (r * q.as_dvec3() + c + t).as_vec3())
        .collect();
    body.set_positions(&positions).unwrap();
}

fn max_diff(a: DMat3, b: DMat3) -> f64 {
    (0..3)
        .map(|c| (a.col(c) - b.col(c)).abs().max_element())
        .fold(0.0, f64::max)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn any_rotation_is_recovered_exactly(
        x in -1.0f64..1.0, y in -1.0f64..1.0, z in -1.0f64..1.0,
        angle in -std::f64::consts::PI..std::f64::consts::PI,
        tx in -50.0f64..50.0,
    ) {
        let mut body = block(Mode::Continuous);
        let r = random_rotation([x, y, z], angle);
        place(&mut body, r, DVec3::new(tx, 0.0, 1.0));
        let got = fitted(&mut body);
        prop_assert!(max_diff(got, DMat3::from_quat(r)) < 1e-4, "{got} vs {r}");
        prop_assert!((got.determinant() - 1.0).abs() < 1e-9);
        // A rigidly placed body at rest stays exactly where it is.
        let before = body.positions().to_vec();
        for _ in 0..5 {
            body.step(0.05).unwrap();
        }
        let moved = body.positions().iter().zip(&before).map(|(a, b)| a.distance(*b)).fold(0.0f32, f32::max);
        prop_assert!(moved < 1e-3, "moved {moved}");
    }
}

#[test]
fn rotations_near_180_degrees_are_recovered() {
    for axis in [
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0, 1.0, 1.0],
        [0.3, -0.8, 0.2],
    ] {
        for angle in [
            std::f64::consts::PI - 1e-3,
            std::f64::consts::PI,
            -std::f64::consts::PI + 1e-2,
        ] {
            let mut body = block(Mode::Continuous);
            let r = random_rotation(axis, angle);
            place(&mut body, r, DVec3::ZERO);
            let got = fitted(&mut body);
            assert!(
                max_diff(got, DMat3::from_quat(r)) < 1e-4,
                "{axis:?} {angle}: {got}"
            );
        }
    }
}

#[test]
fn a_mirrored_body_returns_to_a_proper_rotation() {
    let mut body = block(Mode::Release);
    let c = body.rest().centre();
    let mirrored: Vec<Vec3> = body
        .positions()
        .iter()
        .map(|p| {
            let d = p.as_dvec3() - c;
            (c + DVec3::new(-d.x, d.y, d.z)).as_vec3()
        })
        .collect();
    body.set_positions(&mirrored).unwrap();
    body.release();
    let r = Dim3::rotation_matrix(body.pose().rotation);
    assert!(
        (r.determinant() - 1.0).abs() < 1e-9,
        "det {}",
        r.determinant()
    );
    let mut n = 0;
    while !body.is_at_rest() && n < 20_000 {
        body.step(0.1).unwrap();
        n += 1;
    }
    assert!(body.is_at_rest());
    // Back in its rest shape: distances between particles are the rest distances.
    let p = body.positions();
    let q = body.rest().offsets();
    for i in (0..p.len()).step_by(5) {
        let j = (i * 7 + 3) % p.len();
        assert!(((p[i] - p[j]).length() - (q[i] - q[j]).length()).abs() < 0.01 * S);
    }
}

#[test]
fn the_centre_of_mass_stays_without_external_force() {
    for (mode, deformation) in [
        (Mode::Release, Deformation::Rigid),
        (Mode::Continuous, Deformation::Rigid),
        (Mode::Continuous, Deformation::Linear { beta: 0.5 }),
        (Mode::Continuous, Deformation::Quadratic { beta: 0.5 }),
    ] {
        let mut body = block(mode);
        body.set_deformation(deformation).unwrap();
        body.drag(
            0,
            Vec3::new(8.0, -5.0, 6.0),
            Falloff::Gaussian { radius: 10.0 },
        )
        .unwrap();
        body.release();
        let c0 = body.centre_of_mass();
        for _ in 0..400 {
            body.step(0.1).unwrap();
        }
        let c = body.centre_of_mass();
        assert!(
            (c - c0).length() < 1e-4,
            "{mode:?} {deformation:?}: moved {}",
            (c - c0).length()
        );
    }
}

/// The continuous quadratic step sums its next fit's moments over the quadratic basis inside the
/// integration pass (uniform mass); a body given explicit masses, all 1, fits with the weighted
/// per-particle pass instead. Both agree to round-off after 200 steps of a bent, turning body far
/// from the origin.
fn fused_quadratic_sums_match_the_weighted_pass<D: Dim>(builder: BodyBuilder<D>, spacing: f32) {
    let n = builder.clone().build().unwrap().len();
    let make = |b: BodyBuilder<D>| {
        let mut body = b
            .mode(Mode::Continuous)
            .deformation(Deformation::Quadratic { beta: 0.5 })
            .stiffness(0.3)
            .damping(0.05)
            .build()
            .unwrap();
        let push = D::from_slice(&[8.0 * spacing, -5.0 * spacing, 6.0 * spacing][..D::N]);
        body.drag(
            0,
            push,
            Falloff::Gaussian {
                radius: 3.0 * spacing,
            },
        )
        .unwrap();
        body
    };
    let mut fused = make(builder.clone());
    let mut pass = make(builder.masses(vec![1.0; n]));
    let start = fused.positions().to_vec();
    for _ in 0..200 {
        fused.step(0.1).unwrap();
        pass.step(0.1).unwrap();
    }
    let moved = fused
        .positions()
        .iter()
        .zip(&start)
        .map(|(&a, &b)| D::length_squared(a - b))
        .fold(0.0f32, f32::max)
        .sqrt();
    assert!(
        moved > spacing,
        "{}: the body barely moved ({moved})",
        D::NAME
    );
    let worst = fused
        .positions()
        .iter()
        .zip(pass.positions())
        .map(|(&a, &b)| D::length_squared(a - b))
        .fold(0.0f32, f32::max)
        .sqrt();
    // Far from the origin a step rounds every coordinate to its f32 spacing (`ulp`), and a bent,
    // turning body carries such rounding on: two fits that differ in summation order end a few ulps
    // apart. Either fit against the other, not against an exact answer.
    let far = fused
        .positions()
        .iter()
        .flat_map(|&p| (0..D::N).map(move |a| D::component(p, a).abs()))
        .fold(0.0f32, f32::max);
    let ulp = f32::EPSILON * far;
    assert!(
        worst < 16.0 * ulp,
        "{}: fused and weighted fits differ by {worst} ({} ulps of {far})",
        D::NAME,
        worst / ulp
    );
}

#[test]
fn the_fused_quadratic_step_matches_the_weighted_fit_in_2d_and_3d() {
    fused_quadratic_sums_match_the_weighted_pass(
        BodyBuilder::<Dim2>::builtin(Builtin::Rectangle {
            width: 30,
            height: 9,
        })
        .unwrap()
        .spacing(2.0)
        .origin([900.0, -400.0]),
        2.0,
    );
    fused_quadratic_sums_match_the_weighted_pass(
        BodyBuilder::voxels(&VoxelBlueprint::cuboid(10, 5, 4).unwrap())
            .spacing(S)
            .origin([300.0, 200.0, -500.0]),
        S,
    );
}

#[test]
fn a_2d_body_extruded_to_depth_one_moves_like_the_2d_original() {
    let bp = Builtin::Human.blueprint().unwrap();
    let mut flat = BodyBuilder::<Dim2>::blueprint(&bp)
        .spacing(6.0)
        .origin([100.0, 50.0])
        .build()
        .unwrap();
    let mut deep = BodyBuilder::voxels(&VoxelBlueprint::extrude(&bp, 1).unwrap())
        .spacing(6.0)
        .origin([100.0, 50.0, 0.0])
        .build()
        .unwrap();
    assert_eq!(flat.len(), deep.len());
    for (a, b) in flat.positions().iter().zip(deep.positions()) {
        assert!((a.x - b.x).abs() < 1e-4 && (a.y - b.y).abs() < 1e-4 && b.z == 0.0);
    }
    let grabbed = 40;
    flat.drag(
        grabbed,
        Vec2::new(30.0, -20.0),
        Falloff::Gaussian { radius: 30.0 },
    )
    .unwrap();
    deep.drag(
        grabbed,
        Vec3::new(30.0, -20.0, 0.0),
        Falloff::Gaussian { radius: 30.0 },
    )
    .unwrap();
    flat.release();
    deep.release();
    for _ in 0..150 {
        flat.step(0.1).unwrap();
        deep.step(0.1).unwrap();
    }
    for (a, b) in flat.positions().iter().zip(deep.positions()) {
        assert!(
            (a.x - b.x).abs() < 1e-3 && (a.y - b.y).abs() < 1e-3,
            "{a} vs {b}"
        );
        assert!(b.z.abs() < 1e-4);
    }
}

#[test]
fn voxel_blueprints_read_and_build() {
    let text = "###\n#.#\n---\n###\n###\n";
    let v = VoxelBlueprint::parse(text).unwrap();
    assert_eq!(v.dims(), [3, 2, 2]);
    assert_eq!(v.particle_count(), 11);
    assert_eq!(VoxelBlueprint::parse(&v.to_text()).unwrap(), v);
    // Layers line up as written: shorter rows and missing rows are empty, empty layers stay,
    // empty planes around the whole are trimmed.
    let v = VoxelBlueprint::parse("..##\n---\n.###\n.#\n---\n....\n---\n...#\n").unwrap();
    assert_eq!(v.dims(), [3, 2, 4]);
    assert!(v.get(1, 0, 0) && v.get(2, 0, 0) && !v.get(0, 0, 0) && !v.get(0, 1, 0));
    assert!(v.get(0, 0, 1) && v.get(0, 1, 1) && !v.get(1, 1, 1));
    assert_eq!(
        (0..3).filter(|&x| v.get(x, 0, 2) || v.get(x, 1, 2)).count(),
        0
    );
    assert!(v.get(2, 0, 3) && v.particle_count() == 7);
    // Every built-in survives its own text, spheres (layers of different extent) too.
    for b in [
        VoxelBlueprint::sphere(4.5).unwrap(),
        VoxelBlueprint::revolve(&Builtin::GlassHollow.blueprint().unwrap()).unwrap(),
        v.clone(),
    ] {
        assert_eq!(VoxelBlueprint::parse(&b.to_text()).unwrap(), b);
    }
    let e = VoxelBlueprint::parse("..\n---\n00\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("no particles"), "{e}");
    let e = VoxelBlueprint::parse("##\n---\n#x\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("line 3"), "{e}");
    let ball = VoxelBlueprint::sphere(5.0).unwrap();
    let volume = 4.0 / 3.0 * std::f32::consts::PI * 125.0;
    assert!((ball.particle_count() as f32 - volume).abs() < 0.1 * volume);
    let glass = VoxelBlueprint::revolve(&Builtin::Glass.blueprint().unwrap()).unwrap();
    let hollow = VoxelBlueprint::revolve(&Builtin::GlassHollow.blueprint().unwrap()).unwrap();
    assert!(hollow.particle_count() < glass.particle_count());
    let body = BodyBuilder::voxels(&ball).spacing(2.0).build().unwrap();
    assert_eq!(body.lattice().unwrap().dims(), [11, 11, 11]);
    assert!(VoxelBlueprint::cuboid(0, 1, 1).is_err());
    assert!(VoxelBlueprint::cuboid(100_000, 100_000, 10).is_err());
}

#[test]
fn the_physical_world_works_in_3d() {
    // A box with regions and plasticity, dropped onto the floor of a walled room. Stiffness 0.735
    // per reference step closes half the gap in each substep of 0.01 s.
    let mut world = World::<Dim3>::new(0.02).unwrap();
    world
        .set_settings(WorldSettings {
            gravity: Vec3::new(0.0, -200.0, 0.0),
            bounds: Some(
                Bounds::new(Vec3::new(-60.0, 0.0, -60.0), Vec3::new(60.0, 200.0, 60.0)).unwrap(),
            ),
            particle_collisions: true,
            substeps: 2,
            friction: 1.0,
            ..WorldSettings::default()
        })
        .unwrap();
    let mut a = BodyBuilder::voxels(&VoxelBlueprint::cuboid(10, 4, 10).unwrap())
        .spacing(S)
        .origin([0.0, 20.0, 0.0])
        .stiffness(0.735)
        .mode(Mode::Continuous)
        .build()
        .unwrap();
    a.set_regions(Some(1)).unwrap();
    let mut b = BodyBuilder::voxels(&VoxelBlueprint::sphere(3.0).unwrap())
        .spacing(S)
        .origin([0.0, 70.0, 0.0])
        .stiffness(0.735)
        .mode(Mode::Continuous)
        .rotation(RotationEstimator::Optimal)
        .build()
        .unwrap();
    b.set_plasticity(Some(Plasticity::default())).unwrap();
    world.add(a);
    world.add(b);
    for _ in 0..500 {
        world.step().unwrap();
    }
    let r = S * 0.5;
    for body in world.bodies() {
        for p in body.positions() {
            assert!(p.y >= r - 0.05 && p.is_finite(), "{p}");
        }
    }
    let (lower, upper) = (&world.bodies()[0], &world.bodies()[1]);
    let mut closest = f32::MAX;
    for p in lower.positions() {
        for q in upper.positions() {
            closest = closest.min(p.distance(*q));
        }
    }
    assert!(
        closest > 0.8 * 2.0 * r,
        "the ball sank into the box: {closest}"
    );
    let top = lower
        .positions()
        .iter()
        .map(|p| p.y)
        .fold(f32::MIN, f32::max);
    let low = upper
        .positions()
        .iter()
        .map(|p| p.y)
        .fold(f32::MAX, f32::min);
    assert!(low > top, "the ball rests on the box");
}
