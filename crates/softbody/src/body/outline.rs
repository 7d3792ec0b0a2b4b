//! Drawn outlines: closed polygons turned into blueprints, hollow or filled.
//!
//! # Design
//!
//! An [`Outline`] is one or more closed loops of points in world units. Inside is decided by the
//! even–odd rule — a point is inside when a ray from it crosses the loops an odd number of times —
//! so a second loop inside the first cuts a hole, a loop inside that hole is an island again, and a
//! loop that crosses itself still encloses something sensible (its lobes alternate). A blueprint is
//! made on a lattice of the particle spacing laid over the outline's bounds. A hollow body sets the
//! cells a loop passes through (a cell being the square of points nearest its lattice point) — the
//! outline row, one particle thick at any position and spacing, particles along the outline at the
//! spacing; a filled body sets the cells inside and those on a loop, so that its
//! particle count times the spacing squared is the outline's area. Everything stays on the lattice, so a drawn
//! body gets lattice regions and a lattice mesh like any other blueprint body.

use crate::body::blueprint::check_grid;
use crate::body::{Blueprint, MAX_BLUEPRINT_SIDE, MAX_CELLS};
use crate::error::Error;

/// The most corners an outline may have, over all its loops.
pub const MAX_OUTLINE_POINTS: usize = 1 << 20;

/// Closed loops of points (world units, y up), combined by the even–odd rule.
///
/// ```
/// use softbody::body::Outline;
/// // A 60 × 40 rectangle with a 20 × 20 hole.
/// let outline = Outline::new(vec![
///     vec![[0.0, 0.0], [60.0, 0.0], [60.0, 40.0], [0.0, 40.0]],
///     vec![[20.0, 10.0], [40.0, 10.0], [40.0, 30.0], [20.0, 30.0]],
/// ]).unwrap();
/// assert!(outline.contains([10.0, 20.0]) && !outline.contains([30.0, 20.0]));
/// assert_eq!(outline.area(), 60.0 * 40.0 - 20.0 * 20.0);
/// let drawn = outline.to_blueprint(5.0, true).unwrap();
/// assert!(drawn.blueprint.particle_count() > 60);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Outline {
    loops: Vec<Vec<[f32; 2]>>,
}

/// A blueprint made from an outline, and where it goes in the world.
#[derive(Clone, Debug, PartialEq)]
pub struct DrawnBlueprint {
    /// The cells.
    pub blueprint: Blueprint,
    /// The world position of the blueprint's set cells' centre (pass it to
    /// [`BodyBuilder::origin`](crate::BodyBuilder::origin) to build the body where it was drawn).
    pub centre: [f32; 2],
}

impl Outline {
    /// An outline from its loops. Each loop is closed (its last point joins its first) and needs
    /// at least 3 points; repeated consecutive points are dropped.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming the loop and point: no loops, a loop with fewer than 3
    /// distinct points, or a point that is not finite; [`Error::TooLarge`] past
    /// [`MAX_OUTLINE_POINTS`].
    pub fn new(loops: Vec<Vec<[f32; 2]>>) -> Result<Self, Error> {
        if loops.is_empty() {
            return Err(Error::InvalidValue {
                what: "outline".into(),
                index: 0,
                message: "no loops: an outline needs at least one closed loop of 3 points".into(),
            });
        }
        let total: usize = loops.iter().map(Vec::len).sum();
        if total > MAX_OUTLINE_POINTS {
            return Err(Error::TooLarge {
                what: "outline point count".into(),
                size: total,
                limit: MAX_OUTLINE_POINTS,
            });
        }
        let mut clean = Vec::with_capacity(loops.len());
        for (k, lp) in loops.into_iter().enumerate() {
            if let Some(i) = lp
                .iter()
                .position(|p| !(p[0].is_finite() && p[1].is_finite()))
            {
                return Err(Error::InvalidValue {
                    what: format!("outline[{k}]"),
                    index: i,
                    message: "not a finite point".into(),
                });
            }
            let mut out: Vec<[f32; 2]> = Vec::with_capacity(lp.len());
            for p in lp {
                if out.last() != Some(&p) {
                    out.push(p);
                }
            }
            while out.len() > 1 && out.first() == out.last() {
                out.pop();
            }
            if out.len() < 3 {
                return Err(Error::InvalidValue {
                    what: format!("outline[{k}]"),
                    index: out.len(),
                    message: "a loop needs at least 3 distinct points".into(),
                });
            }
            clean.push(out);
        }
        Ok(Self { loops: clean })
    }

    /// The loops.
    pub fn loops(&self) -> &[Vec<[f32; 2]>] {
        &self.loops
    }

    /// Whether `p` is inside (even–odd rule).
    pub fn contains(&self, p: [f32; 2]) -> bool {
        let mut inside = false;
        for lp in &self.loops {
            let n = lp.len();
            for i in 0..n {
                let (a, b) = (lp[i], lp[(i + 1) % n]);
                if (a[1] > p[1]) != (b[1] > p[1]) {
                    let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
                    if p[0] < x {
                        inside = !inside;
                    }
                }
            }
        }
        inside
    }

    /// The distance from `p` to the nearest loop edge.
    pub fn distance_to_edge(&self, p: [f32; 2]) -> f32 {
        let mut best = f32::INFINITY;
        for lp in &self.loops {
            let n = lp.len();
            for i in 0..n {
                best = best.min(segment_distance(p, lp[i], lp[(i + 1) % n]));
            }
        }
        best
    }

    /// The enclosed area (even–odd), world units². Exact for loops that do not cross each other
    /// or themselves: each loop's area counts with the sign of how deeply it is nested.
    pub fn area(&self) -> f32 {
        let mut total = 0.0f64;
        for (k, lp) in self.loops.iter().enumerate() {
            let n = lp.len();
            let mut a = 0.0f64;
            for i in 0..n {
                let (p, q) = (lp[i], lp[(i + 1) % n]);
                a += f64::from(p[0]) * f64::from(q[1]) - f64::from(q[0]) * f64::from(p[1]);
            }
            let depth = self
                .loops
                .iter()
                .enumerate()
                .filter(|&(j, other)| j != k && Self::loop_contains(other, lp[0]))
                .count();
            let a = 0.5 * a.abs();
            total += if depth % 2 == 0 { a } else { -a };
        }
        total as f32
    }

    fn loop_contains(lp: &[[f32; 2]], p: [f32; 2]) -> bool {
        Outline {
            loops: vec![lp.to_vec()],
        }
        .contains(p)
    }

    /// The smallest and largest corner.
    pub fn bounds(&self) -> ([f32; 2], [f32; 2]) {
        let mut lo = [f32::INFINITY; 2];
        let mut hi = [f32::NEG_INFINITY; 2];
        for p in self.loops.iter().flatten() {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        (lo, hi)
    }

    /// The blueprint of this outline at particle `spacing`. Hollow: the outline row, one particle
    /// thick — the lattice cells a loop passes through (each cell is the square of the points
    /// nearest its lattice point), so the wall follows the loop at the spacing wherever it lies on
    /// the lattice. Filled: every cell inside, and those on a loop (within a quarter spacing), so
    /// the body's area matches the outline's.
    ///
    /// The work is in proportion to the lattice's cells plus the loops' length in spacings, both
    /// checked before anything is allocated.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a spacing that is not positive and finite;
    /// [`Error::TooLarge`] when the lattice would be wider or taller than
    /// [`MAX_BLUEPRINT_SIDE`] cells or have more than [`MAX_CELLS`] cells, or when the loops are
    /// longer than [`MAX_CELLS`] spacings; [`Error::InvalidValue`] when no cell is set (an
    /// outline smaller than one particle at this spacing).
    pub fn to_blueprint(&self, spacing: f32, filled: bool) -> Result<DrawnBlueprint, Error> {
        if !(spacing.is_finite() && spacing > 0.0) {
            return Err(Error::InvalidParameter {
                name: "spacing".into(),
                value: f64::from(spacing),
                expected: "(0, ∞)".into(),
            });
        }
        let (lo, hi) = self.bounds();
        let side = |k: usize| f64::from(hi[k] - lo[k]) / f64::from(spacing);
        for (k, what) in [(0, "outline width"), (1, "outline height")] {
            crate::error::check_measure(
                || format!("{what} in cells of {spacing}"),
                side(k).floor() + 2.0,
                MAX_BLUEPRINT_SIDE,
            )?;
        }
        let width = side(0).floor() as usize + 2;
        let height = side(1).floor() as usize + 2;
        check_grid("outline lattice", &[width, height])?;
        let length: f64 = self
            .edges()
            .map(|(a, b)| {
                (f64::from(b[0]) - f64::from(a[0])).abs()
                    + (f64::from(b[1]) - f64::from(a[1])).abs()
            })
            .sum::<f64>()
            / f64::from(spacing);
        crate::error::check_measure(
            || format!("outline length in spacings of {spacing}"),
            length,
            MAX_CELLS,
        )?;
        // Centre the lattice on the bounds, so that a symmetric outline gives a symmetric body.
        let lattice = LatticeFrame {
            // The midpoints in f64: lo + hi overflows f32 near its largest values.
            x0: (0.5 * (f64::from(lo[0]) + f64::from(hi[0]))) as f32
                - 0.5 * (width - 1) as f32 * spacing,
            y0: (0.5 * (f64::from(lo[1]) + f64::from(hi[1]))) as f32
                + 0.5 * (height - 1) as f32 * spacing,
            spacing,
            width,
            height,
        };
        let mut cells = vec![false; width * height];
        if filled {
            // Inside, or on the line itself: the lattice's own outline row.
            self.fill_inside(&lattice, &mut cells);
            self.mark_near(&lattice, 0.25 * spacing, &mut cells);
        } else {
            self.trace(&lattice, &mut cells);
        }
        let mut sum = [0.0f64; 2];
        let mut count = 0usize;
        for r in 0..height {
            for c in 0..width {
                if cells[r * width + c] {
                    let p = lattice.point(r, c);
                    sum[0] += f64::from(p[0]);
                    sum[1] += f64::from(p[1]);
                    count += 1;
                }
            }
        }
        if count == 0 {
            return Err(Error::InvalidValue {
                what: "outline".into(),
                index: 0,
                message: format!(
                    "smaller than one particle at spacing {spacing}: no lattice point lies on or inside it"
                ),
            });
        }
        // Crop to the set cells.
        let rows: Vec<usize> = (0..height)
            .filter(|&r| cells[r * width..(r + 1) * width].iter().any(|&c| c))
            .collect();
        let cols: Vec<usize> = (0..width)
            .filter(|&c| (0..height).any(|r| cells[r * width + c]))
            .collect();
        let (r0, r1) = (rows[0], rows[rows.len() - 1]);
        let (c0, c1) = (cols[0], cols[cols.len() - 1]);
        let cropped: Vec<bool> = (r0..=r1)
            .flat_map(|r| cells[r * width + c0..=r * width + c1].iter().copied())
            .collect();
        let blueprint = Blueprint::from_cells(c1 - c0 + 1, r1 - r0 + 1, cropped)?;
        Ok(DrawnBlueprint {
            blueprint,
            centre: [
                (sum[0] / count as f64) as f32,
                (sum[1] / count as f64) as f32,
            ],
        })
    }

    /// Every edge of every loop, the closing one included.
    fn edges(&self) -> impl Iterator<Item = ([f32; 2], [f32; 2])> + '_ {
        self.loops.iter().flat_map(|lp| {
            let n = lp.len();
            (0..n).map(move |i| (lp[i], lp[(i + 1) % n]))
        })
    }

    /// Sets the cells whose lattice points are inside (even–odd), row by row: each row's
    /// crossings are found from the edges that span it — the same test as [`Outline::contains`],
    /// at the cost of the crossings rather than of every cell times every edge.
    fn fill_inside(&self, lattice: &LatticeFrame, cells: &mut [bool]) {
        let mut crossings: Vec<Vec<f32>> = vec![Vec::new(); lattice.height];
        for (a, b) in self.edges() {
            if a[1] == b[1] {
                continue;
            }
            let (r_lo, r_hi) = lattice.rows_between(a[1].min(b[1]), a[1].max(b[1]), 0.0);
            for (r, row) in crossings.iter_mut().enumerate().take(r_hi + 1).skip(r_lo) {
                let y = lattice.point(r, 0)[1];
                if (a[1] > y) != (b[1] > y) {
                    row.push(a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]));
                }
            }
        }
        for (r, xs) in crossings.iter_mut().enumerate() {
            xs.sort_unstable_by(f32::total_cmp);
            // A lattice point is inside when an odd number of crossings lie to its right.
            let mut passed = 0;
            for c in 0..lattice.width {
                let px = lattice.point(r, c)[0];
                while passed < xs.len() && xs[passed] <= px {
                    passed += 1;
                }
                if (xs.len() - passed) % 2 == 1 {
                    cells[r * lattice.width + c] = true;
                }
            }
        }
    }

    /// Sets the cells whose lattice points lie within `radius` of a loop: for each edge, only the
    /// cells of the rows it reaches, between the columns it reaches in that row.
    fn mark_near(&self, lattice: &LatticeFrame, radius: f32, cells: &mut [bool]) {
        let s = lattice.spacing;
        for (a, b) in self.edges() {
            let (r_lo, r_hi) = lattice.rows_between(a[1].min(b[1]), a[1].max(b[1]), radius);
            for r in r_lo..=r_hi {
                let y = lattice.point(r, 0)[1];
                // The part of the edge within the band |y' − y| ≤ radius (a little wider, for
                // rounding), then its x range grown by the radius.
                let (x_lo, x_hi) = if a[1] == b[1] {
                    (a[0].min(b[0]), a[0].max(b[0]))
                } else {
                    let t = |yy: f32| ((yy - a[1]) / (b[1] - a[1])).clamp(0.0, 1.0);
                    let band = radius + 0.01 * s;
                    let (t0, t1) = (t(y - band), t(y + band));
                    let x0 = a[0] + t0 * (b[0] - a[0]);
                    let x1 = a[0] + t1 * (b[0] - a[0]);
                    (x0.min(x1), x0.max(x1))
                };
                let (c_lo, c_hi) = lattice.cols_between(x_lo, x_hi, radius);
                for c in c_lo..=c_hi {
                    if segment_distance(lattice.point(r, c), a, b) <= radius {
                        cells[r * lattice.width + c] = true;
                    }
                }
            }
        }
    }

    /// Sets the cells each loop passes through, in order along it (a grid walk per edge: one
    /// step to the next cell across a column or row line, columns first where the edge passes
    /// exactly through a corner), so the wall is connected through cell sides and one cell thick.
    fn trace(&self, lattice: &LatticeFrame, cells: &mut [bool]) {
        let (w, h) = (lattice.width, lattice.height);
        let s = f64::from(lattice.spacing);
        // Cell coordinates: column u, row v, the cell's lattice point at (col + ½, row + ½).
        let to_uv = |p: [f32; 2]| {
            (
                (f64::from(p[0]) - f64::from(lattice.x0)) / s + 0.5,
                (f64::from(lattice.y0) - f64::from(p[1])) / s + 0.5,
            )
        };
        let cell = |u: f64, v: f64| {
            (
                (u.floor().max(0.0) as usize).min(w - 1),
                (v.floor().max(0.0) as usize).min(h - 1),
            )
        };
        for (a, b) in self.edges() {
            let (ua, va) = to_uv(a);
            let (ub, vb) = to_uv(b);
            let (mut c, mut r) = cell(ua, va);
            let (c_end, r_end) = cell(ub, vb);
            cells[r * w + c] = true;
            let (du, dv) = (ub - ua, vb - va);
            // The edge's parameter t at the next column and row line, and per column and row.
            let next = |x: f64, d: f64, i: usize| {
                if d > 0.0 {
                    ((i + 1) as f64 - x) / d
                } else if d < 0.0 {
                    (i as f64 - x) / d
                } else {
                    f64::INFINITY
                }
            };
            let mut t_u = next(ua, du, c);
            let mut t_v = next(va, dv, r);
            let (step_u, step_v) = (1.0 / du.abs(), 1.0 / dv.abs());
            while (c, r) != (c_end, r_end) {
                let col_first = t_u <= t_v;
                let moved = if col_first && c != c_end {
                    t_u += step_u;
                    if du > 0.0 { c + 1 } else { c.wrapping_sub(1) }
                } else if r != r_end {
                    t_v += step_v;
                    r = if dv > 0.0 { r + 1 } else { r.wrapping_sub(1) };
                    c
                } else {
                    // Rounding left the walk beside the end: go straight along the columns.
                    if c_end > c { c + 1 } else { c - 1 }
                };
                c = moved;
                if c >= w || r >= h {
                    break;
                }
                cells[r * w + c] = true;
            }
        }
        thin(cells, w, h);
    }
}

/// Removes cells from every 2 × 2 block of set cells — where a loop turns sharply or doubles back
/// the walk leaves one — while no wall is cut: a cell goes only if its set side neighbours stay
/// connected around it. Of a block's cells, the one with the most set neighbours goes first (the
/// inside of the turn), ties by position.
fn thin(cells: &mut [bool], w: usize, h: usize) {
    let at = |cells: &[bool], r: isize, c: isize| {
        r >= 0
            && c >= 0
            && (r as usize) < h
            && (c as usize) < w
            && cells[r as usize * w + c as usize]
    };
    // The eight neighbours in order around the cell: consecutive ones share a side.
    const RING: [(isize, isize); 8] = [
        (-1, 0),
        (-1, 1),
        (0, 1),
        (1, 1),
        (1, 0),
        (1, -1),
        (0, -1),
        (-1, -1),
    ];
    let removable = |cells: &[bool], r: isize, c: isize| {
        let set: Vec<bool> = RING
            .iter()
            .map(|&(dr, dc)| at(cells, r + dr, c + dc))
            .collect();
        let sides = [0, 2, 4, 6].iter().filter(|&&k| set[k]).count();
        if sides < 2 {
            return false;
        }
        // Runs of set cells around the ring; the side neighbours must all lie in one run.
        let mut run_of = [usize::MAX; 8];
        let mut runs = 0;
        let start = (0..8).find(|&k| !set[k]);
        let Some(start) = start else {
            return false; // surrounded: an inside cell of a thick wall, keep
        };
        for step in 1..=8 {
            let k = (start + step) % 8;
            if set[k] {
                if !set[(k + 7) % 8] {
                    runs += 1;
                }
                run_of[k] = runs;
            }
        }
        let mut side_runs = [0, 2, 4, 6].iter().filter(|&&k| set[k]).map(|&k| run_of[k]);
        let first = side_runs.next();
        side_runs.all(|r| Some(r) == first)
    };
    let neighbours = |cells: &[bool], r: isize, c: isize| {
        RING.iter()
            .filter(|&&(dr, dc)| at(cells, r + dr, c + dc))
            .count()
    };
    for _ in 0..4 {
        let mut changed = false;
        for r in 0..h.saturating_sub(1) {
            for c in 0..w.saturating_sub(1) {
                let block = [(r, c), (r, c + 1), (r + 1, c), (r + 1, c + 1)];
                if !block.iter().all(|&(rr, cc)| cells[rr * w + cc]) {
                    continue;
                }
                let mut order = block;
                order.sort_by_key(|&(rr, cc)| {
                    std::cmp::Reverse(neighbours(cells, rr as isize, cc as isize))
                });
                if let Some(&(rr, cc)) = order
                    .iter()
                    .find(|&&(rr, cc)| removable(cells, rr as isize, cc as isize))
                {
                    cells[rr * w + cc] = false;
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
}

/// Where an outline's lattice lies: the top-left lattice point, the spacing and the size.
struct LatticeFrame {
    x0: f32,
    y0: f32,
    spacing: f32,
    width: usize,
    height: usize,
}

impl LatticeFrame {
    /// The lattice point of row `r` (from the top), column `c`.
    fn point(&self, r: usize, c: usize) -> [f32; 2] {
        [
            self.x0 + c as f32 * self.spacing,
            self.y0 - r as f32 * self.spacing,
        ]
    }

    /// The rows whose lattice points may lie within `margin` of `[y_lo, y_hi]` (one row to spare
    /// each side, for rounding), clamped to the lattice.
    fn rows_between(&self, y_lo: f32, y_hi: f32, margin: f32) -> (usize, usize) {
        let first = ((self.y0 - y_hi - margin) / self.spacing).floor() - 1.0;
        let last = ((self.y0 - y_lo + margin) / self.spacing).ceil() + 1.0;
        clamp_range(first, last, self.height)
    }

    /// The columns whose lattice points may lie within `margin` of `[x_lo, x_hi]`, likewise.
    fn cols_between(&self, x_lo: f32, x_hi: f32, margin: f32) -> (usize, usize) {
        let first = ((x_lo - margin - self.x0) / self.spacing).floor() - 1.0;
        let last = ((x_hi + margin - self.x0) / self.spacing).ceil() + 1.0;
        clamp_range(first, last, self.width)
    }
}

fn clamp_range(first: f32, last: f32, n: usize) -> (usize, usize) {
    let top = (n - 1) as f32;
    (
        first.clamp(0.0, top) as usize,
        last.clamp(0.0, top) as usize,
    )
}

/// The distance from `p` to the segment `a b`.
fn segment_distance(p: [f32; 2], a: [f32; 2], b: [f32; 2]) -> f32 {
    let e = [b[0] - a[0], b[1] - a[1]];
    let d = [p[0] - a[0], p[1] - a[1]];
    let len2 = e[0] * e[0] + e[1] * e[1];
    let t = if len2 > 0.0 {
        ((d[0] * e[0] + d[1] * e[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let q = [d[0] - t * e[0], d[1] - t * e[1]];
    (q[0] * q[0] + q[1] * q[1]).sqrt()
}
