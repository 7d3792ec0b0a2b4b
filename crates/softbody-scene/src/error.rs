//! Scene errors: what was wrong, in which file, at which field or line.

use std::fmt;

/// A scene that cannot be read, checked or written.
///
/// Its message names the file, then the place in it — a JSON path such as `bodies[0].stiffness`, or
/// a line and column for a syntax error — then what is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneError {
    /// The file, when the scene came from one.
    pub file: Option<String>,
    /// Where in the scene: a field path (`bodies[1].drags[0].at`) or `line L column C`.
    pub location: String,
    /// What is wrong.
    pub message: String,
}

impl SceneError {
    pub(crate) fn at(location: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            file: None,
            location: location.into(),
            message: message.into(),
        }
    }

    /// The same error, naming `file` as where it is (unless it names one already).
    pub fn in_file(mut self, file: Option<&str>) -> Self {
        if self.file.is_none() {
            self.file = file.map(str::to_string);
        }
        self
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(file) = &self.file {
            write!(f, "{file}: ")?;
        }
        if self.location.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.location, self.message)
        }
    }
}

impl std::error::Error for SceneError {}
