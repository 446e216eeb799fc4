//! Checkpoint and restart: a run that goes on from its checkpoint (after a clean
//! end, SIGTERM or `kill -9`) writes the same `series.csv` and the same
//! `run.mcap` messages as one that ran through, bit for bit at the same thread
//! count (and the same line-probe file), with kick–drift–kick and RK4; a
//! damaged checkpoint is a clear error.

mod common;
use common::{sph, summary, tmp};
use std::path::Path;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// The dam break's probes and a line probe (its own file, cut back and
/// continued on a restart like `series.csv`).
const PROBES: &str = "probes=[Front(name: \"front\"), Pressure(name: \"P1\", at: [4.0, 0.2]), \
     Gauge(name: \"eta\", from: [0.5, 0.0], to: [0.5, 3.0]), \
     Line(name: \"mid\", from: [0.5, 0.1], to: [3.5, 0.1], points: 7, fields: [Ux, Pressure])]";

/// `sph run` of the dam break at dx = 0.05 into `out`.
fn run(out: &Path, scheme: &str, threads: &str, t_end: &str) -> Output {
    sph()
        .args(["run", "validation/dambreak/scene.ron", "--scheme", scheme])
        .args(["--set", "dx=0.05", "--set", "output_interval=0.01"])
        .args(["--set", PROBES])
        .args(["--t-end", t_end, "--threads", threads, "--quiet"])
        .args(["--checkpoint-every", "0.02", "--out"])
        .arg(out)
        .output()
        .unwrap()
}

fn restart(dir: &Path, extra: &[&str]) -> Output {
    sph()
        .args(["run", "--quiet", "--restart"])
        .arg(dir)
        .args(extra)
        .output()
        .unwrap()
}

fn ok(o: &Output) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// Every message of a run file: topic, log time and bytes.
fn messages(file: &Path) -> Vec<(String, u64, Vec<u8>)> {
    let bytes = std::fs::read(file).unwrap();
    mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| {
            let m = m.expect("a complete file");
            (m.channel.topic.clone(), m.log_time, m.data.to_vec())
        })
        .collect()
}

/// The outputs of `b` (restarted) are those of `a` (run through).
fn same_outputs(a: &Path, b: &Path, what: &str) {
    let (ma, mb) = (messages(&a.join("run.mcap")), messages(&b.join("run.mcap")));
    assert_eq!(ma.len(), mb.len(), "{what}: run.mcap messages");
    if let Some(k) = (0..ma.len()).find(|&k| ma[k] != mb[k]) {
        let text = |m: &(String, u64, Vec<u8>)| {
            let t = String::from_utf8_lossy(&m.2);
            format!("{} at {} ns: {}", m.0, m.1, &t[..t.len().min(300)])
        };
        panic!(
            "{what}: run.mcap message {k} differs:\n{}\n{}",
            text(&ma[k]),
            text(&mb[k])
        );
    }
    let sa = std::fs::read(a.join("series.csv")).unwrap();
    let sb = std::fs::read(b.join("series.csv")).unwrap();
    assert!(sa == sb, "{what}: series.csv differs");
    let (la, lb) = (
        std::fs::read(a.join("probes/mid.csv")).unwrap(),
        std::fs::read(b.join("probes/mid.csv")).unwrap(),
    );
    assert_eq!(
        String::from_utf8_lossy(&la).lines().count(),
        String::from_utf8_lossy(&sa).lines().count(),
        "{what}: a line-probe row per series row"
    );
    assert!(la == lb, "{what}: probes/mid.csv differs");
    let (ja, jb) = (summary(a), summary(b));
    for key in [
        "steps",
        "rhs_evaluations",
        "neighbour_builds",
        "t_end",
        "status",
    ] {
        assert_eq!(ja[key], jb[key], "{what}: summary {key}");
    }
}

#[test]
fn a_restarted_run_writes_what_a_run_through_writes() {
    for scheme in ["molteni", "delta-plus"] {
        for threads in ["1", "2"] {
            let what = format!("{scheme} on {threads} thread(s)");
            let (a, b) = (
                tmp(&format!("a-{scheme}-{threads}")),
                tmp(&format!("b-{scheme}-{threads}")),
            );
            ok(&run(&a, scheme, threads, "0.1"));
            // Ends at 0.06 with a checkpoint, then goes on to 0.1.
            ok(&run(&b, scheme, threads, "0.06"));
            ok(&restart(&b, &["--t-end", "0.1", "--threads", threads]));
            same_outputs(&a, &b, &what);
            let s = summary(&b);
            let from = s["restarted_from"].as_f64().unwrap();
            assert!((from - 0.06).abs() < 1e-12, "{what}: {s}");
            assert!(s["checkpoints"].as_u64().unwrap() >= 2, "{what}: {s}");
            for d in [a, b] {
                std::fs::remove_dir_all(d).ok();
            }
        }
    }
}

/// A molteni dam break at dx = 0.05 to t = 1 with a checkpoint every 0.02 s;
/// the output folder follows.
fn long_run() -> Command {
    let mut c = sph();
    c.args([
        "run",
        "validation/dambreak/scene.ron",
        "--scheme",
        "molteni",
    ])
    .args(["--set", "dx=0.05", "--set", "output_interval=0.01"])
    .args(["--set", PROBES])
    .args([
        "--t-end",
        "1.0",
        "--quiet",
        "--checkpoint-every",
        "0.02",
        "--out",
    ]);
    c
}

/// Starts [`long_run`] into `out` and sends it `signal` once it has written
/// a checkpoint and run on for a while.
fn stopped_run(out: &Path, signal: &str) {
    let mut child = long_run().arg(out).spawn().unwrap();
    let start = Instant::now();
    while !out.join("checkpoint.bin").exists() && start.elapsed() < Duration::from_secs(120) {
        std::thread::sleep(Duration::from_millis(50));
    }
    std::thread::sleep(Duration::from_millis(700));
    let st = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(st.success());
    child.wait().unwrap();
}

#[test]
fn a_run_stopped_by_sigterm_or_killed_goes_on_from_its_checkpoint() {
    let through = tmp("through");
    let o = long_run().arg(&through).output().unwrap();
    ok(&o);
    for signal in ["TERM", "KILL"] {
        let out = tmp(&format!("stopped-{signal}"));
        stopped_run(&out, signal);
        let s = summary(&out);
        let expected = if signal == "KILL" {
            "running"
        } else {
            "interrupted"
        };
        assert_eq!(s["status"], expected, "{signal}");
        ok(&restart(&out, &[]));
        let s = summary(&out);
        assert_eq!(s["status"], "ok", "{signal}: {s}");
        assert!(s["restarted_from"].as_f64().unwrap() > 0.0, "{signal}: {s}");
        same_outputs(&through, &out, signal);
        std::fs::remove_dir_all(&out).ok();
    }
    std::fs::remove_dir_all(&through).ok();
}

fn fails_with(o: &Output, text: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(text), "expected `{text}` in: {err}");
}

#[test]
fn a_damaged_or_finished_checkpoint_is_a_clear_error() {
    let out = tmp("damaged");
    ok(&run(&out, "molteni", "2", "0.02"));
    let file = out.join("checkpoint.bin");
    let good = std::fs::read(&file).unwrap();
    fails_with(&restart(&out, &[]), "reached its end time t = 0.02");
    std::fs::write(&file, &good[..good.len() / 2]).unwrap();
    fails_with(&restart(&out, &["--t-end", "0.04"]), "truncated");
    let mut flipped = good.clone();
    let k = good.len() - 100;
    flipped[k] ^= 0x10;
    std::fs::write(&file, &flipped).unwrap();
    fails_with(&restart(&out, &["--t-end", "0.04"]), "corrupted: checksum");
    std::fs::write(&file, b"{\"status\": \"ok\"}").unwrap();
    fails_with(&restart(&out, &["--t-end", "0.04"]), "not a checkpoint");
    std::fs::remove_file(&file).unwrap();
    fails_with(&restart(&out, &["--t-end", "0.04"]), "checkpoint.bin");
    // The scene comes from the checkpoint.
    std::fs::write(&file, &good).unwrap();
    let o = sph()
        .args(["run", "validation/dambreak/scene.ron", "--restart"])
        .arg(&out)
        .output()
        .unwrap();
    fails_with(&o, "give no scene file");
    ok(&restart(&out, &["--t-end", "0.04"]));
    assert_eq!(summary(&out)["t_end"], 0.04);
    std::fs::remove_dir_all(&out).ok();
}
