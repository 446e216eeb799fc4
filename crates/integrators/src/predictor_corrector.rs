//! Explicit midpoint predictor–corrector (two evaluations per step):
//!
//! w^{n+½} = w^n + ½Δt F(w^n),   w^{n+1} = w^n + Δt F(w^{n+½}),
//!
//! with w = (x, u, ρ, p, m). Second order.
//! Reference: J. J. Monaghan, "On the problem of penetration in particle methods",
//! J. Comput. Phys. 82 (1989) 1–15 (the predictor–corrector used in early SPH).

use crate::update::{apply, apply_from_start};
use crate::Integrator;
use sph_core::{Dim, EvalMode, State, System};

/// K_c of this integrator (a conservative value for a second-order scheme).
pub const COURANT: f64 = 0.25;

/// The predictor–corrector with its buffer, the start of the step.
#[derive(Clone, Debug, Default)]
pub struct PredictorCorrector<D: Dim> {
    w0: State<D>,
}

impl<D: Dim> Integrator<D> for PredictorCorrector<D> {
    fn name(&self) -> &str {
        "predictor-corrector"
    }
    fn evaluations_per_step(&self) -> usize {
        2
    }
    fn courant(&self) -> f64 {
        COURANT
    }
    fn step<S: System<D>>(&mut self, sys: &mut S, dt: f64) {
        step(sys, dt, &mut self.w0)
    }
    fn start_state(&self) -> &State<D> {
        &self.w0
    }
}

/// One predictor–corrector step.
pub fn step<D: Dim, S: System<D>>(sys: &mut S, dt: f64, w0: &mut State<D>) {
    let t = sys.time();
    if !sys.rates_valid() {
        sys.evaluate(EvalMode::Combined);
    }
    {
        let parts = sys.parts();
        let rates = parts.rates;
        apply_from_start(parts, w0, 0.5 * dt, |i| rates.get(i));
    }
    sys.state_advanced(true);
    sys.set_time(t + 0.5 * dt);
    sys.evaluate(EvalMode::Combined);
    {
        let parts = sys.parts();
        let rates = parts.rates;
        apply(parts, w0, dt, true, |i| rates.get(i));
    }
    sys.state_advanced(true);
    sys.set_time(t + dt);
}
