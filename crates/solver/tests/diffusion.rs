//! Density-diffusion terms: conservation of the fluid volume (Σ_i V_i D_i = 0) and
//! of momentum, periodic and with walls; consistency on a linear density field.

use glam::DVec2;
use proptest::prelude::*;
use sph_core::{Eos, EquationOfState, EvalMode, Kind, LinearEos, Shaped, System, D2};
use sph_diffusion::{Antuono, MolteniColagrossi};
use sph_kernels::{Kernel, WendlandC2};
use sph_solver::{ParticleSet, SimConfig, Simulation};
use sph_terms::{AdamiWall, WallSlip};

const H: f64 = 0.06;
const C0: f64 = 10.0;

fn eos() -> Eos {
    Eos::Linear(LinearEos {
        rho0: 1000.0,
        c0: C0,
        background: 0.0,
    })
}

/// Jittered lattice on [0, 1]², optionally with three rows of wall particles below y = 0.
fn set(
    jit: &[(f64, f64, f64)],
    n: usize,
    walls: bool,
    rho: impl Fn(DVec2, f64) -> f64,
) -> ParticleSet<D2> {
    let dx = 1.0 / n as f64;
    let mut s = ParticleSet::<D2>::default();
    for (k, (a, b, r)) in jit.iter().enumerate().take(n * n) {
        let x = DVec2::new(
            ((k % n) as f64 + 0.5 + 0.4 * a) * dx,
            ((k / n) as f64 + 0.5 + 0.4 * b) * dx,
        );
        let d = rho(x, *r);
        s.push(
            Kind::Fluid,
            x,
            DVec2::new(*a, *b),
            d,
            eos().pressure(d),
            d * dx * dx,
        );
    }
    if walls {
        for j in 1..=3 {
            for i in 0..n {
                let x = DVec2::new((i as f64 + 0.5) * dx, -(j as f64 - 0.5) * dx);
                s.push(Kind::Wall, x, DVec2::ZERO, 1000.0, 0.0, 1000.0 * dx * dx);
            }
        }
    }
    s
}

/// Periodic in x (and in y without walls), or a free cloud when `free`.
fn sim_in<T: Shaped<D2>>(
    s: ParticleSet<D2>,
    terms: T,
    walls: bool,
    free: bool,
) -> Simulation<D2, WendlandC2, T> {
    let cfg = SimConfig {
        min: [-0.2, -0.2, 0.0],
        max: [1.2, 1.2, 0.0],
        periodic: [false, false, false],
        eos: eos(),
        wall: None,
        skin: 0.0,
    };
    if free {
        let mut sim = Simulation::new(s, WendlandC2::new(H, 2), terms, cfg).unwrap();
        sim.evaluate(EvalMode::Combined);
        return sim;
    }
    sim(s, terms, walls)
}

fn sim<T: Shaped<D2>>(s: ParticleSet<D2>, terms: T, walls: bool) -> Simulation<D2, WendlandC2, T> {
    let cfg = SimConfig {
        min: [0.0, -0.2, 0.0],
        max: [1.0, 1.2, 0.0],
        periodic: [true, !walls, false],
        eos: eos(),
        wall: walls.then_some(AdamiWall {
            slip: WallSlip::NoSlip,
            eos: eos(),
            gravity: DVec2::ZERO,
            central: None,
        }),
        skin: 0.0,
    };
    let cfg = if walls {
        cfg
    } else {
        SimConfig {
            min: [0.0; 3],
            max: [1.0, 1.0, 0.0],
            ..cfg
        }
    };
    let mut sim = Simulation::new(s, WendlandC2::new(H, 2), terms, cfg).unwrap();
    sim.evaluate(EvalMode::Combined);
    sim
}

/// (Σ V_i D_i, Σ |V_i D_i|, max |du|) over fluid particles.
fn budget<T: Shaped<D2>>(s: &Simulation<D2, WendlandC2, T>) -> (f64, f64, f64) {
    let (mut sum, mut abs, mut du) = (0.0, 0.0, 0.0f64);
    for (i, r) in s.rates().iter().enumerate() {
        if s.kind[i] == Kind::Fluid {
            let v = s.state.m[i] / s.state.rho[i] * r.q.drho;
            sum += v;
            abs += v.abs();
            du = du.max(r.q.du.length());
        }
    }
    (sum, abs, du)
}

fn jitter(n: usize) -> impl Strategy<Value = Vec<(f64, f64, f64)>> {
    prop::collection::vec((-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0), n * n)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]
    #[test]
    fn diffusion_conserves_volume_and_momentum(j in jitter(20), walls in any::<bool>()) {
        let noisy = |_: DVec2, r: f64| 1000.0 * (1.0 + 0.01 * r);
        let m = sim(set(&j, 20, walls, noisy), (MolteniColagrossi { xi: 0.1, h: H, c0: C0 },), walls);
        let a = sim(set(&j, 20, walls, noisy), (Antuono { delta: 0.1, h: H, c0: C0 },), walls);
        for (name, (sum, abs, du)) in [("molteni", budget(&m)), ("antuono", budget(&a))] {
            prop_assert!(abs > 0.0, "{name}: the term is not zero");
            prop_assert!(sum.abs() <= 1e-13 * abs, "{name}: Σ V D = {sum} vs Σ |V D| = {abs}");
            prop_assert!(du == 0.0, "{name}: diffusion changed momentum");
        }
    }

    #[test]
    fn antuono_vanishes_on_a_linear_field_molteni_does_not(j in jitter(20), a in -50.0f64..50.0, b in 10.0f64..50.0) {
        let linear = |x: DVec2, _: f64| 1000.0 + a * (x.x - 0.5) + b * x.y;
        let terms_a = (Antuono { delta: 0.1, h: H, c0: C0 },);
        let terms_m = (MolteniColagrossi { xi: 0.1, h: H, c0: C0 },);
        // A free cloud: the field is linear across every pair, and the renormalised
        // gradient is exact wherever L is invertible, edges included.
        let sa = sim_in(set(&j, 20, false, linear), terms_a, false, true);
        let sm = sim_in(set(&j, 20, false, linear), terms_m, false, true);
        let inner = |x: DVec2| x.x > 2.0 * H && x.x < 1.0 - 2.0 * H && x.y > 2.0 * H && x.y < 1.0 - 2.0 * H;
        let scale = 0.1 * H * C0 * (a.abs() + b.abs()) / H;
        let (mut max_a, mut max_m) = (0.0f64, 0.0f64);
        for i in 0..sa.len() {
            // Every particle whose renormalisation matrix is well conditioned.
            if sa.aux.lambda[i] > 0.3 {
                max_a = max_a.max(sa.rates()[i].q.drho.abs());
            }
            if inner(sm.state.x[i]) {
                max_m = max_m.max(sm.rates()[i].q.drho.abs());
            }
        }
        prop_assert!(max_a <= 1e-9 * scale, "Antuono: |D| = {max_a} (scale {scale})");
        prop_assert!(max_m > 1e-3 * scale, "Molteni: |D| = {max_m} should not vanish (scale {scale})");
    }
}
