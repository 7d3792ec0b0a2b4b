//! Helpers shared by the command-line tests.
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
