//! Blueprints: the 0/1 grids bodies are built from (the thesis's *nacrt*).
//!
//! The text format is documented in `docs/blueprint-format.md`: one row per line, `1` or `#` is a
//! particle, `0`, `.` or a space is an empty cell, `;` starts a comment. Row 0 is the *top* row: a
//! blueprint reads like the picture it makes, and the body is built in world space with y pointing up
//! (see [`Blueprint::points`]).

use crate::error::Error;

/// The widest or tallest blueprint accepted, in cells.
pub const MAX_BLUEPRINT_SIDE: usize = 16_384;
/// The most particles one body may have (2^24).
pub const MAX_PARTICLES: usize = 1 << 24;
/// The largest blueprint text accepted, in bytes (64 MiB).
pub const MAX_BLUEPRINT_BYTES: usize = 64 << 20;
/// The most cells a blueprint grid may have, empty ones included (2^26, for 2D grids and voxel
/// grids alike: 8192 × 8192, or 406³). It is checked before a grid is allocated, so a refusal
/// costs no memory: a grid at the limit takes 64 MiB (one byte a cell).
pub const MAX_CELLS: usize = 1 << 26;

/// Checks a grid's sides against [`MAX_BLUEPRINT_SIDE`] and their product against [`MAX_CELLS`]
/// with checked arithmetic, before anything is allocated; returns the cell count. `what` names the
/// grid in errors ("blueprint", "voxel"), `sides` are its extents (width, height[, depth]).
///
/// # Errors
/// [`Error::EmptyBody`] for a zero side, [`Error::TooLarge`] past a limit.
pub(crate) fn check_grid(what: &str, sides: &[usize]) -> Result<usize, Error> {
    const NAMES: [&str; 3] = ["width", "height", "depth"];
    for (name, &side) in NAMES.iter().zip(sides) {
        if side == 0 {
            return Err(Error::EmptyBody);
        }
        check_side(&format!("{what} {name}"), side)?;
    }
    let total = sides.iter().try_fold(1usize, |acc, &s| acc.checked_mul(s));
    match total {
        Some(n) if n <= MAX_CELLS => Ok(n),
        _ => Err(Error::TooLarge {
            what: format!(
                "{what} cell count ({})",
                sides
                    .iter()
                    .map(usize::to_string)
                    .collect::<Vec<_>>()
                    .join(" × ")
            ),
            size: total.unwrap_or(usize::MAX),
            limit: MAX_CELLS,
        }),
    }
}

/// A rectangular grid of cells, each either a particle or empty. Row 0 is the top row.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Blueprint {
    width: usize,
    height: usize,
    cells: Vec<bool>,
}

impl Blueprint {
    /// A blueprint from explicit cells, row-major from the top row.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] when `cells.len() != width × height`, [`Error::TooLarge`] past
    /// [`MAX_BLUEPRINT_SIDE`] or [`MAX_PARTICLES`], [`Error::EmptyBody`] when no cell is set.
    pub fn from_cells(width: usize, height: usize, cells: Vec<bool>) -> Result<Self, Error> {
        check_grid("blueprint", &[width, height])?;
        if cells.len() != width * height {
            return Err(Error::LengthMismatch {
                what: "blueprint cells".into(),
                expected: width * height,
                got: cells.len(),
            });
        }
        let bp = Self {
            width,
            height,
            cells,
        };
        let count = bp.particle_count();
        if count == 0 {
            return Err(Error::EmptyBody);
        }
        if count > MAX_PARTICLES {
            return Err(Error::TooLarge {
                what: "blueprint particle count".into(),
                size: count,
                limit: MAX_PARTICLES,
            });
        }
        Ok(bp)
    }

    /// A filled `width × height` rectangle.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a zero side, [`Error::TooLarge`] past the limits.
    pub fn rectangle(width: usize, height: usize) -> Result<Self, Error> {
        for (what, v) in [("width", width), ("height", height)] {
            if v == 0 {
                return Err(Error::InvalidValue {
                    what: format!("rectangle {what}"),
                    index: 0,
                    message: "must be at least 1".into(),
                });
            }
        }
        check_side("rectangle width", width)?;
        check_side("rectangle height", height)?;
        // Checked before the cells are allocated: every cell of a rectangle is a particle.
        let count = width * height;
        if count > MAX_PARTICLES {
            return Err(Error::TooLarge {
                what: format!("rectangle particle count ({width} × {height})"),
                size: count,
                limit: MAX_PARTICLES,
            });
        }
        Self::from_cells(width, height, vec![true; count])
    }

    /// Parses the text format (see `docs/blueprint-format.md`).
    ///
    /// Comment-only lines are skipped; blank lines before the first and after the last row are
    /// dropped, blank lines between rows are empty rows. Short rows are padded with empty cells.
    ///
    /// # Errors
    /// [`Error::Blueprint`] naming the line (and column) of an unknown character; size errors as
    /// [`Blueprint::from_cells`].
    pub fn parse(text: &str) -> Result<Self, Error> {
        if text.len() > MAX_BLUEPRINT_BYTES {
            return Err(Error::TooLarge {
                what: "blueprint text (bytes)".into(),
                size: text.len(),
                limit: MAX_BLUEPRINT_BYTES,
            });
        }
        Self::parse_lines(text.lines())
    }

    /// Parses rows given one string each (a scene's `grid`). Same rules as [`Blueprint::parse`];
    /// errors name the 1-based position in `rows` as the line.
    ///
    /// # Errors
    /// As [`Blueprint::parse`].
    pub fn parse_lines<'a>(rows: impl IntoIterator<Item = &'a str>) -> Result<Self, Error> {
        let mut parsed: Vec<Vec<bool>> = Vec::new();
        let mut width = 0usize;
        let mut total = 0usize;
        for (index, raw) in rows.into_iter().enumerate() {
            let line_no = index + 1;
            let Some(row) = parse_row(raw, line_no)? else {
                continue;
            };
            width = width.max(row.len());
            total += 1;
            if total > MAX_BLUEPRINT_SIDE {
                return Err(Error::Blueprint {
                    line: Some(line_no),
                    message: format!("more rows than the limit of {MAX_BLUEPRINT_SIDE}"),
                });
            }
            parsed.push(row);
        }
        // Drop blank rows at either end.
        let first = parsed.iter().position(|r| r.iter().any(|&c| c));
        let Some(first) = first else {
            return Err(Error::Blueprint {
                line: None,
                message: "no particles: the blueprint has no 1 or # cell".into(),
            });
        };
        let last = parsed
            .iter()
            .rposition(|r| r.iter().any(|&c| c))
            .unwrap_or(first);
        let rows = &parsed[first..=last];
        // Trim empty columns on the left as well, so a blueprint's placement depends on its cells only.
        let left = rows
            .iter()
            .filter_map(|r| r.iter().position(|&c| c))
            .min()
            .unwrap_or(0);
        let width = width - left;
        let height = rows.len();
        check_grid("blueprint", &[width, height])?;
        let mut cells = vec![false; width * height];
        for (r, row) in rows.iter().enumerate() {
            for (c, &cell) in row.iter().enumerate().skip(left) {
                cells[r * width + (c - left)] = cell;
            }
        }
        let mut bp = Self::from_cells(width, height, cells)?;
        bp.trim_right();
        Ok(bp)
    }

    fn trim_right(&mut self) {
        let used = (0..self.width)
            .rev()
            .find(|&c| (0..self.height).any(|r| self.cells[r * self.width + c]))
            .map_or(0, |c| c + 1);
        if used < self.width {
            let mut cells = Vec::with_capacity(used * self.height);
            for r in 0..self.height {
                cells.extend_from_slice(&self.cells[r * self.width..r * self.width + used]);
            }
            self.width = used;
            self.cells = cells;
        }
    }

    /// Width in cells.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in cells (rows).
    pub fn height(&self) -> usize {
        self.height
    }

    /// Whether the cell at (`row`, `col`) is a particle; false outside the grid.
    pub fn get(&self, row: usize, col: usize) -> bool {
        row < self.height && col < self.width && self.cells[row * self.width + col]
    }

    /// Number of particle cells.
    pub fn particle_count(&self) -> usize {
        self.cells.iter().filter(|&&c| c).count()
    }

    /// The outline: the particle cells with at least one of their four neighbours empty or outside
    /// the grid. A filled shape becomes its hollow version (the thesis's hollow glass).
    pub fn outline(&self) -> Self {
        let mut cells = vec![false; self.cells.len()];
        for r in 0..self.height {
            for c in 0..self.width {
                if !self.get(r, c) {
                    continue;
                }
                let interior = r > 0
                    && c > 0
                    && self.get(r - 1, c)
                    && self.get(r + 1, c)
                    && self.get(r, c - 1)
                    && self.get(r, c + 1);
                cells[r * self.width + c] = !interior;
            }
        }
        Self {
            width: self.width,
            height: self.height,
            cells,
        }
    }

    /// Particle positions in world space (y up), in particle order: row by row from the top row,
    /// left to right. Cell (row, col) sits at `((col − (w−1)/2)·s, ((h−1)/2 − row)·s)`, so the grid's
    /// centre is the origin; [`crate::BodyBuilder`] then moves the rest centre of mass where asked.
    pub fn points(&self, spacing: f32) -> Vec<[f32; 2]> {
        let cx = (self.width as f32 - 1.0) * 0.5;
        let cy = (self.height as f32 - 1.0) * 0.5;
        let mut out = Vec::with_capacity(self.particle_count());
        for r in 0..self.height {
            for c in 0..self.width {
                if self.cells[r * self.width + c] {
                    out.push([(c as f32 - cx) * spacing, (cy - r as f32) * spacing]);
                }
            }
        }
        out
    }

    /// The blueprint as text in its own format (`#` and `.`), one row per line.
    pub fn to_text(&self) -> String {
        let mut s = String::with_capacity((self.width + 1) * self.height);
        for r in 0..self.height {
            for c in 0..self.width {
                s.push(if self.get(r, c) { '#' } else { '.' });
            }
            s.push('\n');
        }
        s
    }
}

fn check_side(what: &str, size: usize) -> Result<(), Error> {
    if size > MAX_BLUEPRINT_SIDE {
        Err(Error::TooLarge {
            what: what.into(),
            size,
            limit: MAX_BLUEPRINT_SIDE,
        })
    } else {
        Ok(())
    }
}

/// One row of the text format as cells: `None` for a line that is only a comment, else the row
/// up to any `;` comment, trailing blanks dropped. `line_no` (from 1) is named in errors.
///
/// # Errors
/// [`Error::Blueprint`] for a character other than `1 # 0 .` or space, or a row over
/// [`MAX_BLUEPRINT_SIDE`] cells.
pub(crate) fn parse_row(raw: &str, line_no: usize) -> Result<Option<Vec<bool>>, Error> {
    let (content, had_comment) = match raw.find(';') {
        Some(at) => (&raw[..at], true),
        None => (raw, false),
    };
    let content = content.trim_end();
    if content.is_empty() && had_comment {
        return Ok(None);
    }
    let mut row = Vec::with_capacity(content.len().min(MAX_BLUEPRINT_SIDE + 1));
    for (col, ch) in content.chars().enumerate() {
        match ch {
            '1' | '#' => row.push(true),
            '0' | '.' | ' ' => row.push(false),
            other => {
                return Err(Error::Blueprint {
                    line: Some(line_no),
                    message: format!(
                        "column {}: unexpected character {other:?} (use 1 or # for a particle, 0, . or space for empty, ; for a comment)",
                        col + 1
                    ),
                });
            }
        }
        if row.len() > MAX_BLUEPRINT_SIDE {
            return Err(Error::Blueprint {
                line: Some(line_no),
                message: format!("row is wider than the limit of {MAX_BLUEPRINT_SIDE} cells"),
            });
        }
    }
    Ok(Some(row))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_all_cell_characters_comments_and_padding() {
        let bp = Blueprint::parse("; a comment\n\n1#1 ; trailing comment\n0.\n \n#\n\n").unwrap();
        assert_eq!((bp.width(), bp.height()), (3, 4));
        assert!(bp.get(0, 0) && bp.get(0, 1) && bp.get(0, 2));
        assert!(!bp.get(1, 0) && !bp.get(1, 1) && !bp.get(1, 2));
        assert!(!bp.get(2, 0));
        assert!(bp.get(3, 0));
        assert_eq!(bp.particle_count(), 4);
    }

    #[test]
    fn unknown_character_names_line_and_column() {
        let err = Blueprint::parse("11\n1x1\n").unwrap_err();
        assert_eq!(
            err.to_string().split(':').next().unwrap(),
            "blueprint line 2"
        );
        assert!(err.to_string().contains("column 2"), "{err}");
    }

    #[test]
    fn empty_and_oversized_blueprints_are_errors() {
        assert!(Blueprint::parse("").is_err());
        assert!(Blueprint::parse("000\n...\n; only comments").is_err());
        let wide = "1".repeat(MAX_BLUEPRINT_SIDE + 1);
        assert!(matches!(
            Blueprint::parse(&wide),
            Err(Error::Blueprint { line: Some(1), .. })
        ));
        assert!(matches!(
            Blueprint::rectangle(MAX_BLUEPRINT_SIDE + 1, 1),
            Err(Error::TooLarge { .. })
        ));
        assert!(Blueprint::rectangle(0, 3).is_err());
    }

    #[test]
    fn points_go_row_by_row_from_the_top_with_y_up() {
        let bp = Blueprint::parse("1.1\n.1.").unwrap();
        let pts = bp.points(2.0);
        assert_eq!(pts, vec![[-2.0, 1.0], [2.0, 1.0], [0.0, -1.0]]);
    }

    #[test]
    fn outline_of_a_filled_rectangle_is_its_border() {
        let bp = Blueprint::rectangle(5, 4).unwrap().outline();
        assert_eq!(bp.particle_count(), 2 * 5 + 2 * 2);
        assert!(!bp.get(1, 1) && bp.get(0, 0) && bp.get(3, 4));
    }

    #[test]
    fn text_round_trips() {
        let bp = Blueprint::parse("#.#\n###\n").unwrap();
        assert_eq!(Blueprint::parse(&bp.to_text()).unwrap(), bp);
    }
}
