//! The files the page carries: every example scene in `scenes/` and the files they name, embedded
//! at build time (`build.rs`).

use std::path::Path;

use softbody_scene::files::MemoryFiles;

include!(concat!(env!("OUT_DIR"), "/embedded.rs"));

/// Every embedded file, held in memory at its path (`scenes/…`), where the app's scene picker and
/// scene loader find them. The page has no file system: nothing else is there.
pub fn files() -> MemoryFiles {
    let mut files = MemoryFiles::default();
    for (path, bytes) in FILES {
        files.add(Path::new(path), *bytes);
    }
    files
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

    use super::*;

    #[test]
    fn every_embedded_scene_loads_from_memory_in_its_own_dimensions() {
        let scenes: Vec<&str> = FILES
            .iter()
            .map(|(p, _)| *p)
            .filter(|p| p.ends_with(".json"))
            .collect();
        let on_disk = std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes"))
            .unwrap()
            .filter(|e| {
                e.as_ref()
                    .is_ok_and(|e| e.path().extension().is_some_and(|x| x == "json"))
            })
            .count();
        assert_eq!(scenes.len(), on_disk, "every scene is embedded");
        let files = files();
        // Read from memory alone: the paths are relative, and the loader must not need the disk.
        for path in scenes {
            let path = Path::new(path);
            assert!(
                files
                    .files_in(Path::new("scenes"))
                    .contains(&path.to_path_buf())
            );
            let dims = softbody_scene::scene_dimensions(path, &files).unwrap();
            let scene = softbody_scene::load(path, &files).unwrap();
            assert_eq!(scene.dimensions() as u64, dims, "{}", path.display());
        }
        // The scene that names a blueprint file finds it in memory too.
        assert!(
            FILES
                .iter()
                .any(|(p, _)| *p == "scenes/blueprints/star.txt")
        );
    }
}
