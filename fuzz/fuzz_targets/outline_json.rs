//! Fuzz target `outline_json`: see `softbody_fuzz::outline_json`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| softbody_fuzz::outline_json(data));
