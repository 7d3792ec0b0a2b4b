//! The desktop's own file dialog, where it has one: GNOME's `zenity` or KDE's `kdialog`, run as
//! a separate program on a thread of its own, so the window keeps drawing while it is open.
//!
//! # Design
//!
//! A native dialog in-process (GTK, or the XDG portal over D-Bus) needs the desktop's development
//! libraries at build time; the desktop's dialog programs need nothing but themselves, and where
//! neither is installed (a bare X server, Xvfb, a container) the app falls back to the panel's
//! typed path. The program prints the chosen path on standard output; cancelling prints nothing.
//! The command can be set ([`FileDialog::with_command`]) so that tests run a stand-in.

use std::path::PathBuf;
use std::sync::mpsc;

/// A file dialog that may be open.
#[derive(Debug, Default)]
pub struct FileDialog {
    /// The program and its arguments; `None`: look for `zenity`, then `kdialog`.
    command: Option<Vec<String>>,
    /// The answer of the dialog now open.
    waiting: Option<mpsc::Receiver<Option<PathBuf>>>,
}

impl FileDialog {
    /// A dialog run by `command` (a program and its arguments) instead of the desktop's.
    pub fn with_command(command: Vec<String>) -> Self {
        Self {
            command: Some(command),
            waiting: None,
        }
    }

    /// The desktop's dialog program and its arguments, if it has one and a display to show it on.
    fn desktop_command() -> Option<Vec<String>> {
        let display =
            std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some();
        if !display {
            return None;
        }
        let on_path = |name: &str| {
            std::env::var_os("PATH").is_some_and(|paths| {
                std::env::split_paths(&paths).any(|dir| dir.join(name).is_file())
            })
        };
        let filter = "*.txt *.json *.png *.jpg *.jpeg";
        if on_path("zenity") {
            Some(vec![
                "zenity".into(),
                "--file-selection".into(),
                "--title=Open a blueprint, scene or image".into(),
                format!("--file-filter=Bodies | {filter}"),
            ])
        } else if on_path("kdialog") {
            Some(vec![
                "kdialog".into(),
                "--getopenfilename".into(),
                ".".into(),
                filter.into(),
            ])
        } else {
            None
        }
    }

    /// Opens the dialog. Returns false when there is none to open (the caller falls back to the
    /// typed path); true when one is open, now or already.
    pub fn open(&mut self) -> bool {
        if cfg!(target_arch = "wasm32") {
            // The page has the browser's file picker; there are no programs to run.
            return false;
        }
        if self.waiting.is_some() {
            return true;
        }
        let Some(command) = self.command.clone().or_else(Self::desktop_command) else {
            return false;
        };
        let Some((program, args)) = command.split_first() else {
            return false;
        };
        let child = std::process::Command::new(program)
            .args(args)
            .stdin(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .stdout(std::process::Stdio::piped())
            .spawn();
        let Ok(child) = child else {
            return false;
        };
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            let chosen = child.wait_with_output().ok().and_then(|out| {
                let text = String::from_utf8_lossy(&out.stdout);
                let line = text.lines().next().unwrap_or("").trim().to_string();
                (out.status.success() && !line.is_empty()).then(|| PathBuf::from(line))
            });
            let _ = tx.send(chosen);
        });
        self.waiting = Some(rx);
        true
    }

    /// Whether a dialog is open.
    pub fn is_open(&self) -> bool {
        self.waiting.is_some()
    }

    /// The dialog's answer, once it has one: `Some(Some(path))` chosen, `Some(None)` cancelled,
    /// `None` still open (or none open).
    pub fn poll(&mut self) -> Option<Option<PathBuf>> {
        let answer = match self.waiting.as_ref()?.try_recv() {
            Ok(answer) => answer,
            Err(mpsc::TryRecvError::Empty) => return None,
            Err(mpsc::TryRecvError::Disconnected) => None,
        };
        self.waiting = None;
        Some(answer)
    }
}
