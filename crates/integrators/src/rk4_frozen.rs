//! Fourth-order Runge–Kutta with frozen diffusion, exactly as in the seed document:
//!
//! w⁽⁰⁾ = wⁿ
//! w⁽¹⁾ = w⁽⁰⁾ + Q(w⁽⁰⁾) Δt/2 + D(w⁽⁰⁾) Δt/2
//! w⁽²⁾ = w⁽⁰⁾ + Q(w⁽¹⁾) Δt/2 + D(w⁽⁰⁾) Δt/2
//! w⁽³⁾ = w⁽⁰⁾ + Q(w⁽²⁾) Δt   + D(w⁽⁰⁾) Δt
//! w⁽⁴⁾ = w⁽⁰⁾ + [Q(w⁽⁰⁾) + 2Q(w⁽¹⁾) + 2Q(w⁽²⁾) + Q(w⁽³⁾)] Δt/6 + D(w⁽⁰⁾) Δt
//! wⁿ⁺¹ = w⁽⁴⁾
//!
//! Q are the standard SPH terms, D every term of class
//! [`sph_core::TermClass::Diffusive`]: D is evaluated once per step, at w⁽⁰⁾, in the
//! same fused pass as Q(w⁽⁰⁾). Fourth order in Q; the frozen D is first order in
//! time, which is harmless because D itself vanishes as h → 0.
//! References: A. Jameson, W. Schmidt, E. Turkel, AIAA paper 81-1259 (1981);
//! M. Antuono, A. Colagrossi, S. Marrone, "Numerical diffusive terms in
//! weakly-compressible SPH schemes", Comput. Phys. Commun. 183 (2012) 2570–2580.

use crate::update::{accumulate, apply};
use crate::Integrator;
use sph_core::{Dim, EvalMode, Parts, RateArray, State, System};

/// K_c of RK4 with Wendland C2 (the seed's 1.3).
pub const COURANT: f64 = 1.3;

/// RK4 with frozen diffusion and its buffers: w⁽⁰⁾ and the final combination
/// built through the stages.
#[derive(Clone, Debug, Default)]
pub struct Rk4Frozen<D: Dim> {
    w0: State<D>,
    acc: State<D>,
}

impl<D: Dim> Integrator<D> for Rk4Frozen<D> {
    fn name(&self) -> &str {
        "rk4"
    }
    fn evaluations_per_step(&self) -> usize {
        4
    }
    fn courant(&self) -> f64 {
        COURANT
    }
    fn freezes_diffusion(&self) -> bool {
        true
    }
    fn step<S: System<D>>(&mut self, sys: &mut S, dt: f64) {
        step(sys, dt, &mut self.w0, &mut self.acc)
    }
    fn start_state(&self) -> &State<D> {
        &self.w0
    }
}

/// One RK4 step with frozen diffusion. `w0` receives w⁽⁰⁾; `acc` builds w⁽⁴⁾
/// stage by stage, w⁽⁰⁾ + [Q(w⁽⁰⁾) + 2Q(w⁽¹⁾) + 2Q(w⁽²⁾)] Δt/6 + D(w⁽⁰⁾) Δt, so
/// that no stage's Q needs to be kept.
pub fn step<D: Dim, S: System<D>>(sys: &mut S, dt: f64, w0: &mut State<D>, acc: &mut State<D>) {
    let t = sys.time();
    sys.evaluate(EvalMode::Split);
    {
        let parts = sys.parts();
        let (ev, adv) = (parts.evolved, parts.advance);
        let state = &*parts.state;
        rayon::join(
            || w0.snapshot_from(state, ev),
            || acc.snapshot_from(state, ev),
        );
        let (q, d) = (parts.rates, frozen(&parts));
        accumulate(acc, adv, ev, dt, |i| {
            d.get(i).add_scaled(&q.get(i), 1.0 / 6.0)
        });
        apply(parts, w0, 0.5 * dt, true, |i| {
            q.get(i).add_scaled(&d.get(i), 1.0)
        });
    }
    // Stages 2 and 3 (weights 2), stage 4 (weight 1) with its final combination.
    for (stage, (t_eval, h_next)) in [(0.5, 0.5), (0.5, 1.0), (1.0, 1.0)].into_iter().enumerate() {
        sys.state_advanced(true);
        sys.set_time(t + t_eval * dt);
        sys.evaluate(EvalMode::StandardOnly);
        let parts = sys.parts();
        let (q, d) = (parts.rates, frozen(&parts));
        if stage == 2 {
            apply(parts, acc, dt / 6.0, true, |i| q.get(i));
        } else {
            accumulate(acc, parts.advance, parts.evolved, dt / 3.0, |i| q.get(i));
            apply(parts, w0, h_next * dt, true, |i| {
                q.get(i).add_scaled(&d.get(i), 1.0)
            });
        }
    }
    sys.state_advanced(true);
    sys.set_time(t + dt);
}

/// The frozen D of the step: every stage follows the split evaluation of its first.
fn frozen<'a, D: Dim>(parts: &Parts<'a, D>) -> &'a RateArray<D> {
    parts
        .frozen
        .expect("RK4 with frozen diffusion: the step's split evaluation holds D")
}
