//! Observed order of accuracy on a smooth problem with a known solution.
//!
//! Each "particle" is an independent oscillator x'' = −ω² x with a density that
//! follows ρ' = −ρ u_x (non-separable: ρ' depends on the velocity), so
//! x = x0 cos ωt, u = −x0 ω sin ωt, ρ = ρ0 exp(−(x − x0)).

use glam::DVec2;
use sph_core::{Dim, EvalMode, Evolved, Parts, RateArray, Rates, State, System, D2};
use sph_integrators::{AnyIntegrator, Integrator, IntegratorKind};

struct Oscillators {
    state: State<D2>,
    rates: RateArray<D2>,
    frozen: RateArray<D2>,
    advance: Vec<bool>,
    valid: bool,
    t: f64,
    omega: f64,
    /// Strength of a diffusive relaxation ρ' += −κ(ρ − 1) evaluated as D.
    kappa: f64,
}

impl System<D2> for Oscillators {
    fn evaluate(&mut self, mode: EvalMode) {
        for i in 0..self.state.len() {
            let x = self.state.x[i];
            let u = self.state.u[i];
            let rho = self.state.rho[i];
            let q = Rates {
                dx: u,
                du: -x * (self.omega * self.omega),
                drho: -rho * u.x,
                dp: 0.0,
                dm: 0.0,
            };
            let d = Rates {
                drho: -self.kappa * (rho - 1.0),
                ..Rates::ZERO
            };
            match mode {
                EvalMode::Combined => self.rates.set(i, q.add_scaled(&d, 1.0)),
                EvalMode::Split => {
                    self.rates.set(i, q);
                    self.frozen.set(i, d);
                }
                EvalMode::StandardOnly => self.rates.set(i, q),
            }
        }
        self.valid = true;
    }
    fn rates_valid(&self) -> bool {
        self.valid
    }
    fn parts(&mut self) -> Parts<'_, D2> {
        Parts {
            state: &mut self.state,
            rates: &self.rates,
            frozen: Some(&self.frozen),
            advance: &self.advance,
            evolved: Evolved {
                rho: true,
                p: false,
                m: false,
            },
            closure: None,
        }
    }
    fn state(&self) -> &State<D2> {
        &self.state
    }
    fn state_changed(&mut self) {
        self.valid = false;
    }
    fn keep_rates(&mut self) {
        self.valid = true;
    }
    fn time(&self) -> f64 {
        self.t
    }
    fn set_time(&mut self, t: f64) {
        self.t = t;
    }
}

fn run(kind: IntegratorKind, steps: usize, kappa: f64) -> (Vec<f64>, f64) {
    let omega = 2.0;
    let mut s = State::<D2>::default();
    for k in 0..4 {
        s.push(
            DVec2::new(0.5 + 0.1 * k as f64, 0.0),
            DVec2::ZERO,
            1.0,
            0.0,
            1.0,
        );
    }
    let n = s.len();
    let x0: Vec<f64> = s.x.iter().map(|x| x.x).collect();
    let sized = || {
        let mut a = RateArray::new(Evolved::default());
        a.resize(n);
        a
    };
    let mut sys = Oscillators {
        state: s,
        rates: sized(),
        frozen: sized(),
        advance: vec![true; n],
        valid: false,
        t: 0.0,
        omega,
        kappa,
    };
    let t_end = 2.0;
    let dt = t_end / steps as f64;
    let mut int = AnyIntegrator::<D2>::new(kind);
    for _ in 0..steps {
        int.step(&mut sys, dt);
    }
    let rho_end = sys.state.rho.clone();
    let mut e: f64 = 0.0;
    for i in 0..n {
        let x = x0[i] * (omega * t_end).cos();
        let u = -x0[i] * omega * (omega * t_end).sin();
        let rho = (-(x - x0[i])).exp();
        e = e
            .max((sys.state.x[i].x - x).abs())
            .max((sys.state.u[i].x - u).abs())
            .max((sys.state.rho[i] - rho).abs());
    }
    (rho_end, e)
}

fn error(kind: IntegratorKind, steps: usize, kappa: f64) -> f64 {
    run(kind, steps, kappa).1
}

fn observed_order(kind: IntegratorKind, kappa: f64) -> f64 {
    let e1 = error(kind, 200, kappa);
    let e2 = error(kind, 400, kappa);
    (e1 / e2).log2()
}

#[test]
fn symplectic_is_second_order() {
    let p = observed_order(IntegratorKind::Symplectic, 0.0);
    assert!((p - 2.0).abs() < 0.1, "observed order {p}");
}

#[test]
fn predictor_corrector_is_second_order() {
    let p = observed_order(IntegratorKind::PredictorCorrector, 0.0);
    assert!((p - 2.0).abs() < 0.1, "observed order {p}");
}

#[test]
fn rk4_is_fourth_order() {
    let p = observed_order(IntegratorKind::Rk4, 0.0);
    assert!((p - 4.0).abs() < 0.15, "observed order {p}");
}

#[test]
fn frozen_diffusion_is_held_through_the_stages() {
    // With D ≠ 0 the frozen part is integrated with D(w⁰) only: first order in D.
    // Self-convergence of the density: differences between successive halvings.
    let kappa = 0.3;
    let r = |n| run(IntegratorKind::Rk4, n, kappa).0;
    let (a, b, c) = (r(100), r(200), r(400));
    let d1 = (a[0] - b[0]).abs();
    let d2 = (b[0] - c[0]).abs();
    let p = (d1 / d2).log2();
    assert!((p - 1.0).abs() < 0.1, "frozen diffusion order {p}");
    let _ = D2::N;
}
