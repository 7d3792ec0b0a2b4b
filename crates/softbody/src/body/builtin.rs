//! The built-in blueprints: the thesis's example bodies.

use super::blueprint::Blueprint;
use crate::error::Error;

/// A built-in blueprint.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Builtin {
    /// A filled `width × height` rectangle (the thesis built it with loops).
    Rectangle {
        /// Columns.
        width: usize,
        /// Rows.
        height: usize,
    },
    /// A human figure: head, arms held out, legs (the thesis typed one in by hand).
    Human,
    /// A solid wine glass: bowl, stem and foot.
    Glass,
    /// The same glass, outline only — the thesis compared how the two behave.
    GlassHollow,
}

/// The names of the built-ins as scene files spell them.
pub const BUILTIN_NAMES: &[&str] = &["rectangle", "human", "glass", "glass_hollow"];

const HUMAN: &str = "\
; human figure, 21 × 31
........#####........
.......#######.......
......#########......
......#########......
......#########......
.......#######.......
........#####........
.........###.........
....#############....
...###############...
..#################..
.###..#########..###.
###...#########...###
##....#########....##
#.....#########.....#
......#########......
......#########......
......#########......
......#########......
......####.####......
......####.####......
......####.####......
......####.####......
......####.####......
......####.####......
......####.####......
......####.####......
......####.####......
.....#####.#####.....
....######.######....
....######.######....
";

const GLASS: &str = "\
; wine glass, 23 × 27
#######################
#######################
.#####################.
.#####################.
..###################..
..###################..
...#################...
....###############....
.....#############.....
......###########......
........#######........
..........###..........
..........###..........
..........###..........
..........###..........
..........###..........
..........###..........
..........###..........
..........###..........
..........###..........
..........###..........
.........#####.........
.......#########.......
.....#############.....
...#################...
..###################..
..###################..
";

impl Builtin {
    /// Looks a built-in up by name; the rectangle takes `width` and `height`.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for an unknown name (the message lists the known ones).
    pub fn from_name(name: &str, width: usize, height: usize) -> Result<Self, Error> {
        match name {
            "rectangle" => Ok(Builtin::Rectangle { width, height }),
            "human" => Ok(Builtin::Human),
            "glass" => Ok(Builtin::Glass),
            "glass_hollow" => Ok(Builtin::GlassHollow),
            other => Err(Error::InvalidValue {
                what: "builtin".into(),
                index: 0,
                message: format!(
                    "unknown built-in {other:?} (known: {})",
                    BUILTIN_NAMES.join(", ")
                ),
            }),
        }
    }

    /// The name as scene files spell it.
    pub fn name(&self) -> &'static str {
        match self {
            Builtin::Rectangle { .. } => "rectangle",
            Builtin::Human => "human",
            Builtin::Glass => "glass",
            Builtin::GlassHollow => "glass_hollow",
        }
    }

    /// The blueprint.
    ///
    /// # Errors
    /// Only for a rectangle with a zero or oversized side.
    pub fn blueprint(&self) -> Result<Blueprint, Error> {
        match *self {
            Builtin::Rectangle { width, height } => Blueprint::rectangle(width, height),
            Builtin::Human => Blueprint::parse(HUMAN),
            Builtin::Glass => Blueprint::parse(GLASS),
            Builtin::GlassHollow => Blueprint::parse(GLASS).map(|b| b.outline()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_parses_and_the_hollow_glass_is_the_solid_glass_outline() {
        for name in BUILTIN_NAMES {
            let bp = Builtin::from_name(name, 4, 3).unwrap().blueprint().unwrap();
            assert!(bp.particle_count() > 0, "{name}");
        }
        let solid = Builtin::Glass.blueprint().unwrap();
        let hollow = Builtin::GlassHollow.blueprint().unwrap();
        assert_eq!(
            (solid.width(), solid.height()),
            (hollow.width(), hollow.height())
        );
        assert!(hollow.particle_count() * 2 < solid.particle_count());
        // Every hollow cell is a solid cell, and the rim's corners stay.
        for r in 0..solid.height() {
            for c in 0..solid.width() {
                assert!(!hollow.get(r, c) || solid.get(r, c));
            }
        }
        assert!(hollow.get(0, 0) && !hollow.get(2, 5));
        let human = Builtin::Human.blueprint().unwrap();
        assert_eq!((human.width(), human.height()), (21, 31));
        assert!(Builtin::from_name("teapot", 1, 1).is_err());
    }
}
