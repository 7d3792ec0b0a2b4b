//! Rigid bodies in the app: what `b` drops at the pointer (a box or a ball, its size, density
//! and friction). The panel's part is `controls.rs`'s, the commands are `physics.rs`'s.
//!
//! Sizes and densities are relative to the soft bodies on screen (a size of 3 is three particle
//! spacings, a density of 1 is as dense as the bodies), so the same settings make sense in a
//! scene in metres and in the app's pixel-sized world alike.

use softbody::params::{Bound, ParamSpec};
use softbody::{Dim, World};

pub use crate::rigid::{DropShape, DropSpec};

/// The size of a dropped rigid body.
pub const RIGID_SIZE: ParamSpec = ParamSpec {
    key: "rigid_size",
    label: "Rigid body size",
    unit: "particle spacings",
    min: 0.5,
    min_bound: Bound::Inclusive,
    max: 50.0,
    max_bound: Bound::Inclusive,
    slider_max: 20.0,
    logarithmic: true,
    default: 3.0,
    effect: "Half the side of a box, or the radius of a ball, that b drops: in spacings of the first body's particles.",
    thesis: "",
};

/// The density of rigid bodies.
pub const RIGID_DENSITY: ParamSpec = ParamSpec {
    key: "rigid_density",
    label: "Rigid density",
    unit: "× the soft bodies'",
    min: 0.01,
    min_bound: Bound::Inclusive,
    max: 100.0,
    max_bound: Bound::Inclusive,
    slider_max: 20.0,
    logarithmic: true,
    default: 1.0,
    effect: "Mass per area (3D: volume) of the dynamic rigid bodies, against the soft bodies' (a particle's mass over its spacing squared, or cubed): 1 is as heavy as a jelly of the same size. Changing it changes every dynamic rigid body.",
    thesis: "",
};

/// The friction of rigid bodies.
pub const RIGID_FRICTION: ParamSpec = ParamSpec {
    key: "rigid_friction",
    label: "Rigid friction",
    unit: "1",
    min: 0.0,
    min_bound: Bound::Inclusive,
    max: 10.0,
    max_bound: Bound::Inclusive,
    slider_max: 2.0,
    logarithmic: false,
    default: 0.5,
    effect: "Coulomb friction of the rigid bodies' surfaces (combined with the other side's by the mean). Changing it changes every rigid body.",
    thesis: "",
};

/// What `b` drops, and the material of the rigid bodies.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct RigidTool {
    /// The shape `b` drops.
    pub shape: DropShape,
    /// See [`RIGID_SIZE`].
    pub size: f32,
    /// See [`RIGID_DENSITY`].
    pub density: f32,
    /// See [`RIGID_FRICTION`].
    pub friction: f32,
}

impl Default for RigidTool {
    fn default() -> Self {
        Self {
            shape: DropShape::Box,
            size: RIGID_SIZE.default as f32,
            density: RIGID_DENSITY.default as f32,
            friction: RIGID_FRICTION.default as f32,
        }
    }
}

/// What the panel changed.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct RigidChange {
    /// The density.
    pub density: bool,
    /// The friction.
    pub friction: bool,
    /// The button to remove every rigid body was pressed.
    pub clear: bool,
}

impl RigidTool {
    /// The soft bodies' particle spacing and density (a particle's mass over its spacing to the
    /// power of the dimension), from the first body; 1 and 1 for an empty world.
    pub fn scale<D: Dim>(world: &World<D>) -> (f32, f32) {
        world
            .bodies()
            .first()
            .filter(|b| !b.is_empty())
            .map_or((1.0, 1.0), |b| {
                let spacing = b.spacing().max(1e-6);
                let mass = (b.rest().total_mass() / b.len() as f64) as f32;
                (spacing, mass / spacing.powi(D::N as i32))
            })
    }

    /// A dropped body's shape, size and material in `world`'s units.
    pub fn spec<D: Dim>(&self, world: &World<D>) -> DropSpec {
        let (spacing, density) = Self::scale(world);
        DropSpec {
            shape: self.shape,
            size: self.size * spacing,
            density: self.density * density,
            friction: self.friction,
        }
    }

    /// The absolute density of the dynamic rigid bodies in `world`.
    pub fn density_in<D: Dim>(&self, world: &World<D>) -> f32 {
        self.density * Self::scale(world).1
    }
}
