//! Shifting and the quasi-Lagrangian terms.
//!
//! * δ⁺ moves no particle of a perfect lattice and reduces a random perturbation;
//! * at a free surface, particles with λ < λ_s are not shifted and the others only
//!   tangentially (no normal component), and the detection flags the outer rows of a
//!   free slab and nothing deeper than 3 Δx;
//! * near a wall: by default no particle with a wall particle in reach is shifted;
//!   with `NearWalls::Tangential` δu has no component along the wall direction;
//! * the consistent ALE terms vanish for δu = 0, and the density term for a
//!   uniform density whatever δu (no zeroth-order part, free surface included);
//! * momentum balance of the ALE terms (property tests, periodic box): with the
//!   mass equation Σ (m du/dt + u dm/dt) = 0 and Σ dm/dt = 0; with constant
//!   masses Σ m du/dt = −Σ u ṁ (ṁ the mass flux the scheme neglects), and = 0 in
//!   a uniform flow.

use crate::common::{eos, TestSim};
use glam::DVec2;
use proptest::prelude::*;
use sph_core::{BoxedTerms, EquationOfState, EvalMode, Kind, System, Term, D2};
use sph_kernels::{Kernel, WendlandC2};
use sph_shifting::{DeltaPlusParams, FreeSurfaceDetection, NearWalls, QuasiLagrangian};
use sph_solver::{ParticleSet, ShiftingConfig, SimConfig, Simulation};
use sph_terms::{AdamiWall, Continuity, PressureForm, PressureGradient, WallSlip};

pub(crate) const N: usize = 20;
pub(crate) const DX: f64 = 1.0 / N as f64;
pub(crate) const H: f64 = 2.0 * DX;
const U: f64 = 1.0;

/// Lattice of `rows` rows on [0, 1] × [0, rows Δx], positions jittered by
/// `amp` Δx × (a, b), fields from the same random numbers.
pub(crate) fn lattice(jit: &[(f64, f64, f64, f64)], rows: usize, amp: f64) -> ParticleSet<D2> {
    let mut s = ParticleSet::<D2>::default();
    for k in 0..N * rows {
        let (a, b, c, d) = jit.get(k).copied().unwrap_or_default();
        let x = DVec2::new(
            ((k % N) as f64 + 0.5 + amp * a) * DX,
            ((k / N) as f64 + 0.5 + amp * b) * DX,
        );
        let rho = 1000.0 * (1.0 + 0.01 * c);
        s.push(
            Kind::Fluid,
            x,
            DVec2::new(c, d),
            rho,
            eos().pressure(rho),
            1000.0 * DX * DX,
        );
    }
    s
}

/// Position jitter (sin((k + o) a), cos((k + o) b)) for `count` particles, fields
/// unperturbed: the (a, b, c, d) entries of [`lattice`].
pub(crate) fn wave_jitter(count: usize, o: f64, a: f64, b: f64) -> Vec<(f64, f64, f64, f64)> {
    (0..count)
        .map(|k| {
            let t = k as f64 + o;
            ((t * a).sin(), (t * b).cos(), 0.0, 0.0)
        })
        .collect()
}

/// Periodic in x; periodic in y too unless `surface` (then the top is free).
pub(crate) fn config(surface: bool, shifting: bool) -> SimConfig<D2> {
    SimConfig {
        min: [0.0, if surface { -0.5 } else { 0.0 }, 0.0],
        max: [1.0, if surface { 1.5 } else { 1.0 }, 0.0],
        periodic: [true, !surface, false],
        eos: eos(),
        wall: None,
        skin: 0.0,
        shifting: shifting.then_some(ShiftingConfig {
            params: DeltaPlusParams::default(),
            detection: FreeSurfaceDetection::default(),
            u_ref: U,
            dx: DX,
        }),
        dx: DX,
        gravity: [0.0; 3],
        bounds: Default::default(),
    }
}

fn sim(
    s: ParticleSet<D2>,
    terms: impl Term<D2> + 'static,
    surface: bool,
    shifting: bool,
) -> TestSim {
    Simulation::new(
        s,
        WendlandC2::new(H, 2),
        BoxedTerms::new(terms),
        config(surface, shifting),
    )
    .unwrap()
}

/// Mean |Σ_j ∇W_ij V_j| h over particles: zero on a perfect lattice, the
/// "concentration gradient" that shifting diffuses away.
fn disorder(s: &TestSim) -> f64 {
    let n = s.len();
    // n_i = −L_i Σ ∇W V_j from the renormalisation pre-pass; use |Σ ∇W V| directly.
    let k = WendlandC2::new(H, 2);
    let mut total = 0.0;
    for i in 0..n {
        let mut g = DVec2::ZERO;
        for j in 0..n {
            let mut r = s.state.x[i] - s.state.x[j];
            r -= r.round(); // periodic unit box
            let d = r.length();
            if j != i && d < k.radius() {
                let (_, dw) = k.w_dw_over_r(d);
                g += r * dw * (s.state.m[j] / s.state.rho[j]);
            }
        }
        total += g.length() * H;
    }
    total / n as f64
}

#[test]
fn a_perfect_lattice_is_not_shifted() {
    let mut s = sim(lattice(&[], N, 0.0), (Continuity,), false, true);
    s.evaluate(EvalMode::Combined);
    let max = s
        .aux()
        .delta_u
        .iter()
        .map(|d| d.length())
        .fold(0.0, f64::max);
    assert!(max < 1e-12 * U, "max |δu| = {max:e}");
}

#[test]
fn shifting_reduces_a_random_perturbation() {
    let jit: Vec<(f64, f64, f64, f64)> = (0..N * N)
        .map(|k| {
            let t = k as f64;
            ((t * 12.9898).sin(), (t * 78.233).sin(), 0.0, 0.0)
        })
        .map(|(a, b, _, _)| (a, b, 0.0, 0.0))
        .collect();
    let mut s = sim(lattice(&jit, N, 0.25), (Continuity,), false, true);
    let before = disorder(&s);
    // Pure shifting: x ← x + δu Δt with Δt = 0.25 h/c0 worth of a U = 1 flow.
    let dt = 0.25 * H / U;
    for _ in 0..40 {
        s.evaluate(EvalMode::Combined);
        let du = s.aux().delta_u.clone();
        for (x, d) in s.state.x.iter_mut().zip(&du) {
            *x += *d * dt;
        }
        s.state_changed();
        s.begin_step();
    }
    let after = disorder(&s);
    eprintln!("disorder {before:.3e} -> {after:.3e}");
    assert!(
        after < 0.3 * before,
        "disorder {before:.3e} -> {after:.3e} (expected at least a 70 % reduction)"
    );
}

#[test]
fn free_surface_particles_are_never_shifted_across_the_surface() {
    let rows = 10;
    let jit = wave_jitter(N * rows, 0.5, 3.7, 5.3);
    let mut s = sim(lattice(&jit, rows, 0.2), (Continuity,), true, true);
    s.evaluate(EvalMode::Combined);
    let top = rows as f64 * DX;
    let (mut surface, mut tangential, mut frozen) = (0, 0, 0);
    for i in 0..s.len() {
        let y = s.state.x[i].y;
        let fs = s.aux().free_surface[i];
        // The slab is free at its top and its bottom.
        let depth = (top - y).min(y);
        if depth < 0.5 * DX {
            assert!(fs, "outer-row particle at y = {y:.4} not detected");
        }
        assert!(
            !fs || depth < 3.0 * DX,
            "particle at depth {:.2} Δx flagged",
            depth / DX
        );
        if fs {
            surface += 1;
            let du = s.aux().delta_u[i];
            if s.aux().lambda[i] < 0.4 {
                assert_eq!(du, DVec2::ZERO);
                frozen += 1;
            } else {
                let n = s.aux().normal[i].normalize_or_zero();
                assert!(
                    n.dot(du).abs() <= 1e-12 * du.length().max(1e-300),
                    "normal part {:e}",
                    n.dot(du)
                );
                tangential += 1;
            }
        }
    }
    eprintln!("{surface} surface particles: {tangential} shifted tangentially, {frozen} frozen");
    assert!(surface >= 2 * N, "{surface} surface particles");
    assert!(tangential > 0 || frozen > 0);
}

/// A jittered slab of 8 rows on three wall rows (y < 0), periodic in x, the top
/// free: for every fluid particle, its height y, δu for the given near-wall
/// treatment and the wall direction s_i = Σ_wall ∇_iW_ij m_j/ρ0.
fn shifting_over_a_floor(near_walls: NearWalls) -> Vec<(f64, DVec2, DVec2)> {
    let rows = 8;
    let jit = wave_jitter(N * rows, 0.25, 7.1, 2.9);
    let mut set = lattice(&jit, rows, 0.2);
    for k in 0..3 * N {
        let x = DVec2::new(((k % N) as f64 + 0.5) * DX, -((k / N) as f64 + 0.5) * DX);
        set.push(Kind::Wall, x, DVec2::ZERO, 1000.0, 0.0, 1000.0 * DX * DX);
    }
    let mut config = config(true, true);
    config.wall = Some(AdamiWall {
        slip: WallSlip::NoSlip,
        eos: eos(),
        gravity: DVec2::ZERO,
        central: None,
    });
    if let Some(sh) = config.shifting.as_mut() {
        sh.params.near_walls = near_walls;
    }
    let k = WendlandC2::new(H, 2);
    let mut s = Simulation::new(set, k, BoxedTerms::new((Continuity,)), config).unwrap();
    s.evaluate(EvalMode::Combined);
    let wall_direction = |i: usize| {
        let mut g = DVec2::ZERO;
        for j in (0..s.len()).filter(|&j| s.kind[j] == Kind::Wall) {
            let mut r = s.state.x[i] - s.state.x[j];
            r.x -= r.x.round(); // periodic in x, unit length
            let d = r.length();
            if d < k.radius() {
                g += r * (k.w_dw_over_r(d).1 * s.state.m[j] / 1000.0);
            }
        }
        g
    };
    (0..s.len())
        .filter(|&i| s.kind[i] == Kind::Fluid)
        .map(|i| (s.state.x[i].y, s.aux().delta_u[i], wall_direction(i)))
        .collect()
}

#[test]
fn particles_within_reach_of_a_wall_are_not_shifted_by_default() {
    let (mut near, mut shifted_far) = (0, 0);
    for (y, du, s) in shifting_over_a_floor(NearWalls::Off) {
        if s != DVec2::ZERO {
            near += 1;
            assert_eq!(
                du,
                DVec2::ZERO,
                "particle at y = {y:.4} shifted near the wall"
            );
        } else if du != DVec2::ZERO {
            shifted_far += 1;
        }
    }
    // The support (2h = 4 Δx) reaches the wall from the first four rows.
    assert!(near >= 3 * N, "{near} particles with the wall in reach");
    assert!(
        shifted_far > 0,
        "no particle away from the wall was shifted"
    );
}

#[test]
fn tangential_shifting_near_a_wall_has_no_component_along_the_wall_direction() {
    let (mut near, mut moved) = (0, 0);
    for (y, du, s) in shifting_over_a_floor(NearWalls::Tangential) {
        if s != DVec2::ZERO {
            near += 1;
            let n = s.normalize();
            assert!(
                n.dot(du).abs() <= 1e-12 * U,
                "particle at y = {y:.4}: δu·ŝ = {:e}",
                n.dot(du)
            );
            // The wall is below: s_i points down, into the wall.
            assert!(n.y < -0.9, "wall direction {n:?} at y = {y:.4}");
            if du != DVec2::ZERO {
                moved += 1;
            }
        }
    }
    assert!(near >= N, "{near} particles next to the wall");
    assert!(
        moved > 0,
        "no particle next to the wall was shifted tangentially"
    );
}

#[test]
fn the_ale_terms_vanish_without_shifting() {
    let jit: Vec<(f64, f64, f64, f64)> = (0..N * N)
        .map(|k| {
            (
                (k as f64).sin(),
                (k as f64).cos(),
                (2.0 * k as f64).sin(),
                0.3,
            )
        })
        .collect();
    let mut s = sim(
        lattice(&jit, N, 0.3),
        (QuasiLagrangian { mass: true },),
        false,
        false,
    );
    s.evaluate(EvalMode::Combined);
    for r in s.rates() {
        assert_eq!((r.q.drho, r.q.du, r.q.dm), (0.0, DVec2::ZERO, 0.0));
    }
}

#[test]
fn the_ale_density_term_vanishes_for_a_uniform_density() {
    let rows = 10;
    let jit: Vec<(f64, f64, f64, f64)> = (0..N * rows)
        .map(|k| ((k as f64 * 1.3).sin(), (k as f64 * 0.7).cos(), 0.0, 0.0))
        .collect();
    let mut set = lattice(&jit, rows, 0.3);
    set.state.rho.iter_mut().for_each(|r| *r = 1000.0);
    // A free slab: the sum Σ_j ∇W_ij V_j is large at its faces.
    let mut s = sim(set, (QuasiLagrangian { mass: false },), true, false);
    for (k, d) in s.aux_mut().delta_u.iter_mut().enumerate() {
        *d = DVec2::new((k as f64).sin(), (k as f64).cos()) * 0.1;
    }
    s.evaluate(EvalMode::Combined);
    for r in s.rates() {
        assert_eq!(r.q.drho, 0.0);
    }
}

/// Rates of the ALE terms (with the symmetric pressure gradient) for a random δu.
fn ale_rates(
    jit: &[(f64, f64, f64, f64)],
    shift: &[(f64, f64)],
    mass: bool,
    uniform: bool,
) -> (Vec<DVec2>, Vec<DVec2>, Vec<f64>, Vec<f64>) {
    let mut set = lattice(jit, N, 0.35);
    if uniform {
        set.state
            .u
            .iter_mut()
            .for_each(|u| *u = DVec2::new(0.7, -0.2));
    }
    let terms = (
        PressureGradient {
            form: PressureForm::Symmetric,
            ..Default::default()
        },
        QuasiLagrangian { mass },
    );
    let mut s = sim(set, terms, false, false);
    for (d, (a, b)) in s.aux_mut().delta_u.iter_mut().zip(shift) {
        *d = DVec2::new(*a, *b) * 0.05;
    }
    s.evaluate(EvalMode::Combined);
    let du = s.rates().iter().map(|r| r.q.du).collect();
    let dm = s.rates().iter().map(|r| r.q.dm).collect();
    (du, s.state.u.clone(), s.state.m.clone(), dm)
}

fn jitters() -> impl Strategy<Value = Vec<(f64, f64, f64, f64)>> {
    prop::collection::vec(
        (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0),
        N * N,
    )
}

fn shifts() -> impl Strategy<Value = Vec<(f64, f64)>> {
    prop::collection::vec((-1.0f64..1.0, -1.0f64..1.0), N * N)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    #[test]
    fn delta_ale_conserves_mass_and_momentum(j in jitters(), d in shifts()) {
        let (du, u, m, dm) = ale_rates(&j, &d, true, false);
        let scale: f64 = (0..du.len()).map(|i| m[i] * du[i].length() + u[i].length() * dm[i].abs()).sum();
        let p: DVec2 = (0..du.len()).map(|i| du[i] * m[i] + u[i] * dm[i]).sum();
        let mass: f64 = dm.iter().sum();
        let mscale: f64 = dm.iter().map(|x| x.abs()).sum();
        prop_assert!(scale > 0.0 && mscale > 0.0);
        prop_assert!(p.length() <= 1e-12 * scale, "momentum {:e} of {:e}", p.length(), scale);
        prop_assert!(mass.abs() <= 1e-12 * mscale, "mass {:e} of {:e}", mass, mscale);
    }

    #[test]
    fn quasi_lagrangian_momentum_changes_only_by_the_neglected_mass_flux(j in jitters(), d in shifts()) {
        let (du, u, m, _) = ale_rates(&j, &d, false, false);
        // The same δu with the mass equation gives the flux ṁ the constant-mass scheme neglects.
        let (_, _, _, mdot) = ale_rates(&j, &d, true, false);
        let lhs: DVec2 = (0..du.len()).map(|i| du[i] * m[i]).sum();
        let rhs: DVec2 = (0..du.len()).map(|i| -u[i] * mdot[i]).sum();
        let scale: f64 = (0..du.len()).map(|i| m[i] * du[i].length()).sum();
        prop_assert!(lhs.length() > 1e-9 * scale, "the invariant is not trivial here");
        prop_assert!((lhs - rhs).length() <= 1e-12 * scale, "{lhs} vs {rhs}");
    }

    #[test]
    fn quasi_lagrangian_conserves_momentum_in_a_uniform_flow(j in jitters(), d in shifts()) {
        let (du, _, m, _) = ale_rates(&j, &d, false, true);
        let p: DVec2 = (0..du.len()).map(|i| du[i] * m[i]).sum();
        let scale: f64 = (0..du.len()).map(|i| m[i] * du[i].length()).sum();
        prop_assert!(p.length() <= 1e-12 * scale, "{:e} of {:e}", p.length(), scale);
    }
}
