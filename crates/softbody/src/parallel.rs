//! Deterministic data parallelism.
//!
//! # Design
//!
//! Every per-particle loop works on fixed chunks of [`CHUNK`] particles. Element-wise stages write
//! their own chunk only, so they give the same bits however the chunks are spread over threads. Sums
//! are computed per chunk, stored in chunk order, then added up sequentially on one thread: the
//! order of floating-point additions depends on the particle count alone, never on the thread count
//! or on whether the `parallel` feature is on. Small bodies (under [`PARALLEL_MIN`] particles) run on
//! the calling thread, where handing work to a pool would cost more than it saves.

/// Particles per chunk of every per-particle loop.
pub const CHUNK: usize = 8192;

/// Bodies with fewer particles than this are stepped on the calling thread.
pub const PARALLEL_MIN: usize = 32_768;

/// Runs `f` on every chunk `start..end` of `0..n` and stores the results, in chunk order, in `out`
/// (reusing its allocation).
pub(crate) fn map_chunks<T, F>(n: usize, out: &mut Vec<T>, f: F)
where
    T: Send,
    F: Fn(usize, usize) -> T + Sync + Send,
{
    let chunks = n.div_ceil(CHUNK);
    let bounds = move |k: usize| (k * CHUNK, ((k + 1) * CHUNK).min(n));
    out.clear();
    #[cfg(feature = "parallel")]
    if n >= PARALLEL_MIN {
        use rayon::prelude::*;
        (0..chunks)
            .into_par_iter()
            .map(|k| {
                let (s, e) = bounds(k);
                f(s, e)
            })
            .collect_into_vec(out);
        return;
    }
    out.extend((0..chunks).map(|k| {
        let (s, e) = bounds(k);
        f(s, e)
    }));
}

/// Combines `f(start, end)` over every chunk of `0..n` with `combine`, starting from `identity`. The
/// order of combining depends on the thread count, so `combine` must give the same bits in any
/// order (a minimum, a maximum, a bitwise OR — not a floating-point sum). Allocates nothing.
pub(crate) fn combine_chunks<T, F, C>(n: usize, identity: T, f: F, combine: C) -> T
where
    T: Copy + Send + Sync,
    F: Fn(usize, usize) -> T + Sync + Send,
    C: Fn(T, T) -> T + Sync + Send,
{
    let chunks = n.div_ceil(CHUNK);
    let bounds = move |k: usize| (k * CHUNK, ((k + 1) * CHUNK).min(n));
    #[cfg(feature = "parallel")]
    if n >= PARALLEL_MIN {
        use rayon::prelude::*;
        return (0..chunks)
            .into_par_iter()
            .map(|k| {
                let (s, e) = bounds(k);
                f(s, e)
            })
            .reduce(|| identity, &combine);
    }
    (0..chunks).fold(identity, |acc, k| {
        let (s, e) = bounds(k);
        combine(acc, f(s, e))
    })
}

/// Runs `f` on matching chunks of two mutable slices and one shared slice (all of one length), and
/// returns the bitwise OR of its results (order-independent, so deterministic).
pub(crate) fn zip3_or<A, B, C, F>(a: &mut [A], b: &mut [B], c: &[C], f: F) -> u64
where
    A: Send,
    B: Send,
    C: Sync,
    F: Fn(&mut [A], &mut [B], &[C]) -> u64 + Sync + Send,
{
    debug_assert!(a.len() == b.len() && b.len() == c.len());
    #[cfg(feature = "parallel")]
    if a.len() >= PARALLEL_MIN {
        use rayon::prelude::*;
        return a
            .par_chunks_mut(CHUNK)
            .zip(b.par_chunks_mut(CHUNK))
            .zip(c.par_chunks(CHUNK))
            .map(|((a, b), c)| f(a, b, c))
            .reduce(|| 0, |x, y| x | y);
    }
    a.chunks_mut(CHUNK)
        .zip(b.chunks_mut(CHUNK))
        .zip(c.chunks(CHUNK))
        .map(|((a, b), c)| f(a, b, c))
        .fold(0, |x, y| x | y)
}

/// Runs `f(chunk index, …)` on matching chunks of two mutable slices and one shared slice (all of
/// one length) and stores its results, in chunk order, in `out` (reusing its allocation).
pub(crate) fn zip3_map<A, B, C, T, F>(a: &mut [A], b: &mut [B], c: &[C], out: &mut Vec<T>, f: F)
where
    A: Send,
    B: Send,
    C: Sync,
    T: Send,
    F: Fn(usize, &mut [A], &mut [B], &[C]) -> T + Sync + Send,
{
    debug_assert!(a.len() == b.len() && b.len() == c.len());
    out.clear();
    #[cfg(feature = "parallel")]
    if a.len() >= PARALLEL_MIN {
        use rayon::prelude::*;
        a.par_chunks_mut(CHUNK)
            .zip(b.par_chunks_mut(CHUNK))
            .zip(c.par_chunks(CHUNK))
            .enumerate()
            .map(|(k, ((a, b), c))| f(k, a, b, c))
            .collect_into_vec(out);
        return;
    }
    out.extend(
        a.chunks_mut(CHUNK)
            .zip(b.chunks_mut(CHUNK))
            .zip(c.chunks(CHUNK))
            .enumerate()
            .map(|(k, ((a, b), c))| f(k, a, b, c)),
    );
}

/// Runs `f` on matching chunks of three mutable slices and one shared slice (all of one length) and
/// stores its results, in chunk order, in `out` (reusing its allocation).
pub(crate) fn zip4_map<A, B, C, E, T, F>(
    a: &mut [A],
    b: &mut [B],
    c: &[C],
    d: &mut [E],
    out: &mut Vec<T>,
    f: F,
) where
    A: Send,
    B: Send,
    C: Sync,
    E: Send,
    T: Send,
    F: Fn(&mut [A], &mut [B], &[C], &mut [E]) -> T + Sync + Send,
{
    debug_assert!(a.len() == b.len() && b.len() == c.len() && c.len() == d.len());
    out.clear();
    #[cfg(feature = "parallel")]
    if a.len() >= PARALLEL_MIN {
        use rayon::prelude::*;
        a.par_chunks_mut(CHUNK)
            .zip(b.par_chunks_mut(CHUNK))
            .zip(c.par_chunks(CHUNK))
            .zip(d.par_chunks_mut(CHUNK))
            .map(|(((a, b), c), d)| f(a, b, c, d))
            .collect_into_vec(out);
        return;
    }
    out.extend(
        a.chunks_mut(CHUNK)
            .zip(b.chunks_mut(CHUNK))
            .zip(c.chunks(CHUNK))
            .zip(d.chunks_mut(CHUNK))
            .map(|(((a, b), c), d)| f(a, b, c, d)),
    );
}

/// Runs `f` on matching chunks of one mutable and one shared slice (of one length) and stores its
/// results, in chunk order, in `out` (reusing its allocation).
pub(crate) fn zip_chunks<A, C, T, F>(a: &mut [A], c: &[C], out: &mut Vec<T>, f: F)
where
    A: Send,
    C: Sync,
    T: Send,
    F: Fn(usize, &mut [A], &[C]) -> T + Sync + Send,
{
    debug_assert!(a.len() == c.len());
    out.clear();
    #[cfg(feature = "parallel")]
    if a.len() >= PARALLEL_MIN {
        use rayon::prelude::*;
        a.par_chunks_mut(CHUNK)
            .zip(c.par_chunks(CHUNK))
            .enumerate()
            .map(|(k, (a, c))| f(k * CHUNK, a, c))
            .collect_into_vec(out);
        return;
    }
    out.extend(
        a.chunks_mut(CHUNK)
            .zip(c.chunks(CHUNK))
            .enumerate()
            .map(|(k, (a, c))| f(k * CHUNK, a, c)),
    );
}

/// Runs `f(start, …)` on every chunk of a mutable slice and returns the bitwise OR of its results
/// (order-independent, so deterministic). `start` is the chunk's first index.
pub(crate) fn chunks_or<A, F>(a: &mut [A], f: F) -> u64
where
    A: Send,
    F: Fn(usize, &mut [A]) -> u64 + Sync + Send,
{
    #[cfg(feature = "parallel")]
    if a.len() >= PARALLEL_MIN {
        use rayon::prelude::*;
        return a
            .par_chunks_mut(CHUNK)
            .enumerate()
            .map(|(k, a)| f(k * CHUNK, a))
            .reduce(|| 0, |x, y| x | y);
    }
    a.chunks_mut(CHUNK)
        .enumerate()
        .map(|(k, a)| f(k * CHUNK, a))
        .fold(0, |x, y| x | y)
}

/// Runs `f(start, …)` on matching chunks of one mutable and one shared slice (of one length) and
/// returns the bitwise OR of its results.
pub(crate) fn zip2_or<A, C, F>(a: &mut [A], c: &[C], f: F) -> u64
where
    A: Send,
    C: Sync,
    F: Fn(usize, &mut [A], &[C]) -> u64 + Sync + Send,
{
    debug_assert!(a.len() == c.len());
    #[cfg(feature = "parallel")]
    if a.len() >= PARALLEL_MIN {
        use rayon::prelude::*;
        return a
            .par_chunks_mut(CHUNK)
            .zip(c.par_chunks(CHUNK))
            .enumerate()
            .map(|(k, (a, c))| f(k * CHUNK, a, c))
            .reduce(|| 0, |x, y| x | y);
    }
    a.chunks_mut(CHUNK)
        .zip(c.chunks(CHUNK))
        .enumerate()
        .map(|(k, (a, c))| f(k * CHUNK, a, c))
        .fold(0, |x, y| x | y)
}

/// Runs `f(start, …)` on matching chunks of one mutable and one shared slice (of one length), with
/// `slots[k * per..(k + 1) * per]` as chunk `k`'s own slots: `slots` holds `per ≥ 1` for every
/// chunk, so each chunk sums into its own and the caller adds them up in chunk order.
pub(crate) fn zip2_slots<A, C, S, F>(a: &mut [A], c: &[C], slots: &mut [S], per: usize, f: F)
where
    A: Send,
    C: Sync,
    S: Send,
    F: Fn(usize, &mut [A], &[C], &mut [S]) + Sync + Send,
{
    debug_assert!(a.len() == c.len() && per >= 1 && slots.len() == a.len().div_ceil(CHUNK) * per);
    #[cfg(feature = "parallel")]
    if a.len() >= PARALLEL_MIN {
        use rayon::prelude::*;
        a.par_chunks_mut(CHUNK)
            .zip(c.par_chunks(CHUNK))
            .zip(slots.par_chunks_mut(per))
            .enumerate()
            .for_each(|(k, ((a, c), s))| f(k * CHUNK, a, c, s));
        return;
    }
    for (k, ((a, c), s)) in a
        .chunks_mut(CHUNK)
        .zip(c.chunks(CHUNK))
        .zip(slots.chunks_mut(per))
        .enumerate()
    {
        f(k * CHUNK, a, c, s);
    }
}

/// Runs `f` on matching chunks of two mutable slices (of one length) and returns the bitwise OR of
/// its results.
pub(crate) fn zip2_mut_or<A, B, F>(a: &mut [A], b: &mut [B], f: F) -> u64
where
    A: Send,
    B: Send,
    F: Fn(&mut [A], &mut [B]) -> u64 + Sync + Send,
{
    debug_assert!(a.len() == b.len());
    #[cfg(feature = "parallel")]
    if a.len() >= PARALLEL_MIN {
        use rayon::prelude::*;
        return a
            .par_chunks_mut(CHUNK)
            .zip(b.par_chunks_mut(CHUNK))
            .map(|(a, b)| f(a, b))
            .reduce(|| 0, |x, y| x | y);
    }
    a.chunks_mut(CHUNK)
        .zip(b.chunks_mut(CHUNK))
        .map(|(a, b)| f(a, b))
        .fold(0, |x, y| x | y)
}

/// Runs `f(k, &mut slots[k])` for every `k` in `0..n` — on the thread pool when `parallel` — with
/// `slots` grown to `n` (each slot keeps its allocations from call to call). Each `f` writes its own
/// slot only, so the result is the same on any number of threads.
pub(crate) fn each_slot<T, F>(n: usize, slots: &mut Vec<T>, parallel: bool, f: F)
where
    T: Send + Default,
    F: Fn(usize, &mut T) + Sync + Send,
{
    if slots.len() < n {
        slots.resize_with(n, T::default);
    }
    let slots = &mut slots[..n];
    #[cfg(feature = "parallel")]
    if parallel && n > 1 {
        use rayon::prelude::*;
        slots.par_iter_mut().enumerate().for_each(|(k, s)| f(k, s));
        return;
    }
    let _ = parallel;
    for (k, s) in slots.iter_mut().enumerate() {
        f(k, s);
    }
}

/// Runs `f(start, end, slot)` on every chunk `start..end` of `chunk` items of `0..n` — on the
/// thread pool when `n ≥ parallel_min` — with `out[k]` as chunk `k`'s slot: `out` keeps one slot
/// per chunk, and the slots keep their allocations from call to call.
pub(crate) fn fill_chunks<T, F>(n: usize, chunk: usize, parallel_min: usize, out: &mut Vec<T>, f: F)
where
    T: Send + Default,
    F: Fn(usize, usize, &mut T) + Sync + Send,
{
    let chunk = chunk.max(1);
    let chunks = n.div_ceil(chunk);
    out.truncate(chunks);
    out.resize_with(chunks, T::default);
    let bounds = move |k: usize| (k * chunk, ((k + 1) * chunk).min(n));
    #[cfg(feature = "parallel")]
    if n >= parallel_min {
        use rayon::prelude::*;
        out.par_iter_mut().enumerate().for_each(|(k, slot)| {
            let (s, e) = bounds(k);
            f(s, e, slot);
        });
        return;
    }
    let _ = parallel_min;
    for (k, slot) in out.iter_mut().enumerate() {
        let (s, e) = bounds(k);
        f(s, e, slot);
    }
}
