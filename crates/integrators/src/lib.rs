//! Time integrators, one file per scheme, all driving a [`sph_core::System`].
//!
//! * [`kick_drift_kick`]: symplectic velocity-Verlet class, one evaluation per step.
//! * [`predictor_corrector`]: explicit midpoint predictor–corrector, two evaluations.
//! * [`rk4_frozen`]: the seed's fourth-order Runge–Kutta with frozen diffusion.
//!
//! Each implements [`Integrator`]; a user's own integrator implements it too and
//! runs through the same time loop.

pub mod kick_drift_kick;
pub mod predictor_corrector;
pub mod rk4_frozen;
pub mod update;

pub use kick_drift_kick::KickDriftKick;
pub use predictor_corrector::PredictorCorrector;
pub use rk4_frozen::Rk4Frozen;
use sph_core::{Dim, State, System};

/// Integrator names for scheme files.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all(serialize = "kebab-case"))]
pub enum IntegratorKind {
    /// Kick-drift-kick (velocity Verlet), one evaluation per step.
    #[default]
    Symplectic,
    /// Explicit midpoint predictor–corrector, two evaluations per step.
    PredictorCorrector,
    /// Fourth-order Runge–Kutta with frozen diffusion, four evaluations per step.
    Rk4,
}

impl IntegratorKind {
    /// Default acoustic coefficient K_c of Δt_c = K_c h / c0: 1.3 for RK4 with
    /// Wendland C2 (the seed), and a conservative 0.25 for the second-order schemes.
    pub fn default_courant(self) -> f64 {
        match self {
            IntegratorKind::Rk4 => rk4_frozen::COURANT,
            IntegratorKind::Symplectic => kick_drift_kick::COURANT,
            IntegratorKind::PredictorCorrector => predictor_corrector::COURANT,
        }
    }
}

/// A time integrator: advances any [`System`] by one step, reusing its scratch
/// buffers from step to step (no allocation in the time loop). The runner takes
/// any implementation; [`AnyIntegrator`] is the run-time choice of a scheme file.
pub trait Integrator<D: Dim> {
    /// Kebab-case name (for `summary.json`).
    fn name(&self) -> &str;
    /// Right-hand-side evaluations per step.
    fn evaluations_per_step(&self) -> usize;
    /// The acoustic coefficient K_c of Δt_c = K_c h/c0 this integrator is stable
    /// with (a scheme's `time_step.courant` overrides it).
    fn courant(&self) -> f64;
    /// Whether the diffusive terms ([`sph_core::TermClass::Diffusive`]) are
    /// evaluated once per step and held through its stages (default: no).
    fn freezes_diffusion(&self) -> bool {
        false
    }
    /// Advances `sys` by one step of size `dt`.
    fn step<S: System<D>>(&mut self, sys: &mut S, dt: f64);
    /// The start of the latest step (the last good state when a step fails):
    /// positions, velocities and the evolved scalar fields (see
    /// [`State::snapshot_from`]; [`State::restore_from`] writes it back).
    fn start_state(&self) -> &State<D>;
}

/// The integrators a scheme file names, chosen at run time.
#[derive(Clone, Debug)]
pub enum AnyIntegrator<D: Dim> {
    /// Kick-drift-kick.
    Symplectic(KickDriftKick<D>),
    /// Midpoint predictor–corrector.
    PredictorCorrector(PredictorCorrector<D>),
    /// RK4 with frozen diffusion.
    Rk4(Rk4Frozen<D>),
}

impl<D: Dim> AnyIntegrator<D> {
    /// A new integrator of the given kind.
    pub fn new(kind: IntegratorKind) -> Self {
        match kind {
            IntegratorKind::Symplectic => AnyIntegrator::Symplectic(KickDriftKick::default()),
            IntegratorKind::PredictorCorrector => {
                AnyIntegrator::PredictorCorrector(PredictorCorrector::default())
            }
            IntegratorKind::Rk4 => AnyIntegrator::Rk4(Rk4Frozen::default()),
        }
    }
}

/// `$e` on the integrator inside an [`AnyIntegrator`].
macro_rules! each {
    ($s:expr, $i:ident => $e:expr) => {
        match $s {
            AnyIntegrator::Symplectic($i) => $e,
            AnyIntegrator::PredictorCorrector($i) => $e,
            AnyIntegrator::Rk4($i) => $e,
        }
    };
}

impl<D: Dim> Integrator<D> for AnyIntegrator<D> {
    fn name(&self) -> &str {
        each!(self, i => i.name())
    }
    fn evaluations_per_step(&self) -> usize {
        each!(self, i => i.evaluations_per_step())
    }
    fn courant(&self) -> f64 {
        each!(self, i => i.courant())
    }
    fn freezes_diffusion(&self) -> bool {
        each!(self, i => i.freezes_diffusion())
    }
    fn step<S: System<D>>(&mut self, sys: &mut S, dt: f64) {
        each!(self, i => i.step(sys, dt))
    }
    fn start_state(&self) -> &State<D> {
        each!(self, i => i.start_state())
    }
}
