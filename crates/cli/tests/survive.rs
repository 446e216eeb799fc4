//! Runs that survive what a cluster or a script does to them: SIGTERM and SIGHUP
//! stop a run as cleanly as Ctrl-C, a hard kill leaves `summary.json` saying
//! `running` (never the previous run's result), and input that would mislead is
//! refused or warned about.

mod common;
use common::{python_with, sph, summary, tmp};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// A long dam break into `out`, returned once it has written a few output rows
/// and then run on for `more` (the MCAP closes a chunk at least once a second).
fn long_run(out: &Path, more: Duration) -> Child {
    let child = sph()
        .args(["run", "validation/dambreak/scene.ron", "--t-end", "100"])
        .args(["--set", "dx=0.04", "--quiet", "--out"])
        .arg(out)
        .spawn()
        .unwrap();
    // The run writes series.csv and then summary.json (`running`): wait for
    // both, so that an earlier run's files in `out` do not count.
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(120) {
        let running = std::fs::read_to_string(out.join("summary.json"))
            .is_ok_and(|s| s.contains("\"running\""));
        let rows = std::fs::read_to_string(out.join("series.csv")).map_or(0, |s| s.lines().count());
        if running && rows > 3 {
            break;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    std::thread::sleep(more);
    child
}

fn kill(child: &Child, signal: &str) {
    let st = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(st.success());
}

#[test]
fn sigterm_and_sighup_stop_a_run_as_cleanly_as_ctrl_c() {
    for (signal, code, name) in [("TERM", 143, "SIGTERM"), ("HUP", 129, "SIGHUP")] {
        let out = tmp(signal);
        let mut child = long_run(&out, Duration::ZERO);
        assert_eq!(summary(&out)["status"], "running");
        kill(&child, signal);
        assert_eq!(child.wait().unwrap().code(), Some(code), "{signal}");
        let s = summary(&out);
        assert_eq!(s["status"], "interrupted", "{signal}");
        let reason = s["reason"].as_str().unwrap();
        assert!(
            reason.contains(&format!("interrupted by {name} at t = ")),
            "{reason}"
        );
        assert!(s["t_end"].as_f64().unwrap() < 100.0);
        let rec = sph_io::read_run(&out.join("run.mcap")).unwrap();
        assert!(
            rec.truncated.is_none(),
            "{signal}: the MCAP summary is written"
        );
        assert!(!rec.snapshots.is_empty());
        std::fs::remove_dir_all(&out).ok();
    }
}

#[test]
fn a_hard_kill_leaves_running_not_the_previous_result() {
    let out = tmp("kill9");
    let st = sph()
        .args(["run", "validation/dambreak/scene.ron", "--t-end", "0.01"])
        .args(["--set", "dx=0.04", "--quiet", "--out"])
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    assert_eq!(summary(&out)["status"], "ok");
    let mut child = long_run(&out, Duration::from_millis(2500));
    kill(&child, "KILL");
    child.wait().unwrap();
    let s = summary(&out);
    assert_eq!(s["status"], "running", "{s}");
    assert!(!out.join("summary.json.tmp").exists());
    // Every closed chunk reads back with the mcap crate's streaming reader; the
    // summary section is missing until `sph recover` rebuilds it.
    let file = out.join("run.mcap");
    let (kept, cut) = stream(&file);
    assert!(cut, "a killed run's file has no summary section");
    assert!(kept > 3, "{kept} messages");
    let rec = sph_io::read_run(&file).unwrap();
    assert!(!rec.snapshots.is_empty());
    let o = sph().arg("recover").arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains(&format!("rebuilt with its summary: {kept} messages")),
        "{text}"
    );
    let bytes = std::fs::read(&file).unwrap();
    assert!(mcap::Summary::read(&bytes).unwrap().is_some());
    assert_eq!(stream(&file), (kept, false));
    std::fs::remove_dir_all(&out).ok();
}

/// Messages read by the mcap crate's reader with its default options (the end
/// magic required), and whether it stopped on an error (a file cut short).
fn stream(file: &Path) -> (usize, bool) {
    let bytes = std::fs::read(file).unwrap();
    let mut n = 0;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        match m {
            Ok(_) => n += 1,
            Err(_) => return (n, true),
        }
    }
    (n, false)
}

/// The Python `mcap` package (installed here into a virtual environment) streams
/// every closed chunk of a killed run, and reads the recovered file with its
/// default, seeking reader.
#[test]
fn the_python_mcap_reader_reads_a_killed_run() {
    let python = python_with("mcap", &["mcap==1.*"]);
    let out = tmp("python");
    let mut child = long_run(&out, Duration::from_millis(2500));
    kill(&child, "KILL");
    child.wait().unwrap();
    let file = out.join("run.mcap");
    let (kept, _) = stream(&file);
    assert!(kept > 3, "{kept} messages");
    let script = r#"
import sys
from mcap.reader import make_reader, NonSeekingReader
with open(sys.argv[2], "rb") as f:
    if sys.argv[1] == "stream":
        r = NonSeekingReader(f)
        n = 0
        try:
            for _ in r.iter_messages(log_time_order=False):
                n += 1
        except Exception:
            pass
    else:
        n = sum(1 for _ in make_reader(f).iter_messages())
print(n)
"#;
    let count = |mode: &str| -> usize {
        let o = Command::new(&python)
            .args(["-c", script, mode])
            .arg(&file)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).trim().parse().unwrap()
    };
    assert_eq!(count("stream"), kept);
    assert!(sph().arg("recover").arg(&out).status().unwrap().success());
    assert_eq!(count("seek"), kept);
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn thread_counts_are_checked() {
    let o = sph()
        .args(["run", "validation/dambreak/scene.ron", "--threads", "0"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--threads 0: expected at least 1"), "{err}");
    let out = tmp("threads");
    let o = sph()
        .args(["run", "validation/dambreak/scene.ron", "--threads", "1000"])
        .args(["--t-end", "0.002", "--set", "dx=0.04", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("warning: --threads 1000 is more than the"),
        "{err}"
    );
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn fluid_inside_a_wall_is_located_in_the_scene_file() {
    let o = sph()
        .args(["run", "validation/dambreak/scene.ron"])
        .args(["--set", "blocks[0].min=[-0.1, 0.0]", "--quiet", "--out"])
        .arg(tmp("overlap"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    // The block's line in validation/dambreak/scene.ron.
    let text =
        std::fs::read_to_string(common::root().join("validation/dambreak/scene.ron")).unwrap();
    let line = 1 + text.lines().position(|l| l.contains("Box(")).unwrap();
    assert!(
        err.contains(&format!("validation/dambreak/scene.ron:{line}:"))
            && err.contains("field `blocks[0]`")
            && err.contains("blocks[0] overlaps walls[0] (Tank)"),
        "{err}"
    );
}

#[test]
fn a_malformed_set_names_its_own_key() {
    for (set, what) in [("dx=", "empty"), ("dx=0.04,t_end=1", "not one RON value")] {
        let o = sph()
            .args(["run", "validation/dambreak/scene.ron", "--set", set])
            .args(["--t-end", "1", "--quiet"])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("field `dx`") && err.contains(what),
            "{set}: {err}"
        );
        assert!(!err.contains("field `t_end`"), "{set}: {err}");
    }
}

#[test]
fn exporting_a_file_that_is_not_mcap_is_an_error() {
    let dir = tmp("notmcap");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("run.mcap"), "time,dt\n0,1\n").unwrap();
    let o = sph()
        .args(["export", "vtk"])
        .arg(dir.join("run.mcap"))
        .arg("--out")
        .arg(dir.join("vtk"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("not an MCAP file"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_closed_pipe_ends_the_listing_quietly() {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let o = sph()
        .arg("schemes")
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(o.status.code(), Some(141));
}

/// Plain WCSPH has no diffusive term on the density: past its Courant bound (1.2 ×
/// the symplectic integrator's K_c = 0.25) it goes unstable on the dam break
/// (measured at t = 0.97 s), and the reason names the coefficient;
/// Molteni–Colagrossi diffusion runs the same step to t = 2 s.
#[test]
fn plain_wcsph_goes_unstable_past_its_courant_bound_where_molteni_runs() {
    for (scheme, code) in [("plain-wcsph", 3), ("molteni", 0)] {
        let out = tmp(scheme);
        let st = sph()
            .args(["run", "validation/dambreak/scene.ron", "--scheme", scheme])
            .args(["--set", "dx=0.04", "--set", "scheme.time_step.courant=0.3"])
            .args(["--t-end", "2", "--quiet", "--out"])
            .arg(&out)
            .status()
            .unwrap();
        assert_eq!(st.code(), Some(code), "{scheme}");
        let s = summary(&out);
        if code == 3 {
            assert_eq!(s["status"], "unstable");
            let reason = s["reason"].as_str().unwrap();
            assert!(
                reason.contains("time_step.courant = 0.3 (bound 0.25)"),
                "{reason}"
            );
            assert!(s["t_end"].as_f64().unwrap() < 1.5, "{s}");
        } else {
            assert_eq!(s["status"], "ok");
        }
        std::fs::remove_dir_all(&out).ok();
    }
}
