//! How a scatter pass over an index range is cut into tasks that never add to
//! one particle at the same time.
//!
//! A scatter pass run from particle i adds to i and to the entries j > i of its
//! Verlet list (never to an entry j < i: [`sph_core::PairScatter::visits`]), so
//! its writes lie in [i, reach_i], reach_i = max(i, largest entry j), which the
//! list build records per particle. The range is cut into parts balanced by list
//! entries. In the first phase each part runs, in parallel with the others, its
//! particles up to the first one whose reach leaves the part: all their writes
//! stay inside the part. The rest of each part, its seam, runs in the second
//! phase; a seam writes in [its first particle, the largest reach in it], and
//! seams whose write ranges overlap run as one task, in order, so the tasks of
//! the second phase are disjoint too. The seams are as short as the reaches near
//! the cuts allow: in a 3D tank sorted by horizontal layers of cells, a floor
//! layer with many wall particles sets the largest index spread of the set, but
//! a cut among the fluid layers above it has a seam of one fluid layer.

use std::ops::Range;

/// Most parts of a parallel scatter pass.
pub(crate) const MAX_PARTS: usize = 64;

/// Fewest particles per part of a parallel scatter pass.
pub(crate) const MIN_PART: usize = 512;

/// The running sum of the work of a list's particles: `at(i)` is the work of
/// particles 0..i, for i ≤ `len()`.
pub(crate) trait Prefix {
    /// Work of particles 0..i.
    fn at(&self, i: usize) -> u64;
    /// Number of particles n.
    fn len(&self) -> usize;
    /// Work of the particles of r.
    fn work(&self, r: Range<usize>) -> u64 {
        self.at(r.end) - self.at(r.start)
    }
    /// The first particle i < n with at(i) ≥ target (n if none).
    fn first_at_least(&self, target: u64) -> usize {
        let (mut lo, mut hi) = (0, self.len());
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if self.at(mid) < target {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        lo
    }
}

/// Entry starts (n + 1 of them): the work of a particle is its list entries.
impl Prefix for [u32] {
    fn at(&self, i: usize) -> u64 {
        self[i] as u64
    }
    fn len(&self) -> usize {
        <[u32]>::len(self) - 1
    }
}

/// The two phases of a parallel scatter pass over particles 0..n.
#[derive(Clone, Debug)]
pub(crate) struct LinearPlan {
    parts: usize,
    /// Part p holds particles cut[p]..cut[p + 1].
    cut: [usize; MAX_PARTS + 1],
    /// Part p's first phase runs cut[p]..seam[p], its seam seam[p]..cut[p + 1].
    seam: [usize; MAX_PARTS],
    groups: usize,
    /// Second-phase task g runs the seams of parts group[g].0..=group[g].1.
    group: [(usize, usize); MAX_PARTS],
}

impl LinearPlan {
    /// The plan for the list whose particles have the running sum of work
    /// `start` and the reach `reach` (n), whose entries lie within `spread` of
    /// their particle, in `parts` parts (2 ≤ parts ≤ [`MAX_PARTS`]).
    pub(crate) fn new(
        start: &(impl Prefix + ?Sized),
        reach: &[u32],
        spread: usize,
        parts: usize,
    ) -> Self {
        Self::with_seam_work(start, reach, spread, parts, 0)
    }

    /// As [`LinearPlan::new`], with the cuts placed for seams of `seam` list
    /// entries each: cut p at p (T + seam)/parts entries of the T in all, so that
    /// every part's first phase holds about the same work when each but the last
    /// gives `seam` of its entries to the second phase.
    pub(crate) fn with_seam_work(
        start: &(impl Prefix + ?Sized),
        reach: &[u32],
        spread: usize,
        parts: usize,
        seam: u64,
    ) -> Self {
        let n = reach.len();
        debug_assert!((2..=MAX_PARTS).contains(&parts) && start.len() == n);
        let mut plan = LinearPlan {
            parts,
            cut: [n; MAX_PARTS + 1],
            seam: [n; MAX_PARTS],
            groups: 0,
            group: [(0, 0); MAX_PARTS],
        };
        plan.cut = cuts(start, parts, seam);
        // The write range of the current second-phase task ends at `top`.
        let mut top = None;
        for p in 0..parts - 1 {
            let (lo, end) = (plan.cut[p], plan.cut[p + 1]);
            // Only the last `spread` particles of a part can reach beyond it.
            let from = lo.max(end.saturating_sub(spread));
            let seam = (from..end)
                .find(|&i| reach[i] as usize >= end)
                .unwrap_or(end);
            plan.seam[p] = seam;
            if seam == end {
                continue;
            }
            let r = reach[seam..end]
                .iter()
                .map(|&r| r as usize)
                .max()
                .unwrap_or(seam);
            match top {
                Some(t) if seam <= t => {
                    plan.group[plan.groups - 1].1 = p;
                    top = Some(t.max(r));
                }
                _ => {
                    plan.group[plan.groups] = (p, p);
                    plan.groups += 1;
                    top = Some(r);
                }
            }
        }
        plan
    }

    /// An estimate of the time of the plan on `threads` threads, with `work(r)`
    /// the work of particle range r: per phase the makespan of its tasks taken in
    /// order, each by the thread that falls idle first (as work stealing runs
    /// them; three equal tasks on two threads take two tasks' time, not 1.5).
    pub(crate) fn cost(&self, threads: usize, work: impl Fn(Range<usize>) -> u64) -> u64 {
        let first = makespan(threads, (0..self.parts).map(|p| work(self.first(p))));
        let second = makespan(
            threads,
            (0..self.groups).map(|g| self.seams(g).map(&work).sum()),
        );
        first + second
    }

    /// The mean work of the seams (0 without seams).
    pub(crate) fn mean_seam(&self, work: impl Fn(Range<usize>) -> u64) -> u64 {
        let seams = (0..self.parts - 1).filter(|&p| self.seam[p] < self.cut[p + 1]);
        let (count, sum) = seams.fold((0u64, 0u64), |(c, s), p| {
            (c + 1, s + work(self.seam[p]..self.cut[p + 1]))
        });
        sum.checked_div(count).unwrap_or(0)
    }

    /// Number of parts (tasks of the first phase).
    pub(crate) fn parts(&self) -> usize {
        self.parts
    }

    /// Number of tasks of the second phase.
    pub(crate) fn groups(&self) -> usize {
        self.groups
    }

    /// The particles of part p that the first phase runs.
    pub(crate) fn first(&self, p: usize) -> Range<usize> {
        self.cut[p]..self.seam[p]
    }

    /// The particle ranges, in order, of second-phase task g.
    pub(crate) fn seams(&self, g: usize) -> impl Iterator<Item = Range<usize>> + '_ {
        let (a, b) = self.group[g];
        (a..=b).map(|p| self.seam[p]..self.cut[p + 1])
    }
}

/// The two-colour plan of a parallel scatter pass: parts balanced by work, the
/// even ones in the first phase and the odd ones in the second, each part whole.
/// Part p writes in [cut[p], the largest reach in it]; where that stays below
/// cut[p + 2] for every p (each part longer than the overhang of the one before
/// it), the parts of one colour never write one particle. No seams: each phase
/// has half the parts, and with twice as many parts as threads, one per thread.
#[derive(Clone, Debug)]
pub(crate) struct ColourPlan {
    parts: usize,
    /// Part p holds particles cut[p]..cut[p + 1].
    cut: [usize; MAX_PARTS + 1],
}

impl ColourPlan {
    /// The plan in `parts` parts (2 ≤ parts ≤ [`MAX_PARTS`]) cut at equal work of
    /// `start`, for the reaches `reach`; `None` where a part's writes would reach
    /// the next part of its colour.
    pub(crate) fn new(start: &(impl Prefix + ?Sized), reach: &[u32], parts: usize) -> Option<Self> {
        let n = reach.len();
        debug_assert!((2..=MAX_PARTS).contains(&parts) && start.len() == n);
        let mut plan = ColourPlan {
            parts,
            cut: [n; MAX_PARTS + 1],
        };
        plan.cut = cuts(start, parts, 0);
        for p in 0..parts {
            let r = plan.part(p);
            let top = reach[r.clone()].iter().map(|&x| x as usize).max();
            if r.is_empty() || top.is_some_and(|t| p + 2 <= parts && t >= plan.cut[p + 2]) {
                return None;
            }
        }
        Some(plan)
    }

    /// Number of parts.
    pub(crate) fn parts(&self) -> usize {
        self.parts
    }

    /// The particles of part p.
    pub(crate) fn part(&self, p: usize) -> Range<usize> {
        self.cut[p]..self.cut[p + 1]
    }

    /// An estimate of the time of the plan on `threads` threads (as
    /// [`LinearPlan::cost`]): the makespans of the even and of the odd parts.
    pub(crate) fn cost(&self, threads: usize, work: impl Fn(Range<usize>) -> u64) -> u64 {
        (0..2)
            .map(|c| {
                makespan(
                    threads,
                    (c..self.parts).step_by(2).map(|p| work(self.part(p))),
                )
            })
            .sum()
    }
}

/// Cuts of `parts` parts of a list with the running sum of work `start`: cut p at
/// p (T + seam)/parts of the T in all (at most T), cut 0 at 0 and the cuts from
/// `parts` on at n.
fn cuts(start: &(impl Prefix + ?Sized), parts: usize, seam: u64) -> [usize; MAX_PARTS + 1] {
    let n = start.len();
    let total = start.at(n);
    let mut cut = [n; MAX_PARTS + 1];
    cut[0] = 0;
    for (p, c) in cut.iter_mut().enumerate().take(parts).skip(1) {
        let target = ((total + seam) * p as u64 / parts as u64).min(total);
        *c = start.first_at_least(target);
    }
    cut
}

/// The time of `tasks` (at most [`MAX_PARTS`]) taken in order, each by the
/// least loaded of `threads` threads.
fn makespan(threads: usize, tasks: impl Iterator<Item = u64>) -> u64 {
    let mut load = [0u64; MAX_PARTS];
    let load = &mut load[..threads.clamp(1, MAX_PARTS)];
    for w in tasks {
        let idle = load.iter_mut().min().expect("at least one thread");
        *idle += w;
    }
    load.iter().copied().max().unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A list of n particles: entry counts, and reaches within `spread`.
    fn lists() -> impl Strategy<Value = (Vec<u32>, Vec<u32>, usize, usize)> {
        (2usize..3000, 1usize..400, 2usize..=MAX_PARTS).prop_flat_map(|(n, spread, parts)| {
            (
                proptest::collection::vec(0u32..40, n),
                proptest::collection::vec(0usize..=spread, n),
                Just(spread),
                Just(parts),
            )
                .prop_map(|(counts, offs, spread, parts)| {
                    let n = counts.len();
                    let mut start = vec![0u32; n + 1];
                    for i in 0..n {
                        start[i + 1] = start[i] + counts[i];
                    }
                    let reach = offs
                        .iter()
                        .enumerate()
                        .map(|(i, o)| (i + o).min(n - 1) as u32)
                        .collect();
                    (start, reach, spread, parts)
                })
        })
    }

    /// Marks the writes [i, reach_i] of every particle of `ranges` as `task`,
    /// failing where another task of the phase already wrote.
    fn claim(owner: &mut [Option<usize>], reach: &[u32], ranges: &[Range<usize>], task: usize) {
        for r in ranges {
            for i in r.clone() {
                for k in i..=reach[i] as usize {
                    match owner[k] {
                        Some(t) if t != task => {
                            panic!("particle {k}: written by tasks {t} and {task} of one phase")
                        }
                        _ => owner[k] = Some(task),
                    }
                }
            }
        }
    }

    proptest! {
        #[test]
        fn the_tasks_of_a_phase_never_write_one_particle((start, reach, spread, parts) in lists()) {
            let n = reach.len();
            let plan = LinearPlan::new(&start[..], &reach, spread, parts);
            let mut runs = vec![0u32; n];
            let mut owner = vec![None; n];
            for p in 0..plan.parts() {
                claim(&mut owner, &reach, &[plan.first(p)], p);
                plan.first(p).for_each(|i| runs[i] += 1);
            }
            let mut owner = vec![None; n];
            for g in 0..plan.groups() {
                let seams: Vec<_> = plan.seams(g).collect();
                claim(&mut owner, &reach, &seams, g);
                seams.iter().flat_map(|r| r.clone()).for_each(|i| runs[i] += 1);
            }
            prop_assert!(runs.iter().all(|&r| r == 1), "every particle runs exactly once");
        }
    }

    proptest! {
        #[test]
        fn the_parts_of_a_colour_never_write_one_particle((start, reach, _spread, parts) in lists()) {
            let n = reach.len();
            let Some(plan) = ColourPlan::new(&start[..], &reach, parts) else {
                // Refused only where a part is empty or overhangs the next of its colour.
                return Ok(());
            };
            let mut runs = vec![0u32; n];
            for c in 0..2 {
                let mut owner = vec![None; n];
                for p in (c..plan.parts()).step_by(2) {
                    claim(&mut owner, &reach, &[plan.part(p)], p);
                    plan.part(p).for_each(|i| runs[i] += 1);
                }
            }
            prop_assert!(runs.iter().all(|&r| r == 1), "every particle runs exactly once");
        }
    }

    #[test]
    fn two_colours_need_no_seams_where_parts_outgrow_the_reach() {
        // 4000 particles of one entry each, reach 100, four parts: two phases of
        // two 1000-particle parts; the seam plan's second phase is extra.
        let (start, reach) = one_entry_each(4000, 100);
        let work = |r: Range<usize>| r.len() as u64;
        let plan = ColourPlan::new(&start[..], &reach, 4).expect("parts longer than the reach");
        assert_eq!(plan.cost(2, work), 2000);
        let fair = LinearPlan::with_seam_work(&start[..], &reach, 100, 4, 100);
        assert!(plan.cost(2, work) < fair.cost(2, work));
        // Parts shorter than the reach: refused.
        let (_, far) = one_entry_each(4000, 1500);
        assert!(ColourPlan::new(&start[..], &far, 4).is_none());
    }

    /// A list of n particles of one entry each, each reaching `reach` particles on.
    fn one_entry_each(n: usize, reach: usize) -> (Vec<u32>, Vec<u32>) {
        let start = (0..=n as u32).collect();
        let reaches = (0..n).map(|i| (i + reach).min(n - 1) as u32).collect();
        (start, reaches)
    }

    #[test]
    fn a_phase_takes_the_time_of_its_busiest_thread() {
        // Three equal tasks on two threads: one thread runs two of them.
        assert_eq!(makespan(2, [10, 10, 10].into_iter()), 20);
        assert_eq!(makespan(3, [10, 10, 10].into_iter()), 10);
        // Taken in order, each by the least loaded thread.
        assert_eq!(makespan(2, [5, 3, 3, 5].into_iter()), 10);
        assert_eq!(makespan(1, [5, 3].into_iter()), 8);
        assert_eq!(makespan(2, std::iter::empty()), 0);
    }

    #[test]
    fn cuts_for_the_seams_even_out_the_first_phases() {
        // 4000 particles of one entry each, reach 100: with cuts at equal entries
        // the last part has no seam and the longest first phase; cuts that allow
        // for the seams give every first phase 925 particles.
        let (start, reach) = one_entry_each(4000, 100);
        let work = |r: Range<usize>| r.len() as u64;
        let even = LinearPlan::new(&start[..], &reach, 100, 4);
        assert_eq!(even.mean_seam(work), 100);
        assert_eq!(even.first(3), 3000..4000);
        let fair = LinearPlan::with_seam_work(&start[..], &reach, 100, 4, 100);
        for p in 0..4 {
            assert_eq!(fair.first(p).len(), 925, "part {p}");
        }
        assert!(fair.cost(2, work) < even.cost(2, work));
    }

    #[test]
    fn short_reaches_near_the_cuts_give_short_seams() {
        // 4000 particles whose reach is 1000 in the first quarter and 10 after, in
        // four parts: the first part is all seam, and its writes reach into the
        // second's seam, which joins its task; the cut at 3000 gets a seam of 10.
        let n = 4000;
        let start: Vec<u32> = (0..=n as u32).collect();
        let reach: Vec<u32> = (0..n)
            .map(|i| (i + if i < 1000 { 1000 } else { 10 }).min(n - 1) as u32)
            .collect();
        let plan = LinearPlan::new(&start[..], &reach, 1000, 4);
        assert_eq!(plan.first(0), 0..0);
        assert_eq!(plan.first(1), 1000..1990);
        assert_eq!(plan.first(2), 2000..2990);
        assert_eq!(plan.first(3), 3000..4000);
        assert_eq!(plan.groups(), 2);
        assert_eq!(plan.seams(0).collect::<Vec<_>>(), vec![0..1000, 1990..2000]);
        assert_eq!(plan.seams(1).collect::<Vec<_>>(), vec![2990..3000]);
    }
}
