//! Building bodies from blueprints or point sets.

use crate::body::{Blueprint, Body, Builtin, Lattice, MAX_PARTICLES, RestShape, VoxelBlueprint};
use crate::dim::{Dim, Dim2, Dim3};
use crate::dynamics::{Mode, RestTolerance};
use crate::error::Error;
use crate::params::{DAMPING, SPACING, STIFFNESS};
use crate::shape::{Deformation, RotationEstimator};

/// Describes a body before it is built: its particles, masses, placement and parameters.
///
/// ```
/// use softbody::{BodyBuilder, Builtin, Mode};
/// let body = BodyBuilder::builtin(Builtin::Human)
///     .unwrap()
///     .spacing(6.0)
///     .origin([256.0, 256.0])
///     .mode(Mode::Release)
///     .build()
///     .unwrap();
/// assert_eq!(body.len(), Builtin::Human.blueprint().unwrap().particle_count());
/// ```
#[derive(Clone, Debug)]
pub struct BodyBuilder<D: Dim> {
    source: Source<D>,
    spacing: f32,
    origin: Option<D::Vector>,
    masses: Option<Vec<f32>>,
    stiffness: f32,
    damping: f32,
    air_drag: f32,
    deformation: Deformation,
    rotation: RotationEstimator,
    mode: Mode,
    tolerance: Option<RestTolerance>,
}

#[derive(Clone, Debug)]
enum Source<D: Dim> {
    /// A 2D grid: its points and lattice are made at build time, so that a builder costs one byte
    /// a cell until then (a scene holds every body's builder while it checks their total size).
    Grid(Blueprint),
    /// A voxel grid, likewise.
    Voxels(VoxelBlueprint),
    /// Explicit rest positions in world units.
    Points(Vec<D::Vector>),
}

impl BodyBuilder<Dim2> {
    /// A 2D body from a blueprint: one particle per set cell, `spacing` apart, rows going down the
    /// screen (world y up; see [`Blueprint::points`]).
    pub fn blueprint(blueprint: &Blueprint) -> Self {
        Self::from_blueprint(blueprint.clone())
    }

    /// As [`BodyBuilder::blueprint`], keeping the blueprint rather than a copy of it.
    pub fn from_blueprint(blueprint: Blueprint) -> Self {
        Self::with_source(Source::Grid(blueprint))
    }

    /// A 2D body from a built-in blueprint.
    ///
    /// # Errors
    /// As [`Builtin::blueprint`].
    pub fn builtin(builtin: Builtin) -> Result<Self, Error> {
        Ok(Self::from_blueprint(builtin.blueprint()?))
    }
}

impl BodyBuilder<Dim3> {
    /// A 3D body from a voxel blueprint: one particle per set cell, `spacing` apart, y up, layer 0 in
    /// front (see [`VoxelBlueprint::points`]).
    pub fn voxels(voxels: &VoxelBlueprint) -> Self {
        Self::from_voxels(voxels.clone())
    }

    /// As [`BodyBuilder::voxels`], keeping the blueprint rather than a copy of it.
    pub fn from_voxels(voxels: VoxelBlueprint) -> Self {
        Self::with_source(Source::Voxels(voxels))
    }
}

impl<D: Dim> BodyBuilder<D> {
    /// A body whose rest positions are exactly `points` (in world units; [`BodyBuilder::origin`]
    /// can still move them). Any point set works: one point, points on a line, repeated points.
    pub fn points(points: Vec<D::Vector>) -> Self {
        Self::with_source(Source::Points(points))
    }

    /// How many particles the body will have (counted without building it).
    pub fn particle_count(&self) -> usize {
        match &self.source {
            Source::Grid(b) => b.particle_count(),
            Source::Voxels(v) => v.particle_count(),
            Source::Points(p) => p.len(),
        }
    }

    /// The cells of the grid this builder holds until it builds (empty ones included; one byte
    /// each), or 0 for a point set.
    pub fn grid_cells(&self) -> usize {
        match &self.source {
            Source::Grid(b) => b.width() * b.height(),
            Source::Voxels(v) => v.dims().iter().product(),
            Source::Points(_) => 0,
        }
    }

    fn with_source(source: Source<D>) -> Self {
        Self {
            source,
            spacing: SPACING.default_f32(),
            origin: None,
            masses: None,
            stiffness: STIFFNESS.default_f32(),
            damping: DAMPING.default_f32(),
            air_drag: crate::params::AIR_DRAG.default_f32(),
            deformation: Deformation::default(),
            rotation: RotationEstimator::default(),
            mode: Mode::default(),
            tolerance: None,
        }
    }

    /// Particle spacing in world units ([`SPACING`]). For a point set it does not move the points;
    /// it sets the scale of the rest tolerances.
    pub fn spacing(mut self, spacing: f32) -> Self {
        self.spacing = spacing;
        self
    }

    /// Where the rest centre of mass goes. A blueprint body is centred on the origin of the world
    /// by default; a point set stays where its points are.
    pub fn origin(mut self, origin: impl Into<D::Vector>) -> Self {
        self.origin = Some(origin.into());
        self
    }

    /// Per-particle masses, in particle order (uniform when not given).
    pub fn masses(mut self, masses: Vec<f32>) -> Self {
        self.masses = Some(masses);
        self
    }

    /// Stiffness α ([`STIFFNESS`]).
    pub fn stiffness(mut self, stiffness: f32) -> Self {
        self.stiffness = stiffness;
        self
    }

    /// Damping ([`DAMPING`]).
    pub fn damping(mut self, damping: f32) -> Self {
        self.damping = damping;
        self
    }

    /// Air drag, 1/s ([`AIR_DRAG`](crate::params::AIR_DRAG)).
    pub fn air_drag(mut self, air_drag: f32) -> Self {
        self.air_drag = air_drag;
        self
    }

    /// Deformation mode.
    pub fn deformation(mut self, deformation: Deformation) -> Self {
        self.deformation = deformation;
        self
    }

    /// Rotation estimator.
    pub fn rotation(mut self, rotation: RotationEstimator) -> Self {
        self.rotation = rotation;
        self
    }

    /// Simulation mode.
    pub fn mode(mut self, mode: Mode) -> Self {
        self.mode = mode;
        self
    }

    /// Rest tolerances in world units (default: [`RestTolerance::for_spacing`]).
    pub fn rest_tolerance(mut self, tolerance: RestTolerance) -> Self {
        self.tolerance = Some(tolerance);
        self
    }

    /// Builds the body, at rest in its rest shape.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a parameter out of range, [`Error::EmptyBody`],
    /// [`Error::TooLarge`] past [`MAX_PARTICLES`], or the errors of [`RestShape::new`].
    pub fn build(self) -> Result<Body<D>, Error> {
        let spacing = SPACING.check(f64::from(self.spacing))?;
        let is_grid = matches!(self.source, Source::Grid(..) | Source::Voxels(..));
        let mut lattice = None;
        let mut positions: Vec<D::Vector> = match self.source {
            Source::Grid(blueprint) => {
                lattice = Some(grid_lattice(&blueprint));
                blueprint
                    .points(1.0)
                    .iter()
                    .map(|p| {
                        let mut c = [0.0f32; 3];
                        c[0] = p[0] * spacing;
                        c[1] = p[1] * spacing;
                        D::from_slice(&c)
                    })
                    .collect()
            }
            Source::Voxels(voxels) => {
                lattice = Some(Lattice::new(voxels.dims(), voxels.lattice_cells()));
                voxels
                    .points()
                    .iter()
                    .map(|p| {
                        let c = [p[0] * spacing, p[1] * spacing, p[2] * spacing];
                        D::from_slice(&c)
                    })
                    .collect()
            }
            Source::Points(points) => points,
        };
        if positions.is_empty() {
            return Err(Error::EmptyBody);
        }
        if positions.len() > MAX_PARTICLES {
            return Err(Error::TooLarge {
                what: "particle count".into(),
                size: positions.len(),
                limit: MAX_PARTICLES,
            });
        }
        let rest = RestShape::<D>::new(&positions, self.masses.clone())?;
        let origin = match self.origin {
            Some(o) if !D::is_finite(o) => {
                return Err(Error::InvalidValue {
                    what: "origin".into(),
                    index: 0,
                    message: "not a finite point".into(),
                });
            }
            Some(o) => Some(o),
            None if is_grid => Some(D::zero()),
            None => None,
        };
        let rest = match origin {
            Some(o) => {
                let shift = o - D::narrow(rest.centre());
                for p in &mut positions {
                    *p += shift;
                }
                RestShape::<D>::new(&positions, self.masses)?
            }
            None => rest,
        };
        let tolerance = self
            .tolerance
            .unwrap_or_else(|| RestTolerance::for_spacing(spacing));
        let mut body = Body::from_rest(rest, spacing, tolerance, lattice);
        body.set_stiffness(self.stiffness)?;
        body.set_damping(self.damping)?;
        body.set_air_drag(self.air_drag)?;
        body.set_deformation(self.deformation)?;
        body.set_rotation_estimator(self.rotation);
        body.set_mode(self.mode);
        Ok(body)
    }
}

/// The lattice of a 2D blueprint: the cell of every particle, row by row from the top.
fn grid_lattice(blueprint: &Blueprint) -> Lattice {
    let (w, h) = (blueprint.width(), blueprint.height());
    let mut cells = Vec::with_capacity(blueprint.particle_count());
    for r in 0..h {
        for c in 0..w {
            if blueprint.get(r, c) {
                // Lattice y goes up the page like world y: row 0 is the top row.
                cells.push(((h - 1 - r) * w + c) as u32);
            }
        }
    }
    Lattice::new([w, h, 1], cells)
}
