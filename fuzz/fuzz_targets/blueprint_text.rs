//! Fuzz target `blueprint_text`: see `softbody_fuzz::blueprint_text`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| softbody_fuzz::blueprint_text(data));
