//! Where input files come from: the file system, or files held in memory laid over it.
//!
//! Everything that reads a scene, a blueprint, an outline or a texture's existence —
//! [`load`](crate::load), [`SceneOf::load_in`](crate::SceneOf::load_in),
//! [`read_blueprint_file`](crate::read_blueprint_file), … — reads through a [`FileSource`] it is
//! given, so one code path serves the desktop and the web page, and no state is global. [`Disk`]
//! is the file system; [`MemoryFiles`] holds files by path (a web page's example scenes, the files
//! a user drops on the app), each hiding a file of the same path on disk when it is layered over
//! one ([`MemoryFiles::over_disk`]).

use std::collections::BTreeMap;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A source of input files, by path.
pub trait FileSource {
    /// The bytes of the file at `path`.
    ///
    /// # Errors
    /// The source's error for a file it does not have or cannot read.
    fn read(&self, path: &Path) -> io::Result<Vec<u8>>;

    /// The size of the file at `path`, in bytes, without reading it.
    ///
    /// # Errors
    /// As [`FileSource::read`].
    fn len(&self, path: &Path) -> io::Result<u64>;

    /// Whether there is a file at `path`.
    fn is_file(&self, path: &Path) -> bool {
        self.len(path).is_ok()
    }

    /// The file at `path` as text.
    ///
    /// # Errors
    /// As [`FileSource::read`], or [`io::ErrorKind::InvalidData`] for text that is not UTF-8.
    fn read_to_string(&self, path: &Path) -> io::Result<String> {
        String::from_utf8(self.read(path)?)
            .map_err(|_| io::Error::new(io::ErrorKind::InvalidData, "the file is not UTF-8 text"))
    }
}

/// The file system.
#[derive(Copy, Clone, Debug, Default)]
pub struct Disk;

impl FileSource for Disk {
    fn read(&self, path: &Path) -> io::Result<Vec<u8>> {
        std::fs::read(path)
    }

    fn len(&self, path: &Path) -> io::Result<u64> {
        let meta = std::fs::metadata(path)?;
        if meta.is_file() {
            Ok(meta.len())
        } else {
            Err(io::Error::new(io::ErrorKind::InvalidInput, "not a file"))
        }
    }

    fn is_file(&self, path: &Path) -> bool {
        path.is_file()
    }
}

/// Files held in memory by path, optionally laid over the file system (a memory file then hides a
/// file of the same path on disk). Cloning shares the bytes.
///
/// ```
/// use std::path::Path;
/// use softbody_scene::files::{FileSource, MemoryFiles};
/// let mut files = MemoryFiles::default();
/// files.add("scenes/one.json", br#"{ "bodies": [] }"#.to_vec());
/// assert!(files.is_file(Path::new("scenes/one.json")));
/// assert!(!files.is_file(Path::new("Cargo.toml")), "not over the disk");
/// assert_eq!(files.files_in(Path::new("scenes")).len(), 1);
/// ```
#[derive(Clone, Debug, Default)]
pub struct MemoryFiles {
    files: BTreeMap<PathBuf, Arc<[u8]>>,
    over_disk: bool,
}

impl MemoryFiles {
    /// No files, laid over the file system: paths not held here are read from disk.
    pub fn over_disk() -> Self {
        Self {
            files: BTreeMap::new(),
            over_disk: true,
        }
    }

    /// Lays a file at `path` (replacing one that was there). Later reads of `path` get `bytes`.
    pub fn add(&mut self, path: impl Into<PathBuf>, bytes: impl Into<Arc<[u8]>>) {
        self.files.insert(path.into(), bytes.into());
    }

    /// The files held directly in folder `dir`, sorted by path.
    pub fn files_in(&self, dir: &Path) -> Vec<PathBuf> {
        self.files
            .keys()
            .filter(|p| p.parent() == Some(dir))
            .cloned()
            .collect()
    }

    fn held(&self, path: &Path) -> Option<&Arc<[u8]>> {
        self.files.get(path)
    }
}

impl FileSource for MemoryFiles {
    fn read(&self, path: &Path) -> io::Result<Vec<u8>> {
        match self.held(path) {
            Some(bytes) => Ok(bytes.to_vec()),
            None if self.over_disk => Disk.read(path),
            None => Err(not_held(path)),
        }
    }

    fn len(&self, path: &Path) -> io::Result<u64> {
        match self.held(path) {
            Some(bytes) => Ok(bytes.len() as u64),
            None if self.over_disk => Disk.len(path),
            None => Err(not_held(path)),
        }
    }
}

/// Where a scene's relative file names (blueprints, outlines, textures) are found: its folder, in
/// a file source.
#[derive(Copy, Clone)]
pub struct Folder<'a> {
    /// The folder, relative names are joined to it.
    pub dir: &'a Path,
    /// Where its files are read from.
    pub files: &'a dyn FileSource,
}

impl<'a> Folder<'a> {
    /// The folder `dir` in `files`.
    pub fn new(dir: &'a Path, files: &'a dyn FileSource) -> Self {
        Self { dir, files }
    }

    /// The path of the file `name` in this folder.
    pub fn join(&self, name: impl AsRef<Path>) -> PathBuf {
        self.dir.join(name)
    }
}

impl std::fmt::Debug for Folder<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Folder")
            .field("dir", &self.dir)
            .finish_non_exhaustive()
    }
}

fn not_held(path: &Path) -> io::Error {
    io::Error::new(
        io::ErrorKind::NotFound,
        format!("no file {} here", path.display()),
    )
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

    use super::*;

    #[test]
    fn a_memory_file_is_read_by_its_path_and_hides_the_disk() {
        let path = PathBuf::from("Cargo.toml");
        let mut files = MemoryFiles::over_disk();
        assert!(files.is_file(&path), "read through to the disk");
        let on_disk = files.read(&path).unwrap();
        files.add(path.clone(), b"##\n".to_vec());
        assert!(files.is_file(&path));
        assert_eq!(files.len(&path).unwrap(), 3);
        assert_eq!(files.read_to_string(&path).unwrap(), "##\n");
        assert_ne!(on_disk, b"##\n");
        files.add(path.clone(), vec![0xff, 0xfe]);
        assert!(files.read_to_string(&path).is_err(), "not UTF-8");
        assert_eq!(files.files_in(Path::new("")), vec![path]);
        let alone = MemoryFiles::default();
        assert!(
            alone.read(Path::new("Cargo.toml")).is_err(),
            "nothing but its own files"
        );
        assert!(!Disk.is_file(Path::new("src")), "a folder is not a file");
    }
}
