//! A body's working space, kept between steps so that a step allocates nothing after the first.

use crate::dim::Dim;
use crate::kernels::MomentSums;
use crate::shape::FitScratch;
use crate::stats::Stage;

/// Buffers and counters no result depends on beyond the step that fills them.
#[derive(Clone, Debug)]
pub(crate) struct BodyScratch<D: Dim> {
    /// The fit's working space.
    pub fit: FitScratch<D>,
    /// [`Body::step_many`](crate::Body::step_many)'s copy of one chunk (positions, velocities):
    /// the witness that a batch of steps will not end the settle.
    pub witness: (Vec<D::Vector>, Vec<D::Vector>),
    /// The chunk masks of the last batch.
    pub chunk_masks: Vec<u64>,
    /// The chunk to witness the next batch.
    pub next_witness: usize,
    /// Per-chunk results of the continuous mode's fused pass.
    pub chunk_sums: Vec<(u64, MomentSums)>,
    /// Per-chunk momentum and motion of the physical step's velocity pass.
    pub chunk_momenta: Vec<D::DVector>,
    /// Stage times of the physical step so far (its substeps), recorded at its end.
    pub stage_seconds: [f64; Stage::COUNT],
}

impl<D: Dim> Default for BodyScratch<D> {
    fn default() -> Self {
        Self {
            fit: FitScratch::default(),
            witness: (Vec::new(), Vec::new()),
            chunk_masks: Vec::new(),
            next_witness: 0,
            chunk_sums: Vec::new(),
            chunk_momenta: Vec::new(),
            stage_seconds: [0.0; Stage::COUNT],
        }
    }
}

impl<D: Dim> BodyScratch<D> {
    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        (self.witness.0.capacity() + self.witness.1.capacity()) * std::mem::size_of::<D::Vector>()
            + self.chunk_masks.capacity() * 8
            + self.chunk_sums.capacity() * std::mem::size_of::<(u64, MomentSums)>()
            + self.chunk_momenta.capacity() * std::mem::size_of::<D::DVector>()
    }
}
