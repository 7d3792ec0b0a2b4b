//! Fuzz target `scene_json`: see `softbody_fuzz::scene_json`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| softbody_fuzz::scene_json(data));
