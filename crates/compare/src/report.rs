//! The outputs of a comparison: the table, the Pareto front of accuracy against
//! cost, a reading of them in words, `report.md`, `metrics.json` and the PNG plots.

use crate::cases::{Case, CurvePlot};
use crate::jobs::RunRow;
use crate::plot::{accuracy_vs_cost, curves, CostPoint, Layout, OVERLAY_MAX};
use serde::Serialize;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Indices of the rows on the Pareto front of (wall seconds, `figure`): finished
/// runs that no other finished run beats on both cost and accuracy.
pub fn pareto(rows: &[RunRow], figure: &str) -> Vec<usize> {
    let pts: Vec<(usize, f64, f64)> = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r.ok())
        .filter_map(|(k, r)| r.figure(figure).map(|e| (k, r.wall_seconds, e)))
        .collect();
    pts.iter()
        .filter(|&&(k, c, e)| {
            !pts.iter()
                .any(|&(j, cj, ej)| j != k && cj <= c && ej <= e && (cj < c || ej < e))
        })
        .map(|&(k, _, _)| k)
        .collect()
}

/// The metric columns: the primary figure first, then the others by name.
fn metric_names(rows: &[RunRow], primary: &str) -> Vec<String> {
    let mut names: Vec<String> = rows
        .iter()
        .flat_map(|r| r.scores.metrics.keys().cloned())
        .collect();
    names.sort();
    names.dedup();
    names.sort_by_key(|n| n != primary);
    names
}

fn fmt(v: Option<f64>) -> String {
    match v {
        Some(0.0) => "0".into(),
        Some(x) if x.abs() >= 1e-3 && x.abs() < 1e4 => format!("{x:.4}"),
        Some(x) => format!("{x:.2e}"),
        None => "–".into(),
    }
}

fn status(r: &RunRow) -> String {
    let s = match r.status.as_str() {
        "ok" => "ok".into(),
        "error" => format!("error: {}", r.reason.clone().unwrap_or_default()),
        s => format!("{s} at t = {:.3} s", r.t_reached),
    };
    let s = match r.lost_particles {
        0 => return s,
        1 => format!("{s}, 1 particle lost"),
        n => format!("{s}, {n} particles lost"),
    };
    match r.lost_out_of_band {
        0 => s,
        k => format!("{s} ({k} as spray out of the density band)"),
    }
}

/// What the two share columns of the table mean.
const SHARES: &str = "*Cost split*: the shares of the time loop spent building the neighbour \
lists and in the pair pass. *Term cost*: each optional term's knock-out share, 1 − the median \
over timing rounds of t_without / t_whole, the part of a step the term (with the pre-passes \
only it needs) costs. Shares within a few per cent are within the timing noise of the \
machine; a negative share means the step without the term timed slower, that is, the term \
costs less than the noise (removing a term cannot make a step slower).\n\n";

/// The Markdown table of every row.
pub fn table(rows: &[RunRow], primary: &str) -> String {
    let metrics = metric_names(rows, primary);
    let mut md = String::from("| scheme | dx | particles | steps | wall s | wall s per simulated s | M particle-steps/s |");
    for m in &metrics {
        let _ = write!(md, " {m} |");
    }
    md.push_str(" mass drift | energy error | noise index | cost split | term cost | status |\n|");
    for _ in 0..(13 + metrics.len()) {
        md.push_str("---|");
    }
    md.push('\n');
    for r in rows {
        let _ = write!(
            md,
            "| {} | {} | {} | {} | {:.1} | {:.1} | {:.2} |",
            r.scheme,
            Dx(r.dx),
            r.particles,
            r.steps,
            r.wall_seconds,
            r.wall_seconds_per_simulated_second,
            r.particle_steps_per_second / 1e6
        );
        for m in &metrics {
            let _ = write!(md, " {} |", fmt(r.scores.metrics.get(m).copied()));
        }
        let _ = writeln!(
            md,
            " {} | {} | {} | {} | {} | {} |",
            fmt(Some(r.mass_drift)),
            fmt(r.scores.energy_error),
            fmt(r.scores.noise_index),
            shares(&r.cost_share),
            shares(&r.term_share),
            status(r)
        );
    }
    md
}

/// The part of the reading about the finished runs.
fn reading_finished(rows: &[RunRow], primary: &str, label: &str, front: &[usize]) -> String {
    let mut s = String::new();
    let ok: Vec<&RunRow> = rows
        .iter()
        .filter(|r| r.ok() && r.figure(primary).is_some())
        .collect();
    let Some(best) = ok.iter().min_by(|a, b| {
        a.figure(primary)
            .unwrap_or(f64::MAX)
            .total_cmp(&b.figure(primary).unwrap_or(f64::MAX))
    }) else {
        return "No run finished with the accuracy figure: nothing to compare.".into();
    };
    let cheapest = ok
        .iter()
        .min_by(|a, b| a.wall_seconds.total_cmp(&b.wall_seconds));
    let _ = write!(
        s,
        "On {label}, the most accurate run is {} at dx = {} ({}, {:.1} s).",
        best.scheme,
        Dx(best.dx),
        fmt(best.figure(primary)),
        best.wall_seconds
    );
    if let Some(c) = cheapest {
        if c.scheme != best.scheme || c.dx != best.dx {
            let _ = write!(
                s,
                " The cheapest finished run, {} at dx = {}, takes {:.1} s ({:.1}× less) for {}.",
                c.scheme,
                Dx(c.dx),
                c.wall_seconds,
                best.wall_seconds / c.wall_seconds.max(1e-9),
                fmt(c.figure(primary))
            );
        }
    }
    for dx in &spacings(ok.iter().copied()) {
        let at: Vec<&&RunRow> = ok.iter().filter(|r| r.dx == *dx).collect();
        if let Some(b) = at.iter().min_by(|a, b| {
            a.figure(primary)
                .unwrap_or(f64::MAX)
                .total_cmp(&b.figure(primary).unwrap_or(f64::MAX))
        }) {
            let _ = write!(
                s,
                " At dx = {dx} the best is {} ({}).",
                b.scheme,
                fmt(b.figure(primary))
            );
        }
    }
    let mut on: Vec<&RunRow> = front.iter().map(|&k| &rows[k]).collect();
    on.sort_by(|a, b| a.wall_seconds.total_cmp(&b.wall_seconds));
    let names: Vec<String> = on
        .iter()
        .map(|r| {
            format!(
                "{} (dx = {}, {:.1} s, {})",
                r.scheme,
                Dx(r.dx),
                r.wall_seconds,
                fmt(r.figure(primary))
            )
        })
        .collect();
    let _ = write!(
        s,
        " The Pareto front (no other run is both cheaper and more accurate), from cheap to accurate: {}.",
        names.join("; ")
    );
    let quiet = ok
        .iter()
        .filter(|r| r.scores.noise_index.is_some())
        .min_by(|a, b| {
            a.scores
                .noise_index
                .unwrap_or(f64::MAX)
                .total_cmp(&b.scores.noise_index.unwrap_or(f64::MAX))
        });
    if let Some(q) = quiet {
        let _ = write!(
            s,
            " The quietest pressure signal (smallest noise index) is {}'s at dx = {} ({}).",
            q.scheme,
            Dx(q.dx),
            fmt(q.scores.noise_index)
        );
    }
    s
}

/// A paragraph on which scheme is best at which cost, and which runs did not finish.
pub fn reading(rows: &[RunRow], primary: &str, label: &str, front: &[usize]) -> String {
    let mut s = reading_finished(rows, primary, label, front);
    let failed: Vec<String> = rows
        .iter()
        .filter(|r| !r.ok())
        .map(|r| format!("{} at dx = {} ({})", r.scheme, Dx(r.dx), status(r)))
        .collect();
    if !failed.is_empty() {
        let _ = write!(s, " Did not finish: {}.", failed.join("; "));
    }
    s
}

/// A run on the Pareto front.
#[derive(Serialize)]
struct FrontPoint {
    scheme: String,
    dx: f64,
}

/// Everything `metrics.json` holds.
#[derive(Serialize)]
struct Metrics<'a> {
    case: &'a str,
    quick: bool,
    primary: &'a str,
    primary_label: &'a str,
    pareto: Vec<FrontPoint>,
    runs: &'a [RunRow],
}

/// Writes `report.md`, `metrics.json` and the plots into `out`; returns the files
/// written (and the plots that could not be drawn, as warnings). Each curve
/// plot `NAME.png` holds every scheme in one axes up to [`OVERLAY_MAX`] of
/// them, one panel per scheme beyond; with `overlay`, `NAME_overlay.png` has
/// them all in one axes as well.
pub fn write(
    out: &Path,
    case: &Case,
    plots: &[CurvePlot],
    rows: &[RunRow],
    quick: bool,
    overlay: bool,
) -> Result<(Vec<PathBuf>, Vec<String>), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let (primary, label) = case.primary();
    let (primary, label) = (primary.as_str(), label.as_str());
    let front = pareto(rows, primary);
    let mut files = Vec::new();
    let mut warnings = Vec::new();
    let dxs = spacings(rows.iter());
    // Curves: per scheme its finest run that has the curve.
    let mut pngs = Vec::new();
    for p in plots {
        let mut lines = Vec::new();
        let mut schemes: Vec<&str> = Vec::new();
        for r in rows {
            if !schemes.contains(&r.scheme.as_str()) {
                schemes.push(&r.scheme);
            }
        }
        for name in schemes {
            let best = rows
                .iter()
                .filter(|r| r.scheme == name)
                .filter(|r| r.scores.curves.iter().any(|c| c.name == p.curve))
                .min_by(|a, b| a.dx.total_cmp(&b.dx));
            if let Some(r) = best {
                if let Some(c) = r.scores.curves.iter().find(|c| c.name == p.curve) {
                    let tag = if r.ok() {
                        String::new()
                    } else {
                        format!(" ({})", r.status)
                    };
                    lines.push((format!("{name} dx={}{tag}", Dx(r.dx)), c.points.clone()));
                }
            }
        }
        let layout = if lines.len() <= OVERLAY_MAX {
            Layout::Overlay
        } else {
            Layout::Grid
        };
        let mut kinds = vec![(format!("{}.png", p.curve), layout, p.title.clone())];
        if overlay {
            kinds.push((
                format!("{}_overlay.png", p.curve),
                Layout::Overlay,
                format!("{} (all schemes)", p.title),
            ));
        }
        for (name, layout, title) in kinds {
            let file = out.join(name);
            match curves(&file, p, &lines, layout) {
                Ok(_) => {
                    pngs.push((title, file.clone()));
                    files.push(file);
                }
                Err(e) => warnings.push(format!("{}: {e}", file.display())),
            }
        }
    }
    let pts: Vec<CostPoint> = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r.ok())
        .filter_map(|(k, r)| {
            r.figure(primary).map(|e| CostPoint {
                label: format!("{} {}", r.scheme, Dx(r.dx)),
                cost: r.wall_seconds,
                error: e,
                front: front.contains(&k),
                level: dxs.iter().position(|d| *d == r.dx).unwrap_or(0),
            })
        })
        .collect();
    let file = out.join("accuracy_vs_cost.png");
    let title = if dxs.len() > 1 {
        format!(
            "{}: accuracy vs cost (circles dx = {}, triangles finer)",
            case.name,
            dxs.first().copied().unwrap_or(0.0)
        )
    } else {
        format!(
            "{}: accuracy vs cost (dx = {})",
            case.name,
            dxs.first().copied().unwrap_or(0.0)
        )
    };
    match accuracy_vs_cost(&file, &title, label, &pts) {
        Ok(_) => {
            pngs.push(("accuracy versus cost".into(), file.clone()));
            files.push(file);
        }
        Err(e) => warnings.push(format!("{}: {e}", file.display())),
    }
    let mut md = format!(
        "# `sph compare {}{}`\n\n",
        case.name,
        if quick { " --quick" } else { "" }
    );
    let _ = writeln!(md, "{}\n", reading(rows, primary, label, &front));
    let _ = writeln!(
        md,
        "Accuracy figure: **{primary}** ({label}); cost: wall seconds of the time loop, threads per run: {}. \
         The figures are defined in the case's README and in `sph_compare::cases`.\n",
        rows.first().map_or(1, |r| r.threads)
    );
    md.push_str(&table(rows, primary));
    md.push('\n');
    md.push_str(SHARES);
    for (title, f) in &pngs {
        let name = f
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_default();
        let _ = writeln!(md, "![{title}]({name})\n");
    }
    let path = out.join("report.md");
    sph_io::write_atomic(&path, md.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))?;
    files.push(path);
    let m = Metrics {
        case: &case.name,
        quick,
        primary,
        primary_label: label,
        pareto: front
            .iter()
            .map(|&k| FrontPoint {
                scheme: rows[k].scheme.clone(),
                dx: rows[k].dx,
            })
            .collect(),
        runs: rows,
    };
    let path = out.join("metrics.json");
    let json = serde_json::to_string_pretty(&m).map_err(|e| e.to_string())?;
    sph_io::write_atomic(&path, json.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))?;
    files.push(path);
    Ok((files, warnings))
}

/// The distinct spacings of `rows`, coarse to fine.
fn spacings<'a>(rows: impl Iterator<Item = &'a RunRow>) -> Vec<f64> {
    let mut dxs: Vec<f64> = rows.map(|r| r.dx).collect();
    dxs.sort_by(|a, b| b.total_cmp(a));
    dxs.dedup();
    dxs
}

/// A particle spacing as printed in tables, legends and progress lines: four
/// significant digits (`0.04`, `0.006083`); `metrics.json` keeps the full value.
pub struct Dx(pub f64);

impl std::fmt::Display for Dx {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let x = self.0;
        if x == 0.0 || !x.is_finite() {
            return write!(f, "{x}");
        }
        let decimals = (3 - x.abs().log10().floor() as i32).max(0) as usize;
        let s = format!("{x:.decimals$}");
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.')
        } else {
            &s
        };
        write!(f, "{s}")
    }
}

/// "name 40 %, other 12 %", largest first.
fn shares(m: &std::collections::BTreeMap<String, f64>) -> String {
    let mut v: Vec<(&String, &f64)> = m.iter().collect();
    v.sort_by(|a, b| b.1.total_cmp(a.1));
    let v: Vec<String> = v
        .iter()
        .map(|(k, x)| format!("{k} {:.0} %", 100.0 * *x))
        .collect();
    v.join(", ")
}

#[cfg(test)]
mod dx_tests {
    use super::Dx;

    #[test]
    fn spacings_print_with_four_significant_digits() {
        assert_eq!(Dx(0.04).to_string(), "0.04");
        assert_eq!(Dx(0.006083333333333333).to_string(), "0.006083");
        assert_eq!(Dx(0.0030416666666666666).to_string(), "0.003042");
        assert_eq!(Dx(1.0 / 48.0).to_string(), "0.02083");
    }
}
