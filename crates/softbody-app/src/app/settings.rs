//! The app's settings: every parameter the panel shows, in one place.

use softbody::fracture::Fracture;
use softbody::params::{
    BETA, Bound, DAMPING, DT, FALLOFF_LENGTH, FRACTURE_MAX_BREAKS, FRACTURE_MIN_PIECE,
    FRACTURE_ROTATION, FRACTURE_STRAIN, FRICTION, GAUSSIAN_RADIUS, PICK_RADIUS, PLASTIC_CREEP,
    PLASTIC_MAX, PLASTIC_YIELD, ParamSpec, REGION_WIDTH, RESTITUTION, SPACING, STIFFNESS, SUBSTEPS,
};
use softbody::{
    Body, Deformation, Dim, Error, Falloff, Mode, Plasticity, RotationEstimator, World,
};

/// The falloff kernel of a drag when not in single-particle mode.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum FalloffKind {
    /// The thesis's `min(1, L/d)`.
    InverseDistance,
    /// `exp(−(d/r)²)`.
    Gaussian,
}

/// Which texture a textured body wears.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum TextureChoice {
    /// The body's own: a scene's, an image body's image, the face for the human, else the checker.
    Own,
    /// The checkerboard.
    Checker,
    /// The face.
    Face,
    /// An image file (PNG, JPEG).
    Image,
}

impl TextureChoice {
    /// Every choice, for the panel.
    pub const ALL: [TextureChoice; 3] = [
        TextureChoice::Own,
        TextureChoice::Checker,
        TextureChoice::Face,
    ];

    /// A short name.
    pub fn name(&self) -> &'static str {
        match self {
            TextureChoice::Own => "its own",
            TextureChoice::Checker => "checker",
            TextureChoice::Face => "face",
            TextureChoice::Image => "image…",
        }
    }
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
    /// Air drag, 1/s.
    pub air_drag: f32,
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
    /// Gravity on.
    pub gravity_on: bool,
    /// How hard bodies fall, world units/s² (downwards).
    pub gravity: f32,
    /// Walls on: the scene's bounds, or the window's edges.
    pub walls: bool,
    /// Restitution of walls and obstacles.
    pub restitution: f32,
    /// Friction of contacts.
    pub friction: f32,
    /// Particles of different bodies collide.
    pub particle_collisions: bool,
    /// Substeps per step.
    pub substeps: u32,
    /// Plasticity on.
    pub plastic: bool,
    /// Plastic yield.
    pub plastic_yield: f32,
    /// Plastic creep, 1/s.
    pub plastic_creep: f32,
    /// Plastic maximum.
    pub plastic_max: f32,
    /// Lattice regions on.
    pub regions: bool,
    /// Region half-width w.
    pub region_width: usize,
    /// Fracture on: links break past the limits below.
    pub fracture: bool,
    /// Breaking strain.
    pub fracture_strain: f32,
    /// Breaking bend, radians (0: off).
    pub fracture_rotation: f32,
    /// Links that may break per step.
    pub fracture_max_breaks: u32,
    /// The smallest piece that keeps a shape, particles.
    pub fracture_min_piece: u32,
    /// How bodies are drawn (`v`).
    pub look: softbody_render::Look,
    /// Which texture a textured body wears.
    pub texture: TextureChoice,
    /// Bilinear pieces per lattice square along each side, for the texture look.
    pub subdivisions: u32,
    /// Drawn bodies are filled (else hollow: particles along the outline).
    pub draw_filled: bool,
    /// Columns of the blueprint made from an opened image.
    pub image_columns: usize,
    /// The coverage an image cell needs to become a particle.
    pub image_threshold: f32,
}

/// Bilinear pieces per lattice square along each side, for the texture look (a drawing setting
/// of the app; `softbody render --subdivisions` takes the same range).
pub const SUBDIVISIONS: ParamSpec = ParamSpec {
    key: "subdivisions",
    label: "Render subdivisions",
    unit: "per side",
    min: 1.0,
    min_bound: Bound::Inclusive,
    max: softbody_render::MAX_SUBDIVISIONS as f64,
    max_bound: Bound::Inclusive,
    slider_max: softbody_render::MAX_SUBDIVISIONS as f64,
    logarithmic: false,
    default: 4.0,
    effect: "Each lattice square is drawn as n × n bilinear pieces that follow its four particles: higher is smoother, 1 is the bare mesh. Drawing only.",
    thesis: "the thesis's compromise between quality and speed",
};

/// Columns of the blueprint made from an opened image.
pub const IMAGE_COLUMNS: ParamSpec = ParamSpec {
    key: "image_columns",
    label: "Image columns",
    unit: "cells",
    min: 1.0,
    min_bound: Bound::Inclusive,
    max: softbody_render::MAX_IMAGE_COLUMNS as f64,
    max_bound: Bound::Inclusive,
    slider_max: 200.0,
    logarithmic: true,
    default: 48.0,
    effect: "An opened PNG or JPEG becomes a blueprint this many cells across (rows keep its aspect); the image is the body's texture.",
    thesis: "",
};

/// The coverage an image cell needs to become a particle.
pub const IMAGE_THRESHOLD: ParamSpec = ParamSpec {
    key: "image_threshold",
    label: "Image threshold",
    unit: "1",
    min: 0.0,
    min_bound: Bound::Inclusive,
    max: 1.0,
    max_bound: Bound::Inclusive,
    slider_max: 1.0,
    logarithmic: false,
    default: 0.5,
    effect: "The coverage (opacity, or darkness for an opaque image) a cell needs to become a particle.",
    thesis: "",
};

/// The app's air drag, 1/s: a body let go while moving in the live mode glides on and slows to
/// 1/e of its speed in two seconds, rather than float off the window for ever (damping calms only
/// the wobble; the library's default drag is 0).
pub const APP_AIR_DRAG: f32 = 0.5;

/// The gravity the app turns on (world units/s², about a window height fallen in 1.6 s).
pub const APP_GRAVITY: f32 = 400.0;

/// The step the app switches to for a physical world: 1/60 s.
pub const PHYSICS_DT: f32 = 1.0 / 60.0;

impl Default for Settings {
    fn default() -> Self {
        Self {
            stiffness: STIFFNESS.default_f32(),
            damping: DAMPING.default_f32(),
            air_drag: APP_AIR_DRAG,
            dt: DT.default_f32(),
            deformation: DeformationKind::Rigid,
            beta: BETA.default_f32(),
            rotation: RotationEstimator::Optimal,
            falloff: FalloffKind::Gaussian,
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
            gravity_on: false,
            gravity: APP_GRAVITY,
            walls: false,
            restitution: RESTITUTION.default_f32(),
            friction: FRICTION.default_f32(),
            particle_collisions: false,
            substeps: 2,
            plastic: false,
            plastic_yield: PLASTIC_YIELD.default_f32(),
            plastic_creep: PLASTIC_CREEP.default_f32(),
            plastic_max: PLASTIC_MAX.default_f32(),
            regions: false,
            fracture: false,
            fracture_strain: FRACTURE_STRAIN.default_f32(),
            fracture_rotation: FRACTURE_ROTATION.default_f32(),
            fracture_max_breaks: FRACTURE_MAX_BREAKS.default as u32,
            fracture_min_piece: FRACTURE_MIN_PIECE.default as u32,
            region_width: REGION_WIDTH.default as usize,
            look: softbody_render::Look::Points,
            texture: TextureChoice::Own,
            subdivisions: SUBDIVISIONS.default as u32,
            draw_filled: true,
            image_columns: IMAGE_COLUMNS.default as usize,
            image_threshold: 0.5,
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

    /// Puts every body parameter into `body`: [`Settings::apply_basic`] and
    /// [`Settings::apply_body_physics`].
    ///
    /// # Errors
    /// As those two.
    pub fn apply<D: Dim>(&self, body: &mut Body<D>) -> Result<(), Error> {
        self.apply_basic(body)?;
        self.apply_body_physics(body)
    }

    /// Puts stiffness, damping, deformation, rotation and mode into `body`.
    ///
    /// # Errors
    /// A parameter out of range (the sliders keep them in range; a scene's values were checked),
    /// or the quadratic mode for a plastic body.
    pub fn apply_basic<D: Dim>(&self, body: &mut Body<D>) -> Result<(), Error> {
        body.set_stiffness(self.stiffness)?;
        body.set_damping(self.damping)?;
        body.set_air_drag(self.air_drag)?;
        body.set_deformation(self.deformation_mode())?;
        body.set_rotation_estimator(self.rotation);
        body.set_mode(self.mode());
        Ok(())
    }

    /// Puts the plasticity and the lattice regions into `body` (where they differ).
    ///
    /// # Errors
    /// Plasticity with the quadratic mode, or a region width that spans the whole body.
    pub fn apply_body_physics<D: Dim>(&self, body: &mut Body<D>) -> Result<(), Error> {
        let plasticity = if self.plastic {
            Some(Plasticity::new(
                self.plastic_yield,
                self.plastic_creep,
                self.plastic_max,
            )?)
        } else {
            None
        };
        if plasticity != body.plasticity() {
            body.set_plasticity(plasticity)?;
        }
        let width = self
            .regions
            .then(|| self.region_width.clamp(1, REGION_WIDTH.max as usize));
        if width != body.region_width() {
            body.set_regions(width)?;
        }
        let fracture = self.fracture_limits()?;
        if fracture != body.fracture() {
            body.set_fracture(fracture)?;
        }
        Ok(())
    }

    /// The fracture limits, if fracture is on.
    ///
    /// # Errors
    /// A limit out of range (the sliders keep them in range).
    pub fn fracture_limits(&self) -> Result<Option<Fracture>, Error> {
        self.fracture
            .then(|| {
                Fracture::new(
                    self.fracture_strain,
                    self.fracture_rotation,
                    self.fracture_max_breaks,
                    self.fracture_min_piece,
                )
            })
            .transpose()
    }

    /// Whether anything of the physical world is on (which needs the live mode).
    pub fn is_physical(&self) -> bool {
        self.gravity_on || self.walls || self.particle_collisions || self.plastic || self.regions
    }

    /// Turns the physical world on or off at once (the `w` key): gravity and walls, the live mode
    /// and a step of 1/60 s; off takes gravity and walls away again.
    pub fn set_physical(&mut self, on: bool) {
        self.gravity_on = on;
        self.walls = on;
        if on {
            self.live = true;
            self.dt = PHYSICS_DT;
            if !SUBSTEPS.contains(f64::from(self.substeps)) {
                self.substeps = 2;
            }
        }
    }

    /// Everything physical off (gravity, walls, particle collisions, plasticity, regions): the
    /// release mode has none of it.
    pub fn leave_physical(&mut self) {
        self.gravity_on = false;
        self.walls = false;
        self.particle_collisions = false;
        self.plastic = false;
        self.regions = false;
    }

    /// Settings that match a world's physical settings and its first body (for a scene).
    pub fn with_world<D: Dim>(mut self, world: &World<D>) -> Self {
        let s = world.settings();
        self.gravity_on = D::length_squared(s.gravity) > 0.0;
        if self.gravity_on {
            self.gravity = D::length_squared(s.gravity).sqrt();
        }
        self.walls = s.bounds.is_some();
        self.restitution = s.restitution;
        self.friction = s.friction;
        self.particle_collisions = s.particle_collisions;
        self.substeps = s.substeps;
        if let Some(body) = world.bodies().first() {
            self.plastic = body.plasticity().is_some();
            if let Some(p) = body.plasticity() {
                self.plastic_yield = p.yield_strain;
                self.plastic_creep = p.creep;
                self.plastic_max = p.max;
            }
            self.regions = body.region_width().is_some();
            if let Some(w) = body.region_width() {
                self.region_width = w;
            }
            self.fracture = body.fracture().is_some();
            if let Some(f) = body.fracture() {
                self.fracture_strain = f.strain;
                self.fracture_rotation = f.rotation;
                self.fracture_max_breaks = f.max_breaks_per_step;
                self.fracture_min_piece = f.min_piece;
            }
        }
        self
    }

    /// The settings to show for a scene's world: its first body's parameters, its step and its
    /// physical settings, over `base`.
    pub fn of_scene<D: Dim>(world: &World<D>, base: &Settings) -> Self {
        let mut shown = world
            .bodies()
            .first()
            .map_or_else(|| base.clone(), |b| Settings::from_body(b, base));
        shown.dt = world.dt() as f32;
        shown.with_world(world)
    }

    /// Settings that match a body's parameters (for a body from a scene).
    pub fn from_body<D: Dim>(body: &Body<D>, base: &Settings) -> Self {
        let (deformation, beta) = match body.deformation() {
            Deformation::Rigid => (DeformationKind::Rigid, base.beta),
            Deformation::Linear { beta } => (DeformationKind::Linear, beta),
            Deformation::Quadratic { beta } => (DeformationKind::Quadratic, beta),
        };
        Self {
            stiffness: body.stiffness(),
            damping: body.damping(),
            air_drag: body.air_drag(),
            deformation,
            beta,
            rotation: body.rotation_estimator(),
            live: body.mode() == Mode::Continuous,
            spacing: body.spacing(),
            ..base.clone()
        }
    }
}
