//! Validation cases as values of the `CaseModel` trait: every shipped case folder
//! names its case in `validate.ron` and builds; a misspelt case is an error with
//! its position; a case defined here, outside the crate, scores a run.

use sph_compare::cases::{CaseInfo, CaseKind, CaseModel, Curve, CurvePlot, Scores};
use sph_compare::Case;
use sph_solver::{Recorder, Status};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

fn validation() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../validation")
}

fn scene(folder: &Path, set: &[(&str, &str)]) -> sph_scene::Scene {
    let text = std::fs::read_to_string(folder.join("scene.ron")).unwrap();
    let set: Vec<(String, String)> = set
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    sph_scene::parse_scene("scene.ron", &text, &set).unwrap().0
}

#[test]
fn every_case_folder_names_its_case_and_builds() {
    let expected = [
        ("cavity", CaseKind::Cavity, "centreline_error"),
        ("couette", CaseKind::Couette, "l1_velocity"),
        ("cylinder", CaseKind::Cylinder, "strouhal_error"),
        ("dambreak", CaseKind::DamBreak, "front_error"),
        ("dambreak-3d", CaseKind::Generic, "energy_error_abs"),
        ("dambreak-buchner", CaseKind::Generic, "error_P1"),
        ("dambreak-obstacle", CaseKind::Acoustic, "acoustic_P1"),
        ("elliptic-drop", CaseKind::EllipticDrop, "semi_axis_error"),
        ("hydrostatic", CaseKind::Hydrostatic, "max_speed"),
        ("lobovsky", CaseKind::Generic, "error_sensor_1"),
        (
            "oscillating-drop",
            CaseKind::OscillatingDrop,
            "semi_axis_error",
        ),
        ("poiseuille", CaseKind::Poiseuille, "l1_velocity"),
        ("standing-wave", CaseKind::StandingWave, "period_error"),
        ("taylor-green", CaseKind::TaylorGreen, "l1_velocity"),
    ];
    let mut folders: Vec<String> = std::fs::read_dir(validation())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.path().join("scene.ron").is_file())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .collect();
    folders.sort();
    let names: Vec<&str> = expected.iter().map(|e| e.0).collect();
    assert_eq!(folders, names, "a case folder without its expected kind");
    for (name, kind, primary) in expected {
        let folder = validation().join(name);
        let case = Case::new(&folder, &scene(&folder, &[])).unwrap();
        assert_eq!(case.kind, Some(kind), "{name}");
        assert_eq!(case.primary().0, primary, "{name}");
        assert!(!case.ladder(0.02, true).is_empty(), "{name}");
    }
}

#[test]
fn a_misspelt_case_is_an_error_at_its_position() {
    let dir = std::env::temp_dir().join(format!("sph-case-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let src = validation().join("dambreak");
    std::fs::copy(src.join("scene.ron"), dir.join("scene.ron")).unwrap();
    std::fs::write(
        dir.join("validate.ron"),
        "Validate(\n    quick: (dx: 0.04),\n    full: (dx: 0.02),\n    case: DamBrake,\n    checks: [],\n)\n",
    )
    .unwrap();
    let err = Case::new(&dir, &scene(&src, &[])).err().unwrap();
    std::fs::remove_dir_all(&dir).ok();
    assert!(err.contains("validate.ron:4:"), "{err}");
    assert!(
        err.contains("DamBrake") && err.contains("DamBreak"),
        "{err}"
    );
}

/// A case defined outside the crate: the height of the fluid's centre of mass at
/// the last snapshot against its initial H/2, over Δx. A fluid at rest keeps it
/// within the lattice's own settling, a fraction of a spacing.
struct Centroid {
    depth: f64,
}

impl CaseModel for Centroid {
    fn primary(&self) -> (String, String) {
        ("centroid_drift".into(), "|ȳ − H/2| / Δx".into())
    }
    fn plots(&self, _: &CaseInfo) -> Vec<CurvePlot> {
        Vec::new()
    }
    fn score(&self, case: &CaseInfo, rec: &Recorder, s: &mut Scores) {
        let Some(last) = &rec.last else { return };
        let n = last.x.len() as f64;
        let y = last.x.iter().map(|x| x[1]).sum::<f64>() / n;
        let drift = (y - 0.5 * self.depth).abs() / case.scene.dx;
        s.metrics.insert("centroid_drift".into(), drift);
        s.curves.push(Curve {
            name: "centroid".into(),
            points: vec![(last.t, y)],
        });
    }
}

#[test]
fn a_case_defined_outside_the_crate_scores_a_run() {
    let folder = validation().join("hydrostatic");
    let sc = scene(&folder, &[("dx", "0.05"), ("t_end", "0.5")]);
    let case = Case::with_model(&folder, &sc, |_| Ok(Box::new(Centroid { depth: 0.5 }))).unwrap();
    assert_eq!(case.kind, None);
    let text = std::fs::read_to_string(validation().join("../schemes/molteni.ron")).unwrap();
    let (scheme, _) = sph_scene::parse_scheme("molteni", &text, &[]).unwrap();
    let mut rec = case.recorder();
    let r =
        sph_solver::run_scene(&sc, &scheme, Arc::new(AtomicBool::new(false)), &mut rec).unwrap();
    assert_eq!(r.outcome.status, Status::Ok);
    let s = case.score(&sc, &rec);
    let drift = s.metrics["centroid_drift"];
    eprintln!(
        "centroid drift {drift:.4} Δx, energy error {:?}",
        s.energy_error
    );
    // Measured 0.049 Δx (the column settles under its own weight at c0 = 22 m/s).
    assert!(drift < 0.25, "centroid drift {drift} Δx");
    assert!(drift > 0.0, "the figure comes from the run");
    // The figures every run has are scored beside the case's own.
    let e = s.energy_error.unwrap();
    assert!(e.abs() < 0.05, "energy error {e}");
    assert!(s.curves.iter().any(|c| c.name == "p_bottom"));
}
