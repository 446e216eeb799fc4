//! `Generic`: a case folder without an exact solution of its own. Its figures are
//! the ones every run has, `energy_error_abs` = |energy error|, and the errors
//! against the folder's `references.ron` curves (`dambreak-buchner`, `lobovsky`),
//! the first of which is the primary figure; with references the case converges
//! and its ladder is refined.

use super::{refined, single, CaseInfo, CaseModel, CurvePlot, Scores};
use crate::references::Reference;
use sph_solver::Recorder;

/// The primary figure: the first reference's metric and label, if any.
#[derive(Clone, Debug, Default)]
pub struct Generic {
    primary: Option<(String, String)>,
}

impl Generic {
    /// The case of a folder with these reference curves.
    pub fn new(references: &[Reference]) -> Generic {
        Generic {
            primary: references.first().map(|r| {
                (
                    r.metric.clone(),
                    format!("mean |Δ| at {} vs {}", r.probe, r.label),
                )
            }),
        }
    }
}

impl CaseModel for Generic {
    fn ladder(&self, scene_dx: f64, quick: bool) -> Vec<f64> {
        match self.primary {
            Some(_) => refined(scene_dx, quick),
            None => single(scene_dx, quick),
        }
    }

    fn primary(&self) -> (String, String) {
        self.primary
            .clone()
            .unwrap_or_else(|| ("energy_error_abs".into(), "|energy error|".into()))
    }

    fn plots(&self, case: &CaseInfo) -> Vec<CurvePlot> {
        case.probe_plots()
    }

    fn score(&self, _: &CaseInfo, _: &Recorder, s: &mut Scores) {
        if let Some(e) = s.energy_error {
            s.metrics.insert("energy_error_abs".into(), e.abs());
        }
    }
}
