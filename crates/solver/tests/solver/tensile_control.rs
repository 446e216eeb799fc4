//! The tensile instability control of δ⁺-SPH (`PressureGradient::tensile_control`).
//!
//! A jittered slab of 20 rows, periodic in x, free at its top and bottom, at rest
//! under a uniform pressure p:
//!
//! * in tension (p < 0), outside the free-surface region the controlled pressure
//!   sum Σ_j (p_j − p_i) ∇W V_j vanishes exactly whatever the disorder, where the
//!   sum form leaves the tensile attraction 2p Σ_j ∇W V_j; inside the region the
//!   rates are bitwise those of the sum form (both discrete forms);
//! * in compression (p > 0) the control changes nothing (bitwise);
//! * the region is every free-surface particle and every fluid particle with one
//!   within the kernel support (checked against all pairs), with or without the
//!   δ⁺ shifting in the scheme.

use crate::common::{eos, TestSim};
use crate::shifting::{config, lattice, wave_jitter, DX, H, N};
use glam::DVec2;
use sph_core::{BoxedTerms, EquationOfState, EvalMode, Kind, System};
use sph_kernels::{Kernel, WendlandC2};
use sph_solver::Simulation;
use sph_terms::{Continuity, PressureForm, PressureGradient};

const ROWS: usize = 20;

type Sim = TestSim;

/// The slab at uniform pressure p after one evaluation, and the kernel support.
fn slab(p: f64, form: PressureForm, control: bool, shifting: bool) -> (Sim, f64) {
    let mut set = lattice(&wave_jitter(N * ROWS, 0.5, 3.7, 5.3), ROWS, 0.2);
    let rho = eos().density(p);
    for k in 0..set.len() {
        set.state.rho[k] = rho;
        set.state.p[k] = p;
        set.state.u[k] = DVec2::ZERO;
    }
    let terms = (
        Continuity,
        PressureGradient {
            form,
            tensile_control: control,
            ..Default::default()
        },
    );
    let kernel = WendlandC2::new(H, 2);
    let radius = kernel.radius();
    let mut s =
        Simulation::new(set, kernel, BoxedTerms::new(terms), config(true, shifting)).unwrap();
    s.evaluate(EvalMode::Combined);
    (s, radius)
}

/// Per fluid particle: depth below the nearer free surface, du/dt, the
/// free-surface flag and the region flag.
fn rates(
    p: f64,
    form: PressureForm,
    control: bool,
    shifting: bool,
) -> Vec<(f64, DVec2, bool, bool)> {
    let (s, _) = slab(p, form, control, shifting);
    let top = ROWS as f64 * DX;
    let rates = s.rates();
    (0..s.len())
        .filter(|&i| s.kind[i] == Kind::Fluid)
        .map(|i| {
            let y = s.state.x[i].y;
            let region = s.aux().surface_region.get(i).copied().unwrap_or(false);
            let fs = s.aux().free_surface.get(i).copied().unwrap_or(false);
            ((top - y).min(y), rates[i].q.du, fs, region)
        })
        .collect()
}

#[test]
fn in_tension_the_bulk_feels_no_uniform_pressure_and_the_surface_region_keeps_the_sum_form() {
    let p = -100.0;
    for form in [PressureForm::Sum, PressureForm::Symmetric] {
        let plain = rates(p, form, false, false);
        let tic = rates(p, form, true, false);
        let (mut bulk, mut largest_plain) = (0, 0.0f64);
        for (a, b) in plain.iter().zip(&tic) {
            let (depth, du_tic, fs, region) = *b;
            assert!(!fs || region, "a free-surface particle outside the region");
            if region {
                assert_eq!(a.1, du_tic, "{form:?}: region particle at depth {depth:.3}");
            } else {
                bulk += 1;
                largest_plain = largest_plain.max(a.1.length());
                assert_eq!(
                    du_tic,
                    DVec2::ZERO,
                    "{form:?}: bulk particle at depth {depth:.3}"
                );
            }
            // Deeper than the detection band (3 Δx) plus a support (2h = 4 Δx):
            // never in the region.
            if depth > 7.5 * DX {
                assert!(
                    !region,
                    "particle at depth {:.2} Δx in the region",
                    depth / DX
                );
            }
        }
        // The sum form does pull the disordered bulk: of the order of |p|/(ρ Δx).
        let scale = p.abs() / (1000.0 * DX);
        assert!(bulk >= 2 * N, "{bulk} bulk particles");
        assert!(
            largest_plain > 0.1 * scale,
            "{form:?}: largest bulk |du/dt| of the sum form {largest_plain:e}, scale {scale:e}"
        );
    }
}

#[test]
fn in_compression_the_control_changes_nothing() {
    for form in [PressureForm::Sum, PressureForm::Symmetric] {
        let plain = rates(100.0, form, false, false);
        let tic = rates(100.0, form, true, false);
        for (a, b) in plain.iter().zip(&tic) {
            assert_eq!(a.1, b.1);
        }
    }
}

#[test]
fn the_region_is_the_free_surface_and_its_neighbours() {
    for shifting in [false, true] {
        let (s, radius) = slab(-100.0, PressureForm::Sum, true, shifting);
        let fluid: Vec<usize> = (0..s.len()).filter(|&i| s.kind[i] == Kind::Fluid).collect();
        let fs = &s.aux().free_surface;
        let mut inside = 0;
        for &i in &fluid {
            let near = fluid.iter().any(|&j| {
                let mut r = s.state.x[i] - s.state.x[j];
                r.x -= r.x.round(); // periodic in x, unit length
                j != i && fs[j] && r.length() < radius
            });
            assert_eq!(s.aux().surface_region[i], fs[i] || near, "particle {i}");
            inside += s.aux().surface_region[i] as usize;
        }
        assert!(
            inside > 0 && inside < fluid.len(),
            "{inside} of {}",
            fluid.len()
        );
    }
}
