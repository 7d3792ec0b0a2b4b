//! Fuzz target `image_bytes`: see `softbody_fuzz::image_bytes`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| softbody_fuzz::image_bytes(data));
