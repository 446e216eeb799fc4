//! Shared fixtures of the term tests: jittered lattices on the unit square (with or
//! without wall rows below), and simulations evaluated once on them.
#![allow(dead_code)]

use glam::DVec2;
use proptest::prelude::*;
use sph_core::{BoxedTerms, Eos, EquationOfState, EvalMode, Kind, LinearEos, System, Term, D2};
use sph_kernels::{Kernel, WendlandC2};
use sph_solver::{ParticleSet, SimConfig, Simulation};
use sph_terms::{AdamiWall, WallSlip};

pub const H: f64 = 0.06;
pub const C0: f64 = 10.0;
pub const DT: f64 = 1e-3;
pub const G: [f64; 3] = [0.0, -9.81, 0.0];

pub fn eos() -> Eos {
    Eos::Linear(LinearEos {
        rho0: 1000.0,
        c0: C0,
        background: 0.0,
    })
}

/// Jittered lattice on [0, 1]², optionally with three rows of wall particles below y = 0.
pub fn set(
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

/// The lattice spacing of a set from its first particle (m = ρ Δx²).
pub fn spacing(s: &ParticleSet<D2>) -> f64 {
    (s.state.m[0] / s.state.rho[0]).sqrt()
}

/// Periodic in x (and in y without walls), or a free cloud when `free`.
pub fn sim_in(
    s: ParticleSet<D2>,
    terms: impl Term<D2> + 'static,
    walls: bool,
    free: bool,
) -> TestSim {
    let cfg = SimConfig {
        min: [-0.2, -0.2, 0.0],
        max: [1.2, 1.2, 0.0],
        periodic: [false, false, false],
        eos: eos(),
        wall: None,
        skin: 0.0,
        shifting: None,
        dx: spacing(&s),
        gravity: G,
        bounds: Default::default(),
    };
    if free {
        let mut sim =
            Simulation::new(s, WendlandC2::new(H, 2), BoxedTerms::new(terms), cfg).unwrap();
        sim.set_step(DT);
        sim.evaluate(EvalMode::Combined);
        return sim;
    }
    sim(s, terms, walls)
}

pub fn sim(s: ParticleSet<D2>, terms: impl Term<D2> + 'static, walls: bool) -> TestSim {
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
        shifting: None,
        dx: spacing(&s),
        gravity: G,
        bounds: Default::default(),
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
    let mut sim = Simulation::new(s, WendlandC2::new(H, 2), BoxedTerms::new(terms), cfg).unwrap();
    sim.set_step(DT);
    sim.evaluate(EvalMode::Combined);
    sim
}

pub fn jitter(n: usize) -> impl Strategy<Value = Vec<(f64, f64, f64)>> {
    prop::collection::vec((-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0), n * n)
}

/// The simulation of the tests' own term sets: boxed, so that every set shares
/// one compiled solver (the test binary would otherwise compile the whole
/// simulation again for each combination of terms).
pub type TestSim = Simulation<D2, WendlandC2, BoxedTerms<D2>>;

/// A simulation of the validation cases with the standard term slots.
pub type CaseSim = Simulation<D2, WendlandC2, sph_solver::slots::StandardTerms<D2>>;

/// The workspace root (validation cases and scheme presets).
pub fn root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A validation case with overrides and a scheme preset, built and run `steps`
/// steps from its start.
pub fn developed_case(case: &str, set: &[(String, String)], preset: &str, steps: usize) -> CaseSim {
    let text =
        std::fs::read_to_string(root().join(format!("validation/{case}/scene.ron"))).unwrap();
    let (scene, _) = sph_scene::parse_scene(case, &text, set).unwrap();
    let text = std::fs::read_to_string(root().join(format!("schemes/{preset}.ron"))).unwrap();
    let (scheme, _) = sph_scene::parse_scheme(preset, &text, &[]).unwrap();
    let mut run =
        sph_solver::run::preset::<D2, WendlandC2>(&scene, &scheme, Default::default()).unwrap();
    for _ in 0..steps {
        run.step();
    }
    run.sim
}
