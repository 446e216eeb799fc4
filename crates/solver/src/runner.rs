//! The time loop: adaptive time step, output schedule, instability detection and
//! clean stops on interruption.

use crate::checkpoint::{Checkpoint, CheckpointMeta, Progress};
use crate::lost::Lost;
use crate::probes::{diagnostics, particle_energy, Diagnostics, ProbeSet};
use crate::simulation::Simulation;
use rayon::prelude::*;
use sph_core::{Dim, Kind, Shaped, State, System, Vector, D2, D3};
use sph_integrators::Integrator;
use sph_kernels::Kernel;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Coefficients of the adaptive time step Δt = min(Δt_c, Δt_a, term bounds).
#[derive(Copy, Clone, Debug, serde::Serialize)]
pub struct TimeStep {
    /// K_c of Δt_c = K_c h/c0.
    pub courant: f64,
    /// K_a of Δt_a = K_a min √(h/|a_i|).
    pub k_a: f64,
    /// A fixed step (overrides the adaptive one).
    pub fixed: Option<f64>,
    /// Factor on the adaptive step, after every bound.
    pub scale: f64,
}

/// How a run ended.
#[derive(Copy, Clone, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Reached the end time.
    Ok,
    /// Stopped on a NaN, an out-of-band density, a particle that left the
    /// domain through a wall, or too many lost particles.
    Unstable,
    /// Stopped by the user (Ctrl-C).
    Interrupted,
}

/// What the time loop reports to its outputs.
pub trait Observer<D: Dim> {
    /// A row of global diagnostics (every output interval).
    fn diagnostics(&mut self, d: &Diagnostics) -> std::io::Result<()>;
    /// A particle snapshot (every snapshot interval, and the last good state on failure).
    fn snapshot(&mut self, t: f64, s: &Snapshot<'_, D>) -> std::io::Result<()>;
    /// Progress: current time (called every few steps).
    fn progress(&mut self, _t: f64, _steps: usize) {}
    /// The run's whole state, when [`RunSettings::checkpoint_every`] is set: at
    /// every interval and at a clean stop (see [`run_from`]). The default keeps
    /// nothing.
    fn checkpoint(&mut self, _ck: &Checkpoint) -> std::io::Result<()> {
        Ok(())
    }
}

/// An observer of runs in two and three dimensions, taken by [`crate::run_scene`]
/// as a trait object: the time loop of every dimension and kernel is then
/// compiled once, in this crate, whatever observer calls it (each observer type
/// would otherwise instantiate the whole solver again in its own crate). The
/// observer is called at output times only, so the indirection costs nothing
/// measurable. Every `Observer<D2> + Observer<D3>` is one.
pub trait SceneObserver: Observer<D2> + Observer<D3> {}

impl<T: Observer<D2> + Observer<D3>> SceneObserver for T {}

/// Read-only view of the particles for output.
pub struct Snapshot<'a, D: Dim> {
    /// Fields.
    pub state: &'a State<D>,
    /// Kinds.
    pub kind: &'a [Kind],
    /// Original indices.
    pub id: &'a [u32],
    /// Smallest eigenvalue of the renormalisation matrix, when computed.
    pub lambda: &'a [f64],
    /// Free-surface flags, when detected.
    pub free_surface: &'a [bool],
}

/// Settings of the time loop.
#[derive(Clone, Debug)]
pub struct RunSettings {
    /// End time.
    pub t_end: f64,
    /// Interval of diagnostics rows.
    pub output_interval: f64,
    /// Interval of particle snapshots.
    pub snapshot_interval: f64,
    /// Time-step control (the terms' own bounds come from the simulation:
    /// [`Simulation::term_dt_bound`]).
    pub time_step: TimeStep,
    /// Smoothing length.
    pub h: f64,
    /// Reference sound speed.
    pub c0: f64,
    /// Reference density ρ0 and allowed band.
    pub rho0: f64,
    /// Fractional density band.
    pub density_band: f64,
    /// Fraction of a full kernel support below which a particle out of the
    /// band is spray, taken out instead of stopping the run (see
    /// [`crate::lost`]); 0: never.
    pub spray_fraction: f64,
    /// Initial particle spacing Δx (the full support holds its volume over Δx^d).
    pub dx: f64,
    /// Density re-initialisation (with its period in steps), if any.
    pub density_filter: Option<sph_diffusion::DensityFilter>,
    /// Set from another thread to stop the run cleanly.
    pub stop: Arc<AtomicBool>,
    /// Simulated seconds between checkpoints given to the observer
    /// ([`Observer::checkpoint`]), and one at every clean stop; `None`: none.
    pub checkpoint_every: Option<f64>,
}

/// The result of a run.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Outcome {
    /// How it ended.
    pub status: Status,
    /// Why, when not ok.
    pub reason: Option<String>,
    /// Steps taken.
    pub steps: usize,
    /// Simulated time reached.
    pub t: f64,
    /// Wall-clock seconds of the time loop.
    pub wall_seconds: f64,
    /// Fluid mass in the domain at the start and at the end.
    pub mass: (f64, f64),
    /// The fluid particles taken out of the run (see [`crate::lost`]).
    pub lost: Lost,
    /// Smallest and largest step used.
    pub dt_range: (f64, f64),
    /// Checkpoints taken in this part of the run, and the wall-clock seconds
    /// they took (the state's copy and the observer's write).
    pub checkpoints: (usize, f64),
}

impl Outcome {
    /// (m_end + m_lost − m_start) / m_start: the fluid mass the scheme did not
    /// conserve (the mass of lost particles left the domain, it was not lost by
    /// the scheme); 0 without fluid.
    pub fn mass_drift(&self) -> f64 {
        if self.mass.0 != 0.0 {
            (self.mass.1 + self.lost.mass - self.mass.0) / self.mass.0
        } else {
            0.0
        }
    }
}

/// What the check after a step found: the first fluid particle with a
/// non-finite field, the fluid particles with an out-of-band density, and the
/// fluid particles outside the domain (indices in order).
struct Check {
    bad: Option<(usize, String)>,
    out_of_band: Vec<usize>,
    escaped: Vec<usize>,
}

/// What is wrong with one fluid particle.
enum Problem {
    Fatal(String),
    OutOfBand,
    Escaped,
}

fn check<D: Dim, K: Kernel, T: Shaped<D>>(
    sim: &Simulation<D, K, T>,
    rho0: f64,
    band: f64,
) -> Check {
    let s = &sim.state;
    let g = &sim.cells.grid;
    let problem = |i: usize| -> Option<Problem> {
        if sim.kind[i] != Kind::Fluid {
            return None;
        }
        Some(if !s.x[i].is_finite_vec() {
            Problem::Fatal("position is not finite".to_string())
        } else if !s.u[i].is_finite_vec() {
            Problem::Fatal("velocity is not finite".to_string())
        } else if !s.rho[i].is_finite() || !s.p[i].is_finite() {
            Problem::Fatal(format!(
                "density {} / pressure {} not finite",
                s.rho[i], s.p[i]
            ))
        } else if (s.rho[i] / rho0 - 1.0).abs() > band {
            Problem::OutOfBand
        } else if !g.contains(s.x[i], D::N) {
            Problem::Escaped
        } else {
            return None;
        })
    };
    let all = || (0..s.len()).into_par_iter().with_min_len(4096);
    let mut c = Check {
        bad: None,
        out_of_band: Vec::new(),
        escaped: Vec::new(),
    };
    // The common case, nothing found, allocates nothing.
    if !all().any(|i| problem(i).is_some()) {
        return c;
    }
    let found: Vec<(usize, Problem)> = all().filter_map(|i| problem(i).map(|p| (i, p))).collect();
    for (i, p) in found {
        match p {
            Problem::Fatal(w) => {
                c.bad.get_or_insert((i, w));
            }
            Problem::OutOfBand => c.out_of_band.push(i),
            Problem::Escaped => c.escaped.push(i),
        }
    }
    c
}

/// Splits the particles out of the density band into spray, taken out (see
/// [`crate::lost`]), and the first one that is not, a failure, described.
fn sort_out_of_band<D: Dim, K: Kernel, T: Shaped<D>>(
    sim: &Simulation<D, K, T>,
    settings: &RunSettings,
    out: &[usize],
) -> Result<Vec<usize>, (usize, String)> {
    let full = crate::lost::full_support(D::N, sim.cells.radius, settings.dx);
    let limit = settings.spray_fraction * full;
    for &i in out {
        let n = crate::lost::support_count(sim, i);
        if (n as f64) >= limit {
            let (rho0, band) = (settings.rho0, settings.density_band);
            return Err((
                i,
                format!(
                    "density {:.6} outside ρ0(1 ± {band}) = [{:.3}, {:.3}]; {n} particles in its support, \
                     not spray (fewer than {limit:.1}, `stability.spray_fraction` {} of a full support)",
                    sim.state.rho[i],
                    rho0 * (1.0 - band),
                    rho0 * (1.0 + band),
                    settings.spray_fraction
                ),
            ));
        }
    }
    Ok(out.to_vec())
}

/// Splits the escaped particles into those that came through a wall (the first
/// one is a failure, described) and those lost through an open side.
fn sort_escaped<D: Dim, K: Kernel, T: Shaped<D>>(
    sim: &Simulation<D, K, T>,
    escaped: &[usize],
    dx: f64,
) -> Result<Vec<usize>, (usize, String)> {
    for &i in escaped {
        if let Some(w) = crate::lost::exit_wall(sim, i, dx) {
            return Err((
                i,
                format!(
                    "particle left the domain at {:?} through a wall (wall particle {} at {:?})",
                    D::to_xyz(sim.state.x[i]),
                    sim.id[w],
                    D::to_xyz(sim.state.x[w])
                ),
            ));
        }
    }
    Ok(escaped.to_vec())
}

/// The step from `t` of adaptive size `dt` that lands exactly on `target`
/// (the next output time or the end): taken whole, cut to land, or halved
/// when a whole step would leave a sliver before the target.
fn landing(t: f64, dt: f64, target: f64, eps: f64) -> f64 {
    if t + dt > target - eps {
        (target - t).max(eps)
    } else if t + 2.0 * dt > target {
        0.5 * (target - t)
    } else {
        dt
    }
}

/// The checks after a step: the failure, if any (particle and what), else the
/// fluid particles to take out (lost through open sides or as spray, sorted)
/// and how many of them are spray.
#[allow(clippy::type_complexity)]
fn inspect<D: Dim, K: Kernel, T: Shaped<D>>(
    sim: &Simulation<D, K, T>,
    settings: &RunSettings,
    lost: &Lost,
    fluid0: usize,
) -> (Option<(usize, String)>, Vec<usize>, usize) {
    let found = check(sim, settings.rho0, settings.density_band);
    let mut failure = found.bad;
    let mut gone = Vec::new();
    let mut spray = 0;
    if failure.is_none() && !found.out_of_band.is_empty() {
        match sort_out_of_band(sim, settings, &found.out_of_band) {
            Err(f) => failure = Some(f),
            Ok(l) => {
                spray = l.len();
                gone = l;
            }
        }
    }
    if failure.is_none() && !found.escaped.is_empty() {
        match sort_escaped(sim, &found.escaped, settings.dx) {
            Err(f) => failure = Some(f),
            Ok(l) => gone.extend(l),
        }
    }
    if failure.is_none() && !gone.is_empty() && lost.too_many(gone.len(), fluid0) {
        failure = Some((
            gone[0],
            format!(
                "{} fluid particles lost through open sides of the domain or as spray out of the \
                 density band, more than {} % of the fluid",
                lost.particles + gone.len(),
                crate::lost::MAX_LOST_FRACTION * 100.0
            ),
        ))
    }
    if failure.is_some() {
        gone.clear();
    }
    gone.sort_unstable();
    (failure, gone, spray)
}

/// Takes the particles `gone` out of the simulation and adds them to `lost`
/// (`spray` of them left the density band).
fn remove_lost<D: Dim, K: Kernel, T: Shaped<D>>(
    sim: &mut Simulation<D, K, T>,
    probes: &ProbeSet<D>,
    lost: &mut Lost,
    gone: &[usize],
    spray: usize,
) {
    for &i in gone {
        let s = &sim.state;
        let (k, p) = particle_energy(probes, s.m[i], s.x[i], s.u[i]);
        lost.particles += 1;
        lost.mass += s.m[i];
        lost.energy += k + p;
    }
    lost.out_of_band += spray;
    lost.first_time.get_or_insert(sim.time());
    sim.remove_particles(gone);
}

/// Runs `sim` from its current time to `settings.t_end`.
pub fn run<D: Dim, K: Kernel, T: Shaped<D>, I: Integrator<D>, O: Observer<D> + ?Sized>(
    sim: &mut Simulation<D, K, T>,
    integrator: &mut I,
    probes: &ProbeSet<D>,
    settings: &RunSettings,
    obs: &mut O,
) -> std::io::Result<Outcome> {
    let progress = start_progress(sim);
    run_from(sim, integrator, probes, settings, obs, progress)
}

/// The progress of a run that starts at the simulation's current time.
pub fn start_progress<D: Dim, K: Kernel, T: Shaped<D>>(sim: &Simulation<D, K, T>) -> Progress {
    Progress {
        steps: 0,
        next_output: sim.time(),
        next_snapshot: sim.time(),
        next_checkpoint: sim.time(),
        last_dt: 0.0,
        dt_range: (f64::INFINITY, 0.0),
        mass0: total_mass(sim),
        fluid0: sim.kind.iter().filter(|k| **k == Kind::Fluid).count(),
        lost: Lost::default(),
        wall_seconds: 0.0,
    }
}

/// Runs `sim` to `settings.t_end` from `pr`, the progress of a run so far (a
/// fresh one's from [`start_progress`], a restarted one's from its
/// [`Checkpoint`]). With `settings.checkpoint_every`, the observer receives a
/// checkpoint at the first step end at or after every multiple of the interval
/// and at every clean stop (the end, an interruption); taking one changes
/// nothing in the run.
pub fn run_from<D: Dim, K: Kernel, T: Shaped<D>, I: Integrator<D>, O: Observer<D> + ?Sized>(
    sim: &mut Simulation<D, K, T>,
    integrator: &mut I,
    probes: &ProbeSet<D>,
    settings: &RunSettings,
    obs: &mut O,
    mut pr: Progress,
) -> std::io::Result<Outcome> {
    let start = Instant::now();
    let eps = 1e-12 * settings.t_end;
    // A run that goes on from a checkpoint has the rates of its last step (the
    // time-step bound reads them as they are).
    if pr.steps == 0 && !sim.rates_valid() {
        sim.evaluate(sph_core::EvalMode::Combined);
    }
    let t_first = sim.time();
    let mut checkpoints = (0, 0.0);
    let mut status = Status::Ok;
    let mut reason = None;
    loop {
        let t = sim.time();
        if t >= pr.next_output - eps {
            obs.diagnostics(&diagnostics(sim, probes, pr.last_dt, &pr.lost))?;
            pr.next_output += settings.output_interval;
        }
        if t >= pr.next_snapshot - eps {
            obs.snapshot(t, &snapshot(sim))?;
            pr.next_snapshot += settings.snapshot_interval;
        }
        let end = t >= settings.t_end - eps;
        let stop = !end && settings.stop.load(Ordering::Relaxed);
        if let Some(every) = settings.checkpoint_every {
            let due = t >= pr.next_checkpoint - eps;
            while t >= pr.next_checkpoint - eps {
                pr.next_checkpoint += every;
            }
            // Not at the start of a run: that state is the one it started from.
            if (due || end || stop) && t > t_first {
                let t0 = Instant::now();
                let wall = pr.wall_seconds + start.elapsed().as_secs_f64();
                obs.checkpoint(&checkpoint(sim, &pr, wall))?;
                checkpoints.0 += 1;
                checkpoints.1 += t0.elapsed().as_secs_f64();
            }
        }
        if end {
            break;
        }
        if stop {
            status = Status::Interrupted;
            reason = Some(format!("interrupted at t = {t:.6}"));
            obs.diagnostics(&diagnostics(sim, probes, pr.last_dt, &pr.lost))?;
            obs.snapshot(t, &snapshot(sim))?;
            break;
        }
        sim.begin_step();
        // The next output time, or the end; an end within round-off of an
        // output time lands on the output time, as a longer run does there (a
        // run to t_end and its restart then take the steps of one run through).
        let out = pr.next_output.min(pr.next_snapshot);
        let target = if out <= settings.t_end + eps {
            out
        } else {
            settings.t_end
        };
        let dt = landing(t, time_step(sim, settings), target, eps);
        sim.set_step(dt);
        integrator.step(sim, dt);
        pr.steps += 1;
        pr.last_dt = dt;
        pr.dt_range = (pr.dt_range.0.min(dt), pr.dt_range.1.max(dt));
        let (failure, gone, spray) = inspect(sim, settings, &pr.lost, pr.fluid0);
        if !gone.is_empty() {
            remove_lost(sim, probes, &mut pr.lost, &gone, spray);
        }
        if let Some((i, what)) = failure {
            status = Status::Unstable;
            reason = Some(format!(
                "t = {:.6}: particle {} (fluid): {what}",
                sim.time(),
                sim.id[i]
            ));
            // The integrator's start-of-step state is the last good one.
            sim.restore(integrator.start_state());
            sim.set_time(t);
            obs.snapshot(t, &snapshot(sim))?;
            break;
        }
        after_step(sim, settings, pr.steps);
        if pr.steps.is_multiple_of(16) {
            obs.progress(sim.time(), pr.steps);
        }
    }
    Ok(Outcome {
        status,
        reason,
        steps: pr.steps,
        t: sim.time(),
        wall_seconds: pr.wall_seconds + start.elapsed().as_secs_f64(),
        mass: (pr.mass0, total_mass(sim)),
        lost: pr.lost,
        dt_range: if pr.steps == 0 {
            (0.0, 0.0)
        } else {
            pr.dt_range
        },
        checkpoints,
    })
}

/// The checkpoint of `sim` with the time loop's progress `pr` (`wall`: the
/// wall-clock seconds of the loop so far).
fn checkpoint<D: Dim, K: Kernel, T: Shaped<D>>(
    sim: &Simulation<D, K, T>,
    pr: &Progress,
    wall: f64,
) -> Checkpoint {
    let (step, columns) = sim.checkpoint();
    Checkpoint {
        meta: CheckpointMeta {
            dimension: D::N,
            kernel: K::NAME.to_string(),
            particles: sim.len(),
            step,
            progress: Progress {
                wall_seconds: wall,
                ..pr.clone()
            },
        },
        columns,
    }
}

/// What runs between steps: the density re-initialisation every N steps.
pub fn after_step<D: Dim, K: Kernel, T: Shaped<D>>(
    sim: &mut Simulation<D, K, T>,
    settings: &RunSettings,
    steps: usize,
) {
    if let Some(filter) = settings.density_filter {
        if steps.is_multiple_of(filter.every().max(1)) {
            sim.reinitialise_density(filter);
        }
    }
}

/// Δt = scale · min(K_c h/c0, K_a min √(h/|a|), term bounds), or the fixed step.
pub fn time_step<D: Dim, K: Kernel, T: Shaped<D>>(
    sim: &mut Simulation<D, K, T>,
    s: &RunSettings,
) -> f64 {
    if let Some(f) = s.time_step.fixed {
        return f;
    }
    let mut dt = s.time_step.courant * s.h / s.c0;
    let a = sim.max_acceleration();
    if a > 0.0 {
        dt = dt.min(s.time_step.k_a * (s.h / a).sqrt());
    }
    if let Some(b) = sim.term_dt_bound() {
        dt = dt.min(b);
    }
    if let Some(b) = sim.flow_dt_bound() {
        dt = dt.min(b);
    }
    dt * s.time_step.scale
}

/// Total fluid mass, summed in the order of the original particle indices so that
/// the result does not depend on how the particles are currently ordered (a
/// reordered sum of constant masses would differ from the initial one by round-off).
fn total_mass<D: Dim, K: Kernel, T: Shaped<D>>(sim: &Simulation<D, K, T>) -> f64 {
    // Lost particles leave gaps in the ids.
    let n = sim.id.iter().map(|&i| i as usize + 1).max().unwrap_or(0);
    let mut by_id = vec![0.0; n];
    for k in 0..sim.len() {
        if sim.kind[k] == Kind::Fluid {
            by_id[sim.id[k] as usize] = sim.state.m[k];
        }
    }
    by_id.iter().sum()
}

fn snapshot<D: Dim, K: Kernel, T: Shaped<D>>(sim: &Simulation<D, K, T>) -> Snapshot<'_, D> {
    Snapshot {
        state: &sim.state,
        kind: &sim.kind,
        id: &sim.id,
        lambda: &sim.aux().lambda,
        free_surface: &sim.aux().free_surface,
    }
}
