//! The Morris viscosity on the Taylor–Green mode: on a periodic lattice the
//! discrete operator's response to u = (−cos 2πx sin 2πy, sin 2πx cos 2πy) is
//! the kernel-smoothed Laplacian, −ν|k|² σ(|k|h) u with the continuous symbol
//!
//!   σ = −2 ∫ (1 − cos k·r) W'(r)/r dA / |k|²   (1 for |k|h → 0),
//!
//! below 1 at second order in |k|h: the viscous decay a well-resolved run can
//! reach is too slow by 1 − σ (`validation/taylor-green/README.md`). With the
//! `Sum` regularisation every pair is weighted down by η²/(r² + η²) on top.

use glam::DVec2;
use sph_core::{BoxedTerms, Eos, EvalMode, Kind, LinearEos, System, D2};
use sph_kernels::{Kernel, WendlandC2};
use sph_solver::{ParticleSet, SimConfig, Simulation};
use sph_terms::{MorrisViscosity, ViscousRegularisation};
use std::f64::consts::PI;

const NU: f64 = 0.01;

/// Σ du_i·u_i / (−ν|k|² Σ u_i·u_i) of the Morris term on the nx × nx lattice
/// with h = 2Δx.
fn lattice_symbol(nx: usize, regularisation: ViscousRegularisation) -> f64 {
    let dx = 1.0 / nx as f64;
    let eos = Eos::Linear(LinearEos {
        rho0: 1.0,
        c0: 10.0,
        background: 0.0,
    });
    let mut set = ParticleSet::<D2>::default();
    for k in 0..nx * nx {
        let x = DVec2::new(((k % nx) as f64 + 0.5) * dx, ((k / nx) as f64 + 0.5) * dx);
        let (s, c) = ((2.0 * PI * x.x).sin_cos(), (2.0 * PI * x.y).sin_cos());
        let u = DVec2::new(-s.1 * c.0, s.0 * c.1);
        set.push(Kind::Fluid, x, u, 1.0, 0.0, dx * dx);
    }
    let cfg = SimConfig {
        min: [0.0; 3],
        max: [1.0, 1.0, 0.0],
        periodic: [true, true, false],
        eos,
        wall: None,
        skin: 0.0,
        shifting: None,
        dx,
        gravity: [0.0; 3],
        bounds: Default::default(),
    };
    let term = MorrisViscosity {
        nu: NU,
        regularisation,
    };
    let mut sim = Simulation::new(
        set,
        WendlandC2::new(2.0 * dx, 2),
        BoxedTerms::new((term,)),
        cfg,
    )
    .unwrap();
    sim.evaluate(EvalMode::Combined);
    let (mut num, mut den) = (0.0, 0.0);
    for (r, u) in sim.rates().iter().zip(&sim.state.u) {
        num += r.q.du.dot(*u);
        den += u.dot(*u);
    }
    num / (-NU * 8.0 * PI * PI * den)
}

/// σ of the module's equation by the midpoint rule on a fine grid.
fn continuous_symbol(h: f64) -> f64 {
    let kernel = WendlandC2::new(h, 2);
    let (r, n) = (kernel.radius(), 1000);
    let step = 2.0 * r / n as f64;
    let mut sum = 0.0;
    for i in 0..n {
        for j in 0..n {
            let y = DVec2::new(-r + (i as f64 + 0.5) * step, -r + (j as f64 + 0.5) * step);
            let d = y.length();
            if d < r {
                sum += (1.0 - (2.0 * PI * (y.x + y.y)).cos()) * kernel.dw(d) / d;
            }
        }
    }
    -2.0 * sum * step * step / (8.0 * PI * PI)
}

#[test]
fn the_viscous_term_is_the_kernel_smoothed_laplacian_at_second_order() {
    let mut deficit = Vec::new();
    for nx in [25, 50, 100] {
        let sigma = continuous_symbol(2.0 / nx as f64);
        let floor = lattice_symbol(nx, ViscousRegularisation::Floor);
        let sum = lattice_symbol(nx, ViscousRegularisation::Sum);
        // The lattice sum is the integral to within 0.1 % at h = 2Δx (measured
        // 0.08 % below it at each nx); the Sum regularisation takes 1.4 % more
        // at every resolution (measured 1.43–1.45 %).
        approx::assert_relative_eq!(floor, sigma, max_relative = 1e-3);
        approx::assert_relative_eq!(sum / floor, 1.0 - 0.0143, max_relative = 1e-3);
        deficit.push(1.0 - sigma);
    }
    // 3.4, 0.87, 0.22 %: second order in |k|h.
    approx::assert_relative_eq!(deficit[0], 0.0344, max_relative = 0.02);
    for w in deficit.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!((1.9..2.1).contains(&order), "order {order}: {deficit:?}");
    }
}
