//! The serial/parallel split of heavy loops (ARCHITECTURE.md, "Parallelism and
//! its cost"): below a problem size a loop runs on the calling thread, above
//! it rayon splits it. Work is split so that results never depend on the
//! number of threads: each item is computed independently, and anything
//! summed is summed afterwards in a fixed order.

use bevy_ecs::prelude::*;
use rayon::prelude::*;
use std::ops::Range;

/// Default problem size (particles) at which loops go parallel. A rayon
/// split costs a few microseconds; a particle's step costs about 0.1 us, so
/// below a few thousand particles splitting does not pay.
pub const DEFAULT_PARALLEL_THRESHOLD: usize = 4096;

/// Particles per chunk in a parallel split: large enough that a chunk's
/// work dwarfs the scheduling cost. Chunks are cut by this count, never
/// by the number of threads, so what a chunk sums is the same for any.
pub const CHUNK: usize = 1024;

/// Problem size above which heavy systems split their loops over threads.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParallelThreshold(pub usize);

impl Default for ParallelThreshold {
    fn default() -> Self {
        Self(DEFAULT_PARALLEL_THRESHOLD)
    }
}

/// Runs `f` over `0..n` in chunks, each with its own output buffer from
/// `outs` (resized to the chunk count, buffers kept between calls). Serial
/// below `threshold`. Chunk `k` always covers the same range for a given
/// `n`, so concatenating `outs` in order gives the same result for any
/// thread count.
pub(crate) fn for_each_chunk<T, F>(n: usize, threshold: usize, outs: &mut Vec<Vec<T>>, f: F)
where
    T: Send,
    F: Fn(Range<usize>, &mut Vec<T>) + Sync,
{
    let chunks = n.div_ceil(CHUNK).max(1);
    outs.resize_with(chunks, Vec::new);
    outs.truncate(chunks);
    let range = |k: usize| k * CHUNK..((k + 1) * CHUNK).min(n);
    if n < threshold {
        for (k, out) in outs.iter_mut().enumerate() {
            f(range(k), out);
        }
    } else {
        outs.par_iter_mut().enumerate().for_each(|(k, out)| f(range(k), out));
    }
}

/// Maps `f` over `pieces` (each a chunk of the work, owning its slices),
/// in parallel when `parallel`, and appends the results to `out` in the
/// pieces' order: the same results, in the same order, for any thread
/// count. The serial path allocates nothing (the pieces are consumed as
/// they come, and `out` keeps its capacity between calls); the parallel
/// path gathers the pieces into a list first (one entry per chunk), which
/// rayon needs to split them.
pub(crate) fn map_pieces_into<P, R, F>(pieces: impl Iterator<Item = P>, parallel: bool, out: &mut Vec<R>, f: F)
where
    P: Send,
    R: Send,
    F: Fn(P) -> R + Sync + Send,
{
    if parallel {
        let pieces: Vec<P> = pieces.collect();
        if pieces.len() > 1 {
            out.par_extend(pieces.into_par_iter().map(f));
        } else {
            out.extend(pieces.into_iter().map(f));
        }
    } else {
        out.extend(pieces.map(f));
    }
}

/// Runs `f` on each of `pieces`, in parallel when `parallel`: the
/// [`map_pieces_into`] of work whose pieces write only their own slices
/// and return nothing (a list of `()` never allocates).
pub(crate) fn for_each_piece<P, F>(pieces: impl Iterator<Item = P>, parallel: bool, f: F)
where
    P: Send,
    F: Fn(P) + Sync + Send,
{
    map_pieces_into(pieces, parallel, &mut Vec::new(), f);
}
