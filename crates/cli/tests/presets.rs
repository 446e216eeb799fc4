//! Every scheme preset runs the dam break, and the time-step controls of the
//! presets (`time_step.scale`, `time_step.courant`) act as documented.

mod common;
use common::{sph, summary, tmp};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Every diffusion model of the issue has its preset, and each runs the dam break
/// (coarse, through the impact) with its model listed in summary.json.
#[test]
fn every_preset_runs_the_dam_break() {
    let expected = [
        ("plain-wcsph", "artificial-viscosity"),
        ("molteni", "molteni-colagrossi"),
        ("ferrari", "ferrari"),
        ("delta-sph", "antuono"),
        ("green", "green"),
        ("fatehi", "fatehi-manzari"),
        ("fourtakas", "fourtakas"),
        ("fourtakas-full", "fourtakas-full"),
        ("edac", "edac"),
        ("xsph", "xsph"),
        ("shepard", "shepard"),
        ("mls", "mls"),
        ("delta-plus", "antuono"),
        ("delta-plus-consistent", "quasi-lagrangian"),
        ("delta-ale", "delta-ale"),
        ("delta-les", "les-diffusion"),
        ("riemann-pvrs", "riemann-pvrs"),
        ("riemann-first-order", "riemann-pvrs"),
        ("riemann-low-dissipation", "riemann-pvrs"),
        ("riemann-muscl-low-dissipation", "riemann-pvrs"),
        ("delta-plus-acoustic-damper", "acoustic-damper"),
    ];
    let listed =
        String::from_utf8_lossy(&sph().arg("schemes").output().unwrap().stdout).to_string();
    for (preset, _) in expected {
        assert!(
            listed.lines().any(|l| l.starts_with(&format!("{preset} "))),
            "{preset} not listed"
        );
    }
    // Two runs at a time, one thread each: the small runs keep the cores busier
    // that way than one run on two threads.
    let next = AtomicUsize::new(0);
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                while let Some((preset, term)) = expected.get(next.fetch_add(1, Ordering::Relaxed))
                {
                    runs_the_dam_break(preset, term);
                }
            });
        }
    });
}

/// Runs the coarse dam break with `preset` on one thread and checks its summary:
/// status, `term` among the terms (or the density filter), mass, noise index.
fn runs_the_dam_break(preset: &str, term: &str) {
    let out = tmp(&format!("preset-{preset}"));
    // The Riemann presets' front is held back by the wall pairs of Θ^u (a wall
    // friction of order ρ0 c0 h, docs/riemann): it reaches the far wall near
    // t = 0.8 s, so they run to 1 s to be wet there.
    let t_end = if preset.starts_with("riemann") {
        "1.0"
    } else {
        "0.8"
    };
    let st = sph()
        .args(["run", "validation/dambreak/scene.ron", "--scheme", preset])
        .args(["--t-end", t_end, "--set", "dx=0.05", "--threads", "1"])
        .args(["--quiet", "--out"])
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success(), "{preset} failed");
    let s = summary(&out);
    assert_eq!(s["status"], "ok", "{preset}");
    let terms = s["scheme"]["terms"].as_array().unwrap();
    assert!(
        terms.iter().any(|t| t["name"] == term) || s["scheme"]["density_filter"]["name"] == term,
        "{preset}: {term} not among {terms:?} or the filter"
    );
    // Every scheme keeps the fluid mass (δ-ALE's mass flux included: walls are
    // impermeable) to round-off.
    let drift = s["mass_relative_drift"].as_f64().unwrap();
    assert!(drift.abs() < 1e-12, "{preset}: mass drift {drift}");
    // The wall probes are wet after the impact: the noise index is reported.
    // Except with the first-order Riemann fluxes, whose viscosity of order c0 h
    // holds the front back (docs/riemann: Z = 2.5 at T = 3.6).
    assert!(
        s["pressure_noise"]["P1"].as_f64().is_some() || preset == "riemann-first-order",
        "{preset}: {s}"
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_time_step_scale_goes_past_every_bound() {
    // The Riemann preset's step is its dissipation bound Δt_δ = 0.44 h/c0, below
    // the acoustic K_c h/c0: doubling K_c leaves it, doubling `scale` doubles it.
    let dt_max = |name: &str, set: &[&str]| {
        let out = tmp(name);
        let mut cmd = sph();
        cmd.args([
            "run",
            "validation/dambreak/scene.ron",
            "--scheme",
            "riemann-pvrs",
        ]);
        cmd.args(["--set", "dx=0.06", "--t-end", "0.02", "--quiet"]);
        for s in set {
            cmd.args(["--set", s]);
        }
        assert!(cmd.arg("--out").arg(&out).status().unwrap().success());
        let s = summary(&out);
        assert_eq!(s["status"], "ok");
        s["dt_max"].as_f64().unwrap()
    };
    let base = dt_max("scale-base", &[]);
    let courant = dt_max("scale-courant", &["scheme.time_step.courant=2.6"]);
    let scaled = dt_max("scale-two", &["scheme.time_step.scale=2"]);
    assert_eq!(courant, base);
    assert!(
        (scaled / base - 2.0).abs() < 1e-12,
        "{scaled} vs 2 × {base}"
    );
}
