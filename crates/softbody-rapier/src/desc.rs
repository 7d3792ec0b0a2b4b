//! Rigid bodies described without Rapier's types: what a scene file or a binding gives, the same
//! for 2D and 3D (points as slices of 2 or 3 numbers), and the trait through which code generic
//! over the dimension uses either module's [`Coupling`](dim2::Coupling).

use softbody::{Dim, Error, World};

#[cfg(all(doc, feature = "rapier"))]
use crate::dim2;
use crate::{CouplingError, CouplingStats};

/// How a rigid body moves.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum RigidKind {
    /// Moved by forces, contacts and the soft bodies.
    Dynamic,
    /// Never moves.
    Fixed,
    /// Moves at its velocity, pushed by nothing.
    Kinematic,
}

/// A rigid body's shape. Lengths in world units; points of 2 or 3 numbers.
#[derive(Clone, Debug, PartialEq)]
pub enum RigidShape {
    /// A disc (a sphere in 3D).
    Ball {
        /// Positive.
        radius: f32,
    },
    /// A box of these half-extents.
    Cuboid {
        /// One per axis, each positive.
        half: Vec<f32>,
    },
    /// The points within `radius` of a segment of `2 half_length` along the body's x axis.
    Capsule {
        /// At least 0.
        half_length: f32,
        /// Positive.
        radius: f32,
    },
    /// The convex hull of these points (at least 3, not all on a line; 4 not on a plane in 3D).
    Convex {
        /// The points, in the body's frame.
        points: Vec<Vec<f32>>,
    },
    /// A triangle mesh (a surface, not a volume).
    Trimesh {
        /// The vertices, in the body's frame.
        vertices: Vec<Vec<f32>>,
        /// Three vertex indices per triangle.
        triangles: Vec<[u32; 3]>,
    },
    /// A heightfield: heights at evenly spaced points along x (2D: one row), or on a grid of
    /// rows along z and columns along x (3D), centred on the body, scaled by `scale`.
    Heightfield {
        /// The heights: one row in 2D; in 3D rows of equal length.
        heights: Vec<Vec<f32>>,
        /// The whole field's size along x (and z in 3D) and the factor of the heights along y.
        scale: Vec<f32>,
    },
}

/// The most vertices, triangles or heights a shape may have.
pub const MAX_SHAPE_POINTS: usize = 1 << 20;

/// A rigid body to add to a coupling: Rapier's body and one collider.
#[derive(Clone, Debug, PartialEq)]
pub struct RigidBodyDesc {
    /// How it moves.
    pub kind: RigidKind,
    /// Its collider's shape.
    pub shape: RigidShape,
    /// Its centre, 2 or 3 numbers.
    pub position: Vec<f32>,
    /// Its orientation: `[angle]` in radians in 2D, a quaternion `[x, y, z, w]` in 3D (normalised
    /// here; not zero).
    pub rotation: Vec<f32>,
    /// Its velocity, world units/s.
    pub velocity: Vec<f32>,
    /// Its angular velocity, radians/s: `[ω]` in 2D, `[ωx, ωy, ωz]` in 3D.
    pub angular_velocity: Vec<f32>,
    /// Mass per unit area (2D) or volume (3D), positive; `None` with `mass` given.
    pub density: Option<f32>,
    /// The whole body's mass, positive (instead of `density`).
    pub mass: Option<f32>,
    /// Coulomb friction, at least 0.
    pub friction: f32,
    /// Restitution in [0, 1].
    pub restitution: f32,
}

impl RigidBodyDesc {
    /// A body of `kind` and `shape` at the origin, at rest, density 1, friction 0.5, restitution 0,
    /// in `dimensions` (2 or 3).
    pub fn new(kind: RigidKind, shape: RigidShape, dimensions: usize) -> Self {
        Self {
            kind,
            shape,
            position: vec![0.0; dimensions],
            rotation: if dimensions == 3 {
                vec![0.0, 0.0, 0.0, 1.0]
            } else {
                vec![0.0]
            },
            velocity: vec![0.0; dimensions],
            angular_velocity: vec![0.0; if dimensions == 3 { 3 } else { 1 }],
            density: Some(1.0),
            mass: None,
            friction: 0.5,
            restitution: 0.0,
        }
    }
}

/// Where a rigid body is and how it moves, as numbers: what a scene's result reports.
#[derive(Clone, Debug, PartialEq)]
pub struct RigidState {
    /// Its centre (the body's origin), 2 or 3 numbers.
    pub position: Vec<f32>,
    /// `[angle]` (2D) or a unit quaternion `[x, y, z, w]` (3D).
    pub rotation: Vec<f32>,
    /// Velocity of its centre of mass.
    pub velocity: Vec<f32>,
    /// `[ω]` (2D) or `[ωx, ωy, ωz]` (3D).
    pub angular_velocity: Vec<f32>,
    /// Its mass (0 for a fixed or kinematic body).
    pub mass: f32,
    /// Its first collider's friction coefficient.
    pub friction: f32,
}

/// A rigid body's outline for drawing: closed or open polylines in world coordinates (2 or 3
/// numbers a point), and how the body moves.
#[derive(Clone, Debug, PartialEq)]
pub struct RigidOutline {
    /// The body's index among those added through [`CouplingOf::add_rigid`], if it was.
    pub index: Option<usize>,
    /// How it moves.
    pub kind: RigidKind,
    /// Polylines; each closed (its last point joined to its first) when `closed`.
    pub lines: Vec<(Vec<Vec<f32>>, bool)>,
}

/// A coupling of either dimension, for code generic over it: [`dim2::Coupling`] is
/// `CouplingOf<Dim2>`, [`dim3::Coupling`](crate::dim3::Coupling) `CouplingOf<Dim3>`.
pub trait CouplingOf<D: Dim>: Default + Send {
    /// One step of `soft` and the Rapier world together.
    ///
    /// # Errors
    /// As [`World::step`].
    fn step(&mut self, soft: &mut World<D>) -> Result<(), Error>;

    /// Adds a rigid body; returns its index among the bodies added this way.
    ///
    /// # Errors
    /// [`CouplingError::Invalid`] naming the value at fault.
    fn add_rigid(&mut self, desc: &RigidBodyDesc) -> Result<usize, CouplingError>;

    /// The rigid bodies added through [`CouplingOf::add_rigid`], in that order.
    fn rigid_count(&self) -> usize;

    /// Rigid body `index`'s state now.
    fn rigid_state(&self, index: usize) -> Option<RigidState>;

    /// Holds the particles of `soft`'s body `body` within `radius` of `at` to rigid body `rigid`
    /// (an index of [`CouplingOf::add_rigid`]) or, with `None`, in place.
    ///
    /// # Errors
    /// As [`dim2::Coupling::attach`], and [`CouplingError::NoRigidBody`] for an index not added.
    fn attach_to(
        &mut self,
        soft: &World<D>,
        body: usize,
        at: D::Vector,
        radius: f32,
        rigid: Option<usize>,
        stiffness: f32,
    ) -> Result<usize, CouplingError>;

    /// Mirrors `soft`'s walls and obstacles for the rigid bodies (or stops).
    fn mirror(&mut self, soft: &World<D>, on: bool);

    /// Every rigid body's outline (mirrors left out).
    fn outlines(&self) -> Vec<RigidOutline>;

    /// Where the time went.
    fn coupling_stats(&self) -> CouplingStats;

    /// Rigid body `index`'s kind, if there is one.
    fn rigid_kind(&self, index: usize) -> Option<RigidKind>;

    /// The rigid body (an index of [`CouplingOf::add_rigid`]) under `origin`, and the point where
    /// it is met: along the ray from `origin` in the direction `dir` (the nearest hit), or, for a
    /// zero `dir`, the body containing `origin` or the nearest within `radius` of it.
    fn pick_rigid(
        &self,
        origin: D::Vector,
        dir: D::Vector,
        radius: f32,
    ) -> Option<(usize, D::Vector)>;

    /// Takes hold of rigid body `index` by the world point `at` (as a pointer does): from then
    /// on, until [`CouplingOf::let_go_rigid`], every substep pulls that point of the body towards
    /// the target of [`CouplingOf::drag_rigid`] (at first `at` itself).
    ///
    /// # Errors
    /// [`CouplingError::NoRigidBody`] for an index not added; [`CouplingError::Invalid`] for a
    /// fixed body or a point that is not finite.
    fn hold_rigid(&mut self, index: usize, at: D::Vector) -> Result<(), CouplingError>;

    /// Moves the target the held point is pulled to (nothing if nothing is held).
    fn drag_rigid(&mut self, target: D::Vector);

    /// Lets go of the held rigid body.
    fn let_go_rigid(&mut self);

    /// The held rigid body: its index, the held point where it is now, and the target.
    fn held_rigid(&self) -> Option<(usize, D::Vector, D::Vector)>;

    /// Sets rigid body `index`'s density (mass per unit area in 2D, volume in 3D: its mass follows
    /// its shape) and its collider's friction; `None` keeps one as it is.
    ///
    /// # Errors
    /// [`CouplingError::NoRigidBody`] for an index not added; [`CouplingError::Invalid`] for a
    /// density that is not positive and finite or a friction that is negative or not finite.
    fn set_rigid_material(
        &mut self,
        index: usize,
        density: Option<f32>,
        friction: Option<f32>,
    ) -> Result<(), CouplingError>;

    /// Removes rigid body `index` with its colliders and the attachments to it; the later
    /// indices move down by one. Returns whether there was one.
    fn remove_rigid(&mut self, index: usize) -> bool;

    /// Whether any dynamic or kinematic rigid body is moving (awake, with any speed).
    fn rigid_moving(&self) -> bool;
}
