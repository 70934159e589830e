//! The serial/parallel split of heavy loops (ARCHITECTURE.md, "Parallelism and
//! its cost"): below a problem size a loop runs on the calling thread, above
//! it rayon splits it. Work is split so that results never depend on the
//! number of threads: each item is computed independently, and anything
//! summed is summed afterwards in a fixed order.

use bevy_ecs::prelude::*;
use rayon::prelude::*;
use std::ops::Range;

use crate::{ParticleContacts, ParticleIndex, WallContacts};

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

/// Applies `f` to every item, in parallel when there are at least
/// `threshold` items, with per-thread state made by `init` (one for the
/// serial path) and passed to every call on that thread.
pub(crate) fn for_each_mut_init<T, S, I, F>(items: &mut [T], threshold: usize, init: I, f: F)
where
    T: Send,
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, &mut T) + Sync + Send,
{
    if items.len() < threshold {
        let mut state = init();
        items.iter_mut().for_each(|t| f(&mut state, t));
    } else {
        items.par_iter_mut().with_min_len(CHUNK / 4).for_each_init(init, f);
    }
}

/// The contact owners as the narrow phase and the contact law visit them.
pub(crate) type OwnerQuery<'w, 's> = Query<
    'w,
    's,
    (
        &'static ParticleIndex,
        &'static mut ParticleContacts,
        &'static mut WallContacts,
    ),
>;

/// Applies `f(state, i, particle contacts, wall contacts)` to every owner
/// `i`. Below `threshold` owners it walks the query on the calling thread
/// with `serial` as the state (no buffer, so no allocation per step);
/// above, it gathers the owners and splits them over threads, each with a
/// state from `init`. Each owner is computed on its own either way.
pub(crate) fn for_each_owner<S, I, F>(owners: &mut OwnerQuery, threshold: usize, serial: &mut S, init: I, f: F)
where
    S: Send,
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, usize, &mut ParticleContacts, &mut WallContacts) + Sync + Send,
{
    if owners.iter().len() < threshold {
        for (i, p, w) in owners.iter_mut() {
            f(serial, i.0 as usize, p.into_inner(), w.into_inner());
        }
    } else {
        let mut items: Vec<_> = owners
            .iter_mut()
            .map(|(i, p, w)| (i.0 as usize, p.into_inner(), w.into_inner()))
            .collect();
        for_each_mut_init(&mut items, threshold, init, |s, (i, p, w)| f(s, *i, p, w));
    }
}
