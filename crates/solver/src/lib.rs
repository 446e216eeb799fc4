//! The solver: turns a scene and a scheme into a [`Simulation`] of composed
//! terms and runs it.
//!
//! Two ways in:
//! * [`run_scene`]: from RON scene and scheme (what `sph run` does); the
//!   dimension and kernel are chosen at run time and dispatched once onto a
//!   monomorphised pair loop.
//! * [`Simulation::new`] with any tuple of [`sph_core::Term`]s: composing a
//!   scheme in Rust code (see `examples/`).

mod assemble;
pub mod channel_flows;
pub mod drops;
mod flow_bound;
mod fused;
pub mod lost;
pub mod memory;
pub mod metrics;
pub mod probes;
pub mod recorder;
pub mod runner;
pub mod setup;
pub mod simulation;
pub mod slots;
pub mod steal;
pub mod taylor_green;
pub mod term_cost;

pub use channel_flows::ChannelFlow;
pub use drops::{DropState, FreeDrop};
pub use lost::Lost;
pub use probes::{hydrostatic_scales, wall_force, Diagnostics, HydrostaticScales, ProbeSet};
pub use recorder::{FluidFields, Recorder, RestFigures};
pub use runner::{run, Observer, Outcome, RunSettings, SceneObserver, Snapshot, Status, TimeStep};
pub use setup::ParticleSet;
pub use simulation::{ShiftingConfig, SimConfig, Simulation, Timers};
pub use taylor_green::{TaylorGreen, TaylorGreenErrors};
pub use term_cost::term_costs;

use sph_core::{Dim, Eos, Shaped, Term, TermInfo, D2, D3};
use sph_integrators::Integrator;
use sph_kernels::{CubicSpline, Kernel, KernelKind, QuinticSpline, WendlandC2, WendlandC4};
use sph_scene::{BodyForce, Scene, SchemeSpec};
use sph_terms::AdamiWall;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

pub use assemble::standard_terms;
pub use slots::StandardTerms;

/// Calls `$f::<D, K, ...>(args)` with the dimension and kernel of a scene: the one
/// place where run-time choices become monomorphised pair loops.
macro_rules! dispatch {
    ($scene:expr, $scheme:expr, $f:ident, ($($a:expr),*) $(, $extra:ty)*) => {{
        macro_rules! with_kernel {
            ($d:ty) => {
                match $scheme.kernel {
                    KernelKind::WendlandC2 => $f::<$d, WendlandC2 $(, $extra)*>($($a),*),
                    KernelKind::WendlandC4 => $f::<$d, WendlandC4 $(, $extra)*>($($a),*),
                    KernelKind::CubicSpline => $f::<$d, CubicSpline $(, $extra)*>($($a),*),
                    KernelKind::QuinticSpline => $f::<$d, QuinticSpline $(, $extra)*>($($a),*),
                }
            };
        }
        match $scene.dimension {
            2 => with_kernel!(D2),
            3 => with_kernel!(D3),
            d => Err(format!("dimension {d} is not supported")),
        }
    }};
}

/// Smoothing length of a scene.
pub fn smoothing_length(scene: &Scene) -> f64 {
    scene.h_over_dx * scene.dx
}

/// Closure, walls and domain of a scene.
pub fn sim_config<D: Dim>(scene: &Scene, scheme: &SchemeSpec) -> SimConfig<D> {
    let mut min = [0.0; 3];
    let mut max = [0.0; 3];
    let mut periodic = [false; 3];
    for a in 0..D::N {
        min[a] = scene.domain.min[a];
        max[a] = scene.domain.max[a];
        periodic[a] = scene.domain.periodic.get(a).copied().unwrap_or(false);
    }
    let eos = setup::eos_of(scene);
    let central = scene.body_forces.iter().find_map(|b| match b {
        BodyForce::Central { centre, omega } => Some((D::from_slice(centre), *omega)),
        _ => None,
    });
    SimConfig {
        min,
        max,
        periodic,
        eos,
        wall: (!scene.walls.is_empty()).then_some(AdamiWall {
            slip: scene.wall_slip,
            eos,
            gravity: setup::gravity_of::<D>(scene),
            central,
        }),
        skin: scheme.neighbour_skin,
        shifting: scheme.shifting.as_ref().map(|s| ShiftingConfig {
            params: s.delta_plus,
            detection: s.detection,
            u_ref: shifting_speed(scene, s.mach),
            dx: scene.dx,
        }),
    }
}

/// Reference speed U = Ma c0 of the shifting: Ma as given, else the scene's Mach
/// number, else 0.1 (c0 = 10 U).
pub fn shifting_speed(scene: &Scene, mach: Option<f64>) -> f64 {
    let c0 = scene.fluid.sound_speed.c0();
    match (mach, &scene.fluid.sound_speed) {
        (Some(m), _) => m * c0,
        (None, sph_scene::SoundSpeed::Mach { velocity, .. }) => *velocity,
        (None, _) => 0.1 * c0,
    }
}

/// Time-loop settings of a scene and scheme, with the bound of the active terms.
pub fn run_settings(
    scene: &Scene,
    scheme: &SchemeSpec,
    term_bound: Option<f64>,
    stop: Arc<AtomicBool>,
) -> RunSettings {
    RunSettings {
        t_end: scene.t_end,
        output_interval: scene.output_interval,
        snapshot_interval: scene.snapshot_interval.unwrap_or(scene.output_interval),
        time_step: TimeStep {
            courant: scheme
                .time_step
                .courant
                .unwrap_or(scheme.integrator.default_courant()),
            k_a: scheme.time_step.k_a,
            fixed: scheme.time_step.fixed,
            scale: scheme.time_step.scale,
        },
        term_bound,
        h: smoothing_length(scene),
        c0: scene.fluid.sound_speed.c0(),
        rho0: scene.fluid.rho0,
        density_band: scene.stability.density_band,
        spray_fraction: scene.stability.spray_fraction,
        dx: scene.dx,
        density_filter: scheme.density_filter.as_ref().map(|f| f.filter()),
        stop,
    }
}

/// The resolved composition of a run: every active term with its parameters.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ResolvedScheme {
    /// Preset name.
    pub name: String,
    /// Kernel name.
    pub kernel: String,
    /// h/Δx.
    pub h_over_dx: f64,
    /// h.
    pub h: f64,
    /// Integrator name.
    pub integrator: String,
    /// Right-hand-side evaluations per step.
    pub evaluations_per_step: usize,
    /// Equation of state.
    pub eos: Eos,
    /// Active terms in evaluation order.
    pub terms: Vec<TermInfo>,
    /// Wall boundary (absent without walls).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub walls: Option<TermInfo>,
    /// Time-step coefficients.
    pub time_step: TimeStep,
    /// Density re-initialisation (absent when off).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub density_filter: Option<TermInfo>,
    /// Particle shifting (absent when off).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shifting: Option<TermInfo>,
}

/// Everything a finished (or stopped) run reports.
#[derive(Clone, Debug)]
pub struct RunReport {
    /// How it ended.
    pub outcome: Outcome,
    /// The composition.
    pub scheme: ResolvedScheme,
    /// Particle counts at the start (all, fluid).
    pub particles: (usize, usize),
    /// Right-hand-side evaluations.
    pub evaluations: usize,
    /// Phase timers.
    pub timers: Timers,
    /// Neighbour-list builds.
    pub neighbour_builds: usize,
}

/// Runs a validated scene with a scheme, dispatching on dimension and kernel.
/// Any `Observer<D2> + Observer<D3>` is passed as `&mut obs` (a [`SceneObserver`]).
pub fn run_scene(
    scene: &Scene,
    scheme: &SchemeSpec,
    stop: Arc<AtomicBool>,
    obs: &mut dyn SceneObserver,
) -> Result<RunReport, String> {
    dispatch!(
        scene,
        scheme,
        run_with,
        (scene, scheme, stop, obs),
        dyn SceneObserver
    )
}

/// Builds the preset simulation of a scene for a fixed dimension and kernel.
pub fn build<D: Dim, K: Kernel>(
    scene: &Scene,
    scheme: &SchemeSpec,
) -> Result<Simulation<D, K, StandardTerms<D>>, String> {
    let set = setup::particles::<D>(scene, scheme);
    if set.fluid_count() == 0 {
        return Err("the scene generates no fluid particle".into());
    }
    let kernel = K::new(smoothing_length(scene), D::N);
    Simulation::new(
        set,
        kernel,
        standard_terms::<D>(scene, scheme),
        sim_config::<D>(scene, scheme),
    )
    .map_err(|e| format!("domain: {e}"))
}

/// Describes the composition of a simulation.
pub fn resolve<D: Dim, K: Kernel, T: Shaped<D>>(
    scene: &Scene,
    scheme: &SchemeSpec,
    sim: &Simulation<D, K, T>,
    ts: TimeStep,
) -> ResolvedScheme {
    ResolvedScheme {
        name: scheme.name.clone(),
        kernel: K::NAME.to_string(),
        h_over_dx: scene.h_over_dx,
        h: smoothing_length(scene),
        integrator: scheme.integrator.name().to_string(),
        evaluations_per_step: scheme.integrator.evaluations_per_step(),
        eos: sim.config.eos,
        terms: sim.terms.info(),
        walls: sim.config.wall.map(|w| {
            TermInfo::new("adami-wall").text(
                "slip",
                match w.slip {
                    sph_terms::WallSlip::NoSlip => "no-slip",
                    sph_terms::WallSlip::FreeSlip => "free-slip",
                },
            )
        }),
        time_step: ts,
        density_filter: scheme.density_filter.as_ref().map(|f| {
            let (kind, every) = f.filter();
            TermInfo::new(kind.name()).num("every", every as f64)
        }),
        shifting: sim.shifting().map(|d| {
            let det = sim.config.shifting.map(|s| s.detection).unwrap_or_default();
            d.info()
                .num("lambda_min", det.lambda_min)
                .num("lambda_max", det.lambda_max)
        }),
    }
}

fn run_with<D: Dim, K: Kernel, O: Observer<D> + ?Sized>(
    scene: &Scene,
    scheme: &SchemeSpec,
    stop: Arc<AtomicBool>,
    obs: &mut O,
) -> Result<RunReport, String> {
    let mut sim = build::<D, K>(scene, scheme)?;
    let settings = run_settings(scene, scheme, sim.terms.dt_bound(), stop);
    let resolved = resolve(scene, scheme, &sim, settings.time_step);
    let probes = ProbeSet::<D>::from_scene(scene);
    let mut integrator = Integrator::<D>::new(scheme.integrator);
    // At the start: lost particles leave during the run.
    let particles = (
        sim.len(),
        sim.kind
            .iter()
            .filter(|k| **k == sph_core::Kind::Fluid)
            .count(),
    );
    let outcome = run(&mut sim, &mut integrator, &probes, &settings, obs)
        .map_err(|e| format!("output: {e}"))?;
    Ok(RunReport {
        outcome,
        scheme: resolved,
        particles,
        evaluations: sim.evaluations,
        timers: sim.timers,
        neighbour_builds: sim.cells.builds(),
    })
}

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
    /// Tasks of the first phase of the scatter pair pass over the last list (1: serial).
    pub scatter_first_phase_tasks: usize,
    /// Tasks of its second phase (the seams between the first phase's parts).
    pub scatter_second_phase_tasks: usize,
    /// The speedup its plan is estimated to give over one thread, list entries
    /// taken as the work (`sph_neighbours::ScatterSummary`).
    pub scatter_modelled_speedup: f64,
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
}

/// One step of a preset simulation as `sph run` takes it (time-step bound,
/// integrator, filters and checks after the step), without output; evaluates the
/// initial rates.
pub fn stepper<D: Dim, K: Kernel>(
    scene: &Scene,
    scheme: &SchemeSpec,
    sim: &mut Simulation<D, K, StandardTerms<D>>,
) -> impl FnMut(&mut Simulation<D, K, StandardTerms<D>>) {
    use sph_core::System;
    let settings = run_settings(
        scene,
        scheme,
        sim.terms.dt_bound(),
        Arc::new(AtomicBool::new(false)),
    );
    let mut integrator = Integrator::<D>::new(scheme.integrator);
    sim.evaluate(sph_core::EvalMode::Combined);
    let mut n_steps = 0usize;
    move |sim| {
        sim.begin_step();
        let dt = runner::time_step(sim, &settings);
        sim.set_step(dt);
        integrator.step(sim, dt);
        n_steps += 1;
        runner::after_step(sim, &settings, n_steps);
    }
}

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
    dispatch!(
        scene,
        scheme,
        bench_with,
        (scene, scheme, warmup, steps, threads)
    )
}

fn bench_with<D: Dim, K: Kernel>(
    scene: &Scene,
    scheme: &SchemeSpec,
    warmup: f64,
    steps: usize,
    threads: &[usize],
) -> Result<Vec<(usize, BenchResult)>, String> {
    use sph_core::System;
    let base = memory::resident();
    let base_anon = memory::anonymous();
    let mut sim = build::<D, K>(scene, scheme)?;
    // The peak of the time loop: the simulation's arrays and what the loop
    // allocates, not the transient buffers of the particle generation.
    memory::reset_peak();
    let mut step = stepper(scene, scheme, &mut sim);
    while sim.time() < warmup {
        step(&mut sim);
    }
    let mut out = Vec::new();
    for &t in threads {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(t.max(1))
            .build()
            .map_err(|e| e.to_string())?;
        sim.timers = Timers::default();
        let e0 = sim.evaluations;
        let b0 = sim.cells.builds();
        let sim_t0 = sim.time();
        let stolen0 = steal::stolen_seconds();
        let t0 = std::time::Instant::now();
        pool.install(|| {
            for _ in 0..steps {
                step(&mut sim);
            }
        });
        let seconds = t0.elapsed().as_secs_f64();
        let steal_fraction = stolen0
            .zip(steal::stolen_seconds())
            .map(|(a, b)| steal::fraction(a, b, t, seconds));
        let plan = pool.install(|| sim.cells.scatter_summary());
        let evals = sim.evaluations - e0;
        let n = sim.len();
        let tm = &sim.timers;
        let staged =
            tm.neighbours + tm.walls + tm.renormalisation + tm.shifting + tm.pairs + tm.flow_bound;
        let peak = base
            .zip(memory::peak())
            .map(|(b, p)| p.saturating_sub(b) as f64 / n as f64);
        let data = base_anon
            .zip(memory::anonymous())
            .map(|(b, a)| a.saturating_sub(b) as f64 / n as f64);
        out.push((
            t,
            BenchResult {
                particles: n,
                fluid_particles: sim
                    .kind
                    .iter()
                    .filter(|k| **k == sph_core::Kind::Fluid)
                    .count(),
                steps,
                rhs_evaluations: evals,
                neighbour_builds: sim.cells.builds() - b0,
                mean_list_entries: sim.cells.list_len() as f64 / n as f64,
                scatter_first_phase_tasks: plan.map_or(1, |p| p.first_phase_tasks),
                scatter_second_phase_tasks: plan.map_or(0, |p| p.second_phase_tasks),
                scatter_modelled_speedup: plan.map_or(1.0, |p| p.modelled_speedup),
                seconds,
                particle_steps_per_second: n as f64 * steps as f64 / seconds,
                rhs_evaluations_per_second: evals as f64 / seconds,
                neighbours_seconds: sim.timers.neighbours.as_secs_f64(),
                walls_seconds: sim.timers.walls.as_secs_f64(),
                renormalisation_seconds: sim.timers.renormalisation.as_secs_f64(),
                shifting_seconds: sim.timers.shifting.as_secs_f64(),
                pairs_seconds: sim.timers.pairs.as_secs_f64(),
                flow_bound_seconds: sim.timers.flow_bound.as_secs_f64(),
                other_seconds: (seconds - staged.as_secs_f64()).max(0.0),
                peak_bytes_per_particle: peak,
                data_bytes_per_particle: data,
                steal_fraction,
                simulated_time: sim.time(),
                simulated_span: sim.time() - sim_t0,
            },
        ));
    }
    Ok(out)
}
