//! The world resource: the core world, and which entity is which body.

use std::collections::HashMap;

use bevy::math::Vec3;
use bevy::prelude::{Entity, Resource};
use softbody::{Body, Bounds, Error, Falloff, Mode, World, WorldSettings};

use crate::BevyDim;

/// The soft bodies' world: the core [`World`] (gravity, walls, obstacles, collisions between
/// bodies, its fixed step), and which entity each body belongs to.
///
/// A body that breaks (fracture, cuts) falls into pieces in the core world; all of them step and
/// collide, and the entity keeps the piece that stayed in the body's place (the first): its
/// particles, mesh and messages are that piece's.
///
/// The plugin steps it once per `FixedUpdate` and sets Bevy's fixed timestep to its
/// [`dt`](World::dt). Insert one of your own before or after adding the plugin to choose the step
/// and settings; the plugin inserts [`SoftBodyWorld::default`] (1/60 s, no gravity, no walls) where
/// there is none.
///
/// ```
/// use bevy::math::Vec3;
/// use bevy_softbody::SoftBodyWorld;
/// use softbody::Dim2;
///
/// let mut world = SoftBodyWorld::<Dim2>::new(1.0 / 60.0).unwrap();
/// world.set_gravity(Vec3::new(0.0, -300.0, 0.0)).unwrap();
/// world.set_walls(Vec3::new(-200.0, 0.0, 0.0), Vec3::new(200.0, 400.0, 0.0)).unwrap();
/// assert!(world.core().is_physical());
/// // Bad values are refused with the setting's name, and the world keeps what it had.
/// assert!(world.set_gravity(Vec3::new(f32::NAN, 0.0, 0.0)).is_err());
/// assert_eq!(world.core().settings().gravity.y, -300.0);
/// ```
#[derive(Resource)]
pub struct SoftBodyWorld<D: BevyDim> {
    world: World<D>,
    /// Each added entity's body key.
    keys: HashMap<Entity, u64>,
    /// Each key's body index (the first piece, for a body that broke).
    index: HashMap<u64, usize>,
    /// The entity of each key.
    entities: HashMap<u64, Entity>,
    last_error: Option<Error>,
}

impl<D: BevyDim> Default for SoftBodyWorld<D> {
    fn default() -> Self {
        // 1/60 s is inside the step's range, so this cannot fail.
        Self::from_core(World::new(1.0 / 60.0).unwrap_or_else(|_| unreachable!()))
    }
}

impl<D: BevyDim> SoftBodyWorld<D> {
    /// An empty world with steps of `dt` seconds.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] outside the step's range.
    pub fn new(dt: f64) -> Result<Self, Error> {
        Ok(Self::from_core(World::new(dt)?))
    }

    /// A world around a core world, with its bodies and obstacles (bodies already in it belong to
    /// no entity).
    pub fn from_core(world: World<D>) -> Self {
        Self {
            world,
            keys: HashMap::new(),
            index: HashMap::new(),
            entities: HashMap::new(),
            last_error: None,
        }
    }

    /// The core world.
    pub fn core(&self) -> &World<D> {
        &self.world
    }

    /// The core world, to change settings, add obstacles or reach bodies directly. Adding or
    /// removing bodies here bypasses the entities: spawn and despawn [`SoftBody`](crate::SoftBody)
    /// entities instead.
    pub fn core_mut(&mut self) -> &mut World<D> {
        &mut self.world
    }

    /// The world's settings.
    pub fn settings(&self) -> WorldSettings<D> {
        self.world.settings()
    }

    /// Replaces the settings.
    ///
    /// # Errors
    /// The first setting out of range, by name; the world is unchanged.
    pub fn set_settings(&mut self, settings: WorldSettings<D>) -> Result<(), Error> {
        self.world.set_settings(settings)
    }

    /// Sets gravity, world units/s² (2D ignores `z`).
    ///
    /// # Errors
    /// A component out of range or not finite; the world is unchanged.
    pub fn set_gravity(&mut self, gravity: Vec3) -> Result<(), Error> {
        let mut settings = self.world.settings();
        settings.gravity = D::from_vec3(gravity);
        self.world.set_settings(settings)
    }

    /// Puts the world in a box of walls from corner `min` to corner `max` (2D ignores `z`).
    ///
    /// # Errors
    /// A non-finite corner or a side not longer than zero; the world is unchanged.
    pub fn set_walls(&mut self, min: Vec3, max: Vec3) -> Result<(), Error> {
        let mut settings = self.world.settings();
        settings.bounds = Some(Bounds::new(D::from_vec3(min), D::from_vec3(max))?);
        self.world.set_settings(settings)
    }

    /// Turns collisions between bodies' particles on or off.
    pub fn set_particle_collisions(&mut self, on: bool) {
        let mut settings = self.world.settings();
        settings.particle_collisions = on;
        // Only the flag changed, and flags have no range.
        let _ = self.world.set_settings(settings);
    }

    /// The body of `entity`, once added.
    pub fn body(&self, entity: Entity) -> Option<&Body<D>> {
        let i = self.index_of(entity)?;
        self.world.bodies().get(i)
    }

    /// The body of `entity`, to change its material, state or particles.
    pub fn body_mut(&mut self, entity: Entity) -> Option<&mut Body<D>> {
        let i = self.index_of(entity)?;
        self.world.bodies_mut().get_mut(i)
    }

    /// The entity of body `index` of the core world, if it belongs to one.
    pub fn entity_of(&self, index: usize) -> Option<Entity> {
        let key = self.world.bodies().get(index)?.key();
        self.entities.get(&key).copied()
    }

    /// The entities with bodies, once each, in the order the world steps them.
    pub fn entities(&self) -> impl Iterator<Item = Entity> + '_ {
        self.world
            .bodies()
            .iter()
            .enumerate()
            .filter(|(i, b)| self.index.get(&b.key()) == Some(i))
            .filter_map(|(_, b)| self.entities.get(&b.key()).copied())
    }

    /// The index of `entity`'s body in the core world.
    pub fn index_of(&self, entity: Entity) -> Option<usize> {
        self.index.get(self.keys.get(&entity)?).copied()
    }

    /// Releases `entity`'s body (the thesis's `s`): fits the rigid pose, fixes the goals, and the
    /// body springs back to its shape. Returns whether there was such a body.
    pub fn release(&mut self, entity: Entity) -> bool {
        self.body_mut(entity).map(Body::release).is_some()
    }

    /// Releases every body (see [`SoftBodyWorld::release`]).
    pub fn release_all(&mut self) {
        for b in self.world.bodies_mut() {
            b.release();
        }
    }

    /// The particle of `entity`'s body nearest `point` (world coordinates; 2D ignores `z`) within
    /// `radius`, or the nearest of all when none is that near. `None` without such a body.
    pub fn grab(&self, entity: Entity, point: Vec3, radius: f32) -> Option<usize> {
        let body = self.body(entity)?;
        let p = D::from_vec3(point);
        body.pick(p, radius)
            .or_else(|| body.pick(p, f32::MAX.sqrt()))
    }

    /// Moves particle `particle` of `entity`'s body to `target` (world coordinates; 2D ignores
    /// `z`), the way the app's mouse does: a release-mode body is dragged by the difference, its
    /// other particles following by `falloff`, and stays deformed until released; a
    /// continuous-mode body has the particle held there (a pin) while the rest follows through
    /// shape matching, until [`SoftBodyWorld::let_go`]. Returns whether there was such a body.
    ///
    /// # Errors
    /// No such particle, a non-finite target or a bad falloff; the body is unchanged.
    pub fn drag_to(
        &mut self,
        entity: Entity,
        particle: usize,
        target: Vec3,
        falloff: Falloff,
    ) -> Result<bool, Error> {
        let Some(body) = self.body_mut(entity) else {
            return Ok(false);
        };
        let target = D::from_vec3(target);
        match body.mode() {
            Mode::Continuous => body.pin(particle, target)?,
            Mode::Release => {
                let Some(&at) = body.positions().get(particle) else {
                    return Err(Error::NoSuchParticle {
                        index: particle,
                        count: body.len(),
                    });
                };
                body.drag(particle, target - at, falloff)?;
            }
        }
        Ok(true)
    }

    /// Lets go of a particle held by [`SoftBodyWorld::drag_to`] (continuous mode).
    pub fn let_go(&mut self, entity: Entity) {
        if let Some(body) = self.body_mut(entity) {
            body.unpin();
        }
    }

    /// The error of the last step, if it failed.
    pub fn last_error(&self) -> Option<&Error> {
        self.last_error.as_ref()
    }

    /// Takes one step of the world (the plugin calls this in `FixedUpdate`).
    ///
    /// # Errors
    /// The core step's error, kept as [`SoftBodyWorld::last_error`] too.
    pub fn step(&mut self) -> Result<(), Error> {
        let result = self.world.step();
        self.last_error = result.as_ref().err().cloned();
        self.reindex();
        result
    }

    /// Adds `body` for `entity` (first taking out the body it had, if any); returns its index.
    pub(crate) fn add(&mut self, entity: Entity, body: Body<D>) -> usize {
        self.remove(entity);
        let index = self.world.add(body);
        let key = self.world.bodies()[index].key();
        self.keys.insert(entity, key);
        self.entities.insert(key, entity);
        self.index.insert(key, index);
        index
    }

    /// Removes `entity`'s body and its pieces; returns whether it had one.
    pub(crate) fn remove(&mut self, entity: Entity) -> bool {
        let Some(key) = self.keys.remove(&entity) else {
            return false;
        };
        self.remove_key(key);
        true
    }

    /// Removes the body with `key` and its pieces (a body replaced on its entity).
    pub(crate) fn remove_key(&mut self, key: u64) {
        if let Some(entity) = self.entities.remove(&key)
            && self.keys.get(&entity) == Some(&key)
        {
            self.keys.remove(&entity);
        }
        let pieces: Vec<usize> = self.world.pieces_of(key).collect();
        for &i in pieces.iter().rev() {
            self.world.remove(i);
        }
        self.reindex();
    }

    /// Rebuilds the key → index map (bodies shift when one is removed; pieces are appended).
    fn reindex(&mut self) {
        self.index.clear();
        for (i, b) in self.world.bodies().iter().enumerate() {
            self.index.entry(b.key()).or_insert(i);
        }
    }
}
