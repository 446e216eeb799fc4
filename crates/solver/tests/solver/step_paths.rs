//! The shortcuts a [`Simulation`] takes in the integrator protocol give what the
//! protocol's plain form gives, bit for bit: the rates buffer handed over by
//! exchange instead of a copy (`System::take_rates`), the pressure closure
//! applied in the integrator's update sweep instead of a sweep of its own
//! (`Parts::closure`, `System::state_advanced`), the start-of-step snapshot taken
//! in the drift sweep, the time step's largest acceleration taken by the pair
//! pass, and the neighbour-list check skipped where the positions did not move.

use sph_core::{EvalMode, Kind, Parts, RatePair, State, System, Vector, D2};
use sph_integrators::{AnyIntegrator, Integrator, IntegratorKind};

use crate::common::{developed_case, CaseSim as Sim};

/// The dam break at dx = 0.025 with a preset, evaluated once at rest.
fn dam_break(preset: &str) -> Sim {
    let set = [("dx".to_string(), "0.025".to_string())];
    let mut sim = developed_case("dambreak", &set, preset, 0);
    sim.evaluate(EvalMode::Combined);
    sim
}

/// The protocol in its plain form: the rates copied out, no closure handed to the
/// integrator, the closure applied by `state_changed` after every update.
struct Plain<'a>(&'a mut Sim);

impl System<D2> for Plain<'_> {
    fn evaluate(&mut self, mode: EvalMode) {
        self.0.evaluate(mode)
    }
    fn rates_valid(&self) -> bool {
        self.0.rates_valid()
    }
    fn parts(&mut self) -> Parts<'_, D2> {
        Parts {
            closure: None,
            ..self.0.parts()
        }
    }
    fn state(&self) -> &State<D2> {
        self.0.state()
    }
    fn state_changed(&mut self) {
        self.0.state_changed()
    }
    fn keep_rates(&mut self) {
        self.0.keep_rates()
    }
    fn time(&self) -> f64 {
        self.0.time()
    }
    fn set_time(&mut self, t: f64) {
        self.0.set_time(t)
    }
}

/// Runs `steps` steps of `dt` on both forms and compares every field, bitwise.
fn same_steps(preset: &str, kind: IntegratorKind, steps: usize) {
    let (mut fast, mut plain) = (dam_break(preset), dam_break(preset));
    let (mut a, mut b) = (AnyIntegrator::new(kind), AnyIntegrator::new(kind));
    let dt = 2e-4;
    for _ in 0..steps {
        fast.begin_step();
        fast.set_step(dt);
        a.step(&mut fast, dt);
        plain.begin_step();
        plain.set_step(dt);
        b.step(&mut Plain(&mut plain), dt);
    }
    let (s, t) = (fast.state(), plain.state());
    assert!(
        fast.cells.builds() > 1,
        "{preset}: the run rebuilds its list"
    );
    assert_eq!(s.x, t.x, "{preset}: positions");
    assert_eq!(s.u, t.u, "{preset}: velocities");
    assert_eq!(s.rho, t.rho, "{preset}: densities");
    assert_eq!(s.p, t.p, "{preset}: pressures");
    assert_eq!(s.m, t.m, "{preset}: masses");
    assert_eq!(a.start_state().x, b.start_state().x, "{preset}: snapshot");
    assert_eq!(a.start_state().u, b.start_state().u, "{preset}: snapshot");
    // The exchanged buffers were reordered apart; walls still read zero rates.
    let rates = fast.rates();
    for i in (0..fast.len()).filter(|&i| fast.kind[i] == Kind::Wall) {
        let q = rates[i].q;
        let zero = (q.dx.norm2(), q.du.norm2(), q.drho, q.dp, q.dm) == (0.0, 0.0, 0.0, 0.0, 0.0);
        assert!(zero, "{preset}: wall {i}");
    }
}

#[test]
fn kick_drift_kick_through_the_shortcuts_is_bitwise_the_plain_protocol() {
    // Molteni: density evolved, p closed; EDAC: p evolved, no closure.
    same_steps("molteni", IntegratorKind::Symplectic, 250);
    same_steps("edac", IntegratorKind::Symplectic, 250);
}

#[test]
fn predictor_corrector_and_rk4_through_the_shortcuts_are_bitwise_the_plain_protocol() {
    same_steps("molteni", IntegratorKind::PredictorCorrector, 250);
    // δ-ALE evolves the mass and runs RK4 with frozen diffusion.
    same_steps("delta-ale", IntegratorKind::Rk4, 250);
}

/// max |du/dt| over the fluid from a copy of the rates.
fn largest_acceleration(sim: &Sim) -> f64 {
    let rates: Vec<RatePair<D2>> = sim.rates();
    (0..sim.len())
        .filter(|&i| sim.kind[i] == Kind::Fluid)
        .map(|i| (rates[i].q.du + rates[i].d.du).norm2())
        .fold(0.0, f64::max)
        .sqrt()
}

#[test]
fn the_time_steps_acceleration_is_that_of_the_latest_rates_in_every_mode() {
    let mut sim = dam_break("delta-plus");
    let mut int = AnyIntegrator::new(IntegratorKind::Rk4);
    for _ in 0..20 {
        sim.begin_step();
        sim.set_step(2e-4);
        int.step(&mut sim, 2e-4);
    }
    for mode in [EvalMode::Combined, EvalMode::Split, EvalMode::StandardOnly] {
        sim.evaluate(mode);
        let a = sim.max_acceleration();
        assert!(a > 1.0, "{mode:?}: gravity at least ({a})");
        assert_eq!(a, largest_acceleration(&sim), "{mode:?}");
    }
}
