//! The Python reader package in `python/` (installed here by pip into a virtual
//! environment, as a user would): it reads a run's `series.csv` and `run.mcap`
//! (also one cut short by a kill) into the same numbers as the project's own
//! reader, and its example script plots a run.

mod common;
use common::{python_with, root, sph, tmp};
use std::process::Command;

const SCRIPT: &str = r#"
import json, sys
import sph_reader
run = sph_reader.read_run(sys.argv[1])
snaps = list(sph_reader.read_snapshots(sys.argv[2]))
diag = sph_reader.read_diagnostics(sys.argv[2])
fluid = [int((s["kind"] == 0).sum()) for s in snaps]
print(json.dumps({
    "columns": list(run.series),
    "rows": len(run.series["time"]),
    "front": run.series["front"].tolist(),
    "status": run.summary["status"],
    "times": [s.t for s in snaps],
    "points": [len(s) for s in snaps],
    "fluid": fluid,
    "x_max": [float(s["x"][s["kind"] == 0].max()) for s in snaps],
    "diagnostics": len(diag.get("time", [])),
    "line_shape": list(run.lines["bottom"]["p"].shape),
    "line_p1": run.lines["bottom"]["p"][:, 1].tolist(),
    "line_points": run.lines["bottom"].points.tolist(),
    "line_time": run.lines["bottom"].time.tolist(),
}))
"#;

fn read_with_python(
    python: &std::path::Path,
    dir: &std::path::Path,
    mcap: &std::path::Path,
) -> serde_json::Value {
    let o = Command::new(python)
        .args(["-c", SCRIPT])
        .arg(dir)
        .arg(mcap)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// The column `name` of a CSV text.
fn column(csv: &str, name: &str) -> Vec<f64> {
    let k = csv
        .lines()
        .next()
        .unwrap()
        .split(',')
        .position(|h| h == name)
        .unwrap();
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
        .collect()
}

/// A JSON array of numbers.
fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn the_python_reader_reads_what_the_project_reads() {
    let package = format!("{}[plot]", root().join("python").display());
    let python = python_with("reader", &[&package]);
    let out = tmp("python-reader");
    let st = sph()
        .args([
            "run",
            "validation/dambreak/scene.ron",
            "--scheme",
            "molteni",
        ])
        .args(["--set", "dx=0.05", "--set", "snapshot_interval=0.02"])
        .args([
            "--set",
            "probes=[Front(name: \"front\"), Line(name: \"bottom\", \
            from: [0.1, 0.05], to: [3.9, 0.05], points: 9, fields: [Ux, Pressure])]",
        ])
        .args(["--t-end", "0.1", "--quiet", "--out"])
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    let file = out.join("run.mcap");
    let got = read_with_python(&python, &out, &file);
    // series.csv, column by column as the header names them.
    let csv = std::fs::read_to_string(out.join("series.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let columns: Vec<&str> = got["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap())
        .collect();
    assert_eq!(columns, header);
    assert_eq!(got["rows"], csv.lines().count() - 1);
    assert_eq!(column(&csv, "front"), floats(&got["front"]));
    assert_eq!(got["status"], "ok");
    assert_eq!(got["diagnostics"], csv.lines().count() - 1);
    // The line probe: (times, points) per field, p_1 (inside the column) as the file has it, the
    // points from summary.json.
    let line = std::fs::read_to_string(out.join("probes/bottom.csv")).unwrap();
    let p1 = column(&line, "p_1");
    assert_eq!(got["line_shape"], serde_json::json!([p1.len(), 9]));
    assert_eq!(p1, floats(&got["line_p1"]));
    assert_eq!(got["line_time"].as_array().unwrap().len(), p1.len());
    let x1 = got["line_points"][1][0].as_f64().unwrap();
    assert!((x1 - (0.1 + 3.8 / 8.0)).abs() < 1e-12, "{x1}");
    // The snapshots: times, sizes and the fluid's largest x, as sph-io decodes them.
    let check = |got: &serde_json::Value, rec: &sph_io::RunRecording| {
        let times: Vec<f64> = got["times"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert_eq!(times.len(), rec.snapshots.len());
        for (k, s) in rec.snapshots.iter().enumerate() {
            assert!(
                (times[k] - s.t).abs() < 1e-9,
                "{} against {}",
                times[k],
                s.t
            );
            assert_eq!(got["points"][k], s.len());
            let kind = s.column("kind").unwrap();
            let x = s.column("x").unwrap();
            let fluid = kind.iter().filter(|k| **k == 0.0).count();
            assert_eq!(got["fluid"][k], fluid);
            let x_max = (0..s.len())
                .filter(|&i| kind[i] == 0.0)
                .map(|i| x[i])
                .fold(f64::MIN, f64::max);
            assert_eq!(got["x_max"][k].as_f64().unwrap(), x_max);
        }
    };
    let rec = sph_io::read_run(&file).unwrap();
    assert_eq!(rec.snapshots.len(), 6, "t = 0, 0.02, …, 0.1");
    check(&got, &rec);
    // A file cut short (as a kill leaves it): the complete chunks.
    let bytes = std::fs::read(&file).unwrap();
    let cut = out.join("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() * 3 / 5]).unwrap();
    let got_cut = read_with_python(&python, &out, &cut);
    let rec_cut = sph_io::read_run(&cut).unwrap();
    assert!(!rec_cut.snapshots.is_empty() && rec_cut.snapshots.len() < 6);
    check(&got_cut, &rec_cut);
    // The example plots the run.
    let png = out.join("run.png");
    let o = Command::new(&python)
        .arg(root().join("python/examples/plot_run.py"))
        .arg(&out)
        .arg("--out")
        .arg(&png)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let b = std::fs::read(&png).unwrap();
    assert!(
        b.len() > 10_000 && b.starts_with(b"\x89PNG"),
        "{} bytes",
        b.len()
    );
    std::fs::remove_dir_all(&out).ok();
}
