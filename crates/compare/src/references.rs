//! Reference curves of a case, listed in its `references.ron`: which probe each
//! data file is compared with, in the scene's hydrostatic units (t √(g/H),
//! p/(ρ0 g H) for pressure probes, h/H for water-height probes, H the height of
//! the fluid column):
//!
//! ```ron
//! References(curves: [
//!     (probe: "P1", file: "buchner_2002_P1.csv", label: "Buchner 2002 (experiment)"),
//! ])
//! ```
//!
//! A data file has two columns (time, value) separated by commas or white space;
//! `#` lines and one header line are skipped. The figure of each curve is
//! `error_<probe>`: the mean |q(t) − q_ref(t)| over the reference points inside the
//! run, with q the probe's series linearly interpolated at the reference times
//! (none when the run covers less than half of the reference points). A probe
//! listed twice keeps the first file's figure under `error_<probe>` and the second's
//! under `error_<probe>_2`.

use serde::Deserialize;
use std::path::Path;

/// `references.ron`.
#[derive(Clone, Debug, Deserialize)]
#[serde(rename = "References", deny_unknown_fields)]
pub struct ReferenceList {
    /// The curves.
    pub curves: Vec<ReferenceSpec>,
}

/// One entry of `references.ron`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSpec {
    /// Probe name in the scene.
    pub probe: String,
    /// Data file, relative to the case folder.
    pub file: String,
    /// Legend label (author, year, experiment or numerical).
    pub label: String,
}

/// A loaded reference curve.
#[derive(Clone, Debug)]
pub struct Reference {
    /// Probe name in the scene.
    pub probe: String,
    /// Legend label.
    pub label: String,
    /// Name of its figure (`error_<probe>`, `_2` for a second file of one probe).
    pub metric: String,
    /// (scaled time, scaled value).
    pub points: Vec<(f64, f64)>,
}

/// Reads a two-column data file.
pub fn read_columns(text: &str) -> Result<Vec<(f64, f64)>, String> {
    let mut out = Vec::new();
    let mut header_seen = false;
    for (k, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let v: Result<Vec<f64>, _> = line
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|w| !w.is_empty())
            .map(|w| w.parse::<f64>())
            .collect();
        match v {
            Ok(v) if v.len() >= 2 => out.push((v[0], v[1])),
            Ok(_) => return Err(format!("line {}: expected two columns", k + 1)),
            Err(_) if !header_seen && out.is_empty() => header_seen = true,
            Err(e) => return Err(format!("line {}: {e}", k + 1)),
        }
    }
    if out.is_empty() {
        return Err("no data rows".into());
    }
    Ok(out)
}

/// Loads `folder/references.ron` (an empty list when the file does not exist),
/// checking that every probe exists in `probes`.
pub fn load(folder: &Path, probes: &[&str]) -> Result<Vec<Reference>, String> {
    let file = folder.join("references.ron");
    let Ok(text) = std::fs::read_to_string(&file) else {
        return Ok(Vec::new());
    };
    let shown = file.display().to_string();
    let list: ReferenceList = sph_scene::parse_ron(&shown, &text).map_err(|e| e.to_string())?;
    let mut out: Vec<Reference> = Vec::new();
    for (k, spec) in list.curves.into_iter().enumerate() {
        if !probes.contains(&spec.probe.as_str()) {
            return Err(format!(
                "{shown}: curves[{k}].probe: no probe `{}` in the scene (have {})",
                spec.probe,
                probes.join(", ")
            ));
        }
        let path = folder.join(&spec.file);
        let data = std::fs::read_to_string(&path)
            .map_err(|e| format!("{shown}: curves[{k}].file: {}: {e}", path.display()))?;
        let points = read_columns(&data).map_err(|e| format!("{}: {e}", path.display()))?;
        let n = out.iter().filter(|r| r.probe == spec.probe).count();
        let metric = match n {
            0 => format!("error_{}", spec.probe),
            n => format!("error_{}_{}", spec.probe, n + 1),
        };
        out.push(Reference {
            probe: spec.probe,
            label: spec.label,
            metric,
            points,
        });
    }
    Ok(out)
}

/// Mean |q(t_k) − q_k| over the reference points (t_k, q_k) within the span of the
/// series `run` (sorted by time), q linearly interpolated; `None` when fewer than
/// half of the points are covered.
pub fn mean_abs_error(run: &[(f64, f64)], reference: &[(f64, f64)]) -> Option<f64> {
    let (first, last) = (run.first()?.0, run.last()?.0);
    let mut sum = 0.0;
    let mut n = 0usize;
    for &(t, q) in reference {
        if t < first || t > last {
            continue;
        }
        let k = run.partition_point(|p| p.0 < t);
        let v = if k == 0 {
            run[0].1
        } else {
            let (a, b) = (run[k - 1], run[k.min(run.len() - 1)]);
            if b.0 > a.0 {
                a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0)
            } else {
                a.1
            }
        };
        sum += (v - q).abs();
        n += 1;
    }
    (2 * n >= reference.len() && n > 0).then(|| sum / n as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_csv_with_header_and_tab_separated_data() {
        let csv = read_columns("time,P1\n2.0,0.5\n2.5,-0.25\n").unwrap();
        assert_eq!(csv, vec![(2.0, 0.5), (2.5, -0.25)]);
        let dat = read_columns("# sensor 4\n0.1\t0.2\n0.3\t0.4\n").unwrap();
        assert_eq!(dat, vec![(0.1, 0.2), (0.3, 0.4)]);
        assert!(read_columns("a,b\nc,d\n").unwrap_err().contains("line 2"));
        assert!(read_columns("1.0\n").is_err());
    }

    #[test]
    fn error_of_an_exact_linear_series_is_zero_and_of_a_shifted_one_the_shift() {
        let run: Vec<(f64, f64)> = (0..=10).map(|k| (k as f64, 2.0 * k as f64)).collect();
        let reference: Vec<(f64, f64)> = (0..20)
            .map(|k| (0.25 + 0.5 * k as f64, 0.5 + k as f64))
            .collect();
        assert!(mean_abs_error(&run, &reference).unwrap() < 1e-12);
        let shifted: Vec<(f64, f64)> = reference.iter().map(|&(t, q)| (t, q + 0.3)).collect();
        assert!((mean_abs_error(&run, &shifted).unwrap() - 0.3).abs() < 1e-12);
        // A run that stops early covers too little of the reference.
        assert_eq!(mean_abs_error(&run[..3], &reference), None);
    }
}
