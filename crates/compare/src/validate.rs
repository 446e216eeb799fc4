//! Pass thresholds of a validation case (`validation/<case>/validate.ron`) and
//! their evaluation on scored runs.
//!
//! ```ron
//! Validate(
//!     case: DamBreak,                  // how the runs are scored (crate::cases::CaseKind)
//!     quick: (dx: 0.04, t_end: 1.2),   // the set CI runs
//!     full: (dx: 0.02),
//!     checks: [
//!         (scheme: "delta-sph", figure: "front_error", max: 0.2,
//!          why: "better than PySPH's 0.23"),
//!         (scheme: "delta-plus", set: ["scheme.delta_sph_viscosity.alpha=0.0"],
//!          figure: "decay_rate_error", max: 0.04),
//!     ],
//! )
//! ```
//!
//! A check with `only: Quick` or `only: Full` belongs to that set alone.
//! A check passes when its run reached the end time and the figure lies within
//! `[min, max]`. Figures: the case's metrics (see [`crate::cases`]),
//! `energy_error`, `noise_index`, and `mass_drift` (its absolute value).

use crate::cases::CaseKind;
use crate::jobs::RunRow;
use serde::{Deserialize, Serialize};

/// The contents of `validate.ron`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Validate")]
pub struct ValidateSpec {
    /// How the case's runs are scored (default: `Generic`).
    #[serde(default)]
    pub case: CaseKind,
    /// Resolution and end time of the quick set.
    pub quick: Level,
    /// Resolution and end time of the full set.
    pub full: Level,
    /// The checks, each on one (scheme, overrides) run.
    pub checks: Vec<Check>,
}

/// Resolution and end time of a set.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Level {
    /// Particle spacing.
    pub dx: f64,
    /// End time (default: the scene's).
    #[serde(default)]
    pub t_end: Option<f64>,
}

/// One threshold.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Check {
    /// Preset name.
    pub scheme: String,
    /// Overrides of this run (`KEY=VALUE`, as `sph run --set`).
    #[serde(default)]
    pub set: Vec<String>,
    /// The figure checked.
    pub figure: String,
    /// Smallest accepted value.
    #[serde(default)]
    pub min: Option<f64>,
    /// Largest accepted value.
    #[serde(default)]
    pub max: Option<f64>,
    /// Where the threshold comes from.
    #[serde(default)]
    pub why: String,
    /// Checked in one set only (`Quick` or `Full`; default: both).
    #[serde(default)]
    pub only: Option<Only>,
}

/// A set of checks.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Deserialize, Serialize)]
pub enum Only {
    /// The quick set.
    Quick,
    /// The full set.
    Full,
}

impl Check {
    /// Whether the check belongs to the quick (`true`) or full set.
    pub fn applies(&self, quick: bool) -> bool {
        match self.only {
            None => true,
            Some(Only::Quick) => quick,
            Some(Only::Full) => !quick,
        }
    }
    /// The run a check needs: scheme and overrides.
    pub fn run_key(&self) -> (String, Vec<String>) {
        (self.scheme.clone(), self.set.clone())
    }
}

/// The outcome of one check.
#[derive(Clone, Debug, Serialize)]
pub struct Verdict {
    /// Case name.
    pub case: String,
    /// The check.
    #[serde(flatten)]
    pub check: Check,
    /// The measured value, when the run produced it.
    pub value: Option<f64>,
    /// Status of the run.
    pub status: String,
    /// Passed.
    pub pass: bool,
}

/// The value of `figure` in a row (`mass_drift` as an absolute value).
pub fn figure(row: &RunRow, figure: &str) -> Option<f64> {
    match figure {
        "mass_drift" => Some(row.mass_drift.abs()),
        _ => row.figure(figure),
    }
}

/// Judges a check on its run.
pub fn judge(case: &str, check: &Check, row: &RunRow) -> Verdict {
    let value = figure(row, &check.figure);
    let within = value.is_some_and(|v| {
        let above = match check.min {
            Some(m) => v >= m,
            None => true,
        };
        let below = match check.max {
            Some(m) => v <= m,
            None => true,
        };
        v.is_finite() && above && below
    });
    Verdict {
        case: case.to_string(),
        check: check.clone(),
        value,
        status: row.status.clone(),
        pass: row.ok() && within,
    }
}

/// The verdicts as a Markdown table.
pub fn verdict_table(v: &[Verdict]) -> String {
    let mut md = String::from(
        "| case | scheme | overrides | figure | value | threshold | run | result |\n|---|---|---|---|---|---|---|---|\n",
    );
    for x in v {
        let c = &x.check;
        let n = |v: f64| {
            if v != 0.0 && v.abs() < 1e-3 {
                format!("{v:.0e}")
            } else {
                format!("{v}")
            }
        };
        let range = match (c.min, c.max) {
            (Some(a), Some(b)) => format!("[{}, {}]", n(a), n(b)),
            (Some(a), None) => format!("≥ {}", n(a)),
            (None, Some(b)) => format!("≤ {}", n(b)),
            (None, None) => "finite".into(),
        };
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} |\n",
            x.case,
            c.scheme,
            c.set.join(" "),
            c.figure,
            x.value.map_or("–".into(), |v| format!("{v:.4e}")),
            range,
            x.status,
            if x.pass { "pass" } else { "FAIL" }
        ));
    }
    md
}
