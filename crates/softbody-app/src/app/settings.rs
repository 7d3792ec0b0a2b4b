//! The app's settings: every parameter the panel shows, in one place.

use softbody::params::{
    BETA, DAMPING, DT, FALLOFF_LENGTH, GAUSSIAN_RADIUS, PICK_RADIUS, SPACING, STIFFNESS,
};
use softbody::{Body, Deformation, Dim2, Error, Falloff, Mode, RotationEstimator};

/// The falloff kernel of a drag when not in single-particle mode.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum FalloffKind {
    /// The thesis's `min(1, L/d)`.
    InverseDistance,
    /// `exp(−(d/r)²)`.
    Gaussian,
}

/// Which deformation mode, without its β.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum DeformationKind {
    /// Rigid.
    Rigid,
    /// Linear, blended by β.
    Linear,
    /// Quadratic, blended by β.
    Quadratic,
}

/// Everything the user can set. Defaults come from the parameter table ([`softbody::PARAMS`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Stiffness α.
    pub stiffness: f32,
    /// Damping.
    pub damping: f32,
    /// Step interval h, seconds.
    pub dt: f32,
    /// Deformation mode.
    pub deformation: DeformationKind,
    /// β of the linear and quadratic modes.
    pub beta: f32,
    /// Rotation estimator.
    pub rotation: RotationEstimator,
    /// Falloff kernel.
    pub falloff: FalloffKind,
    /// L of the inverse-distance falloff, world units.
    pub falloff_length: f32,
    /// r of the Gaussian falloff, world units.
    pub gaussian_radius: f32,
    /// The thesis's `q`: only the grabbed particle moves.
    pub single: bool,
    /// Live mode: simulated continuously (continuous shape matching).
    pub live: bool,
    /// Pick radius, screen pixels.
    pub pick_radius: f32,
    /// Particle diameter, screen pixels.
    pub point_size: f32,
    /// Particle spacing of blueprint bodies, world units.
    pub spacing: f32,
    /// Show goal positions.
    pub show_goals: bool,
    /// Show the rest shape at the fitted pose.
    pub show_rest: bool,
    /// Show the centre of mass.
    pub show_centre: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            stiffness: STIFFNESS.default_f32(),
            damping: DAMPING.default_f32(),
            dt: DT.default_f32(),
            deformation: DeformationKind::Rigid,
            beta: BETA.default_f32(),
            rotation: RotationEstimator::Optimal,
            falloff: FalloffKind::InverseDistance,
            falloff_length: FALLOFF_LENGTH.default_f32(),
            gaussian_radius: GAUSSIAN_RADIUS.default_f32(),
            single: false,
            live: false,
            pick_radius: PICK_RADIUS.default_f32(),
            point_size: softbody_render::Style::default().point_size,
            spacing: SPACING.default_f32(),
            show_goals: false,
            show_rest: false,
            show_centre: false,
        }
    }
}

impl Settings {
    /// The falloff a drag uses now.
    pub fn falloff(&self) -> Falloff {
        if self.single {
            Falloff::Individual
        } else {
            match self.falloff {
                FalloffKind::InverseDistance => Falloff::InverseDistance {
                    length: self.falloff_length,
                },
                FalloffKind::Gaussian => Falloff::Gaussian {
                    radius: self.gaussian_radius,
                },
            }
        }
    }

    /// The deformation mode with β.
    pub fn deformation_mode(&self) -> Deformation {
        match self.deformation {
            DeformationKind::Rigid => Deformation::Rigid,
            DeformationKind::Linear => Deformation::Linear { beta: self.beta },
            DeformationKind::Quadratic => Deformation::Quadratic { beta: self.beta },
        }
    }

    /// The simulation mode.
    pub fn mode(&self) -> Mode {
        if self.live {
            Mode::Continuous
        } else {
            Mode::Release
        }
    }

    /// Puts the body parameters into `body`.
    ///
    /// # Errors
    /// A parameter out of range (the sliders keep them in range; a scene's values were checked).
    pub fn apply(&self, body: &mut Body<Dim2>) -> Result<(), Error> {
        body.set_stiffness(self.stiffness)?;
        body.set_damping(self.damping)?;
        body.set_deformation(self.deformation_mode())?;
        body.set_rotation_estimator(self.rotation);
        body.set_mode(self.mode());
        Ok(())
    }

    /// Settings that match a body's parameters (for a body from a scene).
    pub fn from_body(body: &Body<Dim2>, base: &Settings) -> Self {
        let (deformation, beta) = match body.deformation() {
            Deformation::Rigid => (DeformationKind::Rigid, base.beta),
            Deformation::Linear { beta } => (DeformationKind::Linear, beta),
            Deformation::Quadratic { beta } => (DeformationKind::Quadratic, beta),
        };
        Self {
            stiffness: body.stiffness(),
            damping: body.damping(),
            deformation,
            beta,
            rotation: body.rotation_estimator(),
            live: body.mode() == Mode::Continuous,
            spacing: body.spacing(),
            ..base.clone()
        }
    }
}
