//! The plugin: which systems run when, and what they do to the world and the entities.
//!
//! # Design
//!
//! The core world owns the bodies, as it must: collisions between bodies and the world's stages
//! see all of them at once. Entities hold a [`SoftBody`] that is only a handle once the body is
//! added, and the plugin copies results back to components after each step — the same split as
//! `bevy_rapier`'s. [`SoftBodyPlugin`]'s docs give the order of the systems.

use std::marker::PhantomData;
use std::time::Duration;

use bevy::prelude::*;

use crate::body::Pending;
use crate::{BevyDim, SoftBody, SoftBodyError, SoftBodyParticles, SoftBodyWorld};

/// Adds soft bodies of dimension `D` ([`softbody::Dim2`] or [`softbody::Dim3`]) to an app: the
/// [`SoftBodyWorld`] resource, stepping in `FixedUpdate`, meshes, the points view and dragging
/// through Bevy's picking. Its systems, every frame:
///
/// 1. `PreUpdate`: new [`SoftBody`] entities are built and added, in the order of their entity
///    indices (so a scene spawned the same way steps the same way); Bevy's fixed timestep is set
///    to the world's (unless [`SoftBodyPlugin::keep_fixed_timestep`]).
/// 2. `FixedUpdate` ([`SoftBodySystems`]): bodies spawned since are added; the world takes one
///    step; every body's [`SoftBodyParticles`] and `Transform` are written, and a
///    [`SoftBodyAtRest`] message is sent for each body that came to rest.
/// 3. `PostUpdate`: meshes follow the particles ([`SoftBodyMesh`](crate::SoftBodyMesh)), and the
///    points view is drawn where gizmos are on.
///
/// A body leaves the world the moment its component is removed or replaced, or its entity
/// despawned (an observer of the component's discard), so no step ever sees a body whose entity
/// is gone, whichever schedule despawned it. A step that returns an error is logged and kept as
/// [`SoftBodyWorld::last_error`].
///
/// Add it once per dimension the game uses ([`SoftBodyPlugin2d`], [`SoftBodyPlugin3d`]): the two
/// worlds do not see each other's bodies; they share the [`SoftBodyDrag`](crate::SoftBodyDrag).
///
/// Both plugins set Bevy's fixed timestep to their world's step: give the two worlds the same step,
/// or call [`SoftBodyPlugin::keep_fixed_timestep`] on one (or both, to keep a timestep the game
/// chose, e.g. for its rigid bodies: the world then takes one step of its own `dt` per fixed
/// update, and runs faster or slower than real time by their ratio).
pub struct SoftBodyPlugin<D: BevyDim> {
    set_timestep: bool,
    _dim: PhantomData<D>,
}

impl<D: BevyDim> SoftBodyPlugin<D> {
    /// Leaves Bevy's fixed timestep as the game set it.
    pub fn keep_fixed_timestep(mut self) -> Self {
        self.set_timestep = false;
        self
    }
}

/// The plugin for 2D bodies.
pub type SoftBodyPlugin2d = SoftBodyPlugin<softbody::Dim2>;
/// The plugin for 3D bodies.
pub type SoftBodyPlugin3d = SoftBodyPlugin<softbody::Dim3>;

impl<D: BevyDim> Default for SoftBodyPlugin<D> {
    fn default() -> Self {
        Self {
            set_timestep: true,
            _dim: PhantomData,
        }
    }
}

/// The plugin's system sets in `FixedUpdate`, in this order: order a game's own systems against
/// them (after [`SoftBodySystems::Writeback`] to read this step's particles).
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SoftBodySystems {
    /// New bodies join the world.
    Add,
    /// The world steps.
    Step,
    /// Particles, transforms and rest messages are written.
    Writeback,
}

/// Sent when a body comes to rest (the core's [`BodyState::AtRest`](softbody::BodyState::AtRest)),
/// after the step it came to rest in: once for each time it does, even where it moved and came to
/// rest again between two fixed updates.
#[derive(Message, Clone, Copy, Debug, PartialEq, Eq)]
pub struct SoftBodyAtRest {
    /// The body's entity.
    pub entity: Entity,
    /// The body's step count when it came to rest.
    pub step: u64,
}

impl<D: BevyDim> Plugin for SoftBodyPlugin<D> {
    fn build(&self, app: &mut App) {
        app.init_resource::<SoftBodyWorld<D>>()
            .add_message::<SoftBodyAtRest>()
            .configure_sets(
                FixedUpdate,
                (
                    SoftBodySystems::Add,
                    SoftBodySystems::Step,
                    SoftBodySystems::Writeback,
                )
                    .chain(),
            )
            .add_observer(take_out::<D>)
            .add_systems(PreUpdate, add_bodies::<D>)
            .add_systems(
                FixedUpdate,
                (
                    add_bodies::<D>.in_set(SoftBodySystems::Add),
                    step_world::<D>.in_set(SoftBodySystems::Step),
                    write_back::<D>.in_set(SoftBodySystems::Writeback),
                ),
            );
        if self.set_timestep {
            app.add_systems(
                PreUpdate,
                match_fixed_timestep::<D>
                    .after(add_bodies::<D>)
                    .run_if(resource_exists::<Time<Fixed>>),
            );
        }
        crate::mesh::build::<D>(app);
        crate::points::build::<D>(app);
        crate::picking::build::<D>(app);
    }
}

/// Sets Bevy's fixed timestep to the world's step, so one `FixedUpdate` is one step.
fn match_fixed_timestep<D: BevyDim>(world: Res<SoftBodyWorld<D>>, mut time: ResMut<Time<Fixed>>) {
    let dt = Duration::from_secs_f64(world.core().dt());
    if time.timestep() != dt {
        time.set_timestep(dt);
    }
}

/// Takes a body out of the world when its component is removed or replaced, or its entity
/// despawned.
fn take_out<D: BevyDim>(
    discarded: On<Discard, SoftBody<D>>,
    bodies: Query<&SoftBody<D>>,
    mut world: ResMut<SoftBodyWorld<D>>,
) {
    if let Ok(soft) = bodies.get(discarded.entity)
        && soft.key != 0
    {
        world.remove_key(soft.key);
    }
}

type NewBody<'a, D> = (
    Entity,
    &'a mut SoftBody<D>,
    &'a mut Transform,
    &'a mut SoftBodyParticles,
);

/// Builds and adds the bodies not yet in the world, in entity order, placed by their transforms.
fn add_bodies<D: BevyDim>(
    mut commands: Commands,
    mut bodies: Query<NewBody<D>>,
    mut world: ResMut<SoftBodyWorld<D>>,
) {
    let mut new: Vec<_> = bodies
        .iter_mut()
        .filter(|(_, b, _, _)| b.pending.is_some())
        .collect();
    if new.is_empty() {
        return;
    }
    // Spawn order (an entity's index), not `Entity`'s own order, which is by opaque bits.
    new.sort_by_key(|(e, ..)| e.index_u32());
    for (entity, mut soft, mut transform, mut particles) in new {
        let Some(pending) = soft.pending.take() else {
            continue;
        };
        match place::<D>(pending, &transform) {
            Ok(body) => {
                world.add(entity, body);
                let Some(body) = world.body(entity) else {
                    continue;
                };
                soft.key = body.key();
                soft.reported_rest = body.rest_step();
                write_body::<D>(body, &mut transform, &mut particles);
                commands.entity(entity).remove::<SoftBodyError>();
            }
            Err(e) => {
                error!("soft body {entity}: {e}");
                commands.entity(entity).insert(SoftBodyError(e.to_string()));
            }
        }
    }
}

/// Builds a pending body; a builder's body goes where `transform` says (see [`SoftBody`]), in
/// the state it was built in, its goals and pose turned with it.
fn place<D: BevyDim>(
    pending: Pending<D>,
    transform: &Transform,
) -> Result<softbody::Body<D>, softbody::Error> {
    let builder = match pending {
        Pending::Body(body) => return Ok(*body),
        Pending::Builder(builder) => builder,
    };
    let mut body = builder
        .origin(D::from_vec3(transform.translation))
        .build()?;
    let turn = D::from_quat(transform.rotation);
    if turn == D::Rotation::default() {
        return Ok(body);
    }
    let c = D::narrow(body.centre_of_mass());
    let turned: Vec<D::Vector> = body
        .positions()
        .iter()
        .map(|&p| c + D::turn(transform.rotation, p - c))
        .collect();
    let still = vec![D::zero(); body.len()];
    let state = body.state();
    body.adopt_steps(&turned, &still, state, 0)?;
    let mut pose = *body.pose();
    pose.rotation = turn;
    pose.linear = D::rotation_matrix(turn);
    pose.quadratic = None;
    body.adopt_pose(&turned, pose)?;
    Ok(body)
}

/// Steps the world once.
fn step_world<D: BevyDim>(mut world: ResMut<SoftBodyWorld<D>>) {
    if let Err(e) = world.step() {
        error!("soft body world step {}: {e}", world.core().steps() + 1);
    }
}

/// Writes every body's particles and transform; sends the rest messages.
fn write_back<D: BevyDim>(
    mut bodies: Query<(
        Entity,
        &mut SoftBody<D>,
        &mut Transform,
        &mut SoftBodyParticles,
    )>,
    world: Res<SoftBodyWorld<D>>,
    mut at_rest: MessageWriter<SoftBodyAtRest>,
) {
    for (entity, mut soft, mut transform, mut particles) in &mut bodies {
        let Some(body) = world.body(entity) else {
            continue;
        };
        write_body::<D>(body, &mut transform, &mut particles);
        let rest = body.rest_step();
        if rest != soft.reported_rest {
            if let Some(step) = rest {
                at_rest.write(SoftBodyAtRest { entity, step });
            }
            soft.reported_rest = rest;
        }
    }
}

/// Copies a body's particles into its components, and its centre of mass and rotation into its
/// transform (a 2D body keeps its `z`).
fn write_body<D: BevyDim>(
    body: &softbody::Body<D>,
    transform: &mut Transform,
    particles: &mut SoftBodyParticles,
) {
    let lift = if D::N == 2 {
        Vec3::new(0.0, 0.0, transform.translation.z)
    } else {
        Vec3::ZERO
    };
    particles.positions.clear();
    particles
        .positions
        .extend(body.positions().iter().map(|&p| D::to_vec3(p) + lift));
    particles.velocities.clear();
    particles
        .velocities
        .extend(body.velocities().iter().map(|&v| D::to_vec3(v)));
    particles.state = Some(body.state());
    particles.steps = body.steps();
    transform.translation = D::to_vec3(D::narrow(body.centre_of_mass())) + lift;
    transform.rotation = D::to_quat(body.pose().rotation);
}
