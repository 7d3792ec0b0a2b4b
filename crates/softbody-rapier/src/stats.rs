//! Where a coupled step's time goes.

/// Seconds of the last coupled step and of all of them, split between the soft world's own
/// stages, Rapier's step and the coupling (contacts with colliders and attachments).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct CouplingStats {
    /// The last step: the soft world's stages (all of its step less the two below).
    pub soft: f64,
    /// The last step: Rapier's steps (one per substep).
    pub rapier: f64,
    /// The last step: finding particle–collider contacts, pushing particles out, attachments,
    /// the impulses on rigid bodies.
    pub coupling: f64,
    /// Particle–collider contacts in the last step, all substeps.
    pub contacts: u64,
    /// All steps: the soft world's stages.
    pub soft_total: f64,
    /// All steps: Rapier's steps.
    pub rapier_total: f64,
    /// All steps: the coupling.
    pub coupling_total: f64,
    /// Steps taken.
    pub steps: u64,
}

impl CouplingStats {
    /// Adds one step's split.
    #[cfg_attr(not(feature = "rapier"), allow(dead_code))]
    pub(crate) fn record(&mut self, soft: f64, rapier: f64, coupling: f64, contacts: u64) {
        self.soft = soft;
        self.rapier = rapier;
        self.coupling = coupling;
        self.contacts = contacts;
        self.soft_total += soft;
        self.rapier_total += rapier;
        self.coupling_total += coupling;
        self.steps += 1;
    }
}
