//! Probes against exact fields: point pressures in a tank at rest against
//! ρ0 g (H − y), a wave gauge on it against H, and a line probe across a
//! Poiseuille channel against the series solution of Morris, Fox & Zhu 1997
//! (J. Comput. Phys. 136:214–226, eq. 21).

use sph_scene::{Probe, ProbeField, Scene, SchemeSpec};
use sph_solver::{Recorder, Status};
use std::f64::consts::PI;
use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

fn case(folder: &str, preset: &str) -> (Scene, SchemeSpec) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text =
        std::fs::read_to_string(root.join(format!("validation/{folder}/scene.ron"))).unwrap();
    let (scene, _) = sph_scene::parse_scene(folder, &text, &[]).unwrap();
    let stext = std::fs::read_to_string(root.join(format!("schemes/{preset}.ron"))).unwrap();
    let (scheme, _) = sph_scene::parse_scheme(preset, &stext, &[]).unwrap();
    (scene, scheme)
}

fn run(scene: &Scene, scheme: &SchemeSpec) -> Recorder {
    let mut rec = Recorder::default();
    let report =
        sph_solver::run_scene(scene, scheme, Arc::new(AtomicBool::new(false)), &mut rec).unwrap();
    assert_eq!(
        report.outcome.status,
        Status::Ok,
        "{:?}",
        report.outcome.reason
    );
    rec
}

/// Mean of a probe over the rows with t ≥ t0.
fn mean_after(rec: &Recorder, name: &str, t0: f64) -> f64 {
    let v: Vec<f64> = rec
        .rows
        .iter()
        .filter(|r| r.time >= t0)
        .map(|r| r.probes.iter().find(|(n, _)| n == name).unwrap().1)
        .collect();
    assert!(!v.is_empty());
    v.iter().sum::<f64>() / v.len() as f64
}

#[test]
fn point_probes_read_the_hydrostatic_pressure_and_a_gauge_the_depth() {
    let (mut scene, scheme) = case("hydrostatic", "delta-sph");
    let sc = sph_solver::hydrostatic_scales(&scene).unwrap();
    let (h, dx, g) = (sc.height, scene.dx, 9.81);
    scene.t_end = 5.0 * sc.time;
    let depths = [0.2, 0.4, 0.6, 0.8];
    for (k, f) in depths.iter().enumerate() {
        scene.probes.push(Probe::Point {
            name: format!("p{k}"),
            at: vec![0.37, f * h],
            field: ProbeField::Pressure,
        });
    }
    for (name, x) in [("g_mid", 0.5), ("g_side", 0.21)] {
        scene.probes.push(Probe::Gauge {
            name: name.into(),
            from: vec![x, 0.0],
            to: vec![x, 0.8],
            step: None,
            threshold: None,
        });
    }
    let rec = run(&scene, &scheme);
    let t0 = 3.0 * sc.time;
    let first = |name: &str| {
        rec.rows[0]
            .probes
            .iter()
            .find(|(n, _)| n == name)
            .unwrap()
            .1
    };
    let mut checks = Vec::new();
    for (k, f) in depths.iter().enumerate() {
        let name = format!("p{k}");
        let p = mean_after(&rec, &name, t0);
        let exact = scene.fluid.rho0 * g * (h - f * h);
        println!(
            "y = {f:.2} H: p = {p:.2} (t = 0: {:.2}), ρ0 g (H − y) = {exact:.2}",
            first(&name)
        );
        // The start is hydrostatic: the interpolation alone.
        checks.push((first(&name), exact, 1e-4 * sc.pressure));
        // After the run, the scheme's own settling: δ-SPH holds the tank's
        // pressure within 2 % of ρ0 g H (the bound of the tank-at-rest test;
        // measured +0.2 to +1.0 % here, a slow rise of the whole column).
        checks.push((p, exact, 0.02 * sc.pressure));
    }
    for name in ["g_mid", "g_side"] {
        let eta = mean_after(&rec, name, t0);
        println!(
            "{name}: η = {eta:.5} (t = 0: {:.5}; H = {h}, dx/10 = {:.4})",
            first(name),
            dx / 10.0
        );
        checks.push((eta, h, dx / 10.0));
    }
    for (v, exact, tol) in checks {
        approx::assert_abs_diff_eq!(v, exact, epsilon = tol);
    }
}

/// The Poiseuille start-up (Morris et al. 1997, eq. 21): v_x(y, t).
fn poiseuille(f: f64, nu: f64, l: f64, y: f64, t: f64) -> f64 {
    let mut v = f * y * (l - y) / (2.0 * nu);
    for n in 0..200 {
        let m = (2 * n + 1) as f64;
        let k = m * PI / l;
        v -= 4.0 * f * l * l / (nu * PI.powi(3) * m.powi(3))
            * (k * y).sin()
            * (-nu * k * k * t).exp();
    }
    v
}

#[test]
fn a_line_probe_across_poiseuille_flow_follows_the_series_solution() {
    let (mut scene, scheme) = case("poiseuille", "delta-sph");
    let (l, nu, force) = (1e-3, scene.fluid.viscosity, 2e-4);
    let points = 11;
    scene.probes.push(Probe::Line {
        name: "profile".into(),
        from: vec![0.5 * l, 0.0],
        to: vec![0.5 * l, l],
        points,
        fields: vec![ProbeField::Ux, ProbeField::Uy],
    });
    let rec = run(&scene, &scheme);
    let v_max = force * l * l / (8.0 * nu);
    // At a third of the start-up and at its end (steady to 0.01 %).
    for target in [0.1, scene.t_end] {
        let row = rec
            .rows
            .iter()
            .min_by(|a, b| (a.time - target).abs().total_cmp(&(b.time - target).abs()))
            .unwrap();
        let (name, values) = &row.lines[0];
        assert_eq!((name.as_str(), values.len()), ("profile", 2 * points));
        let mut worst: f64 = 0.0;
        // The interior points: the ends lie on the plates.
        for k in 1..points - 1 {
            let y = l * k as f64 / (points - 1) as f64;
            let exact = poiseuille(force, nu, l, y, row.time);
            let (ux, uy) = (values[k], values[points + k]);
            worst = worst.max((ux - exact).abs() / v_max);
            assert!(
                uy.abs() < 1e-3 * v_max,
                "t = {}: u_y = {uy:e} at y = {y:e}",
                row.time
            );
        }
        println!(
            "t = {:.3}: largest |u_x − exact| / V = {worst:.4}",
            row.time
        );
        // The bound of the case's `validate.ron` at L/dx = 20 (measured here:
        // 0.4 % at t = 0.1, 1.0 % at the end, the steady overshoot of the
        // case's README).
        assert!(worst < 0.02, "t = {}: {worst}", row.time);
    }
}
