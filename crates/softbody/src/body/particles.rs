//! A body's particles: the hot arrays every step reads and writes.

use crate::dim::Dim;

/// Positions, velocities and goals, struct of arrays, one entry per particle; with the positions
/// at the start of the current physical step.
///
/// These are the arrays every step touches (8 bytes per particle per array in 2D). The rest
/// offsets and masses, read by every fit, live apart in [`RestShape`](crate::RestShape).
#[derive(Clone, Debug, Default)]
pub(crate) struct Particles<D: Dim> {
    /// Current positions, world units.
    pub positions: Vec<D::Vector>,
    /// Current velocities, world units per second.
    pub velocities: Vec<D::Vector>,
    /// Goal positions of the last fit.
    pub goals: Vec<D::Vector>,
    /// Positions at the start of the current physical substep (empty until one ran).
    pub previous: Vec<D::Vector>,
}

impl<D: Dim> Particles<D> {
    /// Particles at `positions`, at rest, with their goals where they are.
    pub fn at(positions: Vec<D::Vector>) -> Self {
        Self {
            goals: positions.clone(),
            velocities: vec![D::zero(); positions.len()],
            positions,
            previous: Vec::new(),
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        (self.positions.capacity()
            + self.velocities.capacity()
            + self.goals.capacity()
            + self.previous.capacity())
            * std::mem::size_of::<D::Vector>()
    }
}
