//! Lists read from a scene file with their length checked while they are read.
//!
//! serde would otherwise collect a list of any length before a check could see it, so a file of
//! millions of tiny bodies would take gigabytes before it is refused. Each list field of the
//! format names its limit here; reading stops at the first item past it, with an error that
//! names the field and the limit (serde_json adds the line and column).

use std::fmt;
use std::marker::PhantomData;

use serde::de::{Deserialize, Deserializer, Error, SeqAccess, Visitor};

use crate::{MAX_BODIES, MAX_KEYS, MAX_OBSTACLES};
use softbody::body::{MAX_BLUEPRINT_SIDE, MAX_PARTICLES};
use softbody::world::MAX_POLYGON_VERTICES;

/// The most drags one body may list.
pub const MAX_DRAGS: usize = 4096;

/// The most cuts one body may list.
pub const MAX_CUTS: usize = 65_536;

struct Bounded<T> {
    limit: usize,
    what: &'static str,
    item: PhantomData<T>,
}

impl<'de, T: Deserialize<'de>> Visitor<'de> for Bounded<T> {
    type Value = Vec<T>;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "a list of at most {} {}", self.limit, self.what)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut out = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(1024));
        while let Some(item) = seq.next_element()? {
            if out.len() == self.limit {
                return Err(A::Error::custom(format!(
                    "more {} than the limit of {}",
                    self.what, self.limit
                )));
            }
            out.push(item);
        }
        Ok(out)
    }
}

fn bounded<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
    limit: usize,
    what: &'static str,
) -> Result<Vec<T>, D::Error> {
    d.deserialize_seq(Bounded {
        limit,
        what,
        item: PhantomData,
    })
}

/// `Option<Vec<T>>` with a bound: `null` or absent is `None`.
fn bounded_opt<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
    limit: usize,
    what: &'static str,
) -> Result<Option<Vec<T>>, D::Error> {
    struct Opt<T>(Bounded<T>);
    impl<'de, T: Deserialize<'de>> Visitor<'de> for Opt<T> {
        type Value = Option<Vec<T>>;
        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            self.0.expecting(f)
        }
        fn visit_none<E: Error>(self) -> Result<Self::Value, E> {
            Ok(None)
        }
        fn visit_unit<E: Error>(self) -> Result<Self::Value, E> {
            Ok(None)
        }
        fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
            d.deserialize_seq(self.0).map(Some)
        }
    }
    d.deserialize_option(Opt(Bounded {
        limit,
        what,
        item: PhantomData,
    }))
}

pub(crate) fn bodies<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Vec<T>, D::Error> {
    bounded(d, MAX_BODIES, "bodies")
}

pub(crate) fn obstacles<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Vec<T>, D::Error> {
    bounded(d, MAX_OBSTACLES, "obstacles")
}

pub(crate) fn drags<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Vec<T>, D::Error> {
    bounded(d, MAX_DRAGS, "drags")
}

pub(crate) fn cuts<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Vec<T>, D::Error> {
    bounded(d, MAX_CUTS, "cuts")
}

pub(crate) fn keys<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Option<Vec<T>>, D::Error> {
    bounded_opt(d, MAX_KEYS, "keyframes")
}

pub(crate) fn vertices<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Option<Vec<T>>, D::Error> {
    bounded_opt(d, MAX_POLYGON_VERTICES, "polygon vertices")
}

pub(crate) fn particles<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Option<Vec<T>>, D::Error> {
    bounded_opt(
        d,
        MAX_PARTICLES,
        "per-particle values (one body's particle limit)",
    )
}

pub(crate) fn rows<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Option<Vec<T>>, D::Error> {
    bounded_opt(d, MAX_BLUEPRINT_SIDE, "grid rows")
}

/// The most loops an outline file may have.
pub const MAX_OUTLINE_LOOPS: usize = 1 << 16;

/// One loop of an outline file, its corners bounded as it is read.
#[derive(Debug)]
pub(crate) struct OutlineLoop(pub Vec<[f64; 2]>);

impl<'de> Deserialize<'de> for OutlineLoop {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        bounded(d, softbody::body::MAX_OUTLINE_POINTS, "outline corners").map(OutlineLoop)
    }
}

pub(crate) fn outline_loops<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<OutlineLoop>, D::Error> {
    bounded(d, MAX_OUTLINE_LOOPS, "outline loops")
}
