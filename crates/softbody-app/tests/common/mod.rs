//! Helpers shared by the app's tests: the binary, folders, the UI harness, the apps the tests
//! start from, and the rigid-fit oracle.
#![allow(dead_code, clippy::unwrap_used)] // Each test file uses some of them; a failed unwrap fails the test.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the `softbody` binary with `args`.
pub fn softbody(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_softbody"))
        .args(args)
        .output()
        .expect("runs")
}

/// The repository's root.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A fresh, empty temporary folder named after the test.
pub fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("softbody-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The app in a 512 × 512 egui_kittest harness, two frames in (so it has been drawn once).
pub fn harness(
    app: softbody_app::app::SoftbodyApp,
) -> egui_kittest::Harness<'static, softbody_app::app::SoftbodyApp> {
    let mut h = egui_kittest::Harness::builder()
        .with_size(egui::vec2(512.0, 512.0))
        .build_ui_state(
            |ui, app: &mut softbody_app::app::SoftbodyApp| app.ui(ui),
            app,
        );
    h.run_steps(2);
    h
}

/// The app in a harness `height` points tall (tall enough for the panel's part that a test
/// uses to be on screen), two frames in, with the panel shown.
pub fn panel_harness(
    app: softbody_app::app::SoftbodyApp,
    height: f32,
) -> egui_kittest::Harness<'static, softbody_app::app::SoftbodyApp> {
    let mut h = egui_kittest::Harness::builder()
        .with_size(egui::vec2(512.0, height))
        .build_ui_state(
            |ui, app: &mut softbody_app::app::SoftbodyApp| app.ui(ui),
            app,
        );
    h.run_steps(2);
    h.key_press(egui::Key::P);
    h.run_steps(2);
    h
}

/// The app on its default body with default settings.
pub fn default_app() -> softbody_app::app::SoftbodyApp {
    softbody_app::app::SoftbodyApp::new(
        softbody_app::app::BodyChoice::default(),
        softbody_app::app::Settings::default(),
    )
    .unwrap()
}

/// Largest distance of a 2D body from the best rigid transform of its rest shape, computed here,
/// independently of the solver's fit: `A = Σ m (x − c) qᵀ` in f64 about the centre of mass, and the
/// rotation maximising `trace(Rᵀ A)` in closed form, `θ = atan2(A₁₀ − A₀₁, A₀₀ + A₁₁)`.
pub fn rigid_residual2(body: &softbody::Body<softbody::Dim2>) -> f64 {
    use glam::DMat2;
    let rest = body.rest();
    let m = |i: usize| f64::from(rest.mass(i));
    let c = body.centre_of_mass();
    let mut a = [[0.0f64; 2]; 2];
    for (i, (&x, &q)) in body.positions().iter().zip(rest.offsets()).enumerate() {
        let (p, q) = (x.as_dvec2() - c, q.as_dvec2());
        for (r, pr) in [p.x, p.y].into_iter().enumerate() {
            for (k, qk) in [q.x, q.y].into_iter().enumerate() {
                a[r][k] += m(i) * pr * qk;
            }
        }
    }
    let r = DMat2::from_angle((a[1][0] - a[0][1]).atan2(a[0][0] + a[1][1]));
    body.positions()
        .iter()
        .zip(rest.offsets())
        .map(|(&x, &q)| (x.as_dvec2() - (r * q.as_dvec2() + c)).length())
        .fold(0.0, f64::max)
}

/// Largest distance of a 3D body from the best rigid transform of its rest shape, computed here,
/// independently of the solver: `A = Σ m (x − c) qᵀ` in f64 and its orthogonal polar factor by
/// Newton's iteration `R ← (R + R⁻ᵀ)/2` from `R = A` (Higham), which converges for any
/// invertible `A` (a body with particles off one plane).
pub fn rigid_residual3(body: &softbody::Body<softbody::Dim3>) -> f64 {
    use glam::DMat3;
    let rest = body.rest();
    let m = |i: usize| f64::from(rest.mass(i));
    let c = body.centre_of_mass();
    let mut a = DMat3::ZERO;
    for (i, (&x, &q)) in body.positions().iter().zip(rest.offsets()).enumerate() {
        let (p, q) = (x.as_dvec3() - c, q.as_dvec3());
        a += DMat3::from_cols(p * q.x, p * q.y, p * q.z) * m(i);
    }
    let mut r = a;
    for _ in 0..100 {
        let next = (r + r.inverse().transpose()) * 0.5;
        let done = (next - r).to_cols_array().iter().all(|d| d.abs() < 1e-14);
        r = next;
        if done {
            break;
        }
    }
    assert!(
        (r.determinant() - 1.0).abs() < 1e-6,
        "a rotation, not a reflection"
    );
    body.positions()
        .iter()
        .zip(rest.offsets())
        .map(|(&x, &q)| (x.as_dvec3() - (r * q.as_dvec3() + c)).length())
        .fold(0.0, f64::max)
}

/// Presses at `from`, moves to `to` in five frames, releases.
pub fn drag(
    h: &mut egui_kittest::Harness<'_, softbody_app::app::SoftbodyApp>,
    from: egui::Pos2,
    to: egui::Pos2,
) {
    h.hover_at(from);
    h.step();
    h.drag_at(from);
    h.step();
    for k in 1..=5 {
        let t = k as f32 / 5.0;
        h.hover_at(from + (to - from) * t);
        h.step();
    }
    h.drop_at(to);
    h.step();
}
