//! # softbody-app
//!
//! The `softbody` program: the desktop app (the thesis's program, interactive — [`app`]) and the
//! headless subcommands (`simulate`, `render`, `bench`, `params`, `blueprint` — [`cli`]). The binary
//! is a thin `main` over [`cli::run`]; everything is in this library so that the UI tests can drive
//! the real app state.

pub mod app;
pub mod bench;
#[cfg(not(target_arch = "wasm32"))]
mod bench_gpu;
#[cfg(not(target_arch = "wasm32"))]
mod bench_rigid;
mod bench_world;
pub mod blueprint_cli;
pub mod cli;
#[cfg(not(target_arch = "wasm32"))]
pub mod gpu_run;
pub mod gpu_step;
pub mod keys;
mod measure;
pub mod paths;
pub mod render;
mod rigid;
