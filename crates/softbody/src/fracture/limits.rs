//! The limits past which a body breaks.

use crate::error::Error;
use crate::params::{FRACTURE_MAX_BREAKS, FRACTURE_MIN_PIECE, FRACTURE_ROTATION, FRACTURE_STRAIN};

/// When a body's links break, and what becomes of small pieces.
///
/// ```
/// use softbody::fracture::Fracture;
/// let brittle = Fracture::new(0.1, 0.0, 8, 3).unwrap();
/// assert_eq!(brittle.strain, 0.1);
/// assert!(Fracture::new(0.0, 0.0, 8, 3).is_err()); // a strain of 0 would break every link at once
/// ```
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Fracture {
    /// A link breaks when stretched past this fraction of its rest length ([`FRACTURE_STRAIN`]).
    /// The rest length is that of the plastic rest shape, `|Sp (q_j − q_i)|`.
    pub strain: f32,
    /// With lattice regions, a link also breaks when the rotations of the regions at its two ends
    /// differ by more than this angle, radians ([`FRACTURE_ROTATION`]); 0 turns the test off.
    pub rotation: f32,
    /// At most this many links break per step, the most strained first, ties by link order
    /// ([`FRACTURE_MAX_BREAKS`]).
    pub max_breaks_per_step: u32,
    /// A piece with fewer particles than this becomes single-particle debris
    /// ([`FRACTURE_MIN_PIECE`]).
    pub min_piece: u32,
}

impl Default for Fracture {
    fn default() -> Self {
        Self {
            strain: FRACTURE_STRAIN.default_f32(),
            rotation: FRACTURE_ROTATION.default_f32(),
            max_breaks_per_step: FRACTURE_MAX_BREAKS.default as u32,
            min_piece: FRACTURE_MIN_PIECE.default as u32,
        }
    }
}

impl Fracture {
    /// Checked limits.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `fracture.strain`, `fracture.rotation`,
    /// `fracture.max_breaks_per_step` or `fracture.min_piece` when out of range.
    pub fn new(
        strain: f32,
        rotation: f32,
        max_breaks_per_step: u32,
        min_piece: u32,
    ) -> Result<Self, Error> {
        Ok(Self {
            strain: FRACTURE_STRAIN.check(f64::from(strain))?,
            rotation: FRACTURE_ROTATION.check(f64::from(rotation))?,
            max_breaks_per_step: FRACTURE_MAX_BREAKS.check(f64::from(max_breaks_per_step))? as u32,
            min_piece: FRACTURE_MIN_PIECE.check(f64::from(min_piece))? as u32,
        })
    }

    /// Checks every field, as [`Fracture::new`].
    ///
    /// # Errors
    /// As [`Fracture::new`].
    pub fn validate(&self) -> Result<(), Error> {
        Self::new(
            self.strain,
            self.rotation,
            self.max_breaks_per_step,
            self.min_piece,
        )
        .map(|_| ())
    }
}
