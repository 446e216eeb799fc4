//! `sph bench --json`: stage times and the measured memory per particle.

use std::path::Path;
use std::process::Command;

fn bench(scheme: &str) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_sph"))
        .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("../.."))
        .args([
            "bench",
            "--scheme",
            scheme,
            "--set",
            "dx=0.02",
            "--threads",
            "1",
            "--steps",
            "20",
            "--warmup",
            "0.01",
            "--json",
        ])
        .output()
        .expect("sph bench runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    v[0]["result"].clone()
}

#[test]
fn bench_reports_stages_and_memory_per_particle() {
    let plain = bench("plain-wcsph");
    let shifted = bench("delta-plus");
    for r in [&plain, &shifted] {
        let staged: f64 = [
            "neighbours_seconds",
            "walls_seconds",
            "renormalisation_seconds",
            "shifting_seconds",
            "pairs_seconds",
        ]
        .iter()
        .map(|k| r[k].as_f64().expect(k))
        .sum();
        let seconds = r["seconds"].as_f64().unwrap();
        assert!(staged > 0.5 * seconds && staged <= seconds, "{r}");
        assert!(r["pairs_seconds"].as_f64().unwrap() > 0.0);
        // Neither has a coefficient that follows the flow: no bound sweep.
        assert_eq!(r["flow_bound_seconds"].as_f64(), Some(0.0), "{r}");
    }
    // Only δ⁺ runs the renormalisation and shifting pre-passes.
    assert_eq!(plain["renormalisation_seconds"].as_f64(), Some(0.0));
    assert!(shifted["renormalisation_seconds"].as_f64().unwrap() > 0.0);
    assert!(shifted["shifting_seconds"].as_f64().unwrap() > 0.0);
    if cfg!(target_os = "linux") {
        // The peak (the executable's pages included) and the data alone: at least
        // the state (x, u in 2D, ρ, p, m: 56 B) and the Verlet list (~37 entries of
        // 4 B), less than a few kB; δ⁺ keeps the renormalisation results and the
        // shifting velocity besides.
        for key in ["peak_bytes_per_particle", "data_bytes_per_particle"] {
            let b = |r: &serde_json::Value| r[key].as_f64().expect("Linux reports it");
            assert!(
                b(&plain) > 56.0 + 100.0 && b(&plain) < 4000.0,
                "{key}: {plain}"
            );
            assert!(
                b(&shifted) > b(&plain),
                "{key}: {} vs {}",
                b(&shifted),
                b(&plain)
            );
        }
    }
}
