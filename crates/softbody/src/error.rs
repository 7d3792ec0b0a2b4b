//! The error type of the core.

use std::fmt;

/// Everything that can go wrong building or driving a body. Each variant names what was wrong and
/// where, so that a message shown to a user can point at the offending field or line.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// A parameter is NaN, infinite or outside its range (see [`crate::params`]).
    InvalidParameter {
        /// The parameter's key.
        name: String,
        /// The rejected value.
        value: f64,
        /// The valid range, e.g. `(0, 1]`.
        expected: String,
    },
    /// A blueprint text could not be read.
    Blueprint {
        /// 1-based line number in the text, when the problem is on one line.
        line: Option<usize>,
        /// What is wrong.
        message: String,
    },
    /// A body would have no particles.
    EmptyBody,
    /// A body or blueprint is larger than the documented limit.
    TooLarge {
        /// What is too large ("blueprint width").
        what: String,
        /// Its size.
        size: usize,
        /// The limit.
        limit: usize,
    },
    /// A per-particle list has the wrong length.
    LengthMismatch {
        /// Which list ("positions").
        what: String,
        /// The particle count.
        expected: usize,
        /// The list's length.
        got: usize,
    },
    /// A value that must be finite (and, for masses, positive) is not.
    InvalidValue {
        /// Which list or field ("masses").
        what: String,
        /// Index in the list.
        index: usize,
        /// What is wrong.
        message: String,
    },
    /// A particle index is out of range.
    NoSuchParticle {
        /// The index.
        index: usize,
        /// The particle count.
        count: usize,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::InvalidParameter {
                name,
                value,
                expected,
            } => {
                write!(
                    f,
                    "{name}: {value} is not a valid value (expected a number in {expected})"
                )
            }
            Error::Blueprint {
                line: Some(line),
                message,
            } => write!(f, "blueprint line {line}: {message}"),
            Error::Blueprint {
                line: None,
                message,
            } => write!(f, "blueprint: {message}"),
            Error::EmptyBody => write!(f, "the body has no particles"),
            Error::TooLarge { what, size, limit } => {
                write!(f, "{what} is {size}, over the limit of {limit}")
            }
            Error::LengthMismatch {
                what,
                expected,
                got,
            } => {
                write!(
                    f,
                    "{what} has {got} entries but the body has {expected} particles"
                )
            }
            Error::InvalidValue {
                what,
                index,
                message,
            } => write!(f, "{what}[{index}]: {message}"),
            Error::NoSuchParticle { index, count } => {
                write!(
                    f,
                    "particle {index} does not exist (the body has {count} particles)"
                )
            }
        }
    }
}

impl std::error::Error for Error {}

/// Checks a size measured in floating point (an estimate, a length in spacings) against `limit`:
/// NaN and infinity are over any limit.
///
/// # Errors
/// [`Error::TooLarge`] naming `what`, with the size rounded down (or `usize::MAX`).
pub(crate) fn check_measure(
    what: impl FnOnce() -> String,
    size: f64,
    limit: usize,
) -> Result<(), Error> {
    if size.is_nan() || size > limit as f64 {
        Err(Error::TooLarge {
            what: what(),
            size: if size.is_finite() {
                size as usize
            } else {
                usize::MAX
            },
            limit,
        })
    } else {
        Ok(())
    }
}
