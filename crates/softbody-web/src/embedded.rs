//! The files the page carries: every example scene in `scenes/` and the files they name, embedded
//! at build time (`build.rs`).

use std::path::Path;

include!(concat!(env!("OUT_DIR"), "/embedded.rs"));

/// Lays every embedded file in memory at its path (`scenes/…`), where the app's scene picker and
/// scene loader find them ([`softbody_scene::files`]).
pub fn install() {
    for (path, bytes) in FILES {
        softbody_scene::files::add_memory_file(Path::new(path), *bytes);
    }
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
        install();
        // Read from memory: the paths are relative, and the loader must not need the disk.
        for path in scenes {
            let path = Path::new(path);
            assert!(
                softbody_scene::files::memory_files_in(Path::new("scenes"))
                    .contains(&path.to_path_buf())
            );
            match softbody_scene::scene_dimensions(path).unwrap() {
                3 => {
                    softbody_scene::Scene3::load(path).unwrap();
                }
                _ => {
                    softbody_scene::Scene::load(path).unwrap();
                }
            }
        }
        // The scene that names a blueprint file finds it in memory too.
        assert!(
            FILES
                .iter()
                .any(|(p, _)| *p == "scenes/blueprints/star.txt")
        );
    }
}
