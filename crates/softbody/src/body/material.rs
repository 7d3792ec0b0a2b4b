//! What a body is made of: the constants of its response, as one value.

use crate::error::Error;
use crate::fracture::Fracture;
use crate::params::{AIR_DRAG, BETA, COLLISION_RADIUS, DAMPING, STIFFNESS};
use crate::shape::{Deformation, Plasticity, RotationEstimator};

/// A body's material: how it springs back, loses energy, deforms, yields and collides.
///
/// A plain value: read it with [`Body::material`](crate::Body::material), change fields and give
/// it back with [`Body::set_material`](crate::Body::set_material), which checks every field first
/// and leaves the body unchanged on error. [`Material::for_spacing`] gives the defaults of the
/// parameter table ([`PARAMS`](crate::PARAMS)).
///
/// ```
/// use softbody::{BodyBuilder, Builtin, Dim2};
/// let mut body = BodyBuilder::<Dim2>::builtin(Builtin::Glass).unwrap().build().unwrap();
/// let mut jelly = *body.material();
/// jelly.stiffness = 0.05;
/// jelly.damping = 0.02;
/// body.set_material(jelly).unwrap();
/// assert_eq!(body.stiffness(), 0.05);
/// jelly.stiffness = 2.0;
/// assert!(body.set_material(jelly).is_err());
/// assert_eq!(body.stiffness(), 0.05);
/// ```
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Material {
    /// Stiffness α, in (0, 1] ([`STIFFNESS`]): the fraction of the way to the goals closed per
    /// step (per substep in a physical world).
    pub stiffness: f32,
    /// Damping δ, in [0, 1) ([`DAMPING`]): the fraction of the wobble's velocity (relative to the
    /// body's rigid motion) lost per step in the continuous mode; of all velocity in the release
    /// mode (the thesis's `fp = 1 − δ`).
    pub damping: f32,
    /// Air drag, 1/s ([`AIR_DRAG`]): velocity, flight and spin included, decays as
    /// `e^(−air_drag · t)`. Continuous mode only.
    pub air_drag: f32,
    /// Rigid, linear or quadratic goals, with their β ([`BETA`]).
    pub deformation: Deformation,
    /// How the rotation of the fit is found.
    pub rotation: RotationEstimator,
    /// Yield, creep and cap of plasticity, or `None` for an elastic body. Not with quadratic goals.
    pub plasticity: Option<Plasticity>,
    /// Half-width of FastLSM lattice regions ([`REGION_WIDTH`](crate::params::REGION_WIDTH)), or
    /// `None` for one region, the whole body.
    pub regions: Option<usize>,
    /// Collision radius, world units: particles collide as discs (balls) of this radius; at most
    /// [`COLLISION_RADIUS`]'s maximum times the spacing.
    pub collision_radius: f32,
    /// Whether parts of the body collide with other parts of it (lattice neighbours never do).
    pub self_collision: bool,
    /// When the body's links break, or `None` for a body that never breaks by itself (cuts still
    /// cut it). See [`Body::set_fracture`](crate::Body::set_fracture).
    pub fracture: Option<Fracture>,
}

impl Material {
    /// The defaults for a body whose particles are `spacing` apart (the collision radius is
    /// [`COLLISION_RADIUS`]'s default times the spacing).
    pub fn for_spacing(spacing: f32) -> Self {
        Self {
            stiffness: STIFFNESS.default_f32(),
            damping: DAMPING.default_f32(),
            air_drag: AIR_DRAG.default_f32(),
            deformation: Deformation::default(),
            rotation: RotationEstimator::default(),
            plasticity: None,
            regions: None,
            collision_radius: spacing * COLLISION_RADIUS.default_f32(),
            self_collision: false,
            fracture: None,
        }
    }

    /// Checks every field for a body of particle spacing `spacing` (the regions' width is checked
    /// against the body when they are built).
    ///
    /// # Errors
    /// The first field out of its range, named.
    pub fn validate(&self, spacing: f32) -> Result<(), Error> {
        STIFFNESS.check(f64::from(self.stiffness))?;
        DAMPING.check(f64::from(self.damping))?;
        AIR_DRAG.check(f64::from(self.air_drag))?;
        BETA.check(f64::from(self.deformation.beta()))?;
        if let Some(p) = self.plasticity {
            Plasticity::new(p.yield_strain, p.creep, p.max)?;
            if matches!(self.deformation, Deformation::Quadratic { .. }) {
                return Err(plastic_quadratic());
            }
        }
        if let Some(f) = &self.fracture {
            f.validate()?;
        }
        check_collision_radius(self.collision_radius, spacing)
    }
}

/// Plasticity with quadratic goals is refused.
pub(crate) fn plastic_quadratic() -> Error {
    Error::InvalidValue {
        what: "plasticity".into(),
        index: 0,
        message: "plasticity works with the rigid and linear deformation modes, not quadratic"
            .into(),
    }
}

/// [`Error::InvalidValue`] unless `radius` is positive, finite and at most [`COLLISION_RADIUS`]'s
/// maximum times `spacing`.
pub(crate) fn check_collision_radius(radius: f32, spacing: f32) -> Result<(), Error> {
    let max = spacing * COLLISION_RADIUS.max as f32;
    if radius.is_finite() && radius > 0.0 && radius <= max {
        Ok(())
    } else {
        Err(Error::InvalidValue {
            what: "collision_radius".into(),
            index: 0,
            message: format!("{radius} is not a radius in (0, {max}] world units"),
        })
    }
}
