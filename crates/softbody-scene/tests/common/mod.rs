//! Shared by the scene crate's tests of bad input: a global allocator that keeps the peak of what
//! is allocated, so a test can hold a refusal to a memory budget, and a lock that keeps measured
//! tests from overlapping.
#![allow(dead_code)] // Each test binary uses the part it needs.

use std::sync::{Mutex, MutexGuard};

use peak_alloc::PeakAlloc;

/// The memory a refusal may take: 200 MB.
pub const BUDGET: usize = 200_000_000;

#[global_allocator]
static ALLOCATOR: PeakAlloc = PeakAlloc;

static SERIAL: Mutex<()> = Mutex::new(());

/// Holds the measuring lock: tests that measure memory run one at a time.
pub fn serial() -> MutexGuard<'static, ()> {
    SERIAL
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Runs `f` and returns its result with the most bytes allocated at once while it ran, above what
/// was allocated when it started.
pub fn peak_bytes_of<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let base = ALLOCATOR.current_usage();
    ALLOCATOR.reset_peak_usage();
    let out = f();
    (out, ALLOCATOR.peak_usage().saturating_sub(base))
}
