//! Voxel blueprints: the 0/1 grids of 3D bodies.
//!
//! The text format is the 2D one (`docs/blueprint-format.md`) layer by layer: the rows of a layer,
//! then a line `---` before the next layer. Layer 0 is the front (largest z), rows go down the page
//! (y up in the world) and columns to the right, so a single layer reads exactly like a 2D blueprint
//! and is that blueprint extruded to a depth of one.

use crate::body::blueprint::check_grid;
use crate::body::blueprint::parse_row;
use crate::body::{Blueprint, MAX_BLUEPRINT_BYTES, MAX_BLUEPRINT_SIDE, MAX_CELLS, MAX_PARTICLES};
use crate::error::Error;

/// The most rows a voxel text may have over all its layers (2^20): each row is kept until the
/// grid is known.
pub const MAX_VOXEL_ROWS: usize = 1 << 20;

/// A `width × height × depth` grid of cells, each a particle or empty.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct VoxelBlueprint {
    dims: [usize; 3],
    cells: Vec<bool>,
}

impl VoxelBlueprint {
    /// A blueprint from explicit cells: layer by layer from the front, each layer row-major from the
    /// top row.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`], [`Error::TooLarge`] past [`MAX_BLUEPRINT_SIDE`] on a side,
    /// [`MAX_CELLS`] cells or [`MAX_PARTICLES`] particles, [`Error::EmptyBody`] when no cell is set.
    pub fn from_cells(
        width: usize,
        height: usize,
        depth: usize,
        cells: Vec<bool>,
    ) -> Result<Self, Error> {
        check_grid("voxel", &[width, height, depth])?;
        if cells.len() != width * height * depth {
            return Err(Error::LengthMismatch {
                what: "voxel cells".into(),
                expected: width * height * depth,
                got: cells.len(),
            });
        }
        let count = cells.iter().filter(|&&c| c).count();
        if count == 0 {
            return Err(Error::EmptyBody);
        }
        if count > MAX_PARTICLES {
            return Err(Error::TooLarge {
                what: "voxel particle count".into(),
                size: count,
                limit: MAX_PARTICLES,
            });
        }
        Ok(Self {
            dims: [width, height, depth],
            cells,
        })
    }

    /// A solid box of `width × height × depth` cells.
    ///
    /// # Errors
    /// As [`VoxelBlueprint::from_cells`].
    pub fn cuboid(width: usize, height: usize, depth: usize) -> Result<Self, Error> {
        let n = width
            .checked_mul(height)
            .and_then(|a| a.checked_mul(depth))
            .unwrap_or(usize::MAX);
        if n > MAX_PARTICLES {
            return Err(Error::TooLarge {
                what: "voxel particle count".into(),
                size: n,
                limit: MAX_PARTICLES,
            });
        }
        Self::from_cells(width, height, depth, vec![true; n])
    }

    /// A ball of `radius` cells: the cells whose centres lie within `radius` of the grid's centre.
    ///
    /// # Errors
    /// As [`VoxelBlueprint::from_cells`] (a radius under 0.5 has no cell).
    pub fn sphere(radius: f32) -> Result<Self, Error> {
        // A ball holds about 4/3 π r³ cells: refuse one past the particle limit before its grid
        // is allocated (the exact count is checked once the cells are known).
        let estimate = 4.0 / 3.0 * std::f64::consts::PI * f64::from(radius).powi(3);
        crate::error::check_measure(
            || format!("sphere of radius {radius}: particle count (about 4/3 π r³)"),
            estimate,
            MAX_PARTICLES,
        )?;
        let side = ((2.0 * radius).ceil().max(1.0) as usize) | 1;
        let c = (side - 1) as f32 * 0.5;
        Self::from_fn(side, side, side, |x, y, z| {
            let d = [x as f32 - c, y as f32 - c, z as f32 - c];
            (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() <= radius
        })
    }

    /// A 2D blueprint extruded `depth` cells deep.
    ///
    /// # Errors
    /// As [`VoxelBlueprint::from_cells`].
    pub fn extrude(blueprint: &Blueprint, depth: usize) -> Result<Self, Error> {
        Self::from_fn(blueprint.width(), blueprint.height(), depth, |x, y, _| {
            blueprint.get(y, x)
        })
    }

    /// A 2D blueprint turned about its vertical centre line: the solid of revolution whose profile is
    /// the blueprint's right half (each row's cells at a distance from the axis become rings).
    ///
    /// # Errors
    /// As [`VoxelBlueprint::from_cells`].
    pub fn revolve(blueprint: &Blueprint) -> Result<Self, Error> {
        let w = blueprint.width();
        let axis = (w as f32 - 1.0) * 0.5;
        Self::from_fn(w, blueprint.height(), w, |x, y, z| {
            let r = ((x as f32 - axis).powi(2) + (z as f32 - axis).powi(2)).sqrt();
            // The profile cell at this distance on the right of the axis.
            let col = (axis + r).round() as usize;
            col < w && blueprint.get(y, col)
        })
    }

    fn from_fn(
        width: usize,
        height: usize,
        depth: usize,
        f: impl Fn(usize, usize, usize) -> bool,
    ) -> Result<Self, Error> {
        check_grid("voxel", &[width, height, depth])?;
        let mut cells = Vec::with_capacity(width * height * depth);
        for z in 0..depth {
            for y in 0..height {
                for x in 0..width {
                    cells.push(f(x, y, z));
                }
            }
        }
        Self::from_cells(width, height, depth, cells)
    }

    /// Reads the text format: 2D layers separated by lines `---`.
    ///
    /// Layers line up at their first row and first column as written: a layer with fewer rows or
    /// shorter rows is empty past them, and an empty layer (all `0` or `.`) is allowed. Empty planes
    /// around the whole grid are trimmed, so a body's placement depends on its cells only.
    ///
    /// # Errors
    /// [`Error::Blueprint`] naming the line of a bad cell, or with no cell set anywhere;
    /// [`Error::TooLarge`] past the limits of [`VoxelBlueprint::from_cells`].
    pub fn parse(text: &str) -> Result<Self, Error> {
        if text.len() > MAX_BLUEPRINT_BYTES {
            return Err(Error::TooLarge {
                what: "voxel text (bytes)".into(),
                size: text.len(),
                limit: MAX_BLUEPRINT_BYTES,
            });
        }
        let mut layers: Vec<Vec<Vec<bool>>> = vec![Vec::new()];
        let (mut width, mut rows, mut total_rows) = (0usize, 0usize, 0usize);
        for (i, line) in text.lines().enumerate() {
            if line.trim() == "---" {
                if layers.len() == MAX_BLUEPRINT_SIDE {
                    return Err(Error::Blueprint {
                        line: Some(i + 1),
                        message: format!("more layers than the limit of {MAX_BLUEPRINT_SIDE}"),
                    });
                }
                layers.push(Vec::new());
            } else if let Some(row) = parse_row(line, i + 1)? {
                let count = layers.len();
                let layer = layers.last_mut().expect("one layer at least");
                if layer.len() == MAX_BLUEPRINT_SIDE {
                    return Err(Error::Blueprint {
                        line: Some(i + 1),
                        message: format!("more rows than the limit of {MAX_BLUEPRINT_SIDE}"),
                    });
                }
                // The grid the rows read so far span, checked as it grows: the text may not
                // describe more cells than a grid may have, even in rows it keeps for now.
                total_rows += 1;
                if total_rows > MAX_VOXEL_ROWS {
                    return Err(Error::Blueprint {
                        line: Some(i + 1),
                        message: format!(
                            "more rows over all layers than the limit of {MAX_VOXEL_ROWS}"
                        ),
                    });
                }
                width = width.max(row.len());
                rows = rows.max(layer.len() + 1);
                let spanned = width.max(1).saturating_mul(rows).saturating_mul(count);
                if spanned > MAX_CELLS {
                    return Err(Error::TooLarge {
                        what: format!(
                            "voxel text up to line {}: cell count ({} × {rows} × {count})",
                            i + 1,
                            width.max(1)
                        ),
                        size: spanned,
                        limit: MAX_CELLS,
                    });
                }
                layer.push(row);
            }
        }
        // The box of set cells over every layer.
        let (mut lo, mut hi) = ([usize::MAX; 3], [0usize; 3]);
        for (z, layer) in layers.iter().enumerate() {
            for (y, row) in layer.iter().enumerate() {
                for (x, _) in row.iter().enumerate().filter(|(_, c)| **c) {
                    for (k, v) in [x, y, z].into_iter().enumerate() {
                        lo[k] = lo[k].min(v);
                        hi[k] = hi[k].max(v);
                    }
                }
            }
        }
        if lo[0] == usize::MAX {
            return Err(Error::Blueprint {
                line: None,
                message: "no particles: the blueprint has no 1 or # cell".into(),
            });
        }
        let [w, h, d] = [0, 1, 2].map(|k| hi[k] - lo[k] + 1);
        let cell = |x: usize, y: usize, z: usize| {
            layers[z + lo[2]]
                .get(y + lo[1])
                .and_then(|row| row.get(x + lo[0]))
                .copied()
                .unwrap_or(false)
        };
        Self::from_fn(w, h, d, cell)
    }

    /// Cells along x, y (rows) and z (layers).
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }

    /// Whether the cell at column `x`, row `y` (from the top), layer `z` (from the front) is set.
    pub fn get(&self, x: usize, y: usize, z: usize) -> bool {
        let [w, h, d] = self.dims;
        x < w && y < h && z < d && self.cells[(z * h + y) * w + x]
    }

    /// Number of particle cells.
    pub fn particle_count(&self) -> usize {
        self.cells.iter().filter(|&&c| c).count()
    }

    /// Particle positions for spacing 1, centred on the grid's centre, y up, z towards the viewer
    /// (layer 0 in front); in particle order: layer by layer, row by row from the top, left to right.
    pub fn points(&self) -> Vec<[f32; 3]> {
        let [w, h, d] = self.dims;
        let c = [
            (w as f32 - 1.0) * 0.5,
            (h as f32 - 1.0) * 0.5,
            (d as f32 - 1.0) * 0.5,
        ];
        let mut out = Vec::with_capacity(self.particle_count());
        for z in 0..d {
            for y in 0..h {
                for x in 0..w {
                    if self.get(x, y, z) {
                        out.push([x as f32 - c[0], c[1] - y as f32, c[2] - z as f32]);
                    }
                }
            }
        }
        out
    }

    /// The lattice cell of every particle, in particle order (`x + w (y' + h z')` with `y'` counted
    /// from the bottom row and `z'` from the back layer, so lattice axes point along the world's).
    pub(crate) fn lattice_cells(&self) -> Vec<u32> {
        let [w, h, d] = self.dims;
        let mut out = Vec::with_capacity(self.particle_count());
        for z in 0..d {
            for y in 0..h {
                for x in 0..w {
                    if self.get(x, y, z) {
                        out.push((x + w * ((h - 1 - y) + h * (d - 1 - z))) as u32);
                    }
                }
            }
        }
        out
    }

    /// The text format.
    pub fn to_text(&self) -> String {
        let [w, h, d] = self.dims;
        let mut s = String::new();
        for z in 0..d {
            if z > 0 {
                s.push_str("---\n");
            }
            for y in 0..h {
                for x in 0..w {
                    s.push(if self.get(x, y, z) { '#' } else { '.' });
                }
                s.push('\n');
            }
        }
        s
    }
}
