//! Every input fuzzing found a crash with, kept in `regressions/TARGET/` after its fix, and every
//! seed of the corpus (`fuzz/seeds/`, `scenes/`), replayed through the target's function: none may
//! panic.

use std::path::Path;

#[test]
fn every_kept_crash_and_seed_is_read_without_a_panic() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut replayed = 0;
    for (name, target) in softbody_fuzz::TARGETS {
        // The kept crashes, and the hand-written seeds of `fuzz/seeds/`.
        for dir in [
            root.join("regressions").join(name),
            root.join("../../fuzz/seeds").join(name),
        ] {
            let Ok(entries) = std::fs::read_dir(&dir) else {
                continue;
            };
            let mut files: Vec<_> = entries.filter_map(Result::ok).map(|e| e.path()).collect();
            files.sort();
            for file in files {
                let Ok(bytes) = std::fs::read(&file) else {
                    continue;
                };
                target(&bytes);
                replayed += 1;
            }
        }
    }
    // The scenes of `scenes/` are the seeds of `scene_json`.
    let scenes = root.join("../../scenes");
    for entry in std::fs::read_dir(scenes).into_iter().flatten().flatten() {
        let path = entry.path();
        if path.extension().is_some_and(|e| e == "json")
            && let Ok(bytes) = std::fs::read(&path)
        {
            softbody_fuzz::scene_json(&bytes);
            replayed += 1;
        }
    }
    assert!(replayed >= 20, "{replayed} inputs replayed");
}
