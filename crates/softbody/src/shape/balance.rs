//! Goals that neither push nor turn the body: the pull of the shape is an internal force.
//!
//! # Design
//!
//! The physical step pulls each predicted position `x̂` towards its goal, `x ← x̂ + α (g − x̂)`,
//! and takes the velocity from the positions. For momentum to be kept, the pull must have no net
//! push, `Σ m (g − x̂) = 0`; for angular momentum, no net turn. A single rigid or linear fit
//! centred at the centre of mass pushes not at all, and turns not at all about `x̂` — but the
//! angular momentum kept is that of the new positions and velocities, and with `Δ = α (g − x̂)`
//!
//! ```text
//! L' = Σ m (r̂ + Δ) × (v + Δ/h) = L + Σ m (r̂ − h v) × Δ / h = L + Σ m r₀ × Δ / h
//! ```
//!
//! (`Σ m Δ = 0`, `Δ × Δ = 0`, `r̂ − h v = r₀` up to a shift): the turn must vanish about the
//! positions the substep *started* from, `x₀`. Goals averaged over overlapping regions satisfy
//! neither condition exactly. So, after any goals are written, [`balance`] takes out their turn
//! about `x₀` as a rigid rotation field, `g ← g − Ω r₀` (`Ω` the angular velocity of that angular
//! momentum, [`RigidMotion`](crate::RigidMotion)), and returns the bias `−Σ m (g − x̂) / M` that
//! the pull adds to every goal, which also takes out what rounding the goals to f32 left. A body
//! with nothing acting on it then keeps its momentum and angular momentum to rounding: it neither
//! drifts nor spins up from its own elasticity.
//!
//! Sums are f64, per chunk, relative to `reference`, added in chunk order.

use crate::body::RestShape;
use crate::dim::Dim;
use crate::dynamics::MotionSums;
use crate::parallel::{map_chunks, zip_chunks};

/// Working space of [`balance`], kept between steps.
#[derive(Clone, Debug, Default)]
pub(crate) struct BalanceScratch<D: Dim> {
    turns: Vec<MotionSums<D>>,
    pulls: Vec<D::DVector>,
}

impl<D: Dim> BalanceScratch<D> {
    /// Heap bytes held.
    pub(crate) fn heap_bytes(&self) -> usize {
        self.turns.capacity() * std::mem::size_of::<MotionSums<D>>()
            + self.pulls.capacity() * std::mem::size_of::<D::DVector>()
    }
}

/// Takes the turn about `start` (each particle's position at the start of the substep) out of the
/// goals of the particles at `predicted`, and returns the bias that takes out their push.
pub(crate) fn balance<D: Dim>(
    start: &[D::Vector],
    predicted: &[D::Vector],
    rest: &RestShape<D>,
    reference: D::Vector,
    goals: &mut [D::Vector],
    scratch: &mut BalanceScratch<D>,
) -> D::Vector {
    let n = goals.len();
    if n == 0 {
        return D::zero();
    }
    {
        let goals = &*goals;
        map_chunks(n, &mut scratch.turns, |s, e| {
            let mut sums = MotionSums::<D>::default();
            for i in s..e {
                let m = f64::from(rest.mass(i));
                sums.add(m, start[i] - reference, goals[i] - predicted[i]);
            }
            sums
        });
    }
    let mut total = MotionSums::<D>::default();
    for c in &scratch.turns {
        total.merge(c);
    }
    let turn = total.motion(D::widen(reference));
    let centre = D::narrow(turn.centre);
    let spin = D::narrow_matrix(turn.spin);
    zip_chunks(goals, start, &mut scratch.pulls, |s, gs, x0s| {
        let mut pull = D::DVector::default();
        for (i, (g, &x0)) in gs.iter_mut().zip(x0s).enumerate() {
            *g -= spin * (x0 - centre);
            pull += D::widen(*g - predicted[s + i]) * f64::from(rest.mass(s + i));
        }
        pull
    });
    let mut pull = D::DVector::default();
    for &p in &scratch.pulls {
        pull += p;
    }
    D::narrow(pull * (-1.0 / rest.total_mass()))
}
