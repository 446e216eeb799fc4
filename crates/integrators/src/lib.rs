//! Time integrators, one file per scheme, all driving a [`sph_core::System`].
//!
//! * [`kick_drift_kick`]: symplectic velocity-Verlet class, one evaluation per step.
//! * [`predictor_corrector`]: explicit midpoint predictor–corrector, two evaluations.
//! * [`rk4_frozen`]: the seed's fourth-order Runge–Kutta with frozen diffusion.

pub mod kick_drift_kick;
pub mod predictor_corrector;
pub mod rk4_frozen;
mod update;

use sph_core::{Dim, RateArray, State, System};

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
    /// Kebab-case name.
    pub fn name(self) -> &'static str {
        match self {
            IntegratorKind::Symplectic => "symplectic",
            IntegratorKind::PredictorCorrector => "predictor-corrector",
            IntegratorKind::Rk4 => "rk4",
        }
    }
    /// Right-hand-side evaluations per step.
    pub fn evaluations_per_step(self) -> usize {
        match self {
            IntegratorKind::Symplectic => 1,
            IntegratorKind::PredictorCorrector => 2,
            IntegratorKind::Rk4 => 4,
        }
    }
    /// Default acoustic coefficient K_c of Δt_c = K_c h / c0: 1.3 for RK4 with
    /// Wendland C2 (the seed), and a conservative 0.25 for the second-order schemes.
    pub fn default_courant(self) -> f64 {
        match self {
            IntegratorKind::Rk4 => 1.3,
            _ => 0.25,
        }
    }
}

/// Scratch buffers reused from step to step (no allocation in the time loop).
#[derive(Clone, Debug, Default)]
pub struct Integrator<D: Dim> {
    /// Which scheme.
    pub kind: IntegratorKind,
    w0: State<D>,
    /// The previous rates (kick-drift-kick).
    k: RateArray<D>,
    /// The final combination built through the stages (RK4).
    acc: State<D>,
}

impl<D: Dim> Integrator<D> {
    /// A new integrator of the given kind.
    pub fn new(kind: IntegratorKind) -> Self {
        Integrator {
            kind,
            w0: State::default(),
            k: RateArray::default(),
            acc: State::default(),
        }
    }

    /// The start of the latest step (the last good state when a step fails):
    /// positions, velocities and the evolved scalar fields only (see
    /// [`State::snapshot_from`]; [`State::restore_from`] writes it back).
    pub fn start_state(&self) -> &State<D> {
        &self.w0
    }

    /// Advances `sys` by one step of size `dt`.
    pub fn step<S: System<D>>(&mut self, sys: &mut S, dt: f64) {
        match self.kind {
            IntegratorKind::Symplectic => kick_drift_kick::step(sys, dt, &mut self.w0, &mut self.k),
            IntegratorKind::PredictorCorrector => predictor_corrector::step(sys, dt, &mut self.w0),
            IntegratorKind::Rk4 => rk4_frozen::step(sys, dt, &mut self.w0, &mut self.acc),
        }
    }
}
