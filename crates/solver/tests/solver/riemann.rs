//! Riemann fluxes and the acoustic damper: the PVRS fluxes vanish for a uniform
//! state and (with MUSCL) for linear fields, conserve fluid volume and momentum
//! pairwise; the acoustic damper vanishes for divergence-free fields on a lattice,
//! reproduces ξ∇(∇·u) for a compressive one, and conserves momentum.

use crate::common;

use common::*;
use glam::DVec2;
use proptest::prelude::*;
use sph_core::{EquationOfState, EvalMode, Kind, Shaped, System, D2};
use sph_diffusion::{AcousticDamper, Limiter};
use sph_kernels::WendlandC2;
use sph_riemann::{Reconstruction, RiemannSph};
use sph_solver::{ParticleSet, Simulation};
use std::f64::consts::PI;

const RECONSTRUCTIONS: [Reconstruction; 4] = [
    Reconstruction::FirstOrder,
    Reconstruction::Muscl(Limiter::VanLeer),
    Reconstruction::Muscl(Limiter::MinMod),
    Reconstruction::Muscl(Limiter::VanAlbada),
];

fn riemann(reconstruction: Reconstruction, low_dissipation: Option<f64>) -> RiemannSph {
    RiemannSph {
        reconstruction,
        low_dissipation,
    }
}

fn damper() -> AcousticDamper {
    AcousticDamper { alpha2: 0.5 }
}

/// Sets density (and the pressure of the equation of state) and velocity of the fluid.
fn with_fields(
    mut s: ParticleSet<D2>,
    f: impl Fn(DVec2, usize) -> (f64, DVec2),
) -> ParticleSet<D2> {
    for i in 0..s.len() {
        if s.kind[i] == Kind::Fluid {
            let (rho, u) = f(s.state.x[i], i);
            s.state.rho[i] = rho;
            s.state.p[i] = eos().pressure(rho);
            s.state.u[i] = u;
        }
    }
    s
}

/// (Σ V_i Θ^ρ_i/ρ_i, Σ |…|, Σ m_i du_i, Σ |m_i du_i|) over fluid particles.
fn budgets<T: Shaped<D2>>(s: &Simulation<D2, WendlandC2, T>) -> (f64, f64, DVec2, f64) {
    let (mut v, mut va, mut m, mut ma) = (0.0, 0.0, DVec2::ZERO, 0.0);
    for (i, r) in s.rates().iter().enumerate() {
        if s.kind[i] == Kind::Fluid {
            let dv = s.state.m[i] / (s.state.rho[i] * s.state.rho[i]) * r.q.drho;
            v += dv;
            va += dv.abs();
            let dm = r.q.du * s.state.m[i];
            m += dm;
            ma += dm.length();
        }
    }
    (v, va, m, ma)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(10))]
    #[test]
    fn riemann_fluxes_conserve_volume_and_momentum(j in jitter(16)) {
        // Periodic box, noisy density and random velocities.
        let noisy = |_: DVec2, r: f64| 1000.0 * (1.0 + 0.01 * r);
        for rec in RECONSTRUCTIONS {
            for ld in [None, Some(3.0)] {
                let sim = sim(set(&j, 16, false, noisy), (riemann(rec, ld),), false);
                let (v, va, m, ma) = budgets(&sim);
                prop_assert!(va > 0.0 && ma > 0.0, "{rec:?}: the fluxes are zero");
                prop_assert!(v.abs() <= 1e-13 * va, "{rec:?} {ld:?}: Σ dV/dt = {v} vs {va}");
                prop_assert!(m.length() <= 1e-13 * ma, "{rec:?} {ld:?}: Σ m du/dt = {m} vs {ma}");
            }
        }
    }

    #[test]
    fn acoustic_damper_conserves_momentum(j in jitter(16)) {
        let sim = sim(set(&j, 16, false, |_, _| 1000.0), (damper(),), false);
        let (_, _, m, ma) = budgets(&sim);
        prop_assert!(ma > 0.0);
        prop_assert!(m.length() <= 1e-13 * ma, "Σ m F_ad = {m} vs {ma}");
        prop_assert!(sim.rates().iter().all(|r| r.q.drho == 0.0));
    }

    #[test]
    fn a_uniform_state_gives_no_flux(j in jitter(16), ux in -2.0f64..2.0, uy in -2.0f64..2.0, walls in any::<bool>()) {
        let s = with_fields(set(&j, 16, walls, |_, _| 1000.0), |_, _| (1003.0, DVec2::new(ux, uy)));
        for rec in RECONSTRUCTIONS {
            let sim = sim(s.clone(), (riemann(rec, None),), walls);
            for (i, r) in sim.rates().iter().enumerate() {
                if sim.kind[i] == Kind::Fluid && !walls {
                    prop_assert!(r.q.drho.abs() <= 1e-9 && r.q.du.length() <= 1e-9,
                        "{rec:?}: dρ/dt = {}, du/dt = {}", r.q.drho, r.q.du);
                }
                // With walls, first order: Θ^ρ stays zero (fluid pairs only) while Θ^u
                // reacts to the walls. (MUSCL slopes near a wall at rest see the wall's
                // velocity: the state there is not uniform.)
                if sim.kind[i] == Kind::Fluid && walls && rec == Reconstruction::FirstOrder {
                    prop_assert!(r.q.drho.abs() <= 1e-9, "{rec:?}: dρ/dt = {}", r.q.drho);
                }
            }
        }
    }

    #[test]
    fn muscl_fluxes_vanish_on_linear_fields(j in jitter(20), a in -20.0f64..20.0, b in -2.0f64..2.0) {
        // ρ and u linear in x and y: reconstructed exactly where L is well conditioned.
        let f = |x: DVec2, _: usize| {
            (1000.0 + a * x.x + 5.0 * x.y, DVec2::new(b * x.y + 0.3 * x.x, -0.3 * x.y + b * x.x))
        };
        let s = with_fields(set(&j, 20, false, |_, _| 1000.0), f);
        let scale_rho = 1000.0 * 1.0 * 0.5;   // ρ0 |∇u| (r/h)
        let scale_u = C0 * 1000.0 * 2.0 / 1000.0; // c0 |∇u| h / h
        let mut first_order = 0.0f64;
        for rec in RECONSTRUCTIONS {
            let sim = sim_in(s.clone(), (riemann(rec, None),), false, true);
            for (i, r) in sim.rates().iter().enumerate() {
                if rec == Reconstruction::FirstOrder {
                    first_order = first_order.max(r.q.du.length());
                } else if sim.aux().lambda[i] > 0.3 {
                    prop_assert!(r.q.drho.abs() <= 1e-9 * scale_rho, "{rec:?}: dρ/dt = {}", r.q.drho);
                    prop_assert!(r.q.du.length() <= 1e-9 * scale_u, "{rec:?}: du/dt = {}", r.q.du);
                }
            }
        }
        prop_assert!(first_order > 1e-3 * scale_u, "first order: |du/dt| = {first_order} should not vanish");
    }
}

/// Damper rate on a regular periodic lattice of n × n for the velocity field `u`.
fn damper_rates(n: usize, u: impl Fn(DVec2) -> DVec2) -> Vec<(DVec2, DVec2)> {
    let zero = vec![(0.0, 0.0, 0.0); n * n];
    let s = with_fields(set(&zero, n, false, |_, _| 1000.0), |x, _| (1000.0, u(x)));
    let sim = sim(s, (damper(),), false);
    sim.rates()
        .iter()
        .zip(&sim.state.x)
        .map(|(r, x)| (*x, r.q.du))
        .collect()
}

#[test]
fn acoustic_damper_vanishes_for_divergence_free_fields_on_a_lattice() {
    let k = 2.0 * PI;
    let xi_over_rho = damper().alpha2 * C0 * H;
    // A compressive field, ∇·u = k cos kx: F/ρ ≈ ξ/ρ ∇(∇·u) = −ξ/ρ k² sin kx e_x.
    let comp = damper_rates(40, |x| DVec2::new((k * x.x).sin(), 0.0));
    let mut worst = 0.0f64;
    for (x, du) in &comp {
        let exact = -xi_over_rho * k * k * (k * x.x).sin();
        worst = worst.max((du.x - exact).abs());
        assert!(du.y.abs() <= 1e-9 * xi_over_rho * k * k);
    }
    // The kernel smoothing of a mode: relative error O((k h)²) ≈ 6 % here.
    assert!(
        worst <= 0.08 * xi_over_rho * k * k,
        "compressive: max error {worst} vs scale {}",
        xi_over_rho * k * k
    );
    // Divergence-free fields: the Taylor–Green vortex and a shear flow. On the square
    // lattice the discrete divergence of each Fourier mode is along its wave vector,
    // orthogonal to the mode's velocity: ċ = 0 and F_ad = 0 to round-off.
    let tg = damper_rates(40, |x| {
        DVec2::new(
            (k * x.x).sin() * (k * x.y).cos(),
            -(k * x.x).cos() * (k * x.y).sin(),
        )
    });
    let shear = damper_rates(40, |x| DVec2::new((k * x.y).sin(), 0.0));
    for (_, du) in tg.iter().chain(&shear) {
        assert!(
            du.length() <= 1e-10 * xi_over_rho * k * k,
            "divergence-free: |F_ad/ρ| = {}",
            du.length()
        );
    }
}

#[test]
fn riemann_and_damper_are_frozen_in_rk4() {
    let j: Vec<_> = (0..256)
        .map(|k| {
            let t = k as f64;
            ((t * 0.37).sin(), (t * 0.91).cos(), (t * 0.13).sin())
        })
        .collect();
    let s = set(&j, 16, false, |_, r| 1000.0 * (1.0 + 0.01 * r));
    let mut sim = sim(
        s,
        (riemann(Reconstruction::default(), None), damper()),
        false,
    );
    let combined: Vec<_> = sim.rates().iter().map(|r| r.q).collect();
    sim.evaluate(EvalMode::Split);
    for (r, c) in sim.rates().iter().zip(&combined) {
        assert_eq!(r.q.drho, 0.0);
        assert_eq!(r.q.du, DVec2::ZERO);
        assert_eq!(r.d.drho, c.drho);
        assert_eq!(r.d.du, c.du);
    }
}

#[test]
fn acoustic_damper_rate_stays_under_its_time_step_bound() {
    // Modes sin(2πm x) e_x, m up to the lattice's Nyquist mode: the rate |F/ρ|/|u|
    // peaks at 1.21 α₂ c0/h (S(k) ≤ 1.10/h), below 2 K_ad⁻¹ α₂ c0/h = 2.5 α₂ c0/h: the
    // frozen (forward-Euler) step of Δt = K_ad h/(α₂ c0) is stable for every mode.
    let n = 40;
    let d = damper();
    let mut peak = 0.0f64;
    for m in 1..=n / 2 {
        let k = 2.0 * PI * m as f64;
        let rates = damper_rates(n, |x| DVec2::new((k * x.x).sin(), 0.0));
        for (x, du) in &rates {
            let u = (k * x.x).sin();
            if u.abs() > 0.5 {
                peak = peak.max(du.x.abs() / u.abs());
            }
        }
    }
    let unit = d.alpha2 * C0 / H;
    assert!(
        peak > 1.0 * unit && peak < 1.3 * unit,
        "peak rate {} α₂c0/h",
        peak / unit
    );
    assert!(peak * sph_diffusion::K_AD * H / (d.alpha2 * C0) < 2.0);
}
