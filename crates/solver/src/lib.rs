//! The solver: turns a scene and a scheme into a [`Simulation`] of composed
//! terms and runs it.
//!
//! Two ways in:
//! * [`run_scene`]: from RON scene and scheme (what `sph run` does); the
//!   dimension and kernel are chosen at run time and dispatched once onto a
//!   monomorphised pair loop.
//! * [`Scheme`]: a scheme built in Rust (or from a preset), with the user's own
//!   terms and integrator, built into a [`Run`] for one dimension and kernel.
//! * [`Simulation::new`] with any tuple of [`sph_core::Term`]s: a composition
//!   from scratch (see `examples/`).

mod assemble;
pub mod checkpoint;
mod flow_bound;
mod fused;
pub mod interpolate;
pub mod lost;
pub mod metrics;
pub mod overlap;
pub mod packing;
pub mod probes;
pub mod recorder;
pub mod run;
pub mod runner;
pub mod scheme;
pub mod setup;
pub mod simulation;
pub mod slots;

pub use checkpoint::{Checkpoint, CheckpointMeta, Column, Progress, StepFlags};
pub use lost::Lost;
pub use probes::{hydrostatic_scales, wall_force, Diagnostics, HydrostaticScales, ProbeSet};
pub use recorder::{FluidFields, Recorder, RestFigures};
pub use run::{PresetRun, Run, Stepper};
pub use runner::{run, Observer, Outcome, RunSettings, SceneObserver, Snapshot, Status, TimeStep};
pub use scheme::{IntegratorChoice, Own, Scheme, SchemeRun, UserTerms, WithTerms};
pub use setup::ParticleSet;
pub use simulation::{ShiftingConfig, SimConfig, Simulation, Timers};

use sph_core::{BoundCoefficients, Dim, Eos, Shaped, TermInfo, D2, D3};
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
        dx: scene.dx,
        gravity: D::to_xyz(setup::gravity_of::<D>(scene)),
        bounds: BoundCoefficients {
            k_alpha: scheme.time_step.k_alpha,
            k_nu: scheme.time_step.k_nu,
        },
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

/// Time-loop settings of a scene and scheme run with `integrator`, whose own
/// Courant coefficient applies unless the scheme sets `time_step.courant` (the
/// active terms' bounds come from the simulation at each step).
pub fn run_settings<D: Dim>(
    scene: &Scene,
    scheme: &SchemeSpec,
    integrator: &impl Integrator<D>,
    stop: Arc<AtomicBool>,
) -> RunSettings {
    RunSettings {
        t_end: scene.t_end,
        output_interval: scene.output_interval,
        snapshot_interval: scene.snapshot_interval.unwrap_or(scene.output_interval),
        time_step: TimeStep {
            courant: scheme.time_step.courant.unwrap_or(integrator.courant()),
            k_a: scheme.time_step.k_a,
            fixed: scheme.time_step.fixed,
            scale: scheme.time_step.scale,
        },
        h: smoothing_length(scene),
        c0: scene.fluid.sound_speed.c0(),
        rho0: scene.fluid.rho0,
        density_band: scene.stability.density_band,
        spray_fraction: scene.stability.spray_fraction,
        dx: scene.dx,
        density_filter: scheme.density_filter,
        stop,
        checkpoint_every: None,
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
    /// The fluid's packings before the run (absent on a lattice start).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub packing: Vec<setup::PackedGroup>,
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

/// How a scene runs besides its scene and scheme.
#[derive(Clone, Debug, Default)]
pub struct RunOptions<'a> {
    /// Set from another thread to stop the run cleanly.
    pub stop: Arc<AtomicBool>,
    /// Simulated seconds between the checkpoints given to the observer
    /// ([`Observer::checkpoint`]), which also gets one at every clean stop.
    pub checkpoint_every: Option<f64>,
    /// The checkpoint to go on from (of a run of the same scene and scheme; the
    /// scene's `t_end` may be later than the original's).
    pub resume: Option<&'a Checkpoint>,
}

/// Runs a validated scene with a scheme, dispatching on dimension and kernel.
/// Any `Observer<D2> + Observer<D3>` is passed as `&mut obs` (a [`SceneObserver`]).
pub fn run_scene(
    scene: &Scene,
    scheme: &SchemeSpec,
    stop: Arc<AtomicBool>,
    obs: &mut dyn SceneObserver,
) -> Result<RunReport, String> {
    let opts = RunOptions {
        stop,
        ..Default::default()
    };
    run_scene_with(scene, scheme, &opts, obs)
}

/// [`run_scene`] with checkpoints, or from one.
pub fn run_scene_with(
    scene: &Scene,
    scheme: &SchemeSpec,
    opts: &RunOptions<'_>,
    obs: &mut dyn SceneObserver,
) -> Result<RunReport, String> {
    let mut report = dispatch!(
        scene,
        scheme,
        run_with,
        (scene, scheme, opts, obs),
        dyn SceneObserver
    )?;
    // An instability with a time-step coefficient past its documented bound
    // names the coefficient as the likely cause.
    let past = scheme
        .time_step
        .past_bounds(scheme.integrator.default_courant());
    if report.outcome.status == Status::Unstable && !past.is_empty() {
        let reason = report.outcome.reason.get_or_insert_with(String::new);
        reason.push_str(&format!(
            "; the time step is set past its documented bound ({}): the likely cause",
            past.join(", ")
        ));
    }
    Ok(report)
}

/// Builds the preset simulation of a scene for a fixed dimension and kernel.
pub fn build<D: Dim, K: Kernel>(
    scene: &Scene,
    scheme: &SchemeSpec,
) -> Result<Simulation<D, K, StandardTerms<D>>, String> {
    Ok(run::preset::<D, K>(scene, scheme, Default::default())?.sim)
}

/// Describes the composition of a simulation run with `integrator`.
pub fn resolve<D: Dim, K: Kernel, T: Shaped<D>>(
    scene: &Scene,
    scheme: &SchemeSpec,
    sim: &Simulation<D, K, T>,
    integrator: &impl Integrator<D>,
    ts: TimeStep,
) -> ResolvedScheme {
    ResolvedScheme {
        name: scheme.name.clone(),
        kernel: K::NAME.to_string(),
        h_over_dx: scene.h_over_dx,
        h: smoothing_length(scene),
        integrator: integrator.name().to_string(),
        evaluations_per_step: integrator.evaluations_per_step(),
        eos: sim.config.eos,
        terms: sim.terms.info(sim.context()),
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
        density_filter: scheme
            .density_filter
            .map(|f| TermInfo::new(f.name()).num("every", f.every() as f64)),
        shifting: sim.shifting().map(|d| {
            let det = sim.config.shifting.map(|s| s.detection).unwrap_or_default();
            d.info()
                .num("lambda_min", det.lambda_min)
                .num("lambda_max", det.lambda_max)
        }),
        packing: Vec::new(),
    }
}

fn run_with<D: Dim, K: Kernel, O: Observer<D> + ?Sized>(
    scene: &Scene,
    scheme: &SchemeSpec,
    opts: &RunOptions<'_>,
    obs: &mut O,
) -> Result<RunReport, String> {
    let mut run = run::preset::<D, K>(scene, scheme, opts.stop.clone())?;
    run.settings.checkpoint_every = opts.checkpoint_every;
    if let Some(ck) = opts.resume {
        run.resume(ck)?;
    }
    run.run(obs)
}

/// The preset run of a scene behind a trait object, dispatched on the scene's
/// dimension and the scheme's kernel: what a tool outside the solver (the
/// benchmark) drives without compiling the time loop again.
pub fn preset_stepper(scene: &Scene, scheme: &SchemeSpec) -> Result<Box<dyn Stepper>, String> {
    dispatch!(scene, scheme, boxed_preset, (scene, scheme))
}

fn boxed_preset<D: Dim, K: Kernel>(
    scene: &Scene,
    scheme: &SchemeSpec,
) -> Result<Box<dyn Stepper>, String> {
    Ok(Box::new(run::preset::<D, K>(
        scene,
        scheme,
        Default::default(),
    )?))
}
