//! The benchmark of `sph bench`: a preset simulation warmed up, then timed under
//! each thread count, in rounds that alternate the counts.

use crate::host_reference::{HostLoops, Shape};
use crate::{memory, steal};
use sph_scene::{Scene, SchemeSpec};
use sph_solver::Stepper;

/// Throughput of a fixed number of steps.
#[derive(Clone, Debug, serde::Serialize)]
pub struct BenchResult {
    /// All particles.
    pub particles: usize,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Timed steps.
    pub steps: usize,
    /// Right-hand-side evaluations in the timed steps.
    pub rhs_evaluations: usize,
    /// Neighbour-list builds in the timed steps.
    pub neighbour_builds: usize,
    /// Mean Verlet-list entries per particle (neighbours within the support plus skin).
    pub mean_list_entries: f64,
    /// Entries of the last list that one fused pair pass reads: the fluid
    /// particles' entries, past the neighbours below that a full list leads
    /// with ([`sph_neighbours::CellList::scatter_entries`]).
    pub pair_pass_entries: f64,
    /// The plan of the scatter pair pass over the last list
    /// (`sph_neighbours::ScatterSummary::kind`: serial, seams, two colours, ring).
    pub scatter_plan: String,
    /// Tasks of the first phase of the scatter pair pass over the last list (1: serial).
    pub scatter_first_phase_tasks: usize,
    /// Tasks of its second phase (the seams between the first phase's parts).
    pub scatter_second_phase_tasks: usize,
    /// The speedup its plan is estimated to give over one thread, list entries
    /// taken as the work (`sph_neighbours::ScatterSummary`).
    pub scatter_modelled_speedup: f64,
    /// The share of the threads' time in the parallel phases of the scatter
    /// pair pass that no task ran on them (`sph_neighbours::ScatterTimes`):
    /// waiting for a slower task or for a worker to wake, the loss the plan's
    /// estimated speedup does not see (`None` on one thread).
    pub scatter_wait_fraction: Option<f64>,
    /// Simulated time at the end of the timed steps.
    pub simulated_time: f64,
    /// Simulated time advanced during the timed steps.
    pub simulated_span: f64,
    /// Seconds of the timed steps.
    pub seconds: f64,
    /// particles × steps / seconds.
    pub particle_steps_per_second: f64,
    /// Right-hand-side evaluations per second.
    pub rhs_evaluations_per_second: f64,
    /// Seconds in neighbour search and reordering.
    pub neighbours_seconds: f64,
    /// Seconds in the wall pre-pass.
    pub walls_seconds: f64,
    /// Seconds in the renormalisation pre-pass.
    pub renormalisation_seconds: f64,
    /// Seconds in the free-surface detection and shifting pre-passes.
    pub shifting_seconds: f64,
    /// Seconds in the fused pair pass.
    pub pairs_seconds: f64,
    /// Nanoseconds of the fused pair pass per list entry it visits: its
    /// seconds over RHS evaluations × the entries of the last list the pass
    /// reads (the fluid particles' entries, past the neighbours below that a
    /// full list leads with), the cost of one pair evaluation (an entry
    /// serves both particles of the pair).
    pub ns_per_pair_evaluation: f64,
    /// Seconds in the pair sweep of the flow-dependent time-step bound (δ-LES).
    pub flow_bound_seconds: f64,
    /// Seconds outside the timed stages: time-step bound, integrator updates, EOS.
    pub other_seconds: f64,
    /// Peak resident memory of the simulation in its time loop, per particle
    /// (bytes): the process's high-water mark over the warm-up and timed steps
    /// (reset after the build) minus its resident size before the build (`None`
    /// where the OS does not report it).
    pub peak_bytes_per_particle: Option<f64>,
    /// The simulation's data per particle (bytes): the process's anonymous
    /// resident memory after the timed steps minus before the build, without the
    /// executable's pages that the peak counts. The time loop does not allocate,
    /// so these are the arrays of the loop; memory the set-up freed but the
    /// allocator kept counts too, so it is an upper bound.
    pub data_bytes_per_particle: Option<f64>,
    /// The share of the timed threads' wall time that the host of a virtual
    /// machine ran something else on their CPUs ([`steal`]; `None` where the OS
    /// does not report it): above a few per cent the timing measures the host's
    /// load too.
    pub steal_fraction: Option<f64>,
    /// Rounds timed ([`crate::bench_scene_rounds`]); this result is the median one.
    pub rounds: usize,
    /// Particle-steps per second of every round, in the order they ran.
    pub round_particle_steps_per_second: Vec<f64>,
    /// Simulated time at the start of every round, in the order they ran.
    pub round_start_times: Vec<f64>,
    /// Seconds per step of the host's reference loop ([`crate::host_reference`]:
    /// the gather, [`REFERENCE_ITEMS`] items) on this count's pool in every round,
    /// in the order they ran: the mean of a timing right before the round's steps
    /// and one right after. Empty unless the benchmark was asked for it.
    pub round_reference_seconds: Vec<f64>,
}

/// Items of the reference loop: about the particles of the dam break at 10⁴.
pub const REFERENCE_ITEMS: usize = 11_000;
/// Steps of the reference loop on each side of a timing (about 30 ms on one
/// thread of the AMD EPYC host).
const REFERENCE_STEPS: usize = 2;
/// The reference loop's shape.
const REFERENCE_SHAPE: Shape = Shape::Gather { divide: true };

/// Warms a scene up to simulated time `warmup` (so that the flow, and with it the
/// neighbour-list rebuild rate, is developed), then times `steps` steps under each
/// thread count in turn, without output.
pub fn bench_scene(
    scene: &Scene,
    scheme: &SchemeSpec,
    warmup: f64,
    steps: usize,
    threads: &[usize],
) -> Result<Vec<(usize, BenchResult)>, String> {
    bench_scene_rounds(scene, scheme, warmup, steps, threads, 1, false)
}

/// [`bench_scene`] in `rounds` rounds that alternate the thread counts, every
/// other round in reverse (1, 2, then 2, 1, 1, 2, ... for `threads = [1, 2]`), so
/// that every count sees the machine over the same span and, as often first as
/// last, the same stage of a developing flow; each count's result is its median
/// round ([`BenchResult::round_particle_steps_per_second`] and
/// [`BenchResult::round_start_times`] list them all). With `reference`, each
/// timing is bracketed by timings of the host's reference loop on the same pool
/// ([`crate::host_reference`], [`BenchResult::round_reference_seconds`]).
pub fn bench_scene_rounds(
    scene: &Scene,
    scheme: &SchemeSpec,
    warmup: f64,
    steps: usize,
    threads: &[usize],
    rounds: usize,
    reference: bool,
) -> Result<Vec<(usize, BenchResult)>, String> {
    // Allocated and touched before the memory baseline, so that the figures per
    // particle do not count it.
    let mut loops = reference.then(|| HostLoops::new(REFERENCE_ITEMS));
    let base = Base {
        resident: memory::resident(),
        anonymous: memory::anonymous(),
    };
    let mut run = sph_solver::preset_stepper(scene, scheme)?;
    // The peak of the time loop: the simulation's arrays and what the loop
    // allocates, not the transient buffers of the particle generation.
    memory::reset_peak();
    run.prime();
    while run.time() < warmup {
        run.step();
    }
    let pools = crate::host_reference::pools(threads)?;
    let mut all: Vec<Vec<BenchResult>> = vec![Vec::new(); threads.len()];
    for round in 0..rounds.max(1) {
        // Every other round runs the counts in reverse (1, 2, then 2, 1, ...):
        // the steps of a flow that develops cost more as it goes, and a fixed
        // order would give them to the last count every round.
        for k in round_order(threads.len(), round) {
            let before = loops
                .as_mut()
                .map(|l| l.time(&pools[k], REFERENCE_SHAPE, REFERENCE_STEPS));
            let mut row = time_steps(run.as_mut(), &pools[k], threads[k], steps, base);
            if let (Some(l), Some(b)) = (loops.as_mut(), before) {
                let after = l.time(&pools[k], REFERENCE_SHAPE, REFERENCE_STEPS);
                row.round_reference_seconds = vec![0.5 * (b + after)];
            }
            all[k].push(row);
        }
    }
    Ok(threads
        .iter()
        .zip(all)
        .map(|(&t, rows)| (t, median_round(rows)))
        .collect())
}

/// The process's memory before the build.
#[derive(Copy, Clone)]
struct Base {
    resident: Option<u64>,
    anonymous: Option<u64>,
}

/// One timing: `steps` steps on `pool` (of `t` threads).
fn time_steps(
    run: &mut dyn Stepper,
    pool: &rayon::ThreadPool,
    t: usize,
    steps: usize,
    base: Base,
) -> BenchResult {
    run.reset_timers();
    let sim_t0 = run.time();
    let e0 = run.evaluations();
    let b0 = run.neighbour_builds();
    let stolen0 = steal::stolen_seconds();
    let scatter0 = run.scatter_times();
    let t0 = std::time::Instant::now();
    pool.install(|| {
        for _ in 0..steps {
            run.step();
        }
    });
    let seconds = t0.elapsed().as_secs_f64();
    let steal_fraction = stolen0
        .zip(steal::stolen_seconds())
        .map(|(a, b)| steal::fraction(a, b, t, seconds));
    let plan = pool.install(|| run.scatter_summary());
    let evals = run.evaluations() - e0;
    let n = run.len();
    let tm = &run.timers();
    let staged =
        tm.neighbours + tm.walls + tm.renormalisation + tm.shifting + tm.pairs + tm.flow_bound;
    let per_particle = |b: Option<u64>, now: Option<u64>| {
        b.zip(now)
            .map(|(b, p)| p.saturating_sub(b) as f64 / n as f64)
    };
    let particle_steps_per_second = n as f64 * steps as f64 / seconds;
    BenchResult {
        particles: n,
        fluid_particles: run.fluid_len(),
        steps,
        rhs_evaluations: evals,
        neighbour_builds: run.neighbour_builds() - b0,
        mean_list_entries: run.list_len() as f64 / n as f64,
        pair_pass_entries: run.scatter_entries() as f64,
        scatter_plan: plan.map_or("serial", |p| p.kind).to_string(),
        scatter_first_phase_tasks: plan.map_or(1, |p| p.first_phase_tasks),
        scatter_second_phase_tasks: plan.map_or(0, |p| p.second_phase_tasks),
        scatter_modelled_speedup: plan.map_or(1.0, |p| p.modelled_speedup),
        scatter_wait_fraction: run.scatter_times().waiting_since(scatter0),
        seconds,
        particle_steps_per_second,
        rhs_evaluations_per_second: evals as f64 / seconds,
        neighbours_seconds: tm.neighbours.as_secs_f64(),
        walls_seconds: tm.walls.as_secs_f64(),
        renormalisation_seconds: tm.renormalisation.as_secs_f64(),
        shifting_seconds: tm.shifting.as_secs_f64(),
        pairs_seconds: tm.pairs.as_secs_f64(),
        ns_per_pair_evaluation: 1e9 * tm.pairs.as_secs_f64()
            / (evals as f64 * run.scatter_entries() as f64).max(1.0),
        flow_bound_seconds: tm.flow_bound.as_secs_f64(),
        other_seconds: (seconds - staged.as_secs_f64()).max(0.0),
        peak_bytes_per_particle: per_particle(base.resident, memory::peak()),
        data_bytes_per_particle: per_particle(base.anonymous, memory::anonymous()),
        steal_fraction,
        rounds: 1,
        round_particle_steps_per_second: vec![particle_steps_per_second],
        round_start_times: vec![sim_t0],
        round_reference_seconds: Vec::new(),
        simulated_time: run.time(),
        simulated_span: run.time() - sim_t0,
    }
}

/// The order of the thread counts in round `round`: as given in even rounds,
/// reversed in odd ones, so that over two rounds each count runs as often first
/// as last.
fn round_order(counts: usize, round: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..counts).collect();
    if round % 2 == 1 {
        order.reverse();
    }
    order
}

/// The round of median particle-steps/s (the lower of the two middle ones for an
/// even count), with every round's figure beside it.
fn median_round(mut rows: Vec<BenchResult>) -> BenchResult {
    let figures: Vec<f64> = rows.iter().map(|r| r.particle_steps_per_second).collect();
    let starts: Vec<f64> = rows
        .iter()
        .flat_map(|r| r.round_start_times.clone())
        .collect();
    let reference: Vec<f64> = rows
        .iter()
        .flat_map(|r| r.round_reference_seconds.clone())
        .collect();
    let mut order: Vec<usize> = (0..rows.len()).collect();
    order.sort_by(|&a, &b| figures[a].total_cmp(&figures[b]));
    let mut r = rows.swap_remove(order[(order.len() - 1) / 2]);
    r.rounds = figures.len();
    r.round_particle_steps_per_second = figures;
    r.round_start_times = starts;
    r.round_reference_seconds = reference;
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(x: f64) -> BenchResult {
        BenchResult {
            particles: 1,
            fluid_particles: 1,
            steps: 1,
            rhs_evaluations: 1,
            neighbour_builds: 0,
            mean_list_entries: 0.0,
            pair_pass_entries: 0.0,
            scatter_plan: "serial".into(),
            scatter_first_phase_tasks: 1,
            scatter_second_phase_tasks: 0,
            scatter_modelled_speedup: 1.0,
            scatter_wait_fraction: None,
            simulated_time: 0.0,
            simulated_span: 0.0,
            seconds: 1.0 / x,
            particle_steps_per_second: x,
            rhs_evaluations_per_second: x,
            neighbours_seconds: 0.0,
            walls_seconds: 0.0,
            renormalisation_seconds: 0.0,
            shifting_seconds: 0.0,
            pairs_seconds: 0.0,
            ns_per_pair_evaluation: 0.0,
            flow_bound_seconds: 0.0,
            other_seconds: 0.0,
            peak_bytes_per_particle: None,
            data_bytes_per_particle: None,
            steal_fraction: None,
            rounds: 1,
            round_particle_steps_per_second: vec![x],
            round_start_times: vec![0.0],
            round_reference_seconds: vec![1.0 / x],
        }
    }

    #[test]
    fn the_median_round_is_reported_with_every_round() {
        let r = median_round([5.0, 1.0, 4.0, 2.0, 3.0].map(row).to_vec());
        assert_eq!(r.particle_steps_per_second, 3.0);
        assert_eq!(r.seconds, 1.0 / 3.0);
        assert_eq!(r.rounds, 5);
        assert_eq!(
            r.round_particle_steps_per_second,
            vec![5.0, 1.0, 4.0, 2.0, 3.0]
        );
        // The reference timings stay with their rounds, in order.
        assert_eq!(
            r.round_reference_seconds,
            [5.0, 1.0, 4.0, 2.0, 3.0].map(|x| 1.0 / x).to_vec()
        );
        // Even count: the lower middle.
        assert_eq!(
            median_round([4.0, 1.0, 3.0, 2.0].map(row).to_vec()).particle_steps_per_second,
            2.0
        );
        assert_eq!(median_round(vec![row(7.0)]).rounds, 1);
    }

    #[test]
    fn every_other_round_reverses_the_counts() {
        let runs: Vec<usize> = (0..4).flat_map(|r| round_order(3, r)).collect();
        assert_eq!(runs, [0, 1, 2, 2, 1, 0, 0, 1, 2, 2, 1, 0]);
        // Over two rounds every count's mean position is the same.
        for k in 0..3 {
            let at: usize = (0..6).filter(|&i| runs[i] == k).sum();
            assert_eq!(at, 5, "count {k}");
        }
    }
}
