//! The time-step bound of the δ-LES coefficients (`Simulation::flow_dt_bound`):
//! taken over the pair coefficients the terms apply.
//!
//! * Under a uniform shear u = (γy, 0) every particle has ‖D_i‖ = γ (the
//!   renormalised gradient is exact for a linear field), every pair coefficient
//!   is the particle one, and the bound is K h²/((C l)² γ) of each term, to
//!   round-off.
//! * With one particle at 40 times the strain of the others, the bound is set by
//!   the harmonic mean of its pairs, 2·40/41 times the others' strain, not by 40.
//! * A scheme without such a term has no bound.

use crate::common::TestSim;
use crate::shifting::{config, lattice, DX, H, N};
use approx::assert_relative_eq;
use glam::DVec2;
use sph_core::{BoxedTerms, EvalMode, System, Term, D2};
use sph_kernels::{Kernel, WendlandC2};
use sph_shifting::{LesDiffusion, LesViscosity};
use sph_solver::Simulation;
use sph_terms::Continuity;

const ROWS: usize = 10;
const SHEAR: f64 = 2.0;

fn viscosity() -> LesViscosity {
    LesViscosity {
        cs: 0.12,
        l_over_dx: 1.0,
    }
}

fn diffusion() -> LesDiffusion {
    LesDiffusion {
        c_delta: 6.0,
        l_over_dx: 1.0,
        k_delta: 0.25,
    }
}

/// A slab, periodic in x, in uniform shear, after one evaluation.
fn sheared(terms: impl Term<D2> + 'static) -> TestSim {
    let mut set = lattice(&[], ROWS, 0.0);
    for k in 0..set.len() {
        set.state.u[k] = DVec2::new(SHEAR * set.state.x[k].y, 0.0);
    }
    let mut s = Simulation::new(
        set,
        WendlandC2::new(H, 2),
        BoxedTerms::new(terms),
        config(true, false),
    )
    .unwrap();
    s.evaluate(EvalMode::Combined);
    s
}

#[test]
fn uniform_shear_gives_the_particle_bound_of_each_term() {
    let v = viscosity();
    let mut s = sheared((Continuity, v));
    for &d in &s.aux().strain {
        assert_relative_eq!(d, SHEAR, max_relative = 1e-10);
    }
    let expected = 0.125 * H * H / ((v.cs * DX).powi(2) * SHEAR);
    assert_relative_eq!(s.flow_dt_bound().unwrap(), expected, max_relative = 1e-10);

    let d = diffusion();
    let mut s = sheared((Continuity, d));
    let expected = d.k_delta * H * H / ((d.c_delta * DX).powi(2) * SHEAR);
    assert_relative_eq!(s.flow_dt_bound().unwrap(), expected, max_relative = 1e-10);

    // Both: the smaller of the two.
    let mut s = sheared((Continuity, v, d));
    assert_relative_eq!(s.flow_dt_bound().unwrap(), expected, max_relative = 1e-10);
}

#[test]
fn one_strained_particle_bounds_the_step_through_its_pairs() {
    let d = diffusion();
    let mut s = sheared((Continuity, d));
    let outlier = ROWS / 2 * N + N / 2;
    for (k, e) in s.aux_mut().strain.iter_mut().enumerate() {
        *e = if k == outlier { 40.0 } else { 1.0 };
    }
    let c = (d.c_delta * DX).powi(2);
    let pair = 2.0 * 40.0 / 41.0;
    let expected = d.k_delta * H * H / (c * pair);
    // The largest particle value would give a bound 40/(80/41) ≈ 20 times smaller.
    assert_relative_eq!(s.flow_dt_bound().unwrap(), expected, max_relative = 1e-12);
}

#[test]
fn no_flow_dependent_term_no_bound() {
    let mut s = sheared((Continuity, sph_terms::PressureGradient::default()));
    assert_eq!(s.flow_dt_bound(), None);
}
