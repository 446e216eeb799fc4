//! A simulation with everything that drives it: the integrator, the time-loop
//! settings and the probes, wired once for every way in (`sph run`, the
//! [`crate::Scheme`] builder, the benchmark). Step it yourself with
//! [`Run::step`] or run it to its end time with [`Run::run`].

use crate::runner::{self, Observer, Outcome, RunSettings};
use crate::{resolve, setup, sim_config, smoothing_length, ProbeSet, ResolvedScheme, RunReport};
use crate::{Simulation, StandardTerms};
use sph_core::{Dim, Kind, Shaped, System};
use sph_integrators::Integrator;
use sph_kernels::Kernel;
use sph_scene::{Scene, SchemeSpec};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// A simulation of terms `T` with kernel `K` in dimension `D`, integrated by `I`.
pub struct Run<D: Dim, K: Kernel, T: Shaped<D>, I: Integrator<D>> {
    /// The particle system.
    pub sim: Simulation<D, K, T>,
    /// The integrator.
    pub integrator: I,
    /// Time-loop settings (the integrator's Courant coefficient unless the scheme
    /// sets one).
    pub settings: RunSettings,
    /// The scene's probes.
    pub probes: ProbeSet<D>,
    /// The composition, as `summary.json` describes it.
    pub resolved: ResolvedScheme,
    /// Steps taken through [`Run::step`].
    pub steps: usize,
    /// The progress of the time loop to go on from ([`Run::resume`]).
    resumed: Option<crate::Progress>,
}

impl<D: Dim, K: Kernel, T: Shaped<D>, I: Integrator<D>> Run<D, K, T, I> {
    /// The scene's particles with `terms` and `integrator`; the scheme gives the
    /// kernel's name, the walls' layers, the time-step coefficients, the
    /// shifting and the filters. `stop` ends [`Run::run`] cleanly when set.
    pub fn new(
        scene: &Scene,
        scheme: &SchemeSpec,
        terms: T,
        integrator: I,
        stop: Arc<AtomicBool>,
    ) -> Result<Self, String> {
        if scheme.kernel != K::KIND {
            return Err(format!(
                "the scheme names the {} kernel but runs with {}",
                scheme.kernel.name(),
                K::NAME
            ));
        }
        let set = setup::particles::<D>(scene, scheme);
        if set.fluid_count() == 0 {
            return Err("the scene generates no fluid particle".into());
        }
        crate::overlap::check(scene, scheme, &set).map_err(|o| o.message)?;
        let kernel = K::new(smoothing_length(scene), D::N);
        let packing = set.packing.clone();
        let sim = Simulation::new(set, kernel, terms, sim_config::<D>(scene, scheme))
            .map_err(|e| format!("domain: {e}"))?;
        let settings = crate::run_settings(scene, scheme, &integrator, stop);
        let mut resolved = resolve(scene, scheme, &sim, &integrator, settings.time_step);
        resolved.packing = packing;
        Ok(Run {
            sim,
            integrator,
            settings,
            probes: ProbeSet::from_scene(scene),
            resolved,
            steps: 0,
            resumed: None,
        })
    }

    /// Puts the simulation in the state of `ck` (a checkpoint of a run of the
    /// same scene and scheme), from which [`Run::run`] goes on.
    pub fn resume(&mut self, ck: &crate::Checkpoint) -> Result<(), String> {
        let m = &ck.meta;
        if m.dimension != D::N || m.kernel != K::NAME {
            return Err(format!(
                "the checkpoint is of a {}D run with the {} kernel, not {}D with {}",
                m.dimension,
                m.kernel,
                D::N,
                K::NAME
            ));
        }
        self.sim
            .resume(&m.step, &ck.columns)
            .map_err(|e| format!("checkpoint: {e}"))?;
        if self.sim.len() != m.particles {
            return Err(format!(
                "checkpoint: {} particles, its header says {}",
                self.sim.len(),
                m.particles
            ));
        }
        self.steps = m.progress.steps;
        self.resumed = Some(m.progress.clone());
        Ok(())
    }

    /// Evaluates the rates of the current state if they are stale (the first
    /// [`Run::step`] does it; call it to keep that evaluation out of a timing).
    pub fn prime(&mut self) {
        if !self.sim.rates_valid() {
            self.sim.evaluate(sph_core::EvalMode::Combined);
        }
    }

    /// One step as the time loop takes it (list check, time step, integrator,
    /// density filter), without output or checks.
    pub fn step(&mut self) {
        if self.steps == 0 {
            self.prime();
        }
        let sim = &mut self.sim;
        sim.begin_step();
        let dt = runner::time_step(sim, &self.settings);
        sim.set_step(dt);
        self.integrator.step(sim, dt);
        self.steps += 1;
        runner::after_step(sim, &self.settings, self.steps);
    }

    /// Runs to the scene's end time with outputs, checks and clean stops
    /// ([`runner::run`]), and reports.
    pub fn run<O: Observer<D> + ?Sized>(&mut self, obs: &mut O) -> Result<RunReport, String> {
        let progress = match self.resumed.take() {
            Some(p) => p,
            None => runner::start_progress(&self.sim),
        };
        // At the start: lost particles leave during the run.
        let particles = (self.sim.len() + progress.lost.particles, progress.fluid0);
        let outcome: Outcome = runner::run_from(
            &mut self.sim,
            &mut self.integrator,
            &self.probes,
            &self.settings,
            obs,
            progress,
        )
        .map_err(|e| format!("output: {e}"))?;
        Ok(RunReport {
            outcome,
            scheme: self.resolved.clone(),
            particles,
            evaluations: self.sim.evaluations,
            timers: self.sim.timers,
            neighbour_builds: self.sim.cells.builds(),
        })
    }
}

/// The run of a preset scheme: its term set and its integrator.
pub type PresetRun<D, K> = Run<D, K, StandardTerms<D>, sph_integrators::AnyIntegrator<D>>;

/// The run of a scene with a preset scheme (what `sph run` builds).
pub fn preset<D: Dim, K: Kernel>(
    scene: &Scene,
    scheme: &SchemeSpec,
    stop: Arc<AtomicBool>,
) -> Result<PresetRun<D, K>, String> {
    Run::new(
        scene,
        scheme,
        crate::standard_terms::<D>(scene, scheme),
        sph_integrators::AnyIntegrator::new(scheme.integrator),
        stop,
    )
}

/// A run behind a trait object: stepping and the figures a benchmark reads
/// (see [`crate::preset_stepper`]).
pub trait Stepper: Send + Sync {
    /// Evaluates the rates if they are stale ([`Run::prime`]).
    fn prime(&mut self);
    /// One step ([`Run::step`]).
    fn step(&mut self);
    /// Simulated time.
    fn time(&self) -> f64;
    /// Particles (fluid and wall).
    fn len(&self) -> usize;
    /// Whether there are no particles.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Fluid particles.
    fn fluid_len(&self) -> usize;
    /// Right-hand-side evaluations so far.
    fn evaluations(&self) -> usize;
    /// Phase timers.
    fn timers(&self) -> crate::Timers;
    /// Sets the phase timers to zero.
    fn reset_timers(&mut self);
    /// Neighbour-list builds so far.
    fn neighbour_builds(&self) -> usize;
    /// Entries of the neighbour list.
    fn list_len(&self) -> usize;
    /// Entries of the neighbour list that one fused pair pass reads
    /// ([`sph_neighbours::CellList::scatter_entries`]).
    fn scatter_entries(&self) -> usize;
    /// The clock of the parallel pair pass.
    fn scatter_times(&self) -> sph_neighbours::ScatterTimes;
    /// The plan of the parallel pair pass on the current thread pool.
    fn scatter_summary(&self) -> Option<sph_neighbours::ScatterSummary>;
}

impl<D: Dim, K: Kernel, T: Shaped<D>, I: Integrator<D> + Send + Sync> Stepper for Run<D, K, T, I> {
    fn prime(&mut self) {
        Run::prime(self)
    }
    fn step(&mut self) {
        Run::step(self)
    }
    fn time(&self) -> f64 {
        self.sim.time()
    }
    fn len(&self) -> usize {
        self.sim.len()
    }
    fn fluid_len(&self) -> usize {
        self.sim.kind.iter().filter(|k| **k == Kind::Fluid).count()
    }
    fn evaluations(&self) -> usize {
        self.sim.evaluations
    }
    fn timers(&self) -> crate::Timers {
        self.sim.timers
    }
    fn reset_timers(&mut self) {
        self.sim.timers = crate::Timers::default();
    }
    fn neighbour_builds(&self) -> usize {
        self.sim.cells.builds()
    }
    fn list_len(&self) -> usize {
        self.sim.cells.list_len()
    }
    fn scatter_entries(&self) -> usize {
        self.sim.cells.scatter_entries()
    }
    fn scatter_times(&self) -> sph_neighbours::ScatterTimes {
        self.sim.cells.scatter_times()
    }
    fn scatter_summary(&self) -> Option<sph_neighbours::ScatterSummary> {
        self.sim.cells.scatter_summary()
    }
}
