//! Conservation of the pair terms on random particle sets (property tests).
//!
//! * total linear momentum Σ m_i du_i/dt = 0 to round-off (periodic box, every term);
//! * total angular momentum Σ m_i x_i × du_i/dt = 0 for the central terms
//!   (pressure gradient, artificial viscosity), on a free cloud;
//! * total mass is exactly constant through integration steps.

use crate::common::eos;
use glam::DVec2;
use proptest::prelude::*;
use sph_core::{BoxedTerms, EquationOfState, EvalMode, Kind, System, Term, D2};
use sph_integrators::{AnyIntegrator, Integrator, IntegratorKind};
use sph_kernels::{Kernel, WendlandC2};
use sph_solver::{ParticleSet, SimConfig, Simulation};
use sph_terms::{
    ArtificialViscosity, Continuity, MorrisViscosity, PressureForm, PressureGradient,
    ViscousRegularisation,
};

const H: f64 = 0.06;

/// A jittered lattice (so that every particle has neighbours) with random fields.
fn particles(jitter: Vec<(f64, f64, f64, f64, f64)>, n: usize) -> ParticleSet<D2> {
    let dx = 1.0 / n as f64;
    let mut set = ParticleSet::<D2>::default();
    for (k, (a, b, u, v, r)) in jitter.into_iter().enumerate().take(n * n) {
        let (i, j) = (k % n, k / n);
        let x = DVec2::new(
            (i as f64 + 0.5 + 0.4 * a) * dx,
            (j as f64 + 0.5 + 0.4 * b) * dx,
        );
        let rho = 1000.0 * (1.0 + 0.02 * r);
        set.push(
            Kind::Fluid,
            x,
            DVec2::new(u, v),
            rho,
            eos().pressure(rho),
            rho * dx * dx,
        );
    }
    set
}

fn config(periodic: bool) -> SimConfig<D2> {
    let (min, max) = if periodic {
        ([0.0; 3], [1.0, 1.0, 0.0])
    } else {
        ([-1.0, -1.0, 0.0], [2.0, 2.0, 0.0])
    };
    SimConfig {
        min,
        max,
        periodic: [periodic, periodic, false],
        eos: eos(),
        wall: None,
        skin: 0.0,
        shifting: None,
        // No term of these tests reads Δx.
        dx: H / 1.5,
        gravity: [0.0; 3],
        bounds: Default::default(),
    }
}

fn rates(
    set: ParticleSet<D2>,
    terms: impl Term<D2> + 'static,
    periodic: bool,
) -> (Vec<DVec2>, Vec<DVec2>, Vec<f64>, Vec<f64>) {
    let mut sim = Simulation::new(
        set,
        WendlandC2::new(H, 2),
        BoxedTerms::new(terms),
        config(periodic),
    )
    .unwrap();
    sim.evaluate(EvalMode::Combined);
    let f: Vec<DVec2> = sim
        .rates()
        .iter()
        .zip(&sim.state.m)
        .map(|(r, m)| r.q.du * *m)
        .collect();
    (
        f,
        sim.state.x.clone(),
        sim.state.m.clone(),
        sim.rates().iter().map(|r| r.q.drho).collect(),
    )
}

fn jitters(n: usize) -> impl Strategy<Value = Vec<(f64, f64, f64, f64, f64)>> {
    prop::collection::vec(
        (
            -1.0f64..1.0,
            -1.0f64..1.0,
            -1.0f64..1.0,
            -1.0f64..1.0,
            -1.0f64..1.0,
        ),
        n * n,
    )
}

fn all_terms(form: PressureForm) -> impl Term<D2> + 'static {
    (
        Continuity,
        PressureGradient {
            form,
            ..Default::default()
        },
        ArtificialViscosity { alpha: 0.1 },
        MorrisViscosity::new(1e-2),
        MorrisViscosity {
            nu: 1e-2,
            regularisation: ViscousRegularisation::Floor,
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn linear_momentum_is_conserved_in_a_periodic_box(j in jitters(24), sum_form in any::<bool>()) {
        let form = if sum_form { PressureForm::Sum } else { PressureForm::Symmetric };
        let (f, _, _, _) = rates(particles(j, 24), all_terms(form), true);
        let total: DVec2 = f.iter().copied().sum();
        let scale: f64 = f.iter().map(|v| v.length()).sum();
        prop_assert!(scale > 0.0);
        prop_assert!(total.length() <= 1e-13 * scale, "|Σ m du| = {} vs Σ|m du| = {scale}", total.length());
    }

    #[test]
    fn angular_momentum_is_conserved_by_central_terms(j in jitters(16)) {
        let terms = (PressureGradient::default(), ArtificialViscosity { alpha: 0.1 });
        let set = particles(j, 16);
        let (f, x, _, _) = rates(set, terms, false);
        let torque: f64 = f.iter().zip(&x).map(|(fi, xi)| xi.perp_dot(*fi)).sum();
        let scale: f64 = f.iter().zip(&x).map(|(fi, xi)| xi.length() * fi.length()).sum();
        prop_assert!(scale > 0.0);
        prop_assert!(torque.abs() <= 1e-13 * scale, "torque {torque} vs scale {scale}");
    }
}

#[test]
fn laminar_viscosity_is_not_central() {
    // The assertion above would fail for the Morris term: check it does, so that the
    // angular-momentum test is not vacuous.
    let j: Vec<_> = (0..256)
        .map(|k| {
            let s = (k as f64 * 0.7).sin();
            (
                s,
                (k as f64 * 1.3).cos(),
                (k as f64 * 0.37).sin(),
                (k as f64 * 0.91).cos(),
                0.0,
            )
        })
        .collect();
    let (f, x, _, _) = rates(particles(j, 16), (MorrisViscosity::new(1e-2),), false);
    let torque: f64 = f.iter().zip(&x).map(|(fi, xi)| xi.perp_dot(*fi)).sum();
    let scale: f64 = f
        .iter()
        .zip(&x)
        .map(|(fi, xi)| xi.length() * fi.length())
        .sum();
    assert!(torque.abs() > 1e-8 * scale);
}

#[test]
fn total_mass_is_exact_through_steps() {
    let j: Vec<_> = (0..400)
        .map(|k| {
            (
                (k as f64).sin(),
                (k as f64 * 2.1).cos(),
                0.1 * (k as f64).cos(),
                0.0,
                0.0,
            )
        })
        .collect();
    let set = particles(j, 20);
    let m0: f64 = set.state.m.iter().sum();
    for kind in [
        IntegratorKind::Symplectic,
        IntegratorKind::PredictorCorrector,
        IntegratorKind::Rk4,
    ] {
        let mut sim = Simulation::new(
            set.clone(),
            WendlandC2::new(H, 2),
            BoxedTerms::new(all_terms(PressureForm::Symmetric)),
            config(true),
        )
        .unwrap();
        let mut int = AnyIntegrator::new(kind);
        for _ in 0..20 {
            sim.begin_step();
            int.step(&mut sim, 1e-4);
        }
        let m1: f64 = {
            // Same summation order: sort masses by original id.
            let mut v: Vec<(u32, f64)> = sim
                .id
                .iter()
                .copied()
                .zip(sim.state.m.iter().copied())
                .collect();
            v.sort_by_key(|p| p.0);
            v.iter().map(|p| p.1).sum()
        };
        assert_eq!(m0, m1, "{kind:?}");
        assert!(sim.state.rho.iter().all(|r| r.is_finite()));
    }
}
