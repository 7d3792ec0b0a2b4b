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

/// `x` as the scene file writes it: the shortest decimal that reads back as the same `f32`
/// (`0.3`, not `0.30000001192092896`).
pub fn shortest(x: f32) -> f64 {
    if !x.is_finite() {
        return f64::from(x);
    }
    // Rust prints an f32 as the shortest decimal that parses back to it.
    format!("{x}").parse::<f64>().unwrap_or(f64::from(x))
}

#[cfg(test)]
mod tests {
    use super::shortest;

    #[test]
    fn written_numbers_are_short_and_read_back_exactly() {
        for x in [
            0.3f32,
            0.1,
            1.0 / 3.0,
            6.0,
            -2.5e-7,
            123_456.79,
            f32::MAX,
            f32::MIN_POSITIVE,
        ] {
            let w = shortest(x);
            assert_eq!(w as f32, x, "{x} reads back");
            assert!(
                format!("{w}").len() <= format!("{x}").len() + 2,
                "{x} → {w}"
            );
        }
        assert_eq!(format!("{}", shortest(0.3)), "0.3");
    }
}
