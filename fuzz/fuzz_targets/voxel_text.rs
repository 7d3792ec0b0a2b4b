//! Fuzz target `voxel_text`: see `softbody_fuzz::voxel_text`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| softbody_fuzz::voxel_text(data));
