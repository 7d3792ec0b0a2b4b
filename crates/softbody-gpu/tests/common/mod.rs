//! What the GPU tests share: the GPU (or a skip), and distances between results.
#![allow(dead_code)] // Each test file uses its own part.

use softbody::{Dim, World};
use softbody_gpu::{Gpu, GpuBody};

/// The GPU, or `None` (said) where there is none and none is required.
pub fn gpu() -> Option<Gpu> {
    match Gpu::new() {
        Ok(gpu) => {
            eprintln!("GPU: {} ({})", gpu.name(), gpu.backend());
            Some(gpu)
        }
        Err(e) if std::env::var_os("SOFTBODY_REQUIRE_GPU").is_none() => {
            eprintln!("skipped, no GPU: {e}");
            None
        }
        Err(e) => panic!("SOFTBODY_REQUIRE_GPU is set and {e}"),
    }
}

/// The largest distance between the GPU's and the CPU's particles, over every body.
pub fn farthest<D: Dim>(gpu: &[GpuBody<D>], cpu: &World<D>) -> f32 {
    gpu.iter()
        .zip(cpu.bodies())
        .flat_map(|(g, c)| {
            g.positions
                .iter()
                .zip(c.positions())
                .map(|(&a, &b)| D::length_squared(a - b).sqrt())
        })
        .fold(0.0, f32::max)
}
