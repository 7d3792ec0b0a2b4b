//! Scene values into core values: points, and core errors at a field.

use softbody::{Dim, Error};

use crate::error::SceneError;
use crate::spec::Coords;

/// A core error at a scene field. The field path already names the parameter, so a range error
/// says only what was wrong with the value.
pub(crate) fn core(location: impl Into<String>, e: Error) -> SceneError {
    let message = match &e {
        Error::InvalidParameter {
            value, expected, ..
        } => {
            format!("{value} is not a valid value (expected a number in {expected})")
        }
        _ => e.to_string(),
    };
    SceneError::at(location, message)
}

fn finite(v: f64, location: &str) -> Result<f32, SceneError> {
    if v.is_finite() && v.abs() < 1e30 {
        Ok(v as f32)
    } else {
        Err(SceneError::at(
            location,
            format!("{v} is not a finite coordinate"),
        ))
    }
}

/// A point of the scene's dimension, each component finite.
pub(crate) fn to_point<D: Dim>(p: &Coords, location: &str) -> Result<D::Vector, SceneError> {
    let c = p.components();
    if c.len() != D::N {
        return Err(SceneError::at(
            location,
            format!(
                "{} numbers where a {}D scene has {} ({})",
                c.len(),
                D::N,
                D::N,
                if D::N == 2 { "[x, y]" } else { "[x, y, z]" }
            ),
        ));
    }
    let mut out = [0.0f32; 3];
    for (o, &v) in out.iter_mut().zip(c) {
        *o = finite(v, location)?;
    }
    Ok(D::from_slice(&out))
}

pub(crate) fn to_points<D: Dim>(
    points: &[Coords],
    location: &str,
) -> Result<Vec<D::Vector>, SceneError> {
    points
        .iter()
        .enumerate()
        .map(|(i, p)| to_point::<D>(p, &format!("{location}[{i}]")))
        .collect()
}
