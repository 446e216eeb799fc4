//! The pair loop: executes a [`PairPass`] over all particles in parallel.

use crate::clock::ScatterTimes;
use crate::plan::{ColourPlan, LinearPlan, Prefix, MAX_PARTS, MIN_PART};
use crate::CellList;
use rayon::prelude::*;
use sph_core::{Dim, Fields, PairGeom, PairPass, PairScatter};
use sph_kernels::Kernel;
use std::borrow::Cow;
use std::ops::Range;
use std::time::Instant;

/// Particles per rayon work item in a pair pass.
const MIN_LEN: usize = 128;

/// How a scatter pass runs: serially, in parts of the index range, or in parts
/// of the index range closed into a ring (a periodic set).
///
/// The linear plan is held inline (2 KB): the list keeps one, rebuilt with the
/// list, and boxing it would allocate at every build.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
pub(crate) enum Plan {
    Serial,
    Linear(LinearPlan),
    Colour(ColourPlan),
    Ring(usize),
}

/// The work of a list's particles for a scatter plan: the list entries of the
/// particles a pass sweeps, kept as one bit per particle and a running sum per
/// block of 64 (0.19 B per particle).
struct Work<'a> {
    start: &'a [u32],
    bits: &'a [u64],
    blocks: &'a [u32],
}

impl Prefix for Work<'_> {
    fn at(&self, i: usize) -> u64 {
        let b = i / 64;
        let mut sum = self.blocks[b];
        for k in 64 * b..i {
            if self.bits[b] >> (k % 64) & 1 == 1 {
                sum += self.start[k + 1] - self.start[k];
            }
        }
        sum as u64
    }
    fn len(&self) -> usize {
        self.start.len() - 1
    }
}

/// The bits and block sums of [`Work`] for the list with entry starts `start`
/// and the particles `swept` selects. The work of a particle is taken as all
/// its entries, the leading ones a scatter pass skips included
/// (`CellList::fill_below`): cutting by the entries it reads balanced two
/// threads no better (δ⁺ dam break), and moved the cuts, hence the order of
/// the additions into each particle.
pub(crate) fn fill_swept(
    start: &[u32],
    swept: impl Fn(usize) -> bool,
    bits: &mut Vec<u64>,
    blocks: &mut Vec<u32>,
) {
    let n = start.len() - 1;
    bits.clear();
    bits.resize(n.div_ceil(64), 0);
    blocks.clear();
    let mut sum = 0u32;
    for i in 0..n {
        if i % 64 == 0 {
            blocks.push(sum);
        }
        if swept(i) {
            bits[i / 64] |= 1 << (i % 64);
            sum += start[i + 1] - start[i];
        }
    }
    blocks.push(sum);
}

/// How a parallel scatter pass is cut ([`CellList::scatter_summary`]).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ScatterSummary {
    /// Threads of the pool it was planned for.
    pub threads: usize,
    /// The plan: `serial`, `seams` (parts, then their seams), `two colours`
    /// (the even parts, then the odd ones) or `ring` (a periodic set).
    pub kind: &'static str,
    /// Tasks of the first phase (1: serial).
    pub first_phase_tasks: usize,
    /// Tasks of the second phase: the seams, or the odd parts of a two-colour plan.
    pub second_phase_tasks: usize,
    /// Serial work over the estimated time of the two phases, the work of a
    /// task taken as the list entries of its swept particles and each task run
    /// by the first idle thread.
    pub modelled_speedup: f64,
}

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

    /// Particles `start..start + out.len()` in parallel, into `out`.
    fn run_range<K: Kernel, P: PairPass<D>>(
        &self,
        kernel: &K,
        f: &Fields<'_, D>,
        pass: &P,
        start: usize,
        out: &mut [P::Out],
    ) {
        sph_core::par::for_each_chunk(out, MIN_LEN, &|o, chunk| {
            for (k, out) in chunk.iter_mut().enumerate() {
                self.gather(kernel, f, pass, start + o + k, out);
            }
        });
    }

    /// [`CellList::run_pass`] for the particles listed in `out` alone: for
    /// each entry (i, o), in parallel, o becomes the pass's output for particle
    /// i (a pass whose active particles are a known subset, without an output
    /// per particle of the set).
    pub fn run_pass_on<K: Kernel, P: PairPass<D>>(
        &self,
        kernel: &K,
        f: &Fields<'_, D>,
        pass: &P,
        out: &mut [(u32, P::Out)],
    ) {
        out.par_iter_mut()
            .with_min_len(MIN_LEN)
            .for_each(|(i, o)| self.gather(kernel, f, pass, *i as usize, o));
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
                    pass.pair(f, &geometry(kernel, i, j, r_ij, r2), &mut acc);
                },
            );
        }
        pass.finish(f, i, acc, o);
    }

    /// Runs `pass` over every pair of the current Verlet list once (Newton's
    /// third law: the pairs (i, j) that [`PairScatter::visits`] accepts, from
    /// the particles it [`PairScatter::sweeps`]), adding to both particles: in
    /// parallel where the set is large enough, serially otherwise (one thread,
    /// or a small set).
    ///
    /// Particles are sorted by cell, and a pass run from i adds to i and to list
    /// entries j > i only, up to i's reach (recorded by the list build). On
    /// several threads the set is cut into parts balanced by list entries, run
    /// in two phases whose tasks never add to one particle at the same time
    /// (`crate::plan`): either first each part up to the first particle whose
    /// reach leaves it, then the rest of each part, its seam; or, where every
    /// part is longer than the overhang of the one before it, the even parts
    /// whole, then the odd ones (two colours, no seams). The plan estimated
    /// fastest is taken.
    ///
    /// In a periodic set the wrap-around pairs join the two ends of the index
    /// range, so the reaches near index 0 span the whole set; closed into a
    /// ring, the spread is the ring distance b = max min(|j − i|, n − |j − i|),
    /// small again. The ring is cut into parts of at least 4b: each part runs
    /// its particles but b at either end (their writes stay inside the part),
    /// then the seams, the 2b particles around each cut (the one at 0 wrapping
    /// round from n − b), run in parallel: a seam writes within 2b of its cut,
    /// and cuts are 4b apart.
    pub fn run_pair_scatter<K: Kernel, P: PairScatter<D>>(
        &self,
        kernel: &K,
        f: &Fields<'_, D>,
        pass: &P,
    ) {
        assert!(
            self.verlet.valid && self.verlet.start.len() == f.x.len() + 1,
            "the scatter pass needs the current Verlet list of the set"
        );
        let n = f.x.len();
        // The leading entries j < i of a swept i that are swept themselves are
        // pairs the pass visits from j (PairScatter::visits): skipped where the
        // pass sweeps every particle the list counts as swept.
        let skip = self.may_skip_below(|i| pass.sweeps(f, i));
        let range = |lo: usize, hi: usize| self.scatter_range(kernel, f, pass, lo, hi, skip);
        match &*self.current_plan(n) {
            Plan::Serial => range(0, n),
            Plan::Linear(plan) => {
                self.phase(plan.parts(), &|p| {
                    let r = plan.first(p);
                    range(r.start, r.end);
                });
                self.phase(plan.groups(), &|g| {
                    for r in plan.seams(g) {
                        range(r.start, r.end);
                    }
                });
            }
            Plan::Colour(plan) => {
                for c in 0..2 {
                    self.phase((plan.parts() - c).div_ceil(2), &|k| {
                        let r = plan.part(2 * k + c);
                        range(r.start, r.end);
                    });
                }
            }
            &Plan::Ring(parts) => {
                let b = self.verlet.ring_offset.max(1);
                // Cuts balanced by list entries; equal counts if that leaves a
                // part short.
                let mut cut = [0usize; MAX_PARTS + 1];
                let total = self.verlet.start[n] as usize;
                for (p, c) in cut.iter_mut().enumerate().take(parts) {
                    let target = (total * p / parts) as u32;
                    *c = self.verlet.start[..n].partition_point(|&s| s < target);
                }
                cut[parts] = n;
                if (0..parts).any(|p| cut[p + 1] - cut[p] < 4 * b) {
                    for (p, c) in cut.iter_mut().enumerate().take(parts + 1) {
                        *c = n * p / parts;
                    }
                }
                self.phase(parts, &|p| {
                    range(cut[p] + b, cut[p + 1] - b);
                });
                self.phase(parts, &|p| {
                    if p == 0 {
                        range(n - b, n);
                        range(0, b);
                    } else {
                        range(cut[p] - b, cut[p] + b);
                    }
                });
            }
        }
    }

    /// One phase of a parallel scatter pass: `task(k)` for k < `tasks`, in
    /// parallel, the tasks' own time and the phase's time on all the pool's
    /// threads added to [`CellList::scatter_times`].
    ///
    /// The task is called through a pointer (once per task, each a range of
    /// particles), so that the thread pool's machinery is compiled once, not
    /// once per pass and phase.
    fn phase(&self, tasks: usize, task: &(dyn Fn(usize) + Sync)) {
        if tasks == 0 {
            return;
        }
        let t0 = Instant::now();
        (0..tasks).into_par_iter().for_each(|k| {
            let t = Instant::now();
            task(k);
            self.scatter.clock.busy.add(t.elapsed());
        });
        let threads = rayon::current_num_threads() as u32;
        self.scatter.clock.span.add(t0.elapsed() * threads);
    }

    /// The time of the parallel scatter passes so far, summed over threads:
    /// how long their tasks ran, and the threads' time through their phases.
    /// The difference is the time the threads waited in those phases, for
    /// work (too few tasks, a slower task, a worker woken late or held up by
    /// the host) or for the pool to start them.
    pub fn scatter_times(&self) -> ScatterTimes {
        ScatterTimes {
            busy: self.scatter.clock.busy.get(),
            span: self.scatter.clock.span.get(),
        }
    }

    /// How the scatter pass over the current list runs on the threads of the
    /// current pool: tasks per phase and the speedup its plan is estimated to
    /// give, the list entries of the swept particles taken as the work (`None`
    /// without a list).
    pub fn scatter_summary(&self) -> Option<ScatterSummary> {
        if !self.verlet.valid {
            return None;
        }
        let n = self.verlet.reach.len();
        let threads = rayon::current_num_threads();
        let st = self.work_prefix();
        let total = st.at(n);
        let (kind, first, second, cost) = match &*self.current_plan(n) {
            Plan::Serial => ("serial", 1, 0, total),
            Plan::Linear(p) => (
                "seams",
                p.parts(),
                p.groups(),
                p.cost(threads, |r| st.work(r)),
            ),
            Plan::Colour(p) => (
                "two colours",
                p.parts().div_ceil(2),
                p.parts() / 2,
                p.cost(threads, |r| st.work(r)),
            ),
            // Parts of equal entries, seams of 2b particles: not modelled.
            &Plan::Ring(parts) => (
                "ring",
                parts,
                parts,
                total.div_ceil(threads.min(parts) as u64),
            ),
        };
        Some(ScatterSummary {
            threads,
            kind,
            first_phase_tasks: first,
            second_phase_tasks: second,
            modelled_speedup: total as f64 / cost.max(1) as f64,
        })
    }

    /// The running sum of work per particle the plans use.
    fn work_prefix(&self) -> Work<'_> {
        Work {
            start: &self.verlet.start,
            bits: &self.scatter.swept_bits,
            blocks: &self.scatter.swept_blocks,
        }
    }

    /// The plan the list build made, or a new one where the current pool has
    /// another number of threads.
    fn current_plan(&self, n: usize) -> Cow<'_, Plan> {
        match &self.scatter.plan {
            Some((threads, plan)) if *threads == rayon::current_num_threads() => {
                Cow::Borrowed(plan)
            }
            _ => Cow::Owned(self.scatter_plan(n)),
        }
    }

    /// Parts of a scatter pass over `n` particles (1: serial): at most four per
    /// thread, each of at least 512 particles (at least four times the ring
    /// spread for a periodic set, see [`CellList::run_pair_scatter`]).
    pub fn scatter_parts(&self, n: usize) -> usize {
        match self.scatter_plan(n) {
            Plan::Serial => 1,
            Plan::Linear(plan) => plan.parts(),
            Plan::Colour(plan) => plan.parts(),
            Plan::Ring(parts) => parts,
        }
    }

    /// How a scatter pass over `n` particles runs.
    pub(crate) fn scatter_plan(&self, n: usize) -> Plan {
        let threads = rayon::current_num_threads();
        if threads == 1 {
            return Plan::Serial;
        }
        let most = (4 * threads).min(MAX_PARTS);
        if !self.verlet.shift.is_empty() {
            let ring = most.min(n / (4 * self.verlet.ring_offset.max(1)));
            if ring >= 2 {
                return Plan::Ring(ring);
            }
        }
        let parts = most.min(n / MIN_PART);
        if parts < 2 || self.verlet.reach.len() != n {
            return Plan::Serial;
        }
        // The number of parts whose plan is estimated fastest, the work of a
        // particle range taken as the list entries of its swept particles.
        let st = self.work_prefix();
        let work = |r: Range<usize>| st.work(r);
        // Each part count twice: cuts balanced by all entries, and cuts that
        // leave every first phase about the same work after its seam.
        let plan = (2..=parts)
            .flat_map(|p| {
                let even = LinearPlan::new(&st, &self.verlet.reach, self.verlet.max_offset, p);
                let seam = even.mean_seam(work);
                let fair = LinearPlan::with_seam_work(
                    &st,
                    &self.verlet.reach,
                    self.verlet.max_offset,
                    p,
                    seam,
                );
                [even, fair]
            })
            .min_by_key(|p| p.cost(threads, work))
            .expect("at least two parts");
        // Two colours of whole parts, where the parts outgrow the reaches: an
        // even count, at least two parts per thread so that each phase has work
        // for every thread.
        let colour = (2 * threads..=parts)
            .step_by(2)
            .filter_map(|p| ColourPlan::new(&st, &self.verlet.reach, p))
            .min_by_key(|p| p.cost(threads, work));
        match colour {
            Some(c) if c.cost(threads, work) <= plan.cost(threads, work) => Plan::Colour(c),
            _ => Plan::Linear(plan),
        }
    }

    /// Particles lo..hi of a scatter pass, serially, each list past its first
    /// `below` entries where `skip` ([`CellList::fill_below`]).
    fn scatter_range<K: Kernel, P: PairScatter<D>>(
        &self,
        kernel: &K,
        f: &Fields<'_, D>,
        pass: &P,
        lo: usize,
        hi: usize,
        skip: bool,
    ) {
        for i in lo..hi {
            if !pass.sweeps(f, i) {
                continue;
            }
            let mut acc_i = P::Acc::default();
            self.list_neighbours(
                f.x,
                i,
                if skip {
                    self.scatter.below[i] as usize
                } else {
                    0
                },
                |j| pass.visits(f, i, j),
                #[inline(always)]
                |j, r_ij, r2| {
                    let g = geometry(kernel, i, j, r_ij, r2);
                    let mut acc_j = P::Acc::default();
                    pass.pair(f, &g, &g.swapped(), &mut acc_i, &mut acc_j);
                    // SAFETY: run_pair_scatter's plan gives the task running
                    // lo..hi, within its phase, the write ranges [i, reach_i] of
                    // its particles alone (crate::plan: seams or two colours; in
                    // a ring, the particles within the ring distance b of
                    // lo..hi); a pass adds to j < i only where it does not write
                    // (PairScatter::visits).
                    unsafe { pass.flush(f, j, &acc_j) };
                },
            );
            // SAFETY: as above; i is in lo..hi.
            unsafe { pass.flush(f, i, &acc_i) };
        }
    }
}

/// The geometry of the pair (i, j) at separation r_ij, |r_ij|² = r2: one kernel
/// evaluation. ∇W = r_ij W'(r)/r, zero for coincident particles since r_ij = 0.
#[inline(always)]
fn geometry<D: Dim, K: Kernel>(kernel: &K, i: usize, j: usize, r_ij: D::V, r2: f64) -> PairGeom<D> {
    let r = r2.sqrt();
    let (w, s) = kernel.w_dw_over_r(r);
    PairGeom {
        i,
        j,
        r_ij,
        r2,
        r,
        w,
        grad_w: r_ij * s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Grid;
    use proptest::prelude::*;
    use std::time::Duration;

    proptest! {
        #[test]
        fn the_swept_work_is_the_running_sum_of_the_swept_entries(
            cells in proptest::collection::vec((0u32..50, any::<bool>()), 0..300)
        ) {
            let n = cells.len();
            let mut start = vec![0u32];
            for &(c, _) in &cells {
                start.push(start.last().unwrap() + c);
            }
            let (mut bits, mut blocks) = (Vec::new(), Vec::new());
            fill_swept(&start, |i| cells[i].1, &mut bits, &mut blocks);
            let w = Work { start: &start, bits: &bits, blocks: &blocks };
            prop_assert_eq!(w.len(), n);
            let mut brute = 0u64;
            for i in 0..=n {
                prop_assert_eq!(w.at(i), brute, "particle {}", i);
                if i < n && cells[i].1 {
                    brute += cells[i].0 as u64;
                }
            }
        }
    }

    fn empty_list() -> CellList<sph_core::D2> {
        let grid = Grid::new(2, [0.0; 3], [1.0, 1.0, 0.0], [false; 3], 0.1).unwrap();
        CellList::new(grid, 0.1, 0.0)
    }

    #[test]
    fn a_phase_of_one_task_leaves_the_second_thread_waiting() {
        // Tasks that sleep need no CPU, so a loaded machine does not change the
        // shares: one 30-ms task on two threads keeps one thread waiting through
        // the phase (half the threads' time), two keep both busy.
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let list = empty_list();
        let nap = || std::thread::sleep(Duration::from_millis(30));
        let t0 = list.scatter_times();
        pool.install(|| list.phase(1, &|_| nap()));
        let t1 = list.scatter_times();
        let one = t1.waiting_since(t0).unwrap();
        assert!(one > 0.45 && one < 0.7, "one task: {one}");
        assert!(t1.busy - t0.busy >= Duration::from_millis(30));
        pool.install(|| list.phase(2, &|_| nap()));
        let two = list.scatter_times().waiting_since(t1).unwrap();
        assert!(two < 0.2, "two tasks: {two}");
        // The copy of a list counts on from its totals; nothing ran since.
        assert_eq!(list.clone().scatter_times(), list.scatter_times());
        assert_eq!(
            list.scatter_times().waiting_since(list.scatter_times()),
            None
        );
    }
}
