//! The tank at rest (`validation/hydrostatic`), the test that tells the diffusion
//! models apart near a free surface: run to t √(g/H) = 10 here (the validation
//! study, `just study hydrostatic`, the `diffusion_study` example of
//! `sph-compare`, runs to 50).
//! Molteni–Colagrossi's term is inconsistent at the free surface and drains the
//! bottom pressure; the consistent models (δ-SPH, Fourtakas, EDAC) hold it.

use sph_solver::{Recorder, RestFigures};
use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// Runs a preset on the tank to t √(g/H) = `t_over_tref`; `alpha` overrides the
/// preset's numerical viscosity.
fn figures(preset: &str, t_over_tref: f64, alpha: Option<f64>) -> RestFigures {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("validation/hydrostatic/scene.ron")).unwrap();
    let (mut scene, _) = sph_scene::parse_scene("hydrostatic", &text, &[]).unwrap();
    let sc = sph_solver::hydrostatic_scales(&scene).unwrap();
    scene.t_end = t_over_tref * sc.time;
    let stext = std::fs::read_to_string(root.join(format!("schemes/{preset}.ron"))).unwrap();
    let (mut scheme, _) = sph_scene::parse_scheme(preset, &stext, &[]).unwrap();
    if let Some(a) = alpha {
        scheme.set_viscosity_alpha(a);
    }
    let mut rec = Recorder::default();
    let report =
        sph_solver::run_scene(&scene, &scheme, Arc::new(AtomicBool::new(false)), &mut rec).unwrap();
    let out = report.outcome;
    assert_eq!(
        out.status,
        sph_solver::Status::Ok,
        "{preset}: {:?}",
        out.reason
    );
    RestFigures::from_recording(&rec, ("max_speed", "p_bottom", "surface"), &sc, scene.dx).unwrap()
}

#[test]
fn consistent_models_hold_the_tank_at_rest_molteni_drifts() {
    let m = figures("molteni", 10.0, None);
    println!("molteni: {m:?}");
    assert!(
        m.bottom_pressure_drift < -0.04,
        "Molteni's drift should show: {m:?}"
    );
    for preset in ["delta-sph", "fourtakas", "edac"] {
        let f = figures(preset, 10.0, None);
        println!("{preset}: {f:?}");
        assert!(
            f.bottom_pressure_drift.abs() < 0.02,
            "{preset}: bottom pressure drifts: {f:?}"
        );
        assert!(
            f.bottom_pressure_drift.abs() < 0.5 * m.bottom_pressure_drift.abs(),
            "{preset}: not better than Molteni: {f:?} vs {m:?}"
        );
    }
}

#[test]
fn consistent_models_come_to_rest_with_enough_viscosity() {
    // With the presets' α = 0.02 a slow bulk mode survives (the study reports it);
    // with α = 0.1 δ-SPH and Fourtakas settle below 1e-3 √(gH). EDAC reaches the
    // bound at t √(g/H) ≈ 10 only to leave it later as its surface rises (see the
    // study), so it is not asserted here.
    for preset in ["delta-sph", "fourtakas"] {
        let f = figures(preset, 10.0, Some(0.1));
        println!("{preset} (α = 0.1): {f:?}");
        assert!(
            f.max_speed <= 1e-3,
            "{preset}: max speed {} √(gH)",
            f.max_speed
        );
    }
}
