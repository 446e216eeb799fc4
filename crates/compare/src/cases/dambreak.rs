//! `DamBreak`: the dam break of Koshizuka & Oka 1996 (a column of width L and
//! height 2L released in a tank 4L long).
//!
//! Figures: `front_error`, the mean over the reference points with T ≤ 3.1 of
//! |Z(T) − Z_ref|, T = t √(2g/L), Z = z/L, Z(T) linearly interpolated in the run's
//! `front` probe series, against the surge-front data of S. Koshizuka, Y. Oka,
//! "Moving-particle semi-implicit method for fragmentation of incompressible
//! fluid", Nucl. Sci. Eng. 123 (1996) 421–434 (`validation/dambreak/
//! koshizuka_oka_1996.txt`); and `noise_<probe>`, the pressure noise index of each
//! wall probe ([`sph_solver::metrics::pressure_noise`]).

use super::{column_width, CaseInfo, CaseModel, Curve, CurvePlot, Scores};
use sph_scene::Scene;
use sph_solver::{hydrostatic_scales, Recorder};
use std::path::Path;

/// The reference file of the case folder.
pub const REFERENCE: &str = "koshizuka_oka_1996.txt";

/// The surge-front reference and the column width L of a dam-break scene.
#[derive(Clone, Debug)]
pub struct DamBreak {
    /// (T, Z) points.
    pub reference: Vec<(f64, f64)>,
    /// Column width L.
    pub l: f64,
}

impl DamBreak {
    /// From the folder's [`REFERENCE`] and the scene's first fluid box.
    pub fn new(folder: &Path, scene: &Scene) -> Result<DamBreak, String> {
        let file = folder.join(REFERENCE);
        let text =
            std::fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display()))?;
        let reference = read_reference(&text).map_err(|e| format!("{}: {e}", file.display()))?;
        let l = column_width(scene).ok_or("DamBreak: the scene has no fluid box")?;
        Ok(DamBreak { reference, l })
    }
}

impl CaseModel for DamBreak {
    fn ladder(&self, _: f64, quick: bool) -> Vec<f64> {
        if quick {
            vec![0.04]
        } else {
            vec![0.04, 0.02]
        }
    }

    fn quick_t_end(&self) -> Option<f64> {
        // Long enough for the front (T ≤ 3.1 is t ≤ 0.7 s) and the first impact.
        Some(1.2)
    }

    fn probe_noise(&self) -> bool {
        true
    }

    fn primary(&self) -> (String, String) {
        (
            "front_error".into(),
            "surge-front mean |ΔZ| (T ≤ 3.1)".into(),
        )
    }

    fn plots(&self, case: &CaseInfo) -> Vec<CurvePlot> {
        let mut v = vec![CurvePlot {
            curve: "front".into(),
            title: "dambreak: surge front".into(),
            x_label: "T = t √(2g/L)".into(),
            y_label: "Z = z / L".into(),
            log_y: false,
            // The front reaches the far wall (Z = 4) at T ≈ 3.
            x_max: Some(3.6),
            references: vec![(
                "Koshizuka & Oka 1996 (experiment)".into(),
                self.reference.clone(),
            )],
        }];
        v.extend(case.probe_plots());
        v
    }

    fn score(&self, case: &CaseInfo, rec: &Recorder, s: &mut Scores) {
        let scene = case.scene;
        let g =
            hydrostatic_scales(scene).map_or(9.81, |h| h.pressure / h.height / scene.fluid.rho0);
        let Some(front) = rec.probe("front") else {
            return;
        };
        let (t, l) = (rec.times(), self.l);
        if let Some(e) = front_error(&t, &front, l, g, &self.reference, 3.1) {
            s.metrics.insert("front_error".into(), e);
        }
        let scale = (2.0 * g / l).sqrt();
        s.curves.push(Curve {
            name: "front".into(),
            points: t
                .iter()
                .zip(&front)
                .map(|(t, f)| (t * scale, f / l))
                .collect(),
        });
    }
}

/// Reads a two-column reference file (`#` comments, whitespace-separated).
pub fn read_reference(text: &str) -> Result<Vec<(f64, f64)>, String> {
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let v: Vec<f64> = line
            .split_whitespace()
            .map(|w| w.parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("line {}: {e}", k + 1))?;
        if v.len() < 2 {
            return Err(format!("line {}: expected two columns", k + 1));
        }
        out.push((v[0], v[1]));
    }
    Ok(out)
}

/// The surge-front error: mean |Z(T) − Z_ref| over the reference points with T ≤ `t_max` (scaled time),
/// for a front series x_front(t) of a column of width `l` released at x = 0 under
/// gravity `g`; `None` when the run does not reach a reference point.
pub fn front_error(
    t: &[f64],
    front: &[f64],
    l: f64,
    g: f64,
    reference: &[(f64, f64)],
    t_max: f64,
) -> Option<f64> {
    let scale = (2.0 * g / l).sqrt();
    let (mut sum, mut n) = (0.0, 0usize);
    for &(tr, zr) in reference.iter().filter(|(tr, _)| *tr <= t_max) {
        let k = t.iter().position(|&tk| tk * scale >= tr)?;
        let z = if k == 0 {
            front[0] / l
        } else {
            let (t0, t1) = (t[k - 1] * scale, t[k] * scale);
            let w = if t1 > t0 { (tr - t0) / (t1 - t0) } else { 1.0 };
            (front[k - 1] + w * (front[k] - front[k - 1])) / l
        };
        sum += (z - zr).abs();
        n += 1;
    }
    (n > 0).then(|| sum / n as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_front_error_of_the_reference_itself_is_zero_and_of_a_shift_is_the_shift() {
        let reference = vec![(0.0, 1.0), (1.0, 1.5), (2.0, 2.5), (3.0, 3.5)];
        let scale = (2.0f64 * 9.81).sqrt();
        let t: Vec<f64> = (0..=400).map(|k| k as f64 * 0.01 / scale).collect();
        // Piecewise linear through the reference, sampled finely.
        let z = |tt: f64| {
            let tt = tt * scale;
            if tt < 1.0 {
                1.0 + 0.5 * tt
            } else {
                1.5 + (tt - 1.0)
            }
        };
        let front: Vec<f64> = t.iter().map(|&tt| z(tt)).collect();
        let e = front_error(&t, &front, 1.0, 9.81, &reference, 3.1).unwrap();
        assert!(e < 1e-9, "{e}");
        let ahead: Vec<f64> = front.iter().map(|f| f + 0.2).collect();
        let e = front_error(&t, &ahead, 1.0, 9.81, &reference, 3.1).unwrap();
        assert_relative_eq!(e, 0.2, max_relative = 1e-9);
    }
}
