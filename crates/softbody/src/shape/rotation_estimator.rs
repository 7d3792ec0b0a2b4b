//! How the rotation of a deformed body is estimated.

/// The rotation estimator used when a pose is fitted.
///
/// See also [`Deformation`](crate::Deformation), which decides what is fitted besides the rotation.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Hash)]
pub enum RotationEstimator {
    /// The least-squares rotation of shape matching (Müller et al. 2005): the rotation `R` that
    /// minimises `Σ m |R q − (x − c)|²`. In 2D it is the closed form
    /// `θ = atan2(Σ m q×p, Σ m q·p)` with `p = x − c`. Never a reflection — a mirrored body gets a
    /// proper rotation — and any angle up to ±180° is recovered.
    #[default]
    Optimal,
    /// The thesis's estimator: the mean over particles of the angle from each rest offset to its
    /// current offset. Made robust: each angle comes from `atan2` (no slopes, so vertical offsets
    /// and angles past 90° work), the mean is circular (−179° and 179° average to 180°, not 0°),
    /// weighted by mass, and particles at the centre of mass, which have no direction, are skipped.
    /// Matches [`RotationEstimator::Optimal`] for small rotations of a rigid body; biased by
    /// strong deformations, where few particles far out should count more than many near the centre.
    AverageAngle,
}

impl RotationEstimator {
    /// The names as scene files spell them.
    pub const NAMES: &'static [&'static str] = &["optimal", "average_angle"];

    /// The name as scene files spell it.
    pub fn name(&self) -> &'static str {
        match self {
            RotationEstimator::Optimal => "optimal",
            RotationEstimator::AverageAngle => "average_angle",
        }
    }

    /// Looks an estimator up by name.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "optimal" => Some(RotationEstimator::Optimal),
            "average_angle" => Some(RotationEstimator::AverageAngle),
            _ => None,
        }
    }
}
