//! Results are bit-identical natively and in the browser: every transcendental function the
//! simulation uses comes from one implementation, the `libm` crate (glam's own through its `libm`
//! feature), never from the platform's maths library, whose last bits differ between targets.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

use std::path::Path;

#[test]
fn glam_rotations_come_from_libm() {
    for k in 0..1000 {
        let a = k as f32 * 0.0137 - 6.0;
        let m = glam::Mat2::from_angle(a);
        assert_eq!(m.x_axis.x.to_bits(), libm::cosf(a).to_bits(), "cos {a}");
        assert_eq!(m.x_axis.y.to_bits(), libm::sinf(a).to_bits(), "sin {a}");
        let d = f64::from(a);
        let dm = glam::DMat2::from_angle(d);
        assert_eq!(dm.x_axis.x.to_bits(), libm::cos(d).to_bits(), "cos {d}");
    }
}

/// The platform calls that would bring a second maths library in.
const PLATFORM_MATHS: [&str; 28] = [
    ".sin()",
    ".cos()",
    ".tan()",
    ".sin_cos()",
    ".asin()",
    ".acos()",
    ".atan()",
    ".atan2(",
    ".exp()",
    ".exp2()",
    ".exp_m1()",
    ".ln()",
    ".ln_1p()",
    ".log(",
    ".log2()",
    ".log10()",
    ".powf(",
    ".cbrt()",
    ".hypot(",
    ".sinh()",
    ".cosh()",
    ".tanh()",
    "f32::sin(",
    "f64::sin(",
    "f32::cos(",
    "f64::cos(",
    "f32::exp(",
    "f64::exp(",
];

#[test]
fn the_simulation_source_calls_no_platform_maths() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut found = Vec::new();
    for krate in ["softbody/src", "softbody-scene/src"] {
        let mut stack = vec![root.join(krate)];
        while let Some(dir) = stack.pop() {
            for entry in std::fs::read_dir(&dir).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    stack.push(path);
                    continue;
                }
                if path.extension().is_none_or(|e| e != "rs") {
                    continue;
                }
                let text = std::fs::read_to_string(&path).unwrap();
                // A file's unit tests (`#[cfg(test)] mod tests`, at its end) may use any maths:
                // they check, not simulate. Other `#[cfg(test)]` items are scanned like the rest.
                let code = text.split("#[cfg(test)]\nmod ").next().unwrap_or_default();
                for (n, line) in code.lines().enumerate() {
                    let line = line.split("//").next().unwrap_or_default();
                    for call in PLATFORM_MATHS {
                        if line.contains(call) {
                            found.push(format!("{}:{}: {call}", path.display(), n + 1));
                        }
                    }
                }
            }
        }
    }
    assert!(
        found.is_empty(),
        "use libm instead (one maths library on every platform):\n{}",
        found.join("\n")
    );
}
