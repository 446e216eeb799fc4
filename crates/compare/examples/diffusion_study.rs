//! Runs every preset of `schemes/` on a validation case and tabulates the figures
//! that tell the diffusion models apart:
//!
//! * `hydrostatic`: the tank at rest to t √(g/H) = 50, with the preset's numerical
//!   viscosity and with α = 0.1: maximum particle speed over the last fifth of the
//!   run, drift of the bottom pressure and of the free surface;
//! * `dambreak`: the pressure noise index at the wall probes (see
//!   `sph_solver::metrics`);
//! * `taylor-green`: decay-rate, L1 velocity and L1 pressure errors of plain
//!   WCSPH, δ-SPH and the shifting presets at nx = 25, 50, 100 (see
//!   `sph_compare::cases::taylor_green`).
//!
//! `cargo run --release -p sph-compare --example diffusion_study -- hydrostatic [--write]`
//! (`--write` stores the table in `validation/<case>/results.md`, in place of the
//! table there with the same header, keeping the text around it; `--only a,b`
//! runs the named presets only, and prints their rows).

use sph_compare::cases::taylor_green::TaylorGreen;
use sph_scene::{parse_scene, parse_scheme, SchemeSpec};
use sph_solver::{hydrostatic_scales, run_scene, Recorder, RestFigures, Status};
use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The presets of `schemes/`, or those named by `--only a,b,c`.
fn presets() -> Vec<(String, SchemeSpec)> {
    let args: Vec<String> = std::env::args().collect();
    let only: Option<Vec<String>> = args
        .iter()
        .position(|a| a == "--only")
        .and_then(|k| args.get(k + 1))
        .map(|v| v.split(',').map(str::to_string).collect());
    all_presets()
        .into_iter()
        .filter(|(n, _)| match &only {
            Some(o) => o.contains(n),
            None => true,
        })
        .collect()
}

fn all_presets() -> Vec<(String, SchemeSpec)> {
    let mut files: Vec<_> = std::fs::read_dir(root().join("schemes"))
        .expect("schemes/")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|p| {
            let name = p.file_stem().unwrap().to_string_lossy().to_string();
            let text = std::fs::read_to_string(p).unwrap();
            let (s, _) = parse_scheme(&name, &text, &[]).unwrap();
            (name, s)
        })
        .collect()
}

fn hydrostatic() -> String {
    let text = std::fs::read_to_string(root().join("validation/hydrostatic/scene.ron")).unwrap();
    let (scene, _) = parse_scene("hydrostatic", &text, &[]).unwrap();
    let sc = hydrostatic_scales(&scene).unwrap();
    let mut md = String::from(
        "| scheme | α | status | t√(g/H) | max speed / √(gH) (last fifth) | Δp_bottom / ρ0gH | Δsurface / Δx | ≤ 1e-3 √(gH) |\n|---|---|---|---|---|---|---|---|\n",
    );
    for (name, preset) in presets() {
        for alpha in [preset.viscosity_alpha(), 0.1] {
            let mut scheme = preset.clone();
            scheme.set_viscosity_alpha(alpha);
            let mut rec = Recorder::default();
            let stop = Arc::new(AtomicBool::new(false));
            let r = run_scene(&scene, &scheme, stop, &mut rec).unwrap();
            let f = RestFigures::from_recording(
                &rec,
                ("max_speed", "p_bottom", "surface"),
                &sc,
                scene.dx,
            )
            .unwrap();
            let status = match r.outcome.status {
                Status::Ok => "ok".to_string(),
                _ => format!("unstable at t = {:.2} s", r.outcome.t),
            };
            let pass = r.outcome.status == Status::Ok && f.max_speed <= 1e-3;
            let line = format!(
                "| {name} | {alpha} | {status} | {:.1} | {:.2e} | {:+.4} | {:+.3} | {} |\n",
                f.time,
                f.max_speed,
                f.bottom_pressure_drift,
                f.surface_drift,
                if pass { "yes" } else { "no" }
            );
            eprint!("{line}");
            md.push_str(&line);
        }
    }
    md
}

fn dambreak() -> String {
    let text = std::fs::read_to_string(root().join("validation/dambreak/scene.ron")).unwrap();
    let (scene, _) = parse_scene("dambreak", &text, &[]).unwrap();
    let ko = std::fs::read_to_string(root().join("validation/dambreak/koshizuka_oka_1996.txt"));
    let ko = sph_compare::cases::dambreak::read_reference(&ko.unwrap()).unwrap();
    let mut md = String::from(
        "| scheme | status | t_end (s) | front mean abs(ΔZ), T ≤ 3.1 | noise P1 | noise P2 | wall seconds |\n|---|---|---|---|---|---|---|\n",
    );
    for (name, scheme) in presets() {
        let mut rec = Recorder::default();
        let stop = Arc::new(AtomicBool::new(false));
        let r = run_scene(&scene, &scheme, stop, &mut rec).unwrap();
        let noise = sph_solver::metrics::pressure_noise(&scene, &rec.table());
        let get = |k: &str| noise.get(k).map_or("–".to_string(), |v| format!("{v:.4}"));
        let front = rec.probe("front").unwrap();
        let dz =
            sph_compare::cases::dambreak::front_error(&rec.times(), &front, 1.0, 9.81, &ko, 3.1)
                .map_or("–".to_string(), |e| format!("{e:.3}"));
        let status = match r.outcome.status {
            Status::Ok => "ok".to_string(),
            _ => format!("unstable at t = {:.2} s", r.outcome.t),
        };
        let line = format!(
            "| {name} | {status} | {:.2} | {dz} | {} | {} | {:.0} |\n",
            r.outcome.t,
            get("P1"),
            get("P2"),
            r.outcome.wall_seconds
        );
        eprint!("{line}");
        md.push_str(&line);
    }
    md
}

fn taylor_green() -> String {
    let text = std::fs::read_to_string(root().join("validation/taylor-green/scene.ron")).unwrap();
    let names = [
        "plain-wcsph",
        "delta-sph",
        "delta-plus",
        "delta-plus-consistent",
        "delta-ale",
    ];
    let mut md = String::from(
        "| scheme | α | nx | status | decay rate b (exact −0.790) | decay-rate error | L1 velocity | L1 velocity, PySPH's measure | L1 pressure | wall s |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let all = all_presets();
    for nx in [25usize, 50, 100] {
        let set = [("dx".to_string(), format!("{}", 1.0 / nx as f64))];
        let (scene, _) = parse_scene("taylor-green", &text, &set).unwrap();
        let exact = TaylorGreen::of(&scene);
        for (name, alpha) in names.iter().flat_map(|n| [(*n, None), (*n, Some(0.0))]) {
            let mut scheme = all.iter().find(|(n, _)| n == name).unwrap().1.clone();
            if let Some(a) = alpha {
                scheme.set_viscosity_alpha(a);
            }
            let alpha = scheme.viscosity_alpha();
            let scheme = &scheme;
            let mut rec = Recorder::default();
            let stop = Arc::new(AtomicBool::new(false));
            let r = run_scene(&scene, scheme, stop, &mut rec).unwrap();
            let e = exact.errors(&rec, "ke").unwrap();
            let status = match r.outcome.status {
                Status::Ok => "ok".to_string(),
                _ => format!("unstable at t = {:.2} s", r.outcome.t),
            };
            let line = format!(
                "| {name} | {alpha} | {nx} | {status} | {:.4} | {:.2} % | {:.2} % | {:.2} % | {:.2} % | {:.1} |\n",
                e.decay_rate,
                100.0 * e.decay_rate_error,
                100.0 * e.l1_velocity,
                100.0 * e.l1_velocity_pysph,
                100.0 * e.l1_pressure,
                r.outcome.wall_seconds
            );
            eprint!("{line}");
            md.push_str(&line);
        }
    }
    md
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let case = args.first().map_or("hydrostatic", |s| s.as_str());
    let md = match case {
        "hydrostatic" => hydrostatic(),
        "dambreak" => dambreak(),
        "taylor-green" => taylor_green(),
        other => {
            eprintln!("unknown case {other}: expected hydrostatic, dambreak or taylor-green");
            std::process::exit(2);
        }
    };
    let mut out = String::new();
    let _ = writeln!(out, "{md}");
    print!("{out}");
    // A partial run (`--only`) never overwrites the full table.
    if args.iter().any(|a| a == "--write") && !args.iter().any(|a| a == "--only") {
        let path = root().join(format!("validation/{case}/results.md"));
        let old = std::fs::read_to_string(&path).unwrap_or_default();
        std::fs::write(&path, splice_table(&old, &md)).unwrap();
        eprintln!("wrote {}", path.display());
    }
}

/// `old` with the table that starts with `table`'s header line replaced by
/// `table`, and the text around it, written by hand, kept; `table` alone when
/// `old` has no such table.
fn splice_table(old: &str, table: &str) -> String {
    let header = table.lines().next().unwrap_or_default();
    let lines: Vec<&str> = old.lines().collect();
    let Some(start) = lines.iter().position(|l| *l == header) else {
        return format!("{table}\n");
    };
    let end = start
        + lines[start..]
            .iter()
            .take_while(|l| l.starts_with('|'))
            .count();
    let mut out = String::new();
    for l in &lines[..start] {
        let _ = writeln!(out, "{l}");
    }
    out.push_str(table);
    for l in &lines[end..] {
        let _ = writeln!(out, "{l}");
    }
    out
}
