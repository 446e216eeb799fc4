//! `sph bench`: stage times, the measured memory per particle, the rounds and the efficiencies.

use std::path::Path;
use std::process::Command;

fn bench(scheme: &str) -> serde_json::Value {
    bench_on(scheme, "1")
}

fn bench_on(scheme: &str, threads: &str) -> serde_json::Value {
    bench_rows(scheme, threads, "1")[0]["result"].clone()
}

/// Every row of `sph bench --json` (one per thread count).
fn bench_rows(scheme: &str, threads: &str, rounds: &str) -> Vec<serde_json::Value> {
    let out = bench_output(scheme, threads, rounds, &["--json"]);
    serde_json::from_slice(&out).expect("JSON")
}

/// The standard output of `sph bench` on the dam break at dx = 0.02 (7 000
/// particles, 20 steps after 0.01 s), with `extra` arguments.
fn bench_output(scheme: &str, threads: &str, rounds: &str, extra: &[&str]) -> Vec<u8> {
    let out = Command::new(env!("CARGO_BIN_EXE_sph"))
        .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("../.."))
        .args([
            "bench",
            "--scheme",
            scheme,
            "--set",
            "dx=0.02",
            "--threads",
            threads,
            "--steps",
            "20",
            "--warmup",
            "0.01",
            "--rounds",
            rounds,
        ])
        .args(extra)
        .output()
        .expect("sph bench runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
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
        // The pair pass's time per list entry visited: its seconds over the
        // entries it reads in every evaluation, fewer than the list holds (the
        // walls' lists are not swept).
        let f = |k: &str| r[k].as_f64().expect(k);
        let held = f("mean_list_entries") * f("particles");
        assert!(
            f("pair_pass_entries") > 0.0 && f("pair_pass_entries") < held,
            "{r}"
        );
        approx::assert_relative_eq!(
            f("ns_per_pair_evaluation"),
            1e9 * f("pairs_seconds") / (f("rhs_evaluations") * f("pair_pass_entries")),
            max_relative = 1e-6
        );
        // Neither has a coefficient that follows the flow: no bound sweep.
        assert_eq!(r["flow_bound_seconds"].as_f64(), Some(0.0), "{r}");
    }
    // The share of the list the fused pass reads. Plain WCSPH's fluid lists
    // hold only the pairs it visits (a half list): it reads them all, the
    // walls' lists aside. δ⁺'s pre-passes keep a full list, whose fluid
    // neighbours below each particle the pass skips: it reads about half.
    let read = |r: &serde_json::Value| {
        r["pair_pass_entries"].as_f64().unwrap()
            / (r["mean_list_entries"].as_f64().unwrap() * r["particles"].as_f64().unwrap())
    };
    assert!(
        read(&shifted) < 0.6 && read(&plain) > 0.6,
        "read: δ⁺ {}, plain {}",
        read(&shifted),
        read(&plain)
    );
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
        // The host's share of the timing's CPU time: a fraction, 0 on bare metal.
        for r in [&plain, &shifted] {
            let s = r["steal_fraction"].as_f64().expect("Linux reports it");
            assert!((0.0..=1.0).contains(&s), "{r}");
        }
    }
}

#[test]
fn bench_reports_the_plan_of_the_parallel_pair_pass() {
    // One thread: serial. Two: parts in two phases and an estimated speedup
    // between one and two (the dam break at dx 0.02 has 7 000 particles).
    let one = bench_on("plain-wcsph", "1");
    assert_eq!(one["scatter_first_phase_tasks"].as_u64(), Some(1), "{one}");
    assert_eq!(one["scatter_second_phase_tasks"].as_u64(), Some(0), "{one}");
    assert_eq!(one["scatter_modelled_speedup"].as_f64(), Some(1.0), "{one}");
    let two = bench_on("plain-wcsph", "2");
    assert!(
        two["scatter_first_phase_tasks"].as_u64().unwrap() >= 2,
        "{two}"
    );
    let s = two["scatter_modelled_speedup"].as_f64().unwrap();
    assert!(s > 1.5 && s <= 2.0, "{two}");
    // The measured wait in its phases: none on one thread (no parallel
    // phase), a share of the threads' time on two.
    assert!(one["scatter_wait_fraction"].is_null(), "{one}");
    let w = two["scatter_wait_fraction"].as_f64().expect("two threads");
    assert!((0.0..1.0).contains(&w), "{two}");
}

#[test]
fn bench_alternates_rounds_and_reports_each_counts_median() {
    let rows = bench_rows("plain-wcsph", "1,2", "3");
    assert_eq!(rows.len(), 2);
    for row in &rows {
        let r = &row["result"];
        assert_eq!(r["rounds"].as_u64(), Some(3), "{r}");
        let mut all: Vec<f64> = r["round_particle_steps_per_second"]
            .as_array()
            .expect("every round")
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(all.len(), 3);
        all.sort_by(f64::total_cmp);
        // The row is the median round, its stage times with it.
        assert_eq!(r["particle_steps_per_second"].as_f64(), Some(all[1]), "{r}");
        let seconds = r["seconds"].as_f64().unwrap();
        let n = r["particles"].as_f64().unwrap() * r["steps"].as_f64().unwrap();
        approx::assert_relative_eq!(n / seconds, all[1], max_relative = 1e-12);
    }
    // The rounds ran 1, 2, then 2, 1, then 1, 2: one simulation goes on through
    // them, so their start times give the order.
    let mut runs: Vec<(f64, u64)> = rows
        .iter()
        .flat_map(|row| {
            let t = row["threads"].as_u64().unwrap();
            row["result"]["round_start_times"]
                .as_array()
                .expect("every round's start")
                .iter()
                .map(move |s| (s.as_f64().unwrap(), t))
        })
        .collect();
    runs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let order: Vec<u64> = runs.iter().map(|r| r.1).collect();
    assert_eq!(order, [1, 2, 2, 1, 1, 2]);
}

#[test]
fn bench_gives_the_efficiency_of_the_medians_and_of_each_round() {
    let text = String::from_utf8(bench_output("plain-wcsph", "1,2", "3", &[])).unwrap();
    let rounds = |t: u32| -> Vec<f64> {
        let head = format!("{t} thread(s), M particle-steps/s of the 3 rounds in order");
        let line = text.lines().find(|l| l.starts_with(&head)).expect(&head);
        let (_, figures) = line.rsplit_once(": ").unwrap();
        figures.split(", ").map(|x| x.parse().unwrap()).collect()
    };
    let (one, two) = (rounds(1), rounds(2));
    let line = text
        .lines()
        .find(|l| l.starts_with("parallel efficiency 1 → 2 threads"))
        .expect("the efficiency line");
    let percent = |after: &str| -> f64 {
        let rest = &line[line.find(after).expect(after) + after.len()..];
        rest.split(" %").next().unwrap().trim().parse().unwrap()
    };
    let lower_middle = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[1]
    };
    // From the printed figures (three decimals, percentages rounded).
    let of_medians = 100.0 * lower_middle(two.clone()) / lower_middle(one.clone()) / 2.0;
    let per_round = one.iter().zip(&two).map(|(a, b)| b / a / 2.0).collect();
    let of_rounds = 100.0 * lower_middle(per_round);
    approx::assert_abs_diff_eq!(percent("threads: "), of_medians, epsilon = 1.0);
    approx::assert_abs_diff_eq!(percent("own ratios: "), of_rounds, epsilon = 1.0);
}

#[test]
fn bench_times_the_host_reference_beside_each_round_when_asked() {
    // Without the flag: no reference timings.
    let plain = bench_rows("plain-wcsph", "1,2", "2");
    for row in &plain {
        let r = &row["result"]["round_reference_seconds"];
        assert_eq!(r.as_array().map(Vec::len), Some(0), "{row}");
    }
    let out = bench_output("plain-wcsph", "1,2", "3", &["--json", "--reference"]);
    let rows: Vec<serde_json::Value> = serde_json::from_slice(&out).expect("JSON");
    let seconds = |row: &serde_json::Value| -> Vec<f64> {
        row["result"]["round_reference_seconds"]
            .as_array()
            .expect("the reference timings")
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    // One per round and count, each a positive time of a few milliseconds per
    // step (about 15 ms on one thread of the AMD EPYC host; a second is far off).
    for row in &rows {
        let s = seconds(row);
        assert_eq!(s.len(), 3, "{row}");
        assert!(s.iter().all(|x| *x > 0.0 && *x < 1.0), "{row}");
    }
    // The memory figures do not count the reference loop's arrays (3 MB, about
    // 450 B per particle of this 7 000-particle set).
    if cfg!(target_os = "linux") {
        for (a, b) in plain.iter().zip(&rows) {
            let data = |r: &serde_json::Value| r["result"]["data_bytes_per_particle"].as_f64();
            let (a, b) = (data(a).unwrap(), data(b).unwrap());
            assert!((b - a).abs() < 100.0, "{a} against {b}");
        }
    }
    // The text gives both efficiencies per round and the rounds' summary.
    let text =
        String::from_utf8(bench_output("plain-wcsph", "1,2", "2", &["--reference"])).unwrap();
    let line = text
        .lines()
        .find(|l| l.starts_with("efficiency 1 → 2 threads per round, in %: the step "))
        .expect("the per-round line");
    assert!(line.contains("the host reference"), "{line}");
    assert!(
        text.lines()
            .any(|l| l.starts_with("rounds in which the host reference reached 90 %: ")),
        "{text}"
    );
}
