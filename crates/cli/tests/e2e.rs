//! End-to-end runs of the `sph` binary: summary.json, run.mcap read back,
//! instability and interruption leave readable output, bad input is reported.

mod common;
use common::{python_with, sph, summary, tmp};
use std::process::Command;

#[test]
fn dambreak_runs_and_its_outputs_read_back() {
    let out = tmp("dambreak");
    let st = sph()
        .args([
            "run",
            "validation/dambreak/scene.ron",
            "--t-end",
            "0.1",
            "--set",
            "dx=0.05",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    let s = summary(&out);
    for key in [
        "scene",
        "scheme",
        "dimension",
        "particles",
        "fluid_particles",
        "steps",
        "rhs_evaluations",
        "t_end",
        "wall_seconds",
        "particle_steps_per_second",
        "mass_relative_drift",
        "status",
    ] {
        assert!(s.get(key).is_some(), "summary.json lacks {key}");
    }
    assert_eq!(s["status"], "ok");
    assert_eq!(s["scene"], "dambreak");
    assert_eq!(s["dimension"], 2);
    assert!((s["t_end"].as_f64().unwrap() - 0.1).abs() < 1e-9);
    let steps = s["steps"].as_u64().unwrap();
    assert!(steps > 10);
    // Kick-drift-kick: one evaluation per step plus the initial one.
    assert_eq!(s["rhs_evaluations"].as_u64().unwrap(), steps + 1);
    assert_eq!(s["mass_relative_drift"].as_f64().unwrap(), 0.0);
    assert!(s["reason"].is_null());
    let names: Vec<&str> = s["scheme"]["terms"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "continuity",
            "pressure-gradient",
            "artificial-viscosity",
            "gravity"
        ]
    );
    assert_eq!(s["scheme"]["walls"]["slip"], "no-slip");

    let rec = sph_io::read_run(&out.join("run.mcap")).unwrap();
    assert!(rec.truncated.is_none());
    assert_eq!(rec.snapshots.len(), 3, "snapshots at 0, 0.05, 0.1");
    let last = rec.snapshots.last().unwrap();
    assert!((last.t - 0.1).abs() < 1e-9);
    assert_eq!(last.len(), s["particles"].as_u64().unwrap() as usize);
    for f in [
        "x", "y", "z", "vx", "vy", "pressure", "density", "kind", "id",
    ] {
        assert!(last.column(f).is_some(), "missing field {f}");
    }
    let fluid = last
        .column("kind")
        .unwrap()
        .iter()
        .filter(|k| **k == 0.0)
        .count();
    assert_eq!(fluid, s["fluid_particles"].as_u64().unwrap() as usize);
    // The column has started to fall: fluid moves down, walls stay put.
    let vy = last.column("vy").unwrap();
    assert!(vy
        .iter()
        .zip(last.column("kind").unwrap())
        .any(|(v, k)| *k == 0.0 && *v < -0.1));
    assert_eq!(rec.diagnostics.len(), 21);
    let series = std::fs::read_to_string(out.join("series.csv")).unwrap();
    let header = series.lines().next().unwrap();
    // The built-in columns, the probes, then the lost particles' account.
    assert_eq!(
        header,
        "time,dt,kinetic_energy,potential_energy,mass,front,P1,P2,H_left,lost_particles,lost_mass,lost_energy"
    );
    assert_eq!(series.lines().count(), 22);

    // VTK export.
    let vtk = out.join("vtk");
    assert!(sph()
        .args(["export", "vtk"])
        .arg(out.join("run.mcap"))
        .arg("--out")
        .arg(&vtk)
        .status()
        .unwrap()
        .success());
    let pvd = std::fs::read_to_string(vtk.join("particles.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 3);
    assert!(vtk.join("particles_00002.vtp").exists());

    // A file cut short still reads up to the cut.
    let bytes = std::fs::read(out.join("run.mcap")).unwrap();
    let cut = out.join("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() * 2 / 3]).unwrap();
    let rec = sph_io::read_run(&cut).unwrap();
    assert!(rec.truncated.is_some());
    assert!(!rec.snapshots.is_empty());
}

#[test]
fn point_line_and_gauge_probes_are_written_and_listed_in_the_summary() {
    let out = tmp("probes");
    let st = sph()
        .args(["run", "validation/dambreak/scene.ron", "--t-end", "0.1"])
        .args(["--set", "dx=0.05", "--quiet", "--set"])
        .arg(
            "probes=[Gauge(name: \"eta\", from: [0.5, 0.0], to: [0.5, 3.0]), \
             Point(name: \"rho_c\", at: [0.5, 0.5], field: Density), \
             Line(name: \"column\", from: [0.5, 0.0], to: [0.5, 2.0], points: 5, fields: [Pressure, Uy])]",
        )
        .arg("--out")
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    // A CSV file's header and rows.
    let csv = |name: &str| -> (String, Vec<Vec<f64>>) {
        let text = std::fs::read_to_string(out.join(name)).unwrap();
        let mut lines = text.lines();
        let header = lines.next().unwrap().to_string();
        let rows = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        (header, rows)
    };
    let (header, rows) = csv("series.csv");
    assert_eq!(
        header,
        "time,dt,kinetic_energy,potential_energy,mass,eta,rho_c,lost_particles,lost_mass,lost_energy"
    );
    let (header, line) = csv("probes/column.csv");
    assert_eq!(header, "time,p_0,p_1,p_2,p_3,p_4,uy_0,uy_1,uy_2,uy_3,uy_4");
    assert_eq!(line.len(), rows.len(), "a row per output time");
    for (a, b) in rows.iter().zip(&line) {
        assert_eq!(a[0], b[0]);
    }
    // At t = 0 the column of height H = 2 is hydrostatic and at rest: the gauge
    // reads H, the line ρ0 g (H − y) inside it (y = 0.5, 1, 1.5).
    let (h, dx) = (2.0, 0.05);
    assert!((rows[0][5] - h).abs() < dx / 10.0, "gauge: {}", rows[0][5]);
    assert!(
        (rows[0][6] / 1000.0 - 1.0).abs() < 0.03,
        "density: {}",
        rows[0][6]
    );
    for k in 1..4 {
        let y = h * k as f64 / 4.0;
        let exact = 1000.0 * 9.81 * (h - y);
        assert!((line[0][1 + k] - exact).abs() < 1e-3 * 1000.0 * 9.81 * h);
        assert_eq!(line[0][6 + k], 0.0);
    }
    // Later the column falls (u_y < 0) and the gauge at x = 0.5 drops (by
    // 0.044 at t = 0.1, measured).
    let last = line.last().unwrap();
    assert!(last[6 + 2] < 0.0, "{last:?}");
    assert!(rows.last().unwrap()[5] < h - 0.5 * dx);
    let s = summary(&out);
    let probes = s["probes"].as_array().unwrap();
    let listed: Vec<(&str, &str, &str)> = probes
        .iter()
        .map(|p| {
            (
                p["name"].as_str().unwrap(),
                p["kind"].as_str().unwrap(),
                p["file"].as_str().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        listed,
        [
            ("eta", "gauge", "series.csv"),
            ("rho_c", "point", "series.csv"),
            ("column", "line", "probes/column.csv")
        ]
    );
    assert_eq!(probes[2]["points"].as_array().unwrap().len(), 5);
    assert_eq!(probes[2]["points"][1], serde_json::json!([0.5, 0.5]));
    assert_eq!(probes[2]["columns"].as_array().unwrap().len(), 10);
}

#[test]
fn hydrostatic_tank_stays_at_rest() {
    let out = tmp("hydrostatic");
    let st = sph()
        .args([
            "run",
            "validation/hydrostatic/scene.ron",
            "--t-end",
            "0.5",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    assert_eq!(summary(&out)["status"], "ok");
    let rec = sph_io::read_run(&out.join("run.mcap")).unwrap();
    let last = rec.snapshots.last().unwrap();
    let (vx, vy, kind) = (
        last.column("vx").unwrap(),
        last.column("vy").unwrap(),
        last.column("kind").unwrap(),
    );
    let vmax = (0..last.len())
        .filter(|&i| kind[i] == 0.0)
        .map(|i| vx[i].hypot(vy[i]))
        .fold(0.0, f64::max);
    // √(gH) = 2.2 m/s: the tank is at rest to a few per cent of it.
    assert!(vmax < 0.05 * (9.81f64 * 0.5).sqrt(), "max speed {vmax}");
    // Bottom pressure close to ρ0 g H = 4905 Pa.
    let last_row = std::fs::read_to_string(out.join("series.csv"))
        .unwrap()
        .lines()
        .last()
        .unwrap()
        .to_string();
    let p: f64 = last_row.split(',').nth(5).unwrap().parse().unwrap();
    assert!((p - 4905.0).abs() < 0.05 * 4905.0, "bottom pressure {p}");
}

#[test]
fn three_dimensional_dambreak_runs() {
    let out = tmp("db3d");
    let st = sph()
        .args([
            "run",
            "validation/dambreak-3d/scene.ron",
            "--t-end",
            "0.05",
            "--quiet",
            "--threads",
            "2",
            "--out",
        ])
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    let s = summary(&out);
    assert_eq!(s["dimension"], 3);
    assert_eq!(s["status"], "ok");
    assert_eq!(s["threads"], 2);
}

#[test]
fn instability_stops_the_run_with_a_reason_and_a_readable_file() {
    let out = tmp("unstable");
    let st = sph()
        .args([
            "run",
            "validation/dambreak/scene.ron",
            "--set",
            "dx=0.05",
            "--set",
            "scheme.time_step.fixed=0.01",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .status()
        .unwrap();
    assert_eq!(st.code(), Some(3));
    let s = summary(&out);
    assert_eq!(s["status"], "unstable");
    let reason = s["reason"].as_str().unwrap();
    assert!(
        reason.contains("particle") && reason.contains("t = "),
        "{reason}"
    );
    let rec = sph_io::read_run(&out.join("run.mcap")).unwrap();
    let last = rec.snapshots.last().unwrap();
    // The last snapshot is the last good state: finite everywhere.
    assert!(last.column("x").unwrap().iter().all(|v| v.is_finite()));
    assert!(last
        .column("pressure")
        .unwrap()
        .iter()
        .all(|v| v.is_finite()));
}

#[test]
fn ctrl_c_leaves_a_complete_file() {
    let out = tmp("interrupt");
    let mut child = sph()
        .args([
            "run",
            "validation/dambreak/scene.ron",
            "--t-end",
            "100",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(2500));
    let st = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(st.success());
    let st = child.wait().unwrap();
    assert_eq!(st.code(), Some(130));
    let s = summary(&out);
    assert_eq!(s["status"], "interrupted");
    assert!(s["t_end"].as_f64().unwrap() < 100.0);
    let rec = sph_io::read_run(&out.join("run.mcap")).unwrap();
    assert!(rec.truncated.is_none());
    assert!(rec.snapshots.len() >= 2);
}

#[test]
fn bad_input_is_reported_with_its_position() {
    let o = sph()
        .args([
            "run",
            "validation/dambreak/scene.ron",
            "--set",
            "dx=-1",
            "--quiet",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("validation/dambreak/scene.ron:") && err.contains("field `dx`"),
        "{err}"
    );
    let o = sph()
        .args([
            "run",
            "validation/dambreak/scene.ron",
            "--scheme",
            "no-such-scheme",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("plain-wcsph"));
}

#[test]
fn schemes_are_listed() {
    let o = sph().arg("schemes").output().unwrap();
    assert!(o.status.success());
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(s.lines().any(|l| l.starts_with("plain-wcsph ")), "{s}");
}

/// `--mcap-time-origin wall-clock` puts the run's start on the MCAP time axis (so
/// Foxglove shows its date); the reader subtracts it and gets the same simulated
/// times as with the default origin at 0.
#[test]
fn the_mcap_time_origin_can_be_the_wall_clock() {
    let start = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .as_nanos() as u64;
    let mut times = Vec::new();
    for origin in ["zero", "wall-clock"] {
        let out = tmp(&format!("origin-{origin}"));
        let st = sph()
            .args(["run", "validation/dambreak/scene.ron", "--t-end", "0.1"])
            .args(["--set", "dx=0.05", "--set", "snapshot_interval=0.05"])
            .args(["--mcap-time-origin", origin, "--quiet", "--out"])
            .arg(&out)
            .status()
            .unwrap();
        assert!(st.success());
        let file = out.join("run.mcap");
        let bytes = std::fs::read(&file).unwrap();
        let first = mcap::MessageStream::new(&bytes)
            .unwrap()
            .map(|m| m.unwrap())
            .find(|m| m.channel.topic == "/particles")
            .unwrap();
        if origin == "zero" {
            assert_eq!(first.log_time, 0);
        } else {
            assert!(first.log_time >= start, "{} < {start}", first.log_time);
            // The point cloud's own stamp carries the same date.
            let pc: serde_json::Value = serde_json::from_slice(&first.data).unwrap();
            let sec = pc["timestamp"]["sec"].as_u64().unwrap();
            assert_eq!(sec, first.log_time / 1_000_000_000);
        }
        let rec = sph_io::read_run(&file).unwrap();
        times.push(rec.snapshots.iter().map(|s| s.t).collect::<Vec<_>>());
        std::fs::remove_dir_all(&out).ok();
    }
    assert_eq!(times[0], times[1]);
    assert_eq!(times[0].first(), Some(&0.0));
    assert!(times[0].len() >= 3);
}

/// `sph export vtk` writes zlib-compressed binary PolyData by default: VTK's own
/// reader (the `vtk` Python package, installed into a virtual environment) reads
/// the same points and fields as from the `--ascii` files, integer fields as
/// integers, and the binary files are several times smaller.
#[test]
fn binary_vtk_files_open_in_vtk_and_match_the_ascii_ones() {
    let out = tmp("vtk");
    let st = sph()
        .args(["run", "validation/dambreak/scene.ron", "--t-end", "0.2"])
        .args([
            "--set", "dx=0.02", "--scheme", "molteni", "--quiet", "--out",
        ])
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    let size = |dir: &std::path::Path| -> u64 {
        std::fs::read_dir(dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .map(|e| e.metadata().unwrap().len())
            .sum()
    };
    for (dir, extra) in [("bin", None), ("ascii", Some("--ascii"))] {
        let mut c = sph();
        c.args(["export", "vtk"])
            .arg(out.join("run.mcap"))
            .arg("--out")
            .arg(out.join(dir));
        c.args(extra);
        assert!(c.status().unwrap().success());
    }
    let (bin, ascii) = (size(&out.join("bin")), size(&out.join("ascii")));
    // Measured 0.29 of the ASCII size (and 0.18 of the ASCII files that printed
    // every float with f64 digits).
    assert!(3 * bin < ascii, "binary {bin} B, ASCII {ascii} B");
    let pvd = std::fs::read_to_string(out.join("bin/particles.pvd")).unwrap();
    assert!(pvd.contains("timestep=\"0.1\""), "{pvd}");
    let python = python_with("vtk", &["vtk", "numpy"]);
    let script = r#"
import sys, vtk, numpy as np
from vtk.util.numpy_support import vtk_to_numpy as arr
def read(p):
    r = vtk.vtkXMLPolyDataReader(); r.SetFileName(p); r.Update(); return r.GetOutput()
b, a = read(sys.argv[1]), read(sys.argv[2])
pd = b.GetPointData()
names = sorted(pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays()))
same = np.array_equal(arr(a.GetPoints().GetData()), arr(b.GetPoints().GetData())) and all(
    np.array_equal(arr(a.GetPointData().GetArray(n)), arr(pd.GetArray(n))) for n in names)
print(b.GetNumberOfPoints(), b.GetNumberOfVerts(), ",".join(names), pd.GetArray("id").GetDataTypeAsString(), same)
"#;
    let o = std::process::Command::new(&python)
        .args(["-c", script])
        .arg(out.join("bin/particles_00002.vtp"))
        .arg(out.join("ascii/particles_00002.vtp"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let line = String::from_utf8_lossy(&o.stdout).trim().to_string();
    let n = summary(&out)["particles"].as_u64().unwrap();
    assert_eq!(
        line,
        format!("{n} {n} density,free_surface,id,kind,pressure,velocity unsigned int True"),
        "lambda (NaN without renormalisation) is left out"
    );
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn pack_reports_the_packing_caches_it_and_a_run_starts_from_it() {
    let (out, cache) = (tmp("pack"), tmp("pack-cache"));
    let _ = std::fs::remove_dir_all(&cache);
    let pack = || {
        sph()
            .env("SPH_CACHE_DIR", &cache)
            .args(["pack", "validation/dambreak/scene.ron", "--set", "dx=0.05"])
            .args(["--set", "packing=Relaxed()", "--out"])
            .arg(&out)
            .output()
            .unwrap()
    };
    let first = pack();
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("packing.json")).unwrap()).unwrap();
    let g = &json["packings"][0];
    assert_eq!(g["blocks"], serde_json::json!([0]));
    assert_eq!(g["cached"], false);
    let r = &g["report"];
    assert_eq!(r["converged"], true, "{r}");
    // The 20 × 40 column keeps its 800 particles; the interior kernel sum of
    // the packed state stays within 0.3 % of its mean.
    assert_eq!(r["particles"], 800);
    let std = r["packed"]["kernel_sum_std"].as_f64().unwrap();
    assert!(
        std < 3e-3 * r["packed"]["kernel_sum_mean"].as_f64().unwrap(),
        "{r}"
    );
    let csv = std::fs::read_to_string(out.join("particles.csv")).unwrap();
    assert!(csv.starts_with("x,y,kind,origin\n"));
    assert_eq!(
        csv.lines().filter(|l| l.contains(",fluid,")).count(),
        800,
        "fluid rows"
    );
    // The second call reads the cache and writes the same particles.
    let second = pack();
    assert!(String::from_utf8_lossy(&second.stdout).contains("from the cache"));
    assert_eq!(
        csv,
        std::fs::read_to_string(out.join("particles.csv")).unwrap()
    );
    // A run of the scene starts from the cached packing and says so.
    let run_out = tmp("pack-run");
    let run = sph()
        .env("SPH_CACHE_DIR", &cache)
        .args([
            "run",
            "validation/dambreak/scene.ron",
            "--t-end",
            "0.01",
            "--set",
            "dx=0.05",
        ])
        .args(["--set", "packing=Relaxed()", "--out"])
        .arg(&run_out)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let said = String::from_utf8_lossy(&run.stdout);
    assert!(
        said.contains("packing of blocks [0]: 800 particles") && said.contains("from the cache"),
        "{said}"
    );
    let s = summary(&run_out);
    assert_eq!(s["scheme"]["packing"][0]["cached"], true, "{s}");
}
