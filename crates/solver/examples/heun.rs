//! A time integrator written outside the solver: Heun's method (the explicit
//! trapezoidal rule, second order, two evaluations per step),
//!
//! w* = wⁿ + Δt F(wⁿ),   wⁿ⁺¹ = wⁿ + ½Δt [F(wⁿ) + F(w*)],
//!
//! run on the dam break with the Molteni preset's terms through the same time
//! loop as the built-in integrators. Reference: K. Heun, "Neue Methode zur
//! approximativen Integration der Differentialgleichungen einer unabhängigen
//! Veränderlichen", Z. Math. Phys. 45 (1900) 23–38.
//!
//! `cargo run --release -p sph-solver --example heun`

use sph_core::{Dim, EvalMode, RateArray, Rates, State, System, D2};
use sph_integrators::update::{apply, apply_from_start};
use sph_integrators::Integrator;
use sph_kernels::WendlandC2;
use sph_solver::{Recorder, Scheme};

/// Heun's method with its buffers: wⁿ and F(wⁿ).
#[derive(Clone, Debug, Default)]
struct Heun<D: Dim> {
    w0: State<D>,
    k1: RateArray<D>,
}

impl<D: Dim> Integrator<D> for Heun<D> {
    fn name(&self) -> &str {
        "heun"
    }
    fn evaluations_per_step(&self) -> usize {
        2
    }
    fn courant(&self) -> f64 {
        0.2
    }
    fn step<S: System<D>>(&mut self, sys: &mut S, dt: f64) {
        let t = sys.time();
        if !sys.rates_valid() {
            sys.evaluate(EvalMode::Combined);
        }
        sys.take_rates(&mut self.k1);
        let k1 = &self.k1;
        // w* = wⁿ + Δt F(wⁿ), wⁿ kept in w0.
        apply_from_start(sys.parts(), &mut self.w0, dt, |i| k1.get(i));
        sys.state_advanced(true);
        sys.set_time(t + dt);
        sys.evaluate(EvalMode::Combined);
        let parts = sys.parts();
        let k2 = parts.rates;
        apply(parts, &self.w0, dt, true, |i| {
            Rates::ZERO
                .add_scaled(&k1.get(i), 0.5)
                .add_scaled(&k2.get(i), 0.5)
        });
        sys.state_advanced(true);
    }
    fn start_state(&self) -> &State<D> {
        &self.w0
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("validation/dambreak/scene.ron"))?;
    let sets = [("dx", "0.04"), ("t_end", "0.5")].map(|(k, v)| (k.to_string(), v.to_string()));
    let (scene, _) = sph_scene::parse_scene("dambreak", &text, &sets)?;
    let preset = std::fs::read_to_string(root.join("schemes/molteni.ron"))?;
    let (spec, _) = sph_scene::parse_scheme("molteni", &preset, &[])?;
    let mut run = Scheme::from(spec)
        .with_integrator(Heun::<D2>::default())
        .build::<D2, WendlandC2>(&scene)?;
    let report = run.run(&mut Recorder::default())?;
    let o = &report.outcome;
    println!(
        "{} (K_c = {}): {:?} at t = {:.3} s after {} steps, {} evaluations, mass drift {:.1e}",
        report.scheme.integrator,
        report.scheme.time_step.courant,
        o.status,
        o.t,
        o.steps,
        report.evaluations,
        o.mass_drift()
    );
    Ok(())
}
