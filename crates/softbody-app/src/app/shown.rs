//! The space on screen, 2D or 3D: the two kinds of [`SpaceOf`] and the choice between them.

use super::flat::Flat;
use super::space::{Space, SpaceOf};
use super::space3d::Orbit;

/// The 2D space.
pub type Space2 = SpaceOf<softbody::Dim2, Flat>;

/// The 3D space.
pub type Space3 = SpaceOf<softbody::Dim3, Orbit>;

/// The one on screen.
// One value per app, replaced only when a new body is shown: the size of a variant costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug)]
pub enum Shown {
    /// A 2D world.
    Flat(Space2),
    /// A 3D world.
    Solid(Space3),
}

impl Shown {
    /// The space, whatever its dimension.
    pub fn get(&self) -> &dyn Space {
        match self {
            Shown::Flat(s) => s,
            Shown::Solid(s) => s,
        }
    }

    /// The space, mutable, whatever its dimension.
    pub fn get_mut(&mut self) -> &mut dyn Space {
        match self {
            Shown::Flat(s) => s,
            Shown::Solid(s) => s,
        }
    }
}
