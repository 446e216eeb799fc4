//! The pair loop: executes a [`PairPass`] over all particles in parallel.

use crate::CellList;
use rayon::prelude::*;
use sph_core::{Dim, Fields, PairGeom, PairPass};
use sph_kernels::Kernel;

/// Particles per rayon work item in a pair pass.
const MIN_LEN: usize = 128;

impl<D: Dim> CellList<D> {
    /// Runs `pass` for every active particle: gathers its neighbours, evaluates the
    /// kernel once per pair, and writes `out[i]`. This is the one neighbour loop of
    /// the workspace.
    pub fn run_pass<K: Kernel, P: PairPass<D>>(
        &self,
        kernel: &K,
        f: &Fields<'_, D>,
        pass: &P,
        out: &mut [P::Out],
    ) {
        self.run_range(kernel, f, pass, 0, out);
    }

    /// [`CellList::run_pass`] into chunked storage: `chunks` yields one sink per
    /// run of `size` consecutive particles (chunk c holds particles `c * size ..`),
    /// and `put(sink, k, output)` stores the output of the chunk's particle k, for
    /// every active particle (outputs stored apart or only in part, such as the
    /// rates' arrays).
    pub fn run_pass_chunks<K: Kernel, P: PairPass<D>, S: Send>(
        &self,
        kernel: &K,
        f: &Fields<'_, D>,
        pass: &P,
        size: usize,
        chunks: impl IndexedParallelIterator<Item = S>,
        put: impl Fn(&mut S, usize, P::Out) + Sync,
    ) where
        P::Out: Default,
    {
        let n = f.x.len();
        chunks.enumerate().for_each(|(c, mut sink)| {
            let lo = c * size;
            for i in lo..(lo + size).min(n) {
                if pass.active(f, i) {
                    let mut o = P::Out::default();
                    self.gather(kernel, f, pass, i, &mut o);
                    put(&mut sink, i - lo, o);
                }
            }
        });
    }

    /// Particles `start..start + out.len()` in parallel, into `out`.
    fn run_range<K: Kernel, P: PairPass<D>>(
        &self,
        kernel: &K,
        f: &Fields<'_, D>,
        pass: &P,
        start: usize,
        out: &mut [P::Out],
    ) {
        out.par_iter_mut()
            .enumerate()
            .with_min_len(MIN_LEN)
            .for_each(|(k, o)| self.gather(kernel, f, pass, start + k, o));
    }

    /// [`CellList::run_pass`] in consecutive blocks of `buf.len()` particles, so
    /// that a pass with a large output type needs no per-particle output array:
    /// each block is computed in parallel into `buf`, then handed to
    /// `sink(first index, outputs)`. The entries of inactive particles are not
    /// written: they hold whatever the buffer held, and the sink must skip them.
    pub fn run_pass_blocks<K: Kernel, P: PairPass<D>>(
        &self,
        kernel: &K,
        f: &Fields<'_, D>,
        pass: &P,
        buf: &mut [P::Out],
        mut sink: impl FnMut(usize, &[P::Out]),
    ) {
        assert!(!buf.is_empty(), "run_pass_blocks needs a non-empty buffer");
        let n = f.x.len();
        let block = buf.len();
        let mut start = 0;
        while start < n {
            let out = &mut buf[..block.min(n - start)];
            self.run_range(kernel, f, pass, start, out);
            sink(start, out);
            start += out.len();
        }
    }

    /// Serial variant of [`CellList::run_pass`] (reference and small sets).
    pub fn run_pass_serial<K: Kernel, P: PairPass<D>>(
        &self,
        kernel: &K,
        f: &Fields<'_, D>,
        pass: &P,
        out: &mut [P::Out],
    ) {
        for (i, o) in out.iter_mut().enumerate() {
            self.gather(kernel, f, pass, i, o);
        }
    }

    #[inline(always)]
    fn gather<K: Kernel, P: PairPass<D>>(
        &self,
        kernel: &K,
        f: &Fields<'_, D>,
        pass: &P,
        i: usize,
        o: &mut P::Out,
    ) {
        if !pass.active(f, i) {
            return;
        }
        let mut acc = pass.init(f, i);
        pass.self_term(f, i, kernel.w(0.0), &mut acc);
        // A pass may skip the sweep where no accepted neighbour is in reach.
        if pass.sweep(f, i) {
            // Inlined at each of the list's call sites: called per pair, the closure
            // paid a full prologue and epilogue for every neighbour.
            self.for_each_neighbour(
                f.x,
                i,
                #[inline(always)]
                |j, r_ij, r2| {
                    if !pass.accepts(f, j) {
                        return;
                    }
                    let r = r2.sqrt();
                    // ∇W = r_ij W'(r)/r; zero for coincident particles since r_ij = 0.
                    let (w, s) = kernel.w_dw_over_r(r);
                    let g = PairGeom {
                        i,
                        j,
                        r_ij,
                        r2,
                        r,
                        w,
                        grad_w: r_ij * s,
                    };
                    pass.pair(f, &g, &mut acc);
                },
            );
        }
        pass.finish(f, i, acc, o);
    }
}
