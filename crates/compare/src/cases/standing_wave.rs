//! The linear standing gravity wave in a tank, against linear theory: the
//! fundamental mode η = a cos(kx) sin(ωt) e^{−2νk²t} with ω² = g k tanh(kh)
//! (Lamb 1932, Hydrodynamics, §227 and, for the viscous decay rate 2νk² of a
//! free-slip container, §348).
//!
//! Figures, from the water-height probe `eta` (at a wall, where |cos kx| = 1):
//! * `period_error`: |T − T_lin|/T_lin, T the mean spacing of the up-crossings of
//!   η − η̄ (linearly interpolated), T_lin = 2π/ω;
//! * `decay_rate`: γ of a least-squares fit of ln |peak| against time over the
//!   half-period extrema, in 1/s (linear theory: 2νk²);
//! * `excess_damping`: (γ − 2νk²)/ω, the damping the scheme adds per radian.

use super::{refined, CaseInfo, CaseModel, Curve, CurvePlot, Scores};
use sph_scene::{Block, BodyForce, Scene, Velocity};
use sph_solver::metrics::{line_fit, up_crossing_period};
use sph_solver::Recorder;
use std::f64::consts::PI;

/// The wave of a scene.
#[derive(Copy, Clone, Debug)]
pub struct StandingWave {
    /// a.
    pub amplitude: f64,
    /// k.
    pub k: f64,
    /// ω from the dispersion relation.
    pub omega: f64,
    /// 2νk².
    pub decay: f64,
}

impl StandingWave {
    /// From the first block with a `StandingWave` velocity.
    pub fn new(scene: &Scene) -> Result<StandingWave, String> {
        let g: f64 = scene
            .body_forces
            .iter()
            .filter_map(|b| match b {
                BodyForce::Gravity(v) => Some(v.iter().map(|c| c * c).sum::<f64>()),
                _ => None,
            })
            .sum::<f64>()
            .sqrt();
        scene
            .blocks
            .iter()
            .find_map(|b| match b {
                Block::Box {
                    velocity:
                        Velocity::StandingWave {
                            amplitude,
                            wavenumber,
                            depth,
                            ..
                        },
                    ..
                } => Some(StandingWave {
                    amplitude: *amplitude,
                    k: *wavenumber,
                    omega: (g * wavenumber * (wavenumber * depth).tanh()).sqrt(),
                    decay: 2.0 * scene.fluid.viscosity * wavenumber * wavenumber,
                }),
                _ => None,
            })
            .ok_or_else(|| "StandingWave: no fluid Box with a StandingWave velocity".into())
    }
}

impl CaseModel for StandingWave {
    fn ladder(&self, scene_dx: f64, quick: bool) -> Vec<f64> {
        refined(scene_dx, quick)
    }

    fn primary(&self) -> (String, String) {
        ("period_error".into(), "|T − T_linear| / T_linear".into())
    }

    /// Scores the probe `eta`.
    fn score(&self, _: &CaseInfo, rec: &Recorder, s: &mut Scores) {
        let (Some(eta), t) = (rec.probe("eta"), rec.times()) else {
            return;
        };
        if eta.len() < 4 {
            return;
        }
        let mean = eta.iter().sum::<f64>() / eta.len() as f64;
        let d: Vec<f64> = eta.iter().map(|e| e - mean).collect();
        let t_lin = 2.0 * PI / self.omega;
        if let Some(period) = up_crossing_period(&t, &d, 0.0) {
            s.metrics
                .insert("period_error".into(), (period - t_lin).abs() / t_lin);
            s.metrics.insert("period".into(), period);
        }
        // Extrema: the largest |η − η̄| in each half-period window.
        let half = 0.5 * t_lin;
        let mut peaks = Vec::new();
        let mut w = 0.0;
        while w + half <= *t.last().unwrap_or(&0.0) {
            let best = t
                .iter()
                .zip(&d)
                .filter(|(tt, _)| **tt >= w && **tt < w + half)
                .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
            if let Some((tt, v)) = best {
                if v.abs() > 0.0 {
                    peaks.push((*tt, v.abs().ln()));
                }
            }
            w += half;
        }
        if let Some((slope, _, _)) = line_fit(&peaks).filter(|_| peaks.len() >= 3) {
            let gamma = -slope;
            s.metrics.insert("decay_rate".into(), gamma);
            s.metrics
                .insert("excess_damping".into(), (gamma - self.decay) / self.omega);
        }
        s.curves.push(Curve {
            name: "eta".into(),
            points: t
                .iter()
                .zip(&d)
                .map(|(t, v)| (t / t_lin, v / self.amplitude))
                .collect(),
        });
    }

    /// The surface-elevation plot with linear theory.
    fn plots(&self, case: &CaseInfo) -> Vec<CurvePlot> {
        let scene = case.scene;
        let t_lin = 2.0 * PI / self.omega;
        let n = 400;
        let pts = (0..=n)
            .map(|k| {
                let t = scene.t_end * k as f64 / n as f64;
                (t / t_lin, (self.omega * t).sin() * (-self.decay * t).exp())
            })
            .collect();
        vec![CurvePlot {
            curve: "eta".into(),
            title: "standing-wave: surface elevation at the wall".into(),
            x_label: "t / T_lin".into(),
            y_label: "η / a".into(),
            log_y: false,
            x_max: None,
            references: vec![("linear theory a sin(ωt) e^(−2νk²t)".into(), pts)],
        }]
    }
}
