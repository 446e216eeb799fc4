//! The lid-driven cavity (`Cavity`) against the centre-line profiles of Ghia, Ghia &
//! Shin 1982 (J. Comput. Phys. 48:387–411, Tables I and II;
//! `validation/cavity/ghia_1982_*.txt`).
//!
//! Figures: `l1_u` and `l1_v`, the mean |u − u_Ghia| along the vertical centre line
//! and |v − v_Ghia| along the horizontal one, over the lid speed U, at Ghia's points
//! more than Δx from the walls; `centreline_error`, their mean. The velocity at a
//! point is a distance-weighted mean of the fluid particles within 1.5 Δx, weights
//! (1 − r/1.5Δx)². Ghia's column is the one of Re = U L/ν.

use super::channel::wall_speed;
use super::{refined, single, CaseInfo, CaseModel, Curve, CurvePlot, Scores};
use sph_scene::{Block, Scene};
use sph_solver::{FluidFields, Recorder};
use std::path::Path;

/// The lid-driven cavity: Re and Ghia's centre-line values for it.
#[derive(Clone, Debug)]
pub struct Cavity {
    /// U L/ν.
    pub re: f64,
    /// Lid speed U.
    pub lid: f64,
    /// Cavity side L and lower-left corner.
    pub side: f64,
    /// Lower-left corner.
    pub origin: (f64, f64),
    /// (y, u) on x = L/2 (Table I).
    pub u: Vec<(f64, f64)>,
    /// (x, v) on y = L/2 (Table II).
    pub v: Vec<(f64, f64)>,
}

/// Re of each column of the tables after the coordinate.
const GHIA_RE: [f64; 7] = [100.0, 400.0, 1000.0, 3200.0, 5000.0, 7500.0, 10000.0];

fn ghia_column(file: &Path, col: usize) -> Result<Vec<(f64, f64)>, String> {
    let text = std::fs::read_to_string(file).map_err(|e| format!("{}: {e}", file.display()))?;
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate() {
        if line.trim_start().starts_with('#') || line.trim().is_empty() {
            continue;
        }
        let v: Vec<f64> = line
            .split_whitespace()
            .map(|w| w.parse())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("{}:{}: {e}", file.display(), k + 1))?;
        if v.len() != GHIA_RE.len() + 1 {
            return Err(format!("{}:{}: expected 8 columns", file.display(), k + 1));
        }
        out.push((v[0], v[col + 1]));
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(out)
}

impl Cavity {
    /// From the scene (fluid box, lid speed, ν) and the Ghia tables in `folder`.
    pub fn new(folder: &Path, scene: &Scene) -> Result<Cavity, String> {
        let (min, max) = scene
            .blocks
            .iter()
            .find_map(|b| match b {
                Block::Box { min, max, .. } => Some((min.clone(), max.clone())),
                _ => None,
            })
            .ok_or("Cavity: the scene has no fluid box")?;
        let side = max[0] - min[0];
        let lid = wall_speed(scene);
        if lid == 0.0 || scene.fluid.viscosity <= 0.0 {
            return Err(
                "cavity: needs a lid (wall Block with a velocity) and fluid.viscosity > 0".into(),
            );
        }
        let re = lid.abs() * side / scene.fluid.viscosity;
        let col = GHIA_RE
            .iter()
            .position(|r| (re / r - 1.0).abs() < 0.01)
            .ok_or(format!(
                "cavity: Re = U L/ν = {re:.4}; Ghia et al. tabulate Re = 100, 400, 1000, 3200, 5000, 7500, 10000"
            ))?;
        Ok(Cavity {
            re,
            lid,
            side,
            origin: (min[0], min[1]),
            u: ghia_column(&folder.join("ghia_1982_u_vertical_centreline.txt"), col)?,
            v: ghia_column(&folder.join("ghia_1982_v_horizontal_centreline.txt"), col)?,
        })
    }

    /// Velocity component `c` at (x, y) from the fluid particles within 1.5 Δx.
    fn sample(f: &FluidFields, p: (f64, f64), c: usize, dx: f64) -> Option<f64> {
        let r = 1.5 * dx;
        let (mut s, mut w) = (0.0, 0.0);
        for (x, u) in f.x.iter().zip(&f.u) {
            let d = ((x[0] - p.0).powi(2) + (x[1] - p.1).powi(2)).sqrt();
            if d < r {
                let wk = (1.0 - d / r).powi(2);
                s += wk * u[c];
                w += wk;
            }
        }
        (w > 0.0).then(|| s / w)
    }
}

impl CaseModel for Cavity {
    fn ladder(&self, scene_dx: f64, quick: bool) -> Vec<f64> {
        if quick {
            single(scene_dx, quick)
        } else {
            refined(scene_dx, quick)
        }
    }

    fn primary(&self) -> (String, String) {
        (
            "centreline_error".into(),
            "centre-line velocity error / U".into(),
        )
    }

    /// Scores the last snapshot of a run.
    fn score(&self, case: &CaseInfo, rec: &Recorder, s: &mut Scores) {
        let scene = case.scene;
        let Some(f) = &rec.last else { return };
        let (l, (x0, y0), dx) = (self.side, self.origin, scene.dx);
        let inner = |a: f64| a * l > dx && (1.0 - a) * l > dx;
        let mid = 0.5 * l;
        let along = |table: &[(f64, f64)], c: usize| -> Option<f64> {
            let e: Vec<f64> = table
                .iter()
                .filter(|(a, _)| inner(*a))
                .filter_map(|&(a, q)| {
                    let p = if c == 0 {
                        (x0 + mid, y0 + a * l)
                    } else {
                        (x0 + a * l, y0 + mid)
                    };
                    Self::sample(f, p, c, dx).map(|v| (v / self.lid - q).abs())
                })
                .collect();
            (!e.is_empty()).then(|| e.iter().sum::<f64>() / e.len() as f64)
        };
        let (eu, ev) = (along(&self.u, 0), along(&self.v, 1));
        if let (Some(eu), Some(ev)) = (eu, ev) {
            s.metrics.insert("l1_u".into(), eu);
            s.metrics.insert("l1_v".into(), ev);
            s.metrics.insert("centreline_error".into(), 0.5 * (eu + ev));
        }
        let n = (l / dx).round() as usize;
        let line = |c: usize| -> Vec<(f64, f64)> {
            (0..n)
                .filter_map(|k| {
                    let a = (k as f64 + 0.5) / n as f64;
                    let p = if c == 0 {
                        (x0 + mid, y0 + a * l)
                    } else {
                        (x0 + a * l, y0 + mid)
                    };
                    Self::sample(f, p, c, dx).map(|v| (a, v / self.lid))
                })
                .collect()
        };
        s.curves.push(Curve {
            name: "u_centreline".into(),
            points: line(0),
        });
        s.curves.push(Curve {
            name: "v_centreline".into(),
            points: line(1),
        });
    }

    /// The two centre-line plots.
    fn plots(&self, _: &CaseInfo) -> Vec<CurvePlot> {
        let label = format!("Ghia et al. 1982, Re = {}", self.re.round());
        vec![
            CurvePlot {
                curve: "u_centreline".into(),
                title: format!(
                    "cavity Re = {}: u on the vertical centre line",
                    self.re.round()
                ),
                x_label: "y / L".into(),
                y_label: "u / U".into(),
                log_y: false,
                x_max: None,
                references: vec![(label.clone(), self.u.clone())],
            },
            CurvePlot {
                curve: "v_centreline".into(),
                title: format!(
                    "cavity Re = {}: v on the horizontal centre line",
                    self.re.round()
                ),
                x_label: "x / L".into(),
                y_label: "v / U".into(),
                log_y: false,
                x_max: None,
                references: vec![(label, self.v.clone())],
            },
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(viscosity: f64) -> Scene {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../validation/cavity");
        let text = std::fs::read_to_string(dir.join("scene.ron")).unwrap();
        let sets = [("fluid.viscosity".to_string(), viscosity.to_string())];
        sph_scene::parse_scene("scene.ron", &text, &sets).unwrap().0
    }

    #[test]
    fn cavity_picks_the_ghia_column_of_its_reynolds_number() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../validation/cavity");
        let c = Cavity::new(&dir, &scene(0.01)).unwrap();
        assert!((c.re - 100.0).abs() < 1e-9);
        // Table I, Re = 100, y = 0.5: u = −0.20581; Table II, x = 0.5: v = 0.05454.
        assert!(c.u.iter().any(|&(y, u)| y == 0.5 && u == -0.20581));
        assert!(c.v.iter().any(|&(x, v)| x == 0.5 && v == 0.05454));
        let c = Cavity::new(&dir, &scene(0.001)).unwrap();
        assert!(c.u.iter().any(|&(y, u)| y == 0.5 && u == -0.06080));
        let e = Cavity::new(&dir, &scene(0.002)).unwrap_err();
        assert!(e.contains("Re = U L/ν = 500") && e.contains("1000"), "{e}");
    }

    #[test]
    fn an_exact_velocity_field_scores_zero_on_the_centre_lines() {
        // A fluid lattice carrying u = u_Ghia(y) and v = v_Ghia(x) (linear between
        // Ghia's points) must score close to zero on both centre lines.
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../validation/cavity");
        let sc = scene(0.01);
        let c = Cavity::new(&dir, &sc).unwrap();
        let interp = |t: &[(f64, f64)], a: f64| {
            let k = t.partition_point(|p| p.0 < a).clamp(1, t.len() - 1);
            let (p, q) = (t[k - 1], t[k]);
            p.1 + (q.1 - p.1) * (a - p.0) / (q.0 - p.0)
        };
        let mut f = FluidFields::default();
        let n = 50;
        for i in 0..n {
            for j in 0..n {
                let (x, y) = ((i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64);
                f.x.push([x, y, 0.0]);
                f.u.push([interp(&c.u, y), interp(&c.v, x), 0.0]);
                f.p.push(0.0);
            }
        }
        let rec = Recorder {
            last: Some(f),
            ..Recorder::default()
        };
        let mut s = Scores::default();
        let info = CaseInfo {
            name: "cavity",
            scene: &sc,
            references: &[],
        };
        c.score(&info, &rec, &mut s);
        // The weighted mean over a 1.5Δx disc of a field linear in y between Ghia's
        // points differs from the point value only where the profile bends.
        assert!(s.metrics["l1_u"] < 5e-3, "{:?}", s.metrics);
        assert!(s.metrics["l1_v"] < 5e-3, "{:?}", s.metrics);
    }
}
