//! The soft body component, and what the plugin writes back to its entity.

use bevy::math::Vec3;
use bevy::prelude::{Component, Transform};
use softbody::{Body, BodyBuilder, BodyState};

use crate::BevyDim;

/// A soft body: an entity with this component (and a [`Transform`], which it requires) is a body
/// of the [`SoftBodyWorld`](crate::SoftBodyWorld).
///
/// Made from the core's own [`BodyBuilder`] (blueprint, voxels or points, and every material
/// parameter) or from a built [`Body`]. The plugin builds it and adds it to the world in
/// `PreUpdate` of the frame after it was spawned (or the next fixed step, whichever comes first).
///
/// **The entity's `Transform` places a body made from a builder**, as it is when the body is
/// added: the rest centre of mass goes to its translation (this replaces the builder's
/// [`origin`](BodyBuilder::origin), and a point set's own place) and the body is turned by its
/// rotation (2D: by the twist about `z`; a 2D body keeps the translation's `z` for drawing order),
/// keeping its state: a body at rest stays at rest, turned. Its scale is not applied to the
/// physics. A body made with [`SoftBody::from_body`] keeps the positions it has. From then on the
/// plugin **writes** the `Transform` after every step: the translation is the centre of mass and
/// the rotation the body's fitted rotation, so children and cameras can follow the body. Use
/// top-level entities (a parent's transform is not taken into account), and move a body through
/// the world ([`SoftBodyWorld::body_mut`](crate::SoftBodyWorld::body_mut)), not by its transform.
///
/// Replacing the component (inserting another `SoftBody`) or removing it takes the old body out
/// of the world at once; the new one is added as any new body is.
///
/// A body that cannot be built (bad parameters, an empty blueprint) is not added: the entity gets
/// a [`SoftBodyError`] that says why, and the error is logged.
///
/// See also [`SoftBodyParticles`] (its particles, for other systems), [`SoftBodyMesh`](crate::SoftBodyMesh)
/// and [`SoftBodyPoints`](crate::SoftBodyPoints) (drawing it).
#[derive(Component)]
#[require(Transform, SoftBodyParticles)]
pub struct SoftBody<D: BevyDim> {
    pub(crate) pending: Option<Pending<D>>,
    /// The body's key in the core world once added (0 before).
    pub(crate) key: u64,
    /// The rest step last reported by a [`SoftBodyAtRest`](crate::SoftBodyAtRest) message.
    pub(crate) reported_rest: Option<u64>,
}

/// A body waiting to be added to the world.
pub(crate) enum Pending<D: BevyDim> {
    Builder(Box<BodyBuilder<D>>),
    Body(Box<Body<D>>),
}

impl<D: BevyDim> SoftBody<D> {
    /// A body the plugin builds from `builder` (its errors are reported on the entity).
    pub fn new(builder: BodyBuilder<D>) -> Self {
        Self::pending(Pending::Builder(Box::new(builder)))
    }

    /// A body already built, added where its particles are (its transform does not move it).
    pub fn from_body(body: Body<D>) -> Self {
        Self::pending(Pending::Body(Box::new(body)))
    }

    fn pending(pending: Pending<D>) -> Self {
        Self {
            pending: Some(pending),
            key: 0,
            reported_rest: None,
        }
    }

    /// The body's key in the core [`World`](softbody::World), once it was added.
    pub fn key(&self) -> Option<u64> {
        (self.key != 0).then_some(self.key)
    }
}

/// A soft body's particles, in world coordinates, as the last step left them: written by the
/// plugin after every fixed step (and when the body is added), for other systems to read. A 2D
/// body's particles lie at its `Transform`'s `z`.
#[derive(Component, Clone, Debug, Default, PartialEq)]
pub struct SoftBodyParticles {
    /// Positions, in particle order.
    pub positions: Vec<Vec3>,
    /// Velocities, world units per second.
    pub velocities: Vec<Vec3>,
    /// The body's state (`None` until the body is added).
    pub state: Option<BodyState>,
    /// Steps the body has taken.
    pub steps: u64,
}

impl SoftBodyParticles {
    /// Whether the body is at rest.
    pub fn is_at_rest(&self) -> bool {
        matches!(self.state, Some(BodyState::AtRest { .. }))
    }
}

/// Why a [`SoftBody`] could not be built or added: the core's error, in words that name the
/// parameter or input at fault.
#[derive(Component, Clone, Debug, PartialEq, Eq)]
pub struct SoftBodyError(pub String);

impl std::fmt::Display for SoftBodyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}
