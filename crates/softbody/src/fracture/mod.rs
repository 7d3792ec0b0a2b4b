//! Fracture: links between neighbouring particles that break past a limit or under a cut, and
//! bodies that fall apart into pieces of their own.
//!
//! See also [`Body::set_fracture`](crate::Body::set_fracture), [`Body::cut`](crate::Body::cut)
//! and [`World::cut`](crate::World::cut).

mod breaking;
mod cut;
mod limits;
mod links;
mod pieces;

pub use cut::Cut;
pub use limits::Fracture;
pub use links::{Links, POINT_REACH};
pub use pieces::Origin;

pub(crate) use breaking::BreakScratch;
