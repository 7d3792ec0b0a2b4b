//! Embeds the example scenes (and the files they name) in the page: `scenes/` has no place to be
//! read from in a browser.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            // The stability suite is for tests and benchmarks, not the page's examples.
            if p.file_name().is_some_and(|n| n == "stability") {
                continue;
            }
            files(&p, out);
        } else if p.extension().is_some_and(|e| {
            ["json", "txt", "png", "jpg", "jpeg"].contains(&e.to_string_lossy().as_ref())
        }) {
            out.push(p);
        }
    }
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let scenes = root.join("scenes");
    println!("cargo:rerun-if-changed={}", scenes.display());
    let mut found = Vec::new();
    files(&scenes, &mut found);
    let mut code = String::from(
        "/// The example scenes and the files they name, by their path from the repository's root.\npub const FILES: &[(&str, &[u8])] = &[\n",
    );
    for p in &found {
        println!("cargo:rerun-if-changed={}", p.display());
        let rel = p.strip_prefix(&root).unwrap_or(p);
        let name = rel.to_string_lossy().replace('\\', "/");
        let abs = p.canonicalize().unwrap_or_else(|_| p.clone());
        let _ = writeln!(
            code,
            "    ({name:?}, include_bytes!({:?})),",
            abs.display().to_string()
        );
    }
    code.push_str("];\n");
    let out = PathBuf::from(std::env::var_os("OUT_DIR").unwrap_or_default()).join("embedded.rs");
    if let Err(e) = std::fs::write(&out, code) {
        panic!("cannot write {}: {e}", out.display());
    }
}
