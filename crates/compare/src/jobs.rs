//! Running the (scheme, resolution) grid of a comparison: several runs at once, each
//! in its own thread pool, one progress bar for the whole grid, and every outcome a
//! row — a run that blows up or fails to start does not stop the others.

use crate::cases::{Case, Scores};
use crate::resume::RunDir;
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use sph_core::Dim;
use sph_integrators::Integrator;
use sph_scene::{Scene, SchemeSpec};
use sph_solver::{Checkpoint, Diagnostics, Observer, Recorder, Snapshot, Status};
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// One run of the grid: a validated scene (at its resolution) and scheme.
pub struct Job {
    /// Preset or file name of the scheme.
    pub scheme_name: String,
    /// The scheme.
    pub scheme: SchemeSpec,
    /// The scene with its resolution and end time applied.
    pub scene: Scene,
    /// The texts the scene and scheme were read from (after overrides): what
    /// identifies the run when a comparison is resumed.
    pub source: sph_io::RunSource,
}

impl Job {
    /// The estimated amount of work of the run, for the progress bar's ETA and
    /// the order in which the runs start: particles (the domain's volume over
    /// dx^D) × steps (t_end over the acoustic step K_c h / c0) × the
    /// integrator's evaluations per step. Comparable across cases; the time-step
    /// bounds of viscosity or diffusion, where they are tighter, are not counted.
    pub fn work(&self) -> f64 {
        let s = &self.scene;
        let d = s.dimension as f64;
        let kind = self.scheme.integrator;
        let evaluations =
            sph_integrators::AnyIntegrator::<sph_core::D2>::new(kind).evaluations_per_step();
        let courant = self
            .scheme
            .time_step
            .courant
            .unwrap_or(kind.default_courant());
        let volume: f64 = (0..s.dimension)
            .map(|a| match (s.domain.max.get(a), s.domain.min.get(a)) {
                (Some(hi), Some(lo)) => (hi - lo).abs(),
                _ => 1.0,
            })
            .product();
        let c0 = s.fluid.sound_speed.c0();
        volume * s.t_end * c0 * evaluations as f64 / (courant * s.h_over_dx * s.dx.powf(d + 1.0))
    }
}

/// One row of the comparison.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct RunRow {
    /// Scheme name.
    pub scheme: String,
    /// Particle spacing.
    pub dx: f64,
    /// All particles.
    pub particles: usize,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Time steps.
    pub steps: usize,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: usize,
    /// Wall-clock seconds of the time loop.
    pub wall_seconds: f64,
    /// particles × steps / wall seconds.
    pub particle_steps_per_second: f64,
    /// Wall seconds of the time loop per simulated second: the cost of the
    /// scheme at the flow's own time scale (schemes' time steps differ 3 ×, so
    /// particle-steps per second alone does not compare them). 0 when nothing
    /// was simulated.
    #[serde(default)]
    pub wall_seconds_per_simulated_second: f64,
    /// Threads the run used.
    pub threads: usize,
    /// `ok`, `unstable`, `interrupted` or `error`.
    pub status: String,
    /// Why, when not ok.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// Simulated time reached.
    pub t_reached: f64,
    /// (m_end + m_lost − m_0)/m_0 (the lost particles' mass counts as kept).
    pub mass_drift: f64,
    /// Fluid particles taken out after leaving the domain through an open side,
    /// or as spray out of the density band.
    pub lost_particles: usize,
    /// How many of `lost_particles` were spray out of the density band.
    pub lost_out_of_band: usize,
    /// Accuracy figures, energy error and noise index.
    #[serde(flatten)]
    pub scores: Scores,
    /// Share of the time loop per phase (neighbours, walls, renormalisation,
    /// shifting, pairs).
    pub cost_share: BTreeMap<String, f64>,
    /// Share of a step's cost per optional term of the scheme (`density_diffusion`,
    /// `shifting`, `riemann`, ...), by knock-out ([`time_terms`]; empty unless the
    /// comparison timed them).
    pub term_share: BTreeMap<String, f64>,
}

impl RunRow {
    /// Whether the run reached its end time.
    pub fn ok(&self) -> bool {
        self.status == "ok"
    }

    /// The figures of a finished (or stopped) run: sizes, steps, speed, cost per
    /// simulated second from `t_start` (the checkpoint's time when resumed),
    /// status, mass and the split of the time loop.
    fn record(&mut self, r: &sph_solver::RunReport, t_start: f64) {
        let o = &r.outcome;
        self.particles = r.particles.0;
        self.fluid_particles = r.particles.1;
        self.steps = o.steps;
        self.rhs_evaluations = r.evaluations;
        self.wall_seconds = o.wall_seconds;
        if o.wall_seconds > 0.0 {
            self.particle_steps_per_second = (r.particles.0 * o.steps) as f64 / o.wall_seconds;
        }
        if o.t > t_start {
            self.wall_seconds_per_simulated_second = o.wall_seconds / (o.t - t_start);
        }
        self.status = match o.status {
            Status::Ok => "ok",
            Status::Unstable => "unstable",
            Status::Interrupted => "interrupted",
        }
        .into();
        self.reason = o.reason.clone();
        self.t_reached = o.t;
        self.mass_drift = o.mass_drift();
        self.lost_particles = o.lost.particles;
        self.lost_out_of_band = o.lost.out_of_band;
        let tm = &r.timers;
        let phases = [
            ("neighbours", tm.neighbours),
            ("walls", tm.walls),
            ("renormalisation", tm.renormalisation),
            ("shifting", tm.shifting),
            ("pairs", tm.pairs),
            ("flow_bound", tm.flow_bound),
        ];
        for (name, d) in phases {
            if o.wall_seconds > 0.0 && !d.is_zero() {
                self.cost_share
                    .insert(name.into(), d.as_secs_f64() / o.wall_seconds);
            }
        }
    }

    /// A figure of the row by name (a metric, `energy_error` or `noise_index`).
    pub fn figure(&self, name: &str) -> Option<f64> {
        match name {
            "energy_error" => self.scores.energy_error,
            "noise_index" => self.scores.noise_index,
            _ => self.scores.metrics.get(name).copied(),
        }
    }
}

/// Records the run and publishes its progress (fraction of t_end, in 1/1000);
/// keeps its checkpoints in its run folder when the comparison keeps them.
struct Tracker<'a> {
    rec: Recorder,
    t_end: f64,
    progress: &'a AtomicU64,
    keep: Option<(&'a RunDir, &'a sph_io::RunSource)>,
}

impl<D: Dim> Observer<D> for Tracker<'_> {
    fn diagnostics(&mut self, d: &Diagnostics) -> std::io::Result<()> {
        Observer::<D>::diagnostics(&mut self.rec, d)
    }
    fn snapshot(&mut self, t: f64, s: &Snapshot<'_, D>) -> std::io::Result<()> {
        Observer::<D>::snapshot(&mut self.rec, t, s)
    }
    fn progress(&mut self, t: f64, _steps: usize) {
        let f = (t / self.t_end * 1000.0).clamp(0.0, 1000.0) as u64;
        self.progress.store(f, Ordering::Relaxed);
    }
    fn checkpoint(&mut self, ck: &Checkpoint) -> std::io::Result<()> {
        match self.keep {
            Some((dir, source)) => dir.save_checkpoint(ck, source, &self.rec),
            None => Ok(()),
        }
    }
}

/// Runs `job` (or keeps its finished row, or goes on from its checkpoint, when
/// `keep` holds them) and scores it.
fn run_one(
    case: &Case,
    job: &Job,
    threads: usize,
    stop: Arc<AtomicBool>,
    p: &AtomicU64,
    keep: Option<&RunDir>,
) -> RunRow {
    if let Some(row) = keep.and_then(|k| k.finished(job)) {
        p.store(1000, Ordering::Relaxed);
        return row;
    }
    let resumed = keep.and_then(|k| k.checkpoint(job));
    let mut row = RunRow {
        scheme: job.scheme_name.clone(),
        dx: job.scene.dx,
        particles: 0,
        fluid_particles: 0,
        steps: 0,
        rhs_evaluations: 0,
        wall_seconds: 0.0,
        particle_steps_per_second: 0.0,
        wall_seconds_per_simulated_second: 0.0,
        threads,
        status: "error".into(),
        reason: None,
        t_reached: 0.0,
        mass_drift: 0.0,
        lost_particles: 0,
        lost_out_of_band: 0,
        scores: Scores::default(),
        cost_share: BTreeMap::new(),
        term_share: BTreeMap::new(),
    };
    let t_start = resumed.as_ref().map_or(0.0, |(f, _)| f.checkpoint.time());
    let (checkpoint, rec) = match resumed {
        Some((file, rec)) => (Some(file.checkpoint), rec),
        None => (None, case.recorder()),
    };
    let mut tracker = Tracker {
        rec,
        t_end: job.scene.t_end,
        progress: p,
        keep: keep.map(|k| (k, &job.source)),
    };
    let opts = sph_solver::RunOptions {
        stop,
        checkpoint_every: keep.map(|_| {
            let s = &job.scene;
            s.snapshot_interval.unwrap_or(s.output_interval)
        }),
        resume: checkpoint.as_ref(),
    };
    let pool = match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(p) => p,
        Err(e) => {
            row.reason = Some(format!("thread pool: {e}"));
            return row;
        }
    };
    let result =
        pool.install(|| sph_solver::run_scene_with(&job.scene, &job.scheme, &opts, &mut tracker));
    p.store(1000, Ordering::Relaxed);
    let r = match result {
        Ok(r) => r,
        Err(e) => {
            row.reason = Some(e);
            return row;
        }
    };
    row.record(&r, t_start);
    row.scores = case.score(&job.scene, &tracker.rec);
    if let Some(k) = keep.filter(|_| r.outcome.status != Status::Interrupted) {
        if let Err(e) = k.save_row(job, &row) {
            eprintln!("warning: keeping the row of {}: {e}", job.scheme_name);
        }
    }
    row
}

/// Fills each finished row's per-term cost share by knock-out timings of its job
/// (`sph_bench::term_costs`), one job at a time on `threads` threads, so that the
/// timings do not share the cores with each other; stops early when `stop` is set.
/// Rows that did not finish are skipped: their scheme may blow up within the
/// timed steps, which the timings do not watch for.
/// A progress bar of its own shows the timings (the last phase of a comparison).
pub fn time_terms(
    jobs: &[Job],
    rows: &mut [RunRow],
    threads: usize,
    stop: &AtomicBool,
    show_progress: bool,
) {
    let Ok(pool) = rayon::ThreadPoolBuilder::new().num_threads(threads).build() else {
        return;
    };
    let todo = rows.iter().filter(|r| r.ok()).count() as u64;
    let bar = if show_progress && todo > 0 {
        let b = ProgressBar::new(todo);
        b.set_style(
            ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] knock-out timing of the terms {wide_bar} {pos}/{len} ETA {eta}\n{msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b.enable_steady_tick(Duration::from_millis(200));
        b
    } else {
        ProgressBar::hidden()
    };
    for (job, row) in jobs.iter().zip(rows.iter_mut()) {
        if stop.load(Ordering::Relaxed) {
            break;
        }
        if !row.ok() {
            continue;
        }
        bar.set_message(format!(
            "{} dx={}",
            job.scheme_name,
            crate::report::Dx(job.scene.dx)
        ));
        if let Ok(t) = pool.install(|| {
            sph_bench::term_costs(&job.scene, &job.scheme, TERM_TIMING_SECONDS, 5, threads)
        }) {
            row.term_share = t;
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
}

/// Length of one knock-out timing for the per-term cost share.
const TERM_TIMING_SECONDS: f64 = 0.15;

/// Runs every job, `parallel` at a time with `threads` threads each, and returns the
/// rows in job order. `stop` ends every run cleanly (their rows say `interrupted`).
pub fn run_all(
    case: &Case,
    jobs: &[Job],
    parallel: usize,
    threads: usize,
    stop: Arc<AtomicBool>,
    show_progress: bool,
) -> Vec<RunRow> {
    run_all_kept(case, jobs, parallel, threads, stop, show_progress, None)
}

/// [`run_all`], keeping each run's checkpoints and finished row in a folder of
/// `runs` ([`RunDir`]): what is there from an earlier call with the same jobs is
/// kept (finished runs) or gone on from (interrupted ones).
pub fn run_all_kept(
    case: &Case,
    jobs: &[Job],
    parallel: usize,
    threads: usize,
    stop: Arc<AtomicBool>,
    show_progress: bool,
    runs: Option<&std::path::Path>,
) -> Vec<RunRow> {
    let grid: Vec<(&Case, &Job)> = jobs.iter().map(|j| (case, j)).collect();
    run_cases(&grid, parallel, threads, stop, show_progress, runs)
}

/// Runs the jobs of several cases as one grid, each job scored by its own case,
/// `parallel` at a time with `threads` threads each, keeping them in `runs` as
/// [`run_all_kept`] does; the rows in the order of `grid`. The runs start
/// longest first (by [`Job::work`]), so that the last one to finish is a short
/// one and no core waits long on it.
pub fn run_cases(
    grid: &[(&Case, &Job)],
    parallel: usize,
    threads: usize,
    stop: Arc<AtomicBool>,
    show_progress: bool,
    runs: Option<&std::path::Path>,
) -> Vec<RunRow> {
    let dirs: Vec<Option<RunDir>> = grid
        .iter()
        .map(|(_, j)| runs.map(|r| RunDir::new(r, j)))
        .collect();
    let n = grid.len();
    let work: Vec<f64> = grid.iter().map(|(_, j)| j.work()).collect();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| work[b].total_cmp(&work[a]));
    let watch = Watch {
        progress: (0..n).map(|_| AtomicU64::new(0)).collect(),
        running: (0..n).map(|_| AtomicBool::new(false)).collect(),
        done: AtomicUsize::new(0),
    };
    let rows: Mutex<Vec<Option<RunRow>>> = Mutex::new(vec![None; n]);
    let next = AtomicUsize::new(0);
    let bar = grid_bar(show_progress);
    std::thread::scope(|s| {
        for _ in 0..parallel.clamp(1, n.max(1)) {
            s.spawn(|| {
                while let Some(&k) = order.get(next.fetch_add(1, Ordering::Relaxed)) {
                    watch.running[k].store(true, Ordering::Relaxed);
                    let keep = dirs[k].as_ref();
                    let (case, job) = grid[k];
                    let p = &watch.progress[k];
                    let row = run_one(case, job, threads, stop.clone(), p, keep);
                    watch.running[k].store(false, Ordering::Relaxed);
                    if let Ok(mut r) = rows.lock() {
                        r[k] = Some(row);
                    }
                    watch.done.fetch_add(1, Ordering::Relaxed);
                }
            });
        }
        watch.show(&bar, grid, &work);
    });
    bar.finish_and_clear();
    rows.into_inner()
        .unwrap_or_default()
        .into_iter()
        .flatten()
        .collect()
}

/// The grid's progress bar (hidden unless `show`).
fn grid_bar(show: bool) -> ProgressBar {
    if !show {
        return ProgressBar::hidden();
    }
    let b = ProgressBar::new(1_000_000);
    b.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {wide_bar} {percent}% ETA {eta}\n{msg}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    b
}

/// What the runs of a grid report while they go: each run's progress in 1/1000
/// of its end time, whether it is running, and how many are done.
struct Watch {
    progress: Vec<AtomicU64>,
    running: Vec<AtomicBool>,
    done: AtomicUsize,
}

impl Watch {
    /// Updates `bar` every 200 ms until every run is done. A run's progress is
    /// weighed by its share of the grid's `work`, so the ETA follows the work
    /// left.
    fn show(&self, bar: &ProgressBar, grid: &[(&Case, &Job)], work: &[f64]) {
        let n = grid.len();
        let total: f64 = work.iter().sum::<f64>().max(f64::MIN_POSITIVE);
        while self.done.load(Ordering::Relaxed) < n {
            let pos: f64 = self
                .progress
                .iter()
                .zip(work)
                .map(|(p, w)| p.load(Ordering::Relaxed) as f64 * w / total)
                .sum();
            bar.set_position((pos * 1000.0) as u64);
            let now: Vec<String> = (0..n)
                .filter(|&k| self.running[k].load(Ordering::Relaxed))
                .map(|k| {
                    format!(
                        "{} dx={} {:.0}%",
                        grid[k].1.scheme_name,
                        crate::report::Dx(grid[k].1.scene.dx),
                        self.progress[k].load(Ordering::Relaxed) as f64 / 10.0
                    )
                })
                .collect();
            bar.set_message(format!(
                "{}/{n} runs done; running: {}",
                self.done.load(Ordering::Relaxed),
                now.join(", ")
            ));
            std::thread::sleep(Duration::from_millis(200));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn job(scheme: &str, dx: f64) -> Job {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let text = std::fs::read_to_string(root.join("validation/dambreak/scene.ron")).unwrap();
        let set = [("dx".to_string(), dx.to_string())];
        let scene = sph_scene::parse_scene("scene.ron", &text, &set).unwrap().0;
        let text = std::fs::read_to_string(root.join(format!("schemes/{scheme}.ron"))).unwrap();
        let scheme_spec = sph_scene::parse_scheme(scheme, &text, &[]).unwrap().0;
        Job {
            scheme_name: scheme.into(),
            scheme: scheme_spec,
            scene,
            source: Default::default(),
        }
    }

    #[test]
    fn the_work_of_a_run_follows_its_particles_steps_and_evaluations() {
        // 2D: half the spacing, four times the particles and twice the steps.
        assert_relative_eq!(
            job("molteni", 0.02).work() / job("molteni", 0.04).work(),
            8.0,
            max_relative = 1e-12
        );
        // RK4 (δ-SPH): four evaluations a step at K_c = 1.3, against one at 0.25.
        assert_relative_eq!(
            job("delta-sph", 0.04).work() / job("molteni", 0.04).work(),
            (4.0 / 1.3) / (1.0 / 0.25),
            max_relative = 1e-12
        );
    }
}
