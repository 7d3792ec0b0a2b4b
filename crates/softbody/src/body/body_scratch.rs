//! A body's working space, kept between steps so that a step allocates nothing after the first.

use crate::dim::Dim;
use crate::dynamics::MotionSums;
use crate::fracture::BreakScratch;
use crate::kernels::MomentSums;
use crate::shape::{BalanceScratch, FitScratch};
use crate::stats::Stage;
use crate::world::contact_patch::PatchSum;
use crate::world::contact_response::BodyResponse;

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
    /// The working space of the goals' balance (`shape::balance`).
    pub balance: BalanceScratch<D>,
    /// Per-chunk momentum (× h) the pull's rounding gave, and its total this substep.
    pub chunk_pull: Vec<D::DVector>,
    pub pull_rounding: D::DVector,
    /// Per-chunk sums of the physical step's velocity pass (its rigid motion).
    pub chunk_motion: Vec<MotionSums<D>>,
    /// The physical step's contact pushes, per chunk and surface (`chunk × surfaces + surface`).
    pub surface_slots: Vec<PatchSum<D>>,
    /// The contact patches with each surface this substep, added up over the chunks.
    pub surface_patches: Vec<PatchSum<D>>,
    /// The body's rigid motion in this substep, before and after the contact response.
    pub response: BodyResponse<D>,
    /// Particles whose speed was capped at the travel limit this step, and the momentum the cap
    /// took (mass × world units/s).
    pub clipped: (u64, f64),
    /// Stage times of the physical step so far (its substeps), recorded at its end.
    pub stage_seconds: [f64; Stage::COUNT],
    /// The fracture test's candidates.
    pub breaks: BreakScratch<D>,
}

impl<D: Dim> Default for BodyScratch<D> {
    fn default() -> Self {
        Self {
            fit: FitScratch::default(),
            witness: (Vec::new(), Vec::new()),
            chunk_masks: Vec::new(),
            next_witness: 0,
            chunk_sums: Vec::new(),
            balance: BalanceScratch::default(),
            chunk_pull: Vec::new(),
            pull_rounding: D::DVector::default(),
            chunk_motion: Vec::new(),
            surface_slots: Vec::new(),
            surface_patches: Vec::new(),
            response: BodyResponse::default(),
            clipped: (0, 0.0),
            stage_seconds: [0.0; Stage::COUNT],
            breaks: BreakScratch::default(),
        }
    }
}

impl<D: Dim> BodyScratch<D> {
    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        (self.witness.0.capacity() + self.witness.1.capacity()) * std::mem::size_of::<D::Vector>()
            + self.chunk_masks.capacity() * 8
            + self.chunk_sums.capacity() * std::mem::size_of::<(u64, MomentSums)>()
            + self.balance.heap_bytes()
            + self.chunk_pull.capacity() * std::mem::size_of::<D::DVector>()
            + self.chunk_motion.capacity() * std::mem::size_of::<MotionSums<D>>()
            + (self.surface_slots.capacity() + self.surface_patches.capacity())
                * std::mem::size_of::<PatchSum<D>>()
            + self.breaks.heap_bytes()
    }
}
