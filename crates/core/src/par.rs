//! Parallel loops whose body is called through a pointer, once per chunk.
//!
//! A rayon pipeline is compiled once for each closure type it runs. The solver's
//! loops are generic over the dimension, the kernel and the active terms, so a
//! closure handed to rayon directly compiles the pool's machinery (splitting,
//! job queues, unwinding) again for every combination. Handing it a `&dyn Fn`
//! that processes a whole chunk instead compiles that machinery once per
//! element type; the body, which holds the arithmetic, is still compiled for
//! its concrete types and called once per chunk.

use rayon::prelude::*;

/// `f(first index, chunk)` for consecutive chunks of `len` elements of `v`
/// (the last one shorter), in parallel.
pub fn for_each_chunk<T: Send>(v: &mut [T], len: usize, f: &(dyn Fn(usize, &mut [T]) + Sync)) {
    v.par_chunks_mut(len)
        .enumerate()
        .for_each(|(c, chunk)| f(c * len, chunk));
}
