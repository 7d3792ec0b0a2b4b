//! Random and mutated scenes: loading gives a scene or a clean error, never a panic, and a
//! refusal stays within the memory budget; a scene that loads takes a few steps without panic.
//!
//! The short form of the fuzzing (`fuzz/`, nightly, run outside CI): the example scenes are the
//! seeds, and each case changes numbers to the values that break careless code (zero, negative,
//! huge, the largest integers, tiny), cuts or inserts text, or is random bytes.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

mod common;

use std::path::{Path, PathBuf};

use common::{BUDGET, peak_bytes_of};
use proptest::prelude::*;
use softbody_scene::{Scene, Scene3};

fn seeds() -> Vec<(PathBuf, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut v: Vec<(PathBuf, String)> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .collect();
    v.sort();
    v
}

const NASTY: [&str; 14] = [
    "0",
    "-1",
    "1e308",
    "-1e308",
    "18446744073709551615",
    "9223372036854775808",
    "4294967296",
    "1e9",
    "16385",
    "0.5",
    "1e-30",
    "3e38",
    "4097",
    "null",
];

const SNIPPETS: [&str; 10] = [
    "{",
    "}",
    "[",
    "]",
    ",",
    "\"x\"",
    "null",
    "true",
    "[[0, 0]]",
    "{\"builtin\": \"sphere\"}",
];

/// The byte ranges of the numbers in `text`.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() || (b[i] == b'-' && b.get(i + 1).is_some_and(u8::is_ascii_digit)) {
            let start = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_digit() || b".eE+-".contains(&b[i])) {
                i += 1;
            }
            out.push((start, i));
        } else {
            i += 1;
        }
    }
    out
}

#[derive(Clone, Debug)]
enum Mutation {
    /// Replace the k-th number (modulo their count) with a nasty value.
    Number(usize, usize),
    /// Cut `len` bytes at a position (a fraction of the length, in thousandths).
    Cut(u16, u8),
    /// Insert a snippet at a position.
    Insert(u16, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        6 => (any::<usize>(), 0..NASTY.len()).prop_map(|(k, v)| Mutation::Number(k, v)),
        1 => (0..1000u16, 1..40u8).prop_map(|(at, len)| Mutation::Cut(at, len)),
        1 => (0..1000u16, 0..SNIPPETS.len()).prop_map(|(at, s)| Mutation::Insert(at, s)),
    ]
}

/// A char boundary at or before `at`.
fn boundary(text: &str, mut at: usize) -> usize {
    at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

fn apply(text: &str, m: &Mutation) -> String {
    match *m {
        Mutation::Number(k, v) => {
            let nums = numbers(text);
            if nums.is_empty() {
                return text.to_string();
            }
            let (a, b) = nums[k % nums.len()];
            format!("{}{}{}", &text[..a], NASTY[v], &text[b..])
        }
        Mutation::Cut(at, len) => {
            let a = boundary(text, text.len() * usize::from(at) / 1000);
            let b = boundary(text, a + usize::from(len));
            format!("{}{}", &text[..a], &text[b..])
        }
        Mutation::Insert(at, s) => {
            let a = boundary(text, text.len() * usize::from(at) / 1000);
            format!("{}{}{}", &text[..a], SNIPPETS[s], &text[a..])
        }
    }
}

/// Loads `text` as the scene it says it is (and as the other dimension too: that must be a clean
/// error, not a panic); steps a loaded scene a few times. Returns whether it loaded.
fn exercise(text: &str, base: &Path) -> bool {
    let _serial = common::serial();
    let three = softbody_scene::Scene3::from_json(text, Some(base));
    let flat = softbody_scene::Scene::from_json(text, Some(base));
    let mut loaded = false;
    for (ok, refused) in [
        (three.as_ref().ok().map(|_| ()), three.as_ref().err()),
        (flat.as_ref().ok().map(|_| ()), flat.as_ref().err()),
    ] {
        if let Some(e) = refused {
            assert!(!e.message.is_empty(), "an error says what is wrong");
        }
        loaded |= ok.is_some();
    }
    drop(three);
    drop(flat);
    // Measure the refusal, or step what loaded.
    let (result, peak) = peak_bytes_of(|| {
        let three = text.contains("\"dimensions\": 3");
        if three {
            Scene3::from_json(text, Some(base)).map(|mut s| step_a_little(&mut s.world))
        } else {
            Scene::from_json(text, Some(base)).map(|mut s| step_a_little(&mut s.world))
        }
    });
    if result.is_err() {
        assert!(peak < BUDGET, "a refusal took {peak} bytes: {result:?}");
    }
    loaded
}

fn step_a_little<D: softbody::Dim>(world: &mut softbody::World<D>) {
    let particles: usize = world.bodies().iter().map(softbody::Body::len).sum();
    if particles <= 50_000 {
        for _ in 0..3 {
            // A step may refuse (say, a body that collapsed to a point): never panic.
            let _ = world.step();
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 384, ..ProptestConfig::default() })]

    #[test]
    fn mutated_example_scenes_load_or_are_refused_cleanly(
        seed in any::<usize>(),
        mutations in prop::collection::vec(mutation(), 1..4),
    ) {
        let seeds = seeds();
        let (path, text) = &seeds[seed % seeds.len()];
        let mut text = text.clone();
        for m in &mutations {
            text = apply(&text, m);
        }
        exercise(&text, path);
    }

    #[test]
    fn random_text_is_refused_cleanly(text in "\\PC{0,200}") {
        let _ = exercise(&text, Path::new("x.json"));
    }
}

#[test]
fn every_example_scene_survives_its_nastiest_single_number() {
    // Every number of every example scene, each nasty value in turn, would be thousands of
    // loads; a fixed stride keeps it to a few hundred, deterministic, beside the random cases.
    let mut runs = 0;
    for (path, text) in seeds() {
        let n = numbers(&text).len();
        for k in (0..n).step_by(n.div_ceil(6).max(1)) {
            for v in [2, 4, 10] {
                exercise(&apply(&text, &Mutation::Number(k, v)), &path);
                runs += 1;
            }
        }
    }
    assert!(runs > 100, "{runs}");
}
