//! Symplectic kick-drift-kick (velocity Verlet) with one evaluation per step:
//!
//! x^{n+1} = x^n + Δt (ẋ^n + ½Δt u̇^n),
//! w̃^{n+1} = w^n + Δt ẇ^n               (Euler prediction of u, ρ, p, m),
//! ẇ^{n+1} = F(x^{n+1}, w̃^{n+1}),
//! w^{n+1} = w^n + ½Δt (ẇ^n + ẇ^{n+1}),
//!
//! where w = (u, ρ, p, m). The rates of the end of a step are reused at the start
//! of the next (first-same-as-last), so a step costs one evaluation. For a
//! separable Hamiltonian (u̇ = a(x)) this is exactly velocity Verlet, symplectic
//! and time-reversible; the velocity-dependent terms of SPH enter through the
//! O(Δt²) prediction, which keeps the scheme second order.
//! Reference: L. Verlet, Phys. Rev. 159 (1967) 98; for SPH, J. J. Monaghan,
//! "Smoothed particle hydrodynamics", Rep. Prog. Phys. 68 (2005) 1703–1759, §11.

use crate::update::{apply, apply_from_start};
use crate::Integrator;
use sph_core::{Dim, EvalMode, RateArray, State, System};

/// K_c of this integrator (a conservative value for a second-order scheme).
pub const COURANT: f64 = 0.25;

/// Kick-drift-kick with its buffers: the start of the step and the rates it
/// began with.
#[derive(Clone, Debug, Default)]
pub struct KickDriftKick<D: Dim> {
    w0: State<D>,
    prev: RateArray<D>,
}

impl<D: Dim> Integrator<D> for KickDriftKick<D> {
    fn name(&self) -> &str {
        "symplectic"
    }
    fn evaluations_per_step(&self) -> usize {
        1
    }
    fn courant(&self) -> f64 {
        COURANT
    }
    fn step<S: System<D>>(&mut self, sys: &mut S, dt: f64) {
        step(sys, dt, &mut self.w0, &mut self.prev)
    }
    fn start_state(&self) -> &State<D> {
        &self.w0
    }
}

/// One kick-drift-kick step.
pub fn step<D: Dim, S: System<D>>(
    sys: &mut S,
    dt: f64,
    w0: &mut State<D>,
    prev: &mut RateArray<D>,
) {
    let t = sys.time();
    if !sys.rates_valid() {
        sys.evaluate(EvalMode::Combined);
    }
    // The rates of the step's start become `prev` (an exchange of buffers where
    // the system allows it), and the state's snapshot is taken in the sweep
    // that drifts it.
    sys.take_rates(prev);
    {
        let pr: &RateArray<D> = prev;
        apply_from_start(sys.parts(), w0, dt, |i| {
            let mut r = pr.get(i);
            r.dx += r.du * (0.5 * dt);
            r
        });
    }
    sys.state_advanced(true);
    sys.set_time(t + dt);
    sys.evaluate(EvalMode::Combined);
    {
        let parts = sys.parts();
        let rates = parts.rates;
        let pr: &RateArray<D> = prev;
        apply(parts, w0, dt, false, |i| {
            let mut r = pr.get(i).add_scaled(&rates.get(i), 1.0);
            r.du *= 0.5;
            r.drho *= 0.5;
            r.dp *= 0.5;
            r.dm *= 0.5;
            r
        });
    }
    sys.state_advanced(false);
    sys.keep_rates();
}
