//! The two simulation modes.

/// When goals are fitted.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Hash)]
pub enum Mode {
    /// The thesis: the body is deformed (dragged) while nothing moves on its own; on
    /// [`Body::release`](crate::Body::release) the pose is fitted once, goals are frozen and
    /// velocities zeroed, and the body settles back until it is at rest, then stops.
    #[default]
    Release,
    /// Müller et al. 2005: the pose is re-fitted and goals recomputed every step, so the body
    /// responds to whatever moves its particles (drags, external forces, collisions) at any time.
    Continuous,
}

impl Mode {
    /// The names as scene files spell them.
    pub const NAMES: &'static [&'static str] = &["release", "continuous"];

    /// The name as scene files spell it.
    pub fn name(&self) -> &'static str {
        match self {
            Mode::Release => "release",
            Mode::Continuous => "continuous",
        }
    }

    /// Looks a mode up by name.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "release" => Some(Mode::Release),
            "continuous" => Some(Mode::Continuous),
            _ => None,
        }
    }
}
