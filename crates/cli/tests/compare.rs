//! End-to-end runs of `sph compare`: the report, metrics.json and plots of a small
//! dam-break comparison, a run that blows up as a row of the table, bad input.

mod common;
use common::{sph, tmp};
use std::path::Path;

fn metrics(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("metrics.json")).expect("metrics.json");
    serde_json::from_str(&text).expect("valid JSON")
}

fn is_png(path: &Path) -> bool {
    std::fs::read(path).is_ok_and(|b| b.len() > 1000 && b.starts_with(b"\x89PNG\r\n\x1a\n"))
}

#[test]
fn a_dam_break_comparison_writes_its_report_metrics_and_plots() {
    let out = tmp("dambreak");
    let st = sph()
        .args([
            "compare",
            "dambreak",
            "--schemes",
            "molteni,delta-sph",
            "--resolutions",
            "0.06,0.05",
            "--t-end",
            "0.75",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    let m = metrics(&out);
    assert_eq!(m["case"], "dambreak");
    assert_eq!(m["primary"], "front_error");
    let runs = m["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 4);
    for r in runs {
        assert_eq!(r["status"], "ok", "{r}");
        // Constant masses: the fluid mass is exact.
        assert!(r["mass_drift"].as_f64().unwrap().abs() < 1e-12, "{r}");
        // Even at 17–20 particles across the column the surge front stays within
        // 0.3 L of Koshizuka & Oka's on average over T ≤ 3.1.
        let dz = r["metrics"]["front_error"].as_f64().unwrap();
        assert!(dz > 0.0 && dz < 0.3, "front error {dz}: {r}");
        // An inviscid dam break only loses mechanical energy.
        let de = r["energy_error"].as_f64().unwrap();
        assert!(de < 0.0 && de > -0.5, "energy error {de}: {r}");
        assert!(r["steps"].as_u64().unwrap() > 0);
        assert!(r["cost_share"]["pairs"].as_f64().unwrap() > 0.0);
        // The cost per simulated second is the loop's wall time over t_end.
        let (wall, t) = (
            r["wall_seconds"].as_f64().unwrap(),
            r["t_reached"].as_f64().unwrap(),
        );
        let per_s = r["wall_seconds_per_simulated_second"].as_f64().unwrap();
        assert!(t >= 0.75 - 1e-9, "{r}");
        assert!(
            per_s > 0.0 && (per_s - wall / t).abs() <= 1e-12 * per_s,
            "{r}"
        );
        // One knock-out share per optional term of the scheme, and no other.
        let terms: Vec<&String> = r["term_share"].as_object().unwrap().keys().collect();
        let viscosity = if r["scheme"] == "molteni" {
            "artificial_viscosity"
        } else {
            "delta_sph_viscosity"
        };
        let mut want = ["density_diffusion", viscosity];
        want.sort();
        assert_eq!(terms, want, "{r}");
        for (_, v) in r["term_share"].as_object().unwrap() {
            let v = v.as_f64().unwrap();
            assert!(v.is_finite() && v < 1.0, "{r}");
        }
    }
    // The front of the Pareto set is made of runs of the table.
    let front = m["pareto"].as_array().unwrap();
    assert!(!front.is_empty());
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("| molteni | 0.06 |"), "{report}");
    assert!(report.contains("Pareto front"), "{report}");
    for png in ["front.png", "P1.png", "P2.png", "accuracy_vs_cost.png"] {
        assert!(is_png(&out.join(png)), "{png}");
        assert!(report.contains(png), "{png} not in report.md");
    }
}

#[test]
fn a_run_that_blows_up_is_a_row_not_a_failure() {
    let out = tmp("unstable");
    // Four times the explicit stability bound of the forward-Euler-type schemes.
    let st = sph()
        .args([
            "compare",
            "dambreak",
            "--schemes",
            "plain-wcsph",
            "--resolutions",
            "0.06",
            "--t-end",
            "0.5",
            "--set",
            "scheme.time_step.courant=4",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    let m = metrics(&out);
    let r = &m["runs"][0];
    assert_eq!(r["status"], "unstable", "{r}");
    assert!(r["t_reached"].as_f64().unwrap() < 0.5);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("unstable at t ="), "{report}");
    assert!(report.contains("Did not finish"), "{report}");
}

#[test]
fn a_scheme_field_set_for_the_compared_schemes_only_is_accepted() {
    // δ-SPH's own viscosity field: plain WCSPH (which declares an artificial
    // viscosity) rejects it, and the comparison does not run plain WCSPH.
    let out = tmp("set-scheme-field");
    let o = sph()
        .args([
            "compare",
            "dambreak",
            "--schemes",
            "delta-sph",
            "--resolutions",
            "0.06",
            "--t-end",
            "0.02",
            "--set",
            "scheme.delta_sph_viscosity.alpha=0.05",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m = metrics(&out);
    assert_eq!(m["runs"][0]["scheme"], "delta-sph");
    assert_eq!(m["runs"][0]["status"], "ok");
}

#[test]
fn an_unknown_case_or_scheme_is_reported() {
    let o = sph()
        .args(["compare", "no-such-case", "--quiet"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no case `no-such-case`"));
    let o = sph()
        .args([
            "compare",
            "dambreak",
            "--schemes",
            "molteni,nope",
            "--quiet",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("nope") && err.contains("no such preset"),
        "{err}"
    );
    let o = sph()
        .args(["compare", "dambreak", "--resolutions", "0.06,-1", "--quiet"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn the_quick_validation_set_passes() {
    let out = tmp("validate");
    let o = sph()
        .args(["validate", "--quick", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{table}");
    for case in [
        "dambreak",
        "hydrostatic",
        "taylor-green",
        "poiseuille",
        "couette",
        "cavity",
        "dambreak-buchner",
        "lobovsky",
        "standing-wave",
        "elliptic-drop",
        "oscillating-drop",
        "dambreak-obstacle",
        "cylinder",
    ] {
        assert!(table.contains(&format!("| {case} |")), "{case}: {table}");
    }
    assert!(!table.contains("FAIL"), "{table}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("verdicts.json")).unwrap()).unwrap();
    assert!(v.as_array().unwrap().iter().all(|c| c["pass"] == true));
}

#[test]
fn a_failed_threshold_exits_one_and_a_bad_file_is_located() {
    // A copy of the Taylor–Green case with a threshold no run can meet.
    let dir = tmp("tg-case").join("taylor-green");
    std::fs::create_dir_all(&dir).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    std::fs::copy(
        root.join("validation/taylor-green/scene.ron"),
        dir.join("scene.ron"),
    )
    .unwrap();
    std::fs::write(
        dir.join("validate.ron"),
        "Validate(quick: (dx: 0.1, t_end: 0.2), full: (dx: 0.1),\n checks: [(scheme: \"delta-sph\", figure: \"l1_velocity\", max: 0.0)])",
    )
    .unwrap();
    let o = sph()
        .args(["validate", "--quick", "--quiet", "--out"])
        .arg(tmp("tg-out"))
        .arg(&dir)
        .output()
        .unwrap();
    let table = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(1), "{table}");
    assert!(
        table.contains("FAIL") && table.contains("1 failed"),
        "{table}"
    );
    std::fs::write(
        dir.join("validate.ron"),
        "Validate(quick: (dx: 0.1),\n  full: (dx: \"fine\"), checks: [])",
    )
    .unwrap();
    let o = sph()
        .args(["validate", "--quiet"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("validate.ron:2:"), "{err}");
}

#[test]
fn a_stability_sweep_reports_every_point_and_draws_the_map() {
    let out = tmp("stability");
    let o = sph()
        .args([
            "stability",
            "dambreak",
            "--schemes",
            "molteni,ferrari",
            "--sweeps",
            "delta,courant",
            "--dx",
            "0.06",
            "--t-end",
            "0.3",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("stability.json")).unwrap();
    let points: serde_json::Value = serde_json::from_str(&text).unwrap();
    let points = points.as_array().unwrap();
    // Ferrari has no δ: 5 δ points for Molteni, 5 time-step points for each.
    let count = |sweep: &str, scheme: &str| {
        points
            .iter()
            .filter(|p| p["sweep"] == sweep && p["scheme"] == scheme)
            .count()
    };
    assert_eq!(count("delta", "molteni"), 5);
    assert_eq!(count("delta", "ferrari"), 0);
    assert_eq!(count("courant", "ferrari"), 5);
    for p in points {
        // Every run either finished or was stopped by the time loop with a reason.
        assert_eq!(p["stopped_cleanly"], true, "{p}");
        let r = p["reached"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&r), "{p}");
        if p["status"] == "ok" {
            assert_eq!(r, 1.0);
        }
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("| ferrari |") && report.contains("n/a"),
        "{report}"
    );
    assert!(is_png(&out.join("stability_map.png")));
}

/// `sph compare` of two schemes on the dam break into `out`, one thread per run.
fn small_comparison(out: &Path, resume: bool) -> std::process::Command {
    let mut c = sph();
    c.args(["compare", "dambreak", "--schemes", "molteni,delta-sph"])
        .args(["--resolutions", "0.06", "--t-end", "1.0", "--jobs", "2"])
        .args(["--threads", "1", "--quiet", "--out"])
        .arg(out);
    if resume {
        c.arg("--resume");
    }
    c
}

/// The figures of a row that do not depend on timing.
fn figures(r: &serde_json::Value) -> serde_json::Value {
    let keep = [
        "scheme",
        "dx",
        "status",
        "steps",
        "rhs_evaluations",
        "t_reached",
        "mass_drift",
        "metrics",
        "energy_error",
        "noise_index",
        "particles",
    ];
    keep.iter()
        .map(|k| (k.to_string(), r[*k].clone()))
        .collect()
}

#[test]
fn an_interrupted_comparison_resumes_from_its_checkpoints() {
    let (through, stopped) = (tmp("through"), tmp("stopped"));
    assert!(small_comparison(&through, false)
        .status()
        .unwrap()
        .success());
    let mut child = small_comparison(&stopped, false).spawn().unwrap();
    // Both runs have written a checkpoint: stop them.
    let start = std::time::Instant::now();
    let checkpoints = || {
        std::fs::read_dir(stopped.join("runs")).map_or(0, |d| {
            d.filter(|e| {
                e.as_ref()
                    .is_ok_and(|e| e.path().join("checkpoint.bin").exists())
            })
            .count()
        })
    };
    while checkpoints() < 2 && start.elapsed().as_secs() < 120 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let st = std::process::Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(st.success());
    assert_eq!(child.wait().unwrap().code(), Some(143));
    let m = metrics(&stopped);
    let statuses: Vec<_> = m["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["status"].clone())
        .collect();
    assert!(statuses.iter().all(|s| s == "interrupted"), "{statuses:?}");
    assert!(small_comparison(&stopped, true).status().unwrap().success());
    let (a, b) = (metrics(&through), metrics(&stopped));
    let rows = |m: &serde_json::Value| -> Vec<serde_json::Value> {
        m["runs"].as_array().unwrap().iter().map(figures).collect()
    };
    assert_eq!(rows(&a), rows(&b));
    // Resumed again, every finished run is kept as it is (its wall time too).
    assert!(small_comparison(&stopped, true).status().unwrap().success());
    let wall = |m: &serde_json::Value| -> Vec<serde_json::Value> {
        m["runs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["wall_seconds"].clone())
            .collect()
    };
    assert_eq!(wall(&b), wall(&metrics(&stopped)));
    for d in [through, stopped] {
        std::fs::remove_dir_all(d).ok();
    }
}
