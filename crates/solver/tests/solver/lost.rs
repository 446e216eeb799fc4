//! Lost particles (`sph_solver::lost`): a fluid particle that leaves the domain
//! through an open side is taken out and accounted for; one that leaves through
//! a wall, or too many lost ones, stop the run.

use crate::common;

use common::{set, sim_in};
use glam::DVec2;
use sph_core::Kind;
use sph_diffusion::Xsph;
use sph_solver::{Recorder, Status};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// A layer of water 0.1 m deep in a tank 0.6 m high (domain top at 0.8 m), and
/// a block `jet` thrown straight up at 6 m/s from 0.3 m: it clears the domain
/// top at about t = 0.09 s.
fn splash(jet: &str) -> (sph_solver::RunReport, Recorder) {
    let text = format!(
        r#"Scene(
    name: "splash",
    dimension: 2,
    domain: (min: [-0.2, -0.2], max: [1.2, 0.8]),
    dx: 0.02,
    h_over_dx: 1.414,
    fluid: (rho0: 1000.0, sound_speed: Value(20.0)),
    body_forces: [Gravity([0.0, -9.81])],
    blocks: [
        Box(min: [0.0, 0.0], max: [1.0, 0.1], pressure: Hydrostatic),
        Box({jet}, velocity: Uniform([0.0, 6.0])),
    ],
    walls: [Tank(min: [0.0, 0.0], max: [1.0, 0.6])],
    t_end: 0.2,
    output_interval: 0.01,
    snapshot_interval: 0.1,
)"#
    );
    let (scene, _) = sph_scene::parse_scene("splash", &text, &[]).unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let stext = std::fs::read_to_string(root.join("schemes/delta-sph.ron")).unwrap();
    let (scheme, _) = sph_scene::parse_scheme("delta-sph", &stext, &[]).unwrap();
    let mut rec = Recorder::default();
    let report =
        sph_solver::run_scene(&scene, &scheme, Arc::new(AtomicBool::new(false)), &mut rec).unwrap();
    (report, rec)
}

#[test]
fn a_particle_thrown_out_of_the_open_top_is_taken_out_with_its_mass_and_energy() {
    let (report, rec) = splash("min: [0.49, 0.3], max: [0.51, 0.32]");
    let o = &report.outcome;
    assert_eq!(o.status, Status::Ok, "{:?}", o.reason);
    let (first, last) = (&rec.rows[0], rec.rows.last().unwrap());
    assert_eq!(first.lost.particles, 0);
    assert_eq!(last.lost.particles, 1);
    assert_eq!(o.lost, last.lost);
    // One particle of 1000 kg/m³ × 0.02² m².
    approx::assert_relative_eq!(o.lost.mass, 0.4, max_relative = 1e-12);
    let t_lost = o.lost.first_time.unwrap();
    assert!((0.08..0.1).contains(&t_lost), "lost at t = {t_lost}");
    // The mass left the domain; the scheme lost none.
    approx::assert_relative_eq!(first.mass, last.mass + o.lost.mass, max_relative = 1e-12);
    assert!(o.mass_drift().abs() < 1e-12, "{}", o.mass_drift());
    // In free flight the particle keeps ½ m u² + m g y = ½ 0.4 6² + 0.4 g 0.31.
    let e0 = 0.5 * 0.4 * 36.0 + 0.4 * 9.81 * 0.31;
    approx::assert_relative_eq!(o.lost.energy, e0, max_relative = 1e-3);
}

#[test]
fn losing_more_than_one_percent_of_the_fluid_stops_the_run() {
    // Ten particles thrown up out of 260: the limit is 2.
    let (report, _) = splash("min: [0.4, 0.3], max: [0.6, 0.34]");
    let o = &report.outcome;
    assert_eq!(o.status, Status::Unstable);
    let why = o.reason.clone().unwrap();
    assert!(why.contains("lost through open sides"), "{why}");
    assert!(o.lost.particles <= 2, "{:?}", o.lost);
}

#[test]
fn an_exit_through_a_wall_is_told_from_one_through_an_open_side() {
    // Fluid on [0, 1]² with three wall rows below y = 0, domain [-0.2, 1.2]².
    let jit = vec![(0.0, 0.0, 0.0); 400];
    let mut sim = sim_in(
        set(&jit, 20, true, |_, _| 1000.0),
        (Xsph { epsilon: 0.5 },),
        true,
        true,
    );
    let fluid: Vec<usize> = (0..sim.len())
        .filter(|&i| sim.kind[i] == Kind::Fluid)
        .collect();
    let (a, b, c) = (fluid[0], fluid[1], fluid[2]);
    // Below the floor: the wall rows lie between it and the fluid.
    sim.state.x[a] = DVec2::new(0.5, -0.25);
    // Above the open top, and out of the open left side: fluid first, or nothing.
    sim.state.x[b] = DVec2::new(0.5, 1.25);
    sim.state.x[c] = DVec2::new(-0.25, 1.1);
    let dx = 0.05;
    let w = sph_solver::lost::exit_wall(&sim, a, dx).expect("came through the floor");
    assert_eq!(sim.kind[w], Kind::Wall);
    assert!(sim.state.x[w].y < 0.0 && (sim.state.x[w].x - 0.5).abs() < 0.1);
    assert_eq!(sph_solver::lost::exit_wall(&sim, b, dx), None);
    assert_eq!(sph_solver::lost::exit_wall(&sim, c, dx), None);
    // The floor seen edge-on: lift the fluid 0.15 m clear of it, and let particles
    // leave through the left side at heights through the wall rows (y = −0.025,
    // −0.075, −0.125) and over the top row. Through the rows is through the wall;
    // 0.9 Δx above the top row, as a splash clearing the top of a wall, is an open
    // side, though the top row lies well within a kernel support of the line.
    for &k in &fluid[3..] {
        sim.state.x[k].y += 0.15;
    }
    for (y, through) in [(-0.06, true), (-0.125, true), (-0.012, true), (0.02, false)] {
        sim.state.x[c] = DVec2::new(-0.25, y);
        let w = sph_solver::lost::exit_wall(&sim, c, dx);
        assert_eq!(w.is_some(), through, "exit at y = {y}: {w:?}");
        if let Some(w) = w {
            let reach = sph_solver::lost::EXIT_LINE_REACH * dx;
            assert!(sim.state.x[w].x < 0.1 && (sim.state.x[w].y - y).abs() < reach);
        }
    }
    assert!(
        sim.cells.radius > 0.045,
        "the top row is within a support of the line"
    );
    // Without walls, the same exit is through an open side.
    let mut free = sim_in(
        set(&jit, 20, false, |_, _| 1000.0),
        (Xsph { epsilon: 0.5 },),
        false,
        true,
    );
    free.state.x[0] = DVec2::new(0.5, -0.25);
    assert_eq!(sph_solver::lost::exit_wall(&free, 0, dx), None);
}

/// A 10 × 10 block of water at rest and a 2 × 2 droplet 0.5 m away, no gravity;
/// one particle of the block (`bulk`) or of the droplet is set to 1.5 ρ0 and
/// the scene run for 5 ms with the overrides `set`.
fn density_spike(bulk: bool, set: &[(String, String)]) -> (sph_solver::Outcome, usize) {
    let text = r#"Scene(
    name: "spike",
    dimension: 2,
    domain: (min: [-1.0, -1.0], max: [1.0, 1.0]),
    dx: 0.02,
    h_over_dx: 1.414,
    fluid: (rho0: 1000.0, sound_speed: Value(20.0)),
    blocks: [
        Box(min: [0.0, 0.0], max: [0.2, 0.2]),
        Box(min: [0.7, 0.0], max: [0.74, 0.04]),
    ],
    t_end: 0.005,
    output_interval: 0.001,
)"#;
    let (scene, _) = sph_scene::parse_scene("spike", text, set).unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let stext = std::fs::read_to_string(root.join("schemes/plain-wcsph.ron")).unwrap();
    let (scheme, _) = sph_scene::parse_scheme("plain-wcsph", &stext, &[]).unwrap();
    let mut sim =
        sph_solver::build::<sph_core::D2, sph_kernels::WendlandC2>(&scene, &scheme).unwrap();
    let target = if bulk {
        DVec2::new(0.11, 0.11)
    } else {
        DVec2::new(0.71, 0.01)
    };
    let i = (0..sim.len())
        .min_by(|&a, &b| {
            let (da, db) = (sim.state.x[a] - target, sim.state.x[b] - target);
            da.length_squared().total_cmp(&db.length_squared())
        })
        .unwrap();
    sim.state.rho[i] = 1500.0;
    let fluid = sim.len();
    let mut integrator = sph_integrators::AnyIntegrator::new(scheme.integrator);
    let stop = Arc::new(AtomicBool::new(false));
    let settings = sph_solver::run_settings(&scene, &scheme, &integrator, stop);
    let probes = sph_solver::ProbeSet::from_scene(&scene);
    let mut rec = Recorder::default();
    let o = sph_solver::run(&mut sim, &mut integrator, &probes, &settings, &mut rec).unwrap();
    (o, fluid - sim.len())
}

#[test]
fn a_spray_particle_out_of_the_density_band_is_taken_out_and_a_bulk_one_stops_the_run() {
    // The droplet's four particles are within 0.06 m of one another: 4 in the
    // support of 2.83 Δx, fewer than a quarter of the full 25.1.
    let (o, removed) = density_spike(false, &[]);
    assert_eq!(o.status, Status::Ok, "{:?}", o.reason);
    assert_eq!((o.lost.particles, o.lost.out_of_band, removed), (1, 1, 1));
    approx::assert_relative_eq!(o.lost.mass, 0.4, max_relative = 1e-12);
    assert!(o.mass_drift().abs() < 1e-12, "{}", o.mass_drift());
    // In the block the particle has a full support (21 of 25.1 within
    // 2.83 Δx on the lattice): a blow-up, not spray.
    let (o, removed) = density_spike(true, &[]);
    assert_eq!(o.status, Status::Unstable);
    let why = o.reason.unwrap();
    assert!(
        why.contains("outside ρ0(1 ± 0.3)") && why.contains("not spray"),
        "{why}"
    );
    assert_eq!((o.lost.particles, removed), (0, 0));
    // With `spray_fraction: 0` every particle out of the band stops the run.
    let strict = [("stability.spray_fraction".to_string(), "0".to_string())];
    let (o, removed) = density_spike(false, &strict);
    assert_eq!(o.status, Status::Unstable);
    assert!(o.reason.unwrap().contains("4 particles in its support"));
    assert_eq!((o.lost.particles, removed), (0, 0));
}
