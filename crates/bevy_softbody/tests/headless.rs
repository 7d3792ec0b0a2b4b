//! The plugin in a headless Bevy app (`MinimalPlugins`, no window or renderer): bodies fall, rest
//! on the floor and match the core world step for step; entities come and go; bad bodies are
//! reported on their entity; the mouse's drag and the thesis's `s` work through the world.

#![allow(clippy::unwrap_used)]

use std::time::Duration;

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_softbody::prelude::*;
use softbody::body::VoxelBlueprint;
use softbody::{BodyBuilder, Builtin, Falloff, Mode, World, WorldSettings};

const DT: f64 = 1.0 / 60.0;

fn room2() -> WorldSettings<Dim2> {
    WorldSettings {
        gravity: [0.0, -300.0].into(),
        bounds: Some(softbody::Bounds::new([-200.0, 0.0].into(), [200.0, 400.0].into()).unwrap()),
        ..WorldSettings::default()
    }
}

fn room3() -> WorldSettings<Dim3> {
    WorldSettings {
        gravity: [0.0, -300.0, 0.0].into(),
        bounds: Some(
            softbody::Bounds::new([-100.0, 0.0, -100.0].into(), [100.0, 300.0, 100.0].into())
                .unwrap(),
        ),
        substeps: 2,
        ..WorldSettings::default()
    }
}

fn jelly() -> BodyBuilder<Dim2> {
    BodyBuilder::builtin(Builtin::Rectangle {
        width: 6,
        height: 4,
    })
    .unwrap()
    .spacing(5.0)
    .stiffness(0.3)
    .mode(Mode::Continuous)
}

fn cube() -> BodyBuilder<Dim3> {
    BodyBuilder::voxels(&VoxelBlueprint::cuboid(3, 3, 3).unwrap())
        .spacing(6.0)
        .stiffness(0.4)
        .mode(Mode::Continuous)
}

/// A headless app with the plugin for `D`, its world set to `settings`, and virtual time that
/// advances one world step per update.
fn app<D: bevy_softbody::BevyDim>(settings: WorldSettings<D>) -> App {
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, SoftBodyPlugin::<D>::default()));
    let mut world = SoftBodyWorld::<D>::new(DT).unwrap();
    world.set_settings(settings).unwrap();
    app.insert_resource(world);
    app.insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f64(
        DT,
    )));
    app.init_resource::<Rested>().add_systems(
        Update,
        |mut read: MessageReader<SoftBodyAtRest>, mut rested: ResMut<Rested>| {
            rested.0.extend(read.read().copied());
        },
    );
    app
}

/// Every rest message a system read, as a game's system would.
#[derive(Resource, Default)]
struct Rested(Vec<SoftBodyAtRest>);

/// Updates until the world has taken `steps` steps; returns the updates it took.
fn run_steps<D: bevy_softbody::BevyDim>(app: &mut App, steps: u64) -> u64 {
    let mut updates = 0;
    while app.world().resource::<SoftBodyWorld<D>>().core().steps() < steps {
        app.update();
        updates += 1;
        assert!(
            updates < 2 * steps + 10,
            "the fixed step does not keep up with time"
        );
    }
    updates
}

/// The body rests on the floor at `y = 0`: its lowest particle one collision radius above it.
fn assert_on_the_floor<D: bevy_softbody::BevyDim>(body: &softbody::Body<D>) {
    let lowest = body
        .positions()
        .iter()
        .map(|&p| D::component(p, 1))
        .fold(f32::MAX, f32::min);
    let r = body.collision_radius();
    assert!(
        (lowest - r).abs() < 0.05 * r,
        "on the floor, one collision radius ({r}) above it: {lowest}"
    );
}

/// Spawns a jelly with its rest centre of mass at `(x, y)`.
fn spawn_jelly(app: &mut App, x: f32, y: f32) -> Entity {
    app.world_mut()
        .spawn((SoftBody::new(jelly()), Transform::from_xyz(x, y, 0.0)))
        .id()
}

/// The core world of [`room2`] with jellies at `spots`, as the plugin's would be.
fn core_room2(spots: &[[f32; 2]]) -> World<Dim2> {
    let mut core = World::<Dim2>::new(DT).unwrap();
    core.set_settings(room2()).unwrap();
    for &s in spots {
        core.add(jelly().origin(s).build().unwrap());
    }
    core
}

/// The entity's particles are `body`'s, bit for bit.
fn assert_same_particles(app: &App, entity: Entity, body: &softbody::Body<Dim2>) {
    let particles = app.world().get::<SoftBodyParticles>(entity).unwrap();
    assert_eq!(particles.positions.len(), body.len());
    for (p, q) in particles.positions.iter().zip(body.positions()) {
        assert_eq!((p.x, p.y), (q.x, q.y));
    }
}

fn rest_messages(app: &mut App) -> Vec<SoftBodyAtRest> {
    std::mem::take(&mut app.world_mut().resource_mut::<Rested>().0)
}

#[test]
fn a_2d_body_falls_comes_to_rest_on_the_floor_and_matches_the_core_step_for_step() {
    let mut app = app(room2());
    let entity = app
        .world_mut()
        .spawn((
            SoftBody::new(jelly()),
            Transform::from_xyz(10.0, 120.0, 3.0),
        ))
        .id();
    let mut core = core_room2(&[[10.0, 120.0]]);

    let mut rested = Vec::new();
    for target in (20..=600).step_by(20) {
        run_steps::<Dim2>(&mut app, target);
        core.step_many(target - core.steps()).unwrap();
        let particles = app.world().get::<SoftBodyParticles>(entity).unwrap();
        let expected = core.bodies()[0].positions();
        assert_eq!(particles.steps, target);
        assert_eq!(particles.positions.len(), expected.len());
        for (p, q) in particles.positions.iter().zip(expected) {
            // The same bits: the plugin steps the core world, and nothing else.
            assert_eq!((p.x, p.y, p.z), (q.x, q.y, 3.0), "step {target}");
        }
        let transform = app.world().get::<Transform>(entity).unwrap();
        let com = core.bodies()[0].centre_of_mass();
        assert!((transform.translation.x as f64 - com.x).abs() < 1e-4);
        assert!((transform.translation.y as f64 - com.y).abs() < 1e-4);
        assert_eq!(
            transform.translation.z, 3.0,
            "a 2D body keeps its drawing depth"
        );
        rested.extend(rest_messages(&mut app));
    }
    let body = &core.bodies()[0];
    let rest_step = body.rest_step().expect("the core's body came to rest");
    assert_eq!(
        rested,
        vec![SoftBodyAtRest {
            entity,
            step: rest_step
        }],
        "one message, in the step the body came to rest"
    );
    assert_on_the_floor(body);
    let particles = app.world().get::<SoftBodyParticles>(entity).unwrap();
    assert!(particles.is_at_rest());
    assert!(particles.velocities.iter().all(|v| v.length() < 1.0));
}

#[test]
fn soft_cubes_dropped_in_3d_rest_on_the_floor_as_the_core_s_do() {
    let mut app = app(room3());
    let spots = [[0.0, 60.0, 0.0], [30.0, 100.0, -10.0], [-25.0, 40.0, 20.0]];
    let entities: Vec<Entity> = spots
        .iter()
        .map(|&[x, y, z]| {
            app.world_mut()
                .spawn((SoftBody::new(cube()), Transform::from_xyz(x, y, z)))
                .id()
        })
        .collect();
    let mut core = World::<Dim3>::new(DT).unwrap();
    core.set_settings(room3()).unwrap();
    for s in spots {
        core.add(cube().origin(s).build().unwrap());
    }
    run_steps::<Dim3>(&mut app, 400);
    core.step_many(400).unwrap();
    let mut rested: Vec<Entity> = rest_messages(&mut app).iter().map(|m| m.entity).collect();
    rested.sort_by_key(|e| e.index_u32());
    assert_eq!(rested, entities, "every cube came to rest, once");
    assert_eq!(core.bodies().len(), entities.len());
    for (entity, body) in entities.iter().zip(core.bodies()) {
        let particles = app.world().get::<SoftBodyParticles>(*entity).unwrap();
        assert_eq!(particles.positions.len(), body.len());
        for (p, q) in particles.positions.iter().zip(body.positions()) {
            assert_eq!((p.x, p.y, p.z), (q.x, q.y, q.z));
        }
        assert_on_the_floor(body);
        assert!(body.is_at_rest());
    }
}

#[test]
fn the_transform_places_and_turns_a_new_body_which_stays_at_rest() {
    let mut app = app(WorldSettings::<Dim2>::default());
    let turn = Quat::from_rotation_z(std::f32::consts::FRAC_PI_2);
    // A release-mode body, as built: at rest.
    let builder = BodyBuilder::builtin(Builtin::Rectangle {
        width: 6,
        height: 4,
    })
    .unwrap()
    .spacing(5.0);
    let entity = app
        .world_mut()
        .spawn((
            SoftBody::new(builder),
            Transform::from_xyz(50.0, 70.0, 0.0).with_rotation(turn),
        ))
        .id();
    app.update();
    let world = app.world().resource::<SoftBodyWorld<Dim2>>();
    let body = world.body(entity).unwrap();
    let com = body.centre_of_mass();
    assert!((com.x - 50.0).abs() < 1e-4 && (com.y - 70.0).abs() < 1e-4);
    // 6 × 4 particles 5 apart, turned a quarter: 15 wide and 25 tall.
    let extent = |body: &softbody::Body<Dim2>| {
        let (lo, hi) = body.positions().iter().fold(
            (glam::Vec2::splat(f32::MAX), glam::Vec2::splat(f32::MIN)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        hi - lo
    };
    assert!(
        (extent(body) - glam::Vec2::new(15.0, 25.0))
            .abs()
            .max_element()
            < 1e-3
    );
    assert!(body.is_at_rest(), "{:?}", body.state());
    assert!(body.max_goal_distance() < 1e-3, "its goals turned with it");
    let transform = app.world().get::<Transform>(entity).unwrap();
    assert!(
        transform.rotation.angle_between(turn) < 1e-3,
        "{:?}",
        transform.rotation
    );
    // Dragged and released, it springs back to the turned shape, not the built one.
    let top = world.grab(entity, Vec3::new(50.0, 90.0, 0.0), 6.0).unwrap();
    let at = body.positions()[top];
    let mut world = app.world_mut().resource_mut::<SoftBodyWorld<Dim2>>();
    world
        .drag_to(
            entity,
            top,
            Vec3::new(at.x + 20.0, at.y, 0.0),
            Falloff::Individual,
        )
        .unwrap();
    world.release(entity);
    run_steps::<Dim2>(&mut app, 400);
    let world = app.world().resource::<SoftBodyWorld<Dim2>>();
    let body = world.body(entity).unwrap();
    assert!(body.is_at_rest());
    assert!(
        body.max_goal_distance() < 0.05,
        "{}",
        body.max_goal_distance()
    );
    // The drag turned it a little more; it is still the turned shape, not the built one.
    let transform = app.world().get::<Transform>(entity).unwrap();
    assert!(
        transform.rotation.angle_between(turn) < 0.2,
        "{:?}",
        transform.rotation
    );
}

#[test]
fn a_body_released_again_after_resting_sends_a_second_message() {
    let mut app = app(WorldSettings::<Dim2>::default());
    let figure = BodyBuilder::builtin(Builtin::Human).unwrap().spacing(4.0);
    let entity = app
        .world_mut()
        .spawn((SoftBody::new(figure), Transform::default()))
        .id();
    app.update();
    assert!(
        rest_messages(&mut app).is_empty(),
        "a body built at rest sends none"
    );
    let mut steps = 0;
    for round in 1..=2 {
        let mut world = app.world_mut().resource_mut::<SoftBodyWorld<Dim2>>();
        world
            .drag_to(entity, 0, Vec3::new(-60.0, 90.0, 0.0), Falloff::default())
            .unwrap();
        world.release(entity);
        steps += 500;
        run_steps::<Dim2>(&mut app, steps);
        let messages = rest_messages(&mut app);
        let body = app
            .world()
            .resource::<SoftBodyWorld<Dim2>>()
            .body(entity)
            .unwrap();
        assert_eq!(
            messages,
            vec![SoftBodyAtRest {
                entity,
                step: body.rest_step().unwrap()
            }],
            "round {round}"
        );
    }
}

#[test]
fn the_2d_and_3d_plugins_run_side_by_side_and_drag_only_their_own_bodies() {
    let mut app = app(room2());
    app.add_plugins(SoftBodyPlugin3d::default());
    let mut world3 = SoftBodyWorld::<Dim3>::new(DT).unwrap();
    world3.set_settings(room3()).unwrap();
    app.insert_resource(world3);
    let flat = app
        .world_mut()
        .spawn((SoftBody::new(jelly()), Transform::from_xyz(0.0, 100.0, 0.0)))
        .id();
    let solid = app
        .world_mut()
        .spawn((SoftBody::new(cube()), Transform::from_xyz(0.0, 100.0, 0.0)))
        .id();
    run_steps::<Dim2>(&mut app, 10);
    assert_eq!(
        app.world().resource::<SoftBodyWorld<Dim3>>().core().steps(),
        10
    );
    // A press on the cube grabs its nearest particle; the drag holds it (continuous mode: a
    // pin); letting go releases it, whichever plugin's observer sees the event first.
    let camera = app.world_mut().spawn_empty().id();
    let location = bevy::picking::pointer::Location {
        target: bevy::camera::NormalizedRenderTarget::None {
            width: 800,
            height: 600,
        },
        position: Vec2::new(400.0, 300.0),
    };
    let corner = app
        .world()
        .get::<SoftBodyParticles>(solid)
        .unwrap()
        .positions[0];
    let id = bevy::picking::pointer::PointerId::Mouse;
    let button = bevy::picking::pointer::PointerButton::Primary;
    let hit = bevy::picking::backend::HitData::new(camera, 1.0, Some(corner), None);
    app.world_mut().trigger(bevy::picking::events::Pointer::new(
        id,
        location.clone(),
        bevy::picking::events::DragStart { button, hit },
        solid,
    ));
    let held = app.world().resource::<SoftBodyDrag>().held.unwrap();
    assert_eq!(
        (held.entity, held.particle, held.camera),
        (solid, 0, camera)
    );
    app.world_mut()
        .resource_mut::<SoftBodyWorld<Dim3>>()
        .drag_to(
            solid,
            0,
            corner + Vec3::new(0.0, 30.0, 0.0),
            Falloff::default(),
        )
        .unwrap();
    assert!(
        app.world()
            .resource::<SoftBodyWorld<Dim3>>()
            .body(solid)
            .unwrap()
            .pinned()
            .is_some()
    );
    app.world_mut().trigger(bevy::picking::events::Pointer::new(
        id,
        location,
        bevy::picking::events::DragEnd {
            button,
            distance: Vec2::ZERO,
        },
        solid,
    ));
    assert!(app.world().resource::<SoftBodyDrag>().held.is_none());
    let world3 = app.world().resource::<SoftBodyWorld<Dim3>>();
    assert!(world3.body(solid).unwrap().pinned().is_none(), "let go");
    // Each world has its own body only.
    assert!(world3.body(flat).is_none());
    assert!(
        app.world()
            .resource::<SoftBodyWorld<Dim2>>()
            .body(solid)
            .is_none()
    );
}

#[test]
fn despawned_bodies_leave_the_world_and_the_others_keep_their_entities() {
    let xs = [-120.0, 0.0, 120.0];
    let mut app = app(room2());
    let ids: Vec<Entity> = xs
        .iter()
        .map(|&x| spawn_jelly(&mut app, x, 100.0))
        .collect();
    // The same world in the core, without the middle body after step 5.
    let mut core = core_room2(&xs.map(|x| [x, 100.0]));
    run_steps::<Dim2>(&mut app, 5);
    core.step_many(5).unwrap();
    app.world_mut().despawn(ids[1]);
    core.remove(1);
    // Gone at once, before any other system runs.
    let world = app.world().resource::<SoftBodyWorld<Dim2>>();
    assert_eq!(world.core().bodies().len(), 2);
    assert!(world.body(ids[1]).is_none());
    run_steps::<Dim2>(&mut app, 40);
    core.step_many(35).unwrap();
    let world = app.world().resource::<SoftBodyWorld<Dim2>>();
    assert_eq!(world.entities().collect::<Vec<_>>(), vec![ids[0], ids[2]]);
    for (e, body) in [ids[0], ids[2]].into_iter().zip(core.bodies()) {
        assert_eq!(app.world().get::<SoftBodyParticles>(e).unwrap().steps, 40);
        assert_same_particles(&app, e, body);
    }
}

#[test]
fn a_body_despawned_inside_the_fixed_step_never_steps_again() {
    let mut app = app(room2());
    let doomed = spawn_jelly(&mut app, -50.0, 100.0);
    let kept = spawn_jelly(&mut app, 50.0, 100.0);
    app.add_systems(
        FixedUpdate,
        (move |mut commands: Commands, world: Res<SoftBodyWorld<Dim2>>| {
            if world.core().steps() == 7 {
                commands.entity(doomed).despawn();
            }
        })
        .after(SoftBodySystems::Writeback),
    );
    run_steps::<Dim2>(&mut app, 20);
    let world = app.world().resource::<SoftBodyWorld<Dim2>>();
    assert_eq!(world.core().bodies().len(), 1);
    assert_eq!(world.entities().collect::<Vec<_>>(), vec![kept]);
    // The kept body's steps are those of a world that lost the other after step 7.
    let mut core = core_room2(&[[-50.0, 100.0], [50.0, 100.0]]);
    core.step_many(7).unwrap();
    core.remove(0);
    core.step_many(13).unwrap();
    assert_same_particles(&app, kept, &core.bodies()[0]);
}

#[test]
fn a_replaced_soft_body_takes_the_old_one_out_of_the_world() {
    let mut app = app(room2());
    let entity = spawn_jelly(&mut app, 0.0, 100.0);
    run_steps::<Dim2>(&mut app, 3);
    let bigger = BodyBuilder::builtin(Builtin::Rectangle {
        width: 8,
        height: 5,
    })
    .unwrap()
    .spacing(5.0)
    .mode(Mode::Continuous);
    app.world_mut()
        .entity_mut(entity)
        .insert(SoftBody::new(bigger));
    run_steps::<Dim2>(&mut app, 6);
    let world = app.world().resource::<SoftBodyWorld<Dim2>>();
    assert_eq!(world.core().bodies().len(), 1, "no orphan left stepping");
    assert_eq!(world.body(entity).unwrap().len(), 40);
    assert_eq!(world.entities().collect::<Vec<_>>(), vec![entity]);
    assert_eq!(
        app.world()
            .get::<SoftBodyParticles>(entity)
            .unwrap()
            .positions
            .len(),
        40
    );
}

#[test]
fn a_body_that_cannot_be_built_is_reported_on_its_entity_and_the_world_goes_on() {
    let mut app = app(room2());
    let good = app
        .world_mut()
        .spawn((SoftBody::new(jelly()), Transform::from_xyz(0.0, 100.0, 0.0)))
        .id();
    let bad = app
        .world_mut()
        .spawn((
            SoftBody::new(jelly().stiffness(f32::NAN)),
            Transform::from_xyz(0.0, 200.0, 0.0),
        ))
        .id();
    run_steps::<Dim2>(&mut app, 3);
    let error = app.world().get::<SoftBodyError>(bad).unwrap();
    assert!(
        error.0.contains("stiffness"),
        "names the parameter: {error}"
    );
    let world = app.world().resource::<SoftBodyWorld<Dim2>>();
    assert!(world.body(bad).is_none());
    assert_eq!(world.core().bodies().len(), 1);
    assert_eq!(world.body(good).unwrap().steps(), 3);
    assert!(app.world().get::<SoftBodyError>(good).is_none());
}

#[test]
fn a_dragged_release_mode_body_stays_deformed_until_released_then_springs_back() {
    let mut app = app(WorldSettings::<Dim2>::default());
    let figure = BodyBuilder::builtin(Builtin::Human).unwrap().spacing(4.0);
    let entity = app
        .world_mut()
        .spawn((SoftBody::new(figure), Transform::default()))
        .id();
    app.update();
    let (particle, start) = {
        let world = app.world().resource::<SoftBodyWorld<Dim2>>();
        let body = world.body(entity).unwrap();
        let top = body
            .positions()
            .iter()
            .map(|p| Vec3::new(p.x, p.y, 0.0))
            .fold(Vec3::splat(f32::MIN), |a, p| if p.y > a.y { p } else { a });
        let particle = world.grab(entity, top, 8.0).unwrap();
        let p = body.positions()[particle];
        (particle, Vec3::new(p.x, p.y, 0.0))
    };
    let target = start + Vec3::new(30.0, 10.0, 0.0);
    {
        let mut world = app.world_mut().resource_mut::<SoftBodyWorld<Dim2>>();
        let dragged = world
            .drag_to(entity, particle, target, Falloff::default())
            .unwrap();
        assert!(dragged);
        let p = world.body(entity).unwrap().positions()[particle];
        assert!((p.x - target.x).abs() < 1e-4 && (p.y - target.y).abs() < 1e-4);
        // Bad input is refused, and the body keeps its shape.
        assert!(
            world
                .drag_to(entity, particle, Vec3::NAN, Falloff::default())
                .is_err()
        );
        assert!(
            world
                .drag_to(entity, 9999, target, Falloff::default())
                .is_err()
        );
    }
    run_steps::<Dim2>(&mut app, 30);
    let world = app.world().resource::<SoftBodyWorld<Dim2>>();
    let p = world.body(entity).unwrap().positions()[particle];
    assert!(
        (p.x - target.x).abs() < 1e-4,
        "stays where it was put until `s`"
    );
    let mut world = app.world_mut().resource_mut::<SoftBodyWorld<Dim2>>();
    assert!(world.release(entity));
    let deformed = world.body(entity).unwrap().max_goal_distance();
    assert!(deformed > 5.0, "{deformed}");
    run_steps::<Dim2>(&mut app, 600);
    let world = app.world().resource::<SoftBodyWorld<Dim2>>();
    let body = world.body(entity).unwrap();
    assert!(body.is_at_rest());
    assert!(
        body.max_goal_distance() < 0.02 * deformed,
        "back in shape: {} of {deformed}",
        body.max_goal_distance()
    );
}
