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
    /// step in the release mode (the thesis's), and per [`REFERENCE_STEP`] in the continuous
    /// mode and the physical world, whatever their step ([`Material::stiffness_over`]).
    pub stiffness: f32,
    /// Damping δ, in [0, 1) ([`DAMPING`]): the fraction of all velocity lost per step in the
    /// release mode (the thesis's `fp = 1 − δ`); in the continuous mode the fraction of the
    /// wobble's velocity (relative to the body's rigid motion) lost per [`REFERENCE_STEP`]
    /// ([`Material::damping_over`]).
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

/// The step, in seconds, for which a continuous-mode body's stiffness and damping are given: 1/60
/// s, a frame of a game. Steps and substeps of other lengths take what makes the same motion in
/// the same time ([`stiffness_over`], [`Material::damping_over`]).
pub const REFERENCE_STEP: f32 = 1.0 / 60.0;

/// The fraction of the way to the goals that stiffness `alpha` (given per [`REFERENCE_STEP`])
/// closes in a step or substep of `h` seconds.
///
/// The pull `x ← x + α_h (g − x)` of a position-based step is a spring of stiffness `k` (1/s²)
/// taken implicitly, as XPBD takes a constraint of compliance `1/k`: `α_h = k h² / (1 + k h²)`.
/// `k` is what gives `alpha` at the reference step, `k h_ref² = α / (1 − α)`, so
///
/// ```text
/// α_h = α r² / (1 − α + α r²),   r = h / h_ref
/// ```
///
/// The body then springs back with the same angular frequency `√k` at any step and substep count
/// (the motion converges as `h` shrinks), and `α_h = α` at the reference step itself (exactly:
/// that case returns `alpha`). Stiffness 1 is a rigid pull at any step.
///
/// ```
/// use softbody::body::{REFERENCE_STEP, stiffness_over};
/// assert_eq!(stiffness_over(0.3, REFERENCE_STEP), 0.3);
/// assert_eq!(stiffness_over(1.0, 0.001), 1.0);
/// // Half the step: a quarter of k h², so a quarter of the pull for a soft body.
/// let half = stiffness_over(0.01, REFERENCE_STEP / 2.0);
/// assert!((half / 0.01 - 0.25).abs() < 0.01);
/// // The same spring: k = α_h / ((1 − α_h) h²) does not depend on h.
/// let k = |h: f32| { let a = stiffness_over(0.5, h) as f64; a / ((1.0 - a) * (h as f64).powi(2)) };
/// assert!((k(0.001) / k(REFERENCE_STEP) - 1.0).abs() < 1e-4);
/// ```
pub fn stiffness_over(alpha: f32, h: f32) -> f32 {
    if h == REFERENCE_STEP || alpha >= 1.0 {
        return alpha;
    }
    let r = f64::from(h / REFERENCE_STEP);
    let a = f64::from(alpha);
    let kh2 = a * r * r;
    (kh2 / (1.0 - a + kh2)) as f32
}

impl Material {
    /// The fraction of the way to the goals this material's stiffness closes in a continuous-mode
    /// step or substep of `h` seconds ([`stiffness_over`]).
    pub fn stiffness_over(&self, h: f32) -> f32 {
        stiffness_over(self.stiffness, h)
    }

    /// The fraction of the wobble's velocity a continuous-mode step or substep of `h` seconds
    /// keeps: `(1 − δ)^(h / h_ref)`, so that the wobble decays at the same rate per second at any
    /// step ([`REFERENCE_STEP`]). Exactly `1 − δ` at the reference step.
    pub fn keep_over(&self, h: f32) -> f32 {
        let keep = 1.0 - self.damping;
        if h == REFERENCE_STEP {
            keep
        } else {
            libm::powf(keep, h / REFERENCE_STEP)
        }
    }

    /// The damping of a continuous-mode step or substep of `h` seconds: `1 −`
    /// [`Material::keep_over`], exactly `δ` at the reference step.
    pub fn damping_over(&self, h: f32) -> f32 {
        if h == REFERENCE_STEP {
            self.damping
        } else {
            1.0 - self.keep_over(h)
        }
    }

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
