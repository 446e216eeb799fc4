//! Walls that push but do not pull (`PressureGradient::wall_suction = false`).
//!
//! A uniform lattice of fluid on three rows of Adami wall particles, periodic in
//! x, no gravity. Fluid–fluid pressure pairs cancel in Σ m_i du_i/dt (the `Sum`
//! form is pairwise antisymmetric), so that sum is the force of the wall on the
//! fluid. With the fluid in tension (p < 0) and its pressure extrapolated to the
//! wall, the wall pulls the fluid towards itself; with the clip the pull is zero
//! to round-off. In compression the clip changes nothing (bitwise).

use crate::common;

use common::eos;
use glam::DVec2;
use sph_core::{EquationOfState, Kind, D2};
use sph_solver::ParticleSet;
use sph_terms::{Continuity, PressureForm, PressureGradient};

const N: usize = 20;
const DX: f64 = 1.0 / N as f64;

/// Σ m_i du_i/dt over the fluid and the largest |du_i/dt| for a uniform fluid
/// pressure `p` (eight rows, free top).
fn wall_force(p: f64, wall_suction: bool) -> (DVec2, f64) {
    let rho = eos().density(p);
    let mut set = ParticleSet::<D2>::default();
    for k in 0..8 * N {
        let x = DVec2::new(((k % N) as f64 + 0.5) * DX, ((k / N) as f64 + 0.5) * DX);
        set.push(Kind::Fluid, x, DVec2::ZERO, rho, p, 1000.0 * DX * DX);
    }
    for k in 0..3 * N {
        let x = DVec2::new(((k % N) as f64 + 0.5) * DX, -((k / N) as f64 + 0.5) * DX);
        set.push(Kind::Wall, x, DVec2::ZERO, 1000.0, 0.0, 1000.0 * DX * DX);
    }
    let terms = (
        Continuity,
        PressureGradient {
            form: PressureForm::Sum,
            wall_suction,
            ..Default::default()
        },
    );
    let s = common::sim(set, terms, true);
    let mut total = DVec2::ZERO;
    let mut largest = 0.0f64;
    for i in 0..s.len() {
        if s.kind[i] == Kind::Fluid {
            let a = s.rates()[i].q.du;
            total += a * s.state.m[i];
            largest = largest.max(a.length());
        }
    }
    (total, largest)
}

#[test]
fn a_wall_pulls_fluid_in_tension_unless_suction_is_clipped() {
    let p = -100.0;
    let (pull, _) = wall_force(p, true);
    let (clipped, largest) = wall_force(p, false);
    // The pull: of the order of p times the wall length (1 m), towards the wall.
    assert!(pull.y < 0.1 * p, "wall force with suction {pull:?}");
    assert!(
        clipped.y.abs() <= 1e-9 * p.abs(),
        "wall force with the clip {clipped:?} (largest |du/dt| {largest:e})"
    );
    // Along the wall nothing acts in either case (a periodic, uniform lattice).
    assert!(pull.x.abs() <= 1e-9 * p.abs() && clipped.x.abs() <= 1e-9 * p.abs());
}

#[test]
fn the_clip_changes_nothing_in_compression() {
    let (a, la) = wall_force(100.0, true);
    let (b, lb) = wall_force(100.0, false);
    assert!(a.y > 0.0, "the wall pushes the fluid away: {a:?}");
    assert_eq!(a, b);
    assert_eq!(la, lb);
}

/// Archimedes: the `Force` probe on a disc held in a tank of water at rest reads
/// the buoyancy ρ0 g π R² upwards and nothing sideways.
#[test]
fn a_submerged_disc_feels_its_buoyancy() {
    use sph_solver::{run_scene, Recorder};
    use std::sync::{atomic::AtomicBool, Arc};
    let scene = r#"Scene(
        name: "buoyancy", description: "disc in a tank at rest", dimension: 2,
        domain: (min: [-0.1, -0.1], max: [2.1, 2.5]), dx: 0.025, h_over_dx: 1.414,
        fluid: (rho0: 1000.0, sound_speed: Mach(mach: 0.1, velocity: 6.264)),
        body_forces: [Gravity([0.0, -9.81])],
        blocks: [Box(min: [0.0, 0.0], max: [2.0, 2.0], pressure: Hydrostatic)],
        walls: [Tank(min: [0.0, 0.0], max: [2.0, 2.4]), Disc(centre: [1.0, 1.0], radius: 0.3)],
        t_end: 0.2, output_interval: 0.01,
        probes: [
            Force(name: "fx", min: [0.6, 0.6], max: [1.4, 1.4], axis: 0),
            Force(name: "fy", min: [0.6, 0.6], max: [1.4, 1.4], axis: 1),
        ],
    )"#;
    let (scene, _) = sph_scene::parse_scene("buoyancy", scene, &[]).unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("schemes/delta-sph.ron")).unwrap();
    let (scheme, _) = sph_scene::parse_scheme("delta-sph", &text, &[]).unwrap();
    let mut rec = Recorder::default();
    let report = run_scene(&scene, &scheme, Arc::new(AtomicBool::new(false)), &mut rec).unwrap();
    assert_eq!(report.outcome.status, sph_solver::Status::Ok);
    let buoyancy = 1000.0 * 9.81 * std::f64::consts::PI * 0.3 * 0.3;
    let (fx, fy) = (rec.probe("fx").unwrap(), rec.probe("fy").unwrap());
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (mx, my) = (mean(&fx), mean(&fy));
    eprintln!(
        "buoyancy {buoyancy:.1} N/m: mean force ({mx:.1}, {my:.1}), first {:.1}",
        fy[0]
    );
    assert!(
        (my - buoyancy).abs() < 0.03 * buoyancy,
        "vertical force {my:.1} against ρ0 g π R² = {buoyancy:.1}"
    );
    assert!(mx.abs() < 0.01 * buoyancy, "horizontal force {mx:.1}");
}
