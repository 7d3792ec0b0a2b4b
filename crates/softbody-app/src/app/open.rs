//! Opening files: a typed path, a dropped file, or one picked on the web page (its bytes laid
//! in the app's files), as a blueprint, a scene or an image.

use super::body_choice::BodyChoice;
use super::state::SoftbodyApp;

impl SoftbodyApp {
    /// Files are picked with the host's file picker (the web page): the panel's Open button asks
    /// for one ([`SoftbodyApp::take_file_request`]) instead of reading a typed path.
    pub fn use_file_picker(&mut self) {
        self.file_picker = true;
    }

    /// ctrl+O, or the panel's Open button: with a file picker (the web page), asks for it; with a
    /// path typed in the open panel, opens it; else the desktop's file dialog where it has one
    /// ([`super::FileDialog`]), or the panel, where a path is typed beside Open….
    pub fn ask_for_file(&mut self) {
        if self.file_picker {
            self.file_request = true;
        } else if !self.file_field.trim().is_empty() && self.show_panel {
            // A path is typed: open it.
            let path = std::path::PathBuf::from(self.file_field.trim());
            self.open_path(&path);
        } else if self.dialog.open() {
            self.say("choose a blueprint, scene or image in the file dialog");
        } else {
            self.show_panel = true;
            self.say("type a path beside Open… and press Enter (or drop a file on the window)");
        }
    }

    /// Empties the panel's path field.
    pub fn file_field_clear(&mut self) {
        self.file_field.clear();
    }

    /// Files are chosen with `command` (a program and its arguments that prints the chosen path)
    /// instead of the desktop's file dialog.
    pub fn set_file_dialog(&mut self, command: Vec<String>) {
        self.dialog = super::file_dialog::FileDialog::with_command(command);
    }

    /// Opens what the file dialog chose, once it has; called every frame.
    pub(super) fn poll_file_dialog(&mut self) {
        match self.dialog.poll() {
            Some(Some(path)) => {
                self.file_field = path.display().to_string();
                self.open_path(&path);
            }
            Some(None) => self.say("no file chosen"),
            None => {}
        }
    }

    /// Whether the Open button was pressed since the last call (with [`SoftbodyApp::use_file_picker`]).
    pub fn take_file_request(&mut self) -> bool {
        std::mem::take(&mut self.file_request)
    }

    /// Opens a file given by its name and bytes (dropped on the web page, or picked there): it is
    /// laid in memory as `dropped/NAME` ([`softbody_scene::files`]) and opened as
    /// [`SoftbodyApp::open_path`] opens a file.
    pub fn open_bytes(&mut self, name: &str, bytes: &[u8]) {
        let name = std::path::Path::new(name)
            .file_name()
            .map_or_else(|| "file".into(), |n| n.to_string_lossy().into_owned());
        let path = std::path::Path::new("dropped").join(name);
        self.files.add(path.clone(), bytes.to_vec());
        self.open_path(&path);
    }

    /// Opens a blueprint file (`.txt`) or a scene (`.json`); errors name the file and line and keep
    /// the current body.
    pub fn open_path(&mut self, path: &std::path::Path) {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        if ext == "json" {
            self.choose(BodyChoice::Scene(path.to_path_buf()));
            return;
        }
        if matches!(ext.as_str(), "png" | "jpg" | "jpeg") {
            let columns = self.settings.image_columns.max(1);
            let threshold = self.settings.image_threshold;
            let shown = path.display().to_string();
            let files = &self.files;
            match super::guard::guarded(&shown, || {
                BodyChoice::from_image(path, columns, threshold, files)
            }) {
                Ok(choice) => self.choose(choice),
                Err(e) => self.complain(e),
            }
            return;
        }
        let shown = path.display().to_string();
        let files = &self.files;
        match super::guard::guarded(&shown, || BodyChoice::from_file(path, files)) {
            Ok(choice) => self.choose(choice),
            Err(e) => self.complain(e),
        }
    }
}
