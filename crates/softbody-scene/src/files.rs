//! Reading input files: the file system, with in-memory files laid over it.
//!
//! A web page has no file system. The browser build of the app puts the example scenes (and the
//! blueprints they name) here under `scenes/…`, and every file the user drops on the page or picks
//! with the browser's file picker under `dropped/NAME`; then it opens them by those paths like any
//! other file. Everything that reads a scene, a blueprint or an image — [`SceneOf::load`],
//! [`read_blueprint_file`], [`scene_dimensions`], textures — asks here, so one code path serves
//! the desktop and the page. A memory file hides a real file of the same path.
//!
//! [`SceneOf::load`]: crate::SceneOf::load
//! [`read_blueprint_file`]: crate::read_blueprint_file
//! [`scene_dimensions`]: crate::scene_dimensions

use std::collections::BTreeMap;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::{Arc, RwLock};

static MEMORY: RwLock<BTreeMap<PathBuf, Arc<[u8]>>> = RwLock::new(BTreeMap::new());

/// Lays an in-memory file at `path` (replacing one that was there). Later reads of `path` get
/// `bytes`.
pub fn add_memory_file(path: impl Into<PathBuf>, bytes: impl Into<Arc<[u8]>>) {
    let mut files = MEMORY
        .write()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    files.insert(path.into(), bytes.into());
}

/// The in-memory files directly in folder `dir`, sorted by path.
pub fn memory_files_in(dir: &Path) -> Vec<PathBuf> {
    let files = MEMORY
        .read()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    files
        .keys()
        .filter(|p| p.parent() == Some(dir))
        .cloned()
        .collect()
}

fn memory(path: &Path) -> Option<Arc<[u8]>> {
    let files = MEMORY
        .read()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    files.get(path).cloned()
}

/// Whether `path` is an in-memory file or a file on disk.
pub fn is_file(path: &Path) -> bool {
    memory(path).is_some() || path.is_file()
}

/// The size of the file at `path`, in bytes.
///
/// # Errors
/// The file system's error for a file that is neither in memory nor on disk.
pub fn file_len(path: &Path) -> io::Result<u64> {
    match memory(path) {
        Some(bytes) => Ok(bytes.len() as u64),
        None => std::fs::metadata(path).map(|m| m.len()),
    }
}

/// The bytes of the file at `path`: the in-memory one, else the one on disk.
///
/// # Errors
/// The file system's error for a file that is neither.
pub fn read_file(path: &Path) -> io::Result<Vec<u8>> {
    match memory(path) {
        Some(bytes) => Ok(bytes.to_vec()),
        None => std::fs::read(path),
    }
}

/// The file at `path` as text (see [`read_file`]).
///
/// # Errors
/// As [`read_file`], or [`io::ErrorKind::InvalidData`] for text that is not UTF-8.
pub fn read_file_to_string(path: &Path) -> io::Result<String> {
    String::from_utf8(read_file(path)?)
        .map_err(|_| io::Error::new(io::ErrorKind::InvalidData, "the file is not UTF-8 text"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_memory_file_is_read_by_its_path_and_hides_the_disk() {
        let path = PathBuf::from("memory-test/one.txt");
        assert!(!is_file(&path));
        assert!(read_file(&path).is_err());
        add_memory_file(path.clone(), b"##\n".to_vec());
        assert!(is_file(&path));
        assert_eq!(file_len(&path).unwrap(), 3);
        assert_eq!(read_file_to_string(&path).unwrap(), "##\n");
        add_memory_file(path.clone(), vec![0xff, 0xfe]);
        assert!(read_file_to_string(&path).is_err(), "not UTF-8");
        assert_eq!(memory_files_in(Path::new("memory-test")), vec![path]);
    }
}
