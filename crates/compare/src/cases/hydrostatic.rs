//! `Hydrostatic`: a tank of fluid at rest, which should stay at rest. Figures
//! ([`sph_solver::RestFigures`], from the probes `max_speed`, `p_bottom` and
//! `surface`): `max_speed`, the largest particle speed over the last fifth of the
//! run over √(gH); `bottom_pressure_drift` over ρ0 g H; `surface_drift` over Δx.

use super::{CaseInfo, CaseModel, CurvePlot, Scores};
use sph_solver::{hydrostatic_scales, Recorder, RestFigures};

/// The hydrostatic tank.
#[derive(Copy, Clone, Debug)]
pub struct Hydrostatic;

impl CaseModel for Hydrostatic {
    fn primary(&self) -> (String, String) {
        ("max_speed".into(), "max speed / √(gH), last fifth".into())
    }

    fn plots(&self, case: &CaseInfo) -> Vec<CurvePlot> {
        case.probe_plots()
    }

    fn score(&self, case: &CaseInfo, rec: &Recorder, s: &mut Scores) {
        let Some(sc) = hydrostatic_scales(case.scene) else {
            return;
        };
        let names = ("max_speed", "p_bottom", "surface");
        if let Some(f) = RestFigures::from_recording(rec, names, &sc, case.scene.dx) {
            s.metrics.insert("max_speed".into(), f.max_speed);
            s.metrics
                .insert("bottom_pressure_drift".into(), f.bottom_pressure_drift);
            s.metrics.insert("surface_drift".into(), f.surface_drift);
        }
    }
}
