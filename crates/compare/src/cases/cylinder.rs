//! Flow past a circular cylinder at Re = U D/ν = 100: drag, lift and the
//! Strouhal number of the vortex street against published values.
//!
//! C_D = F_x / (½ ρ0 U² D),  C_L = F_y / (½ ρ0 U² D),  St = f D / U,
//!
//! F the force of the fluid on the cylinder (the `drag` and `lift` probes,
//! [`sph_solver::wall_force`]), U the velocity of the scene's relaxation zone,
//! D the diameter of its Disc wall, f the shedding frequency: the peak of the
//! amplitude spectrum of C_L (detrended, Hann window, evaluated on a grid of
//! 0.0005 U/D, finer than the bins, [`super::acoustic::Windowed`]) between 0.05
//! and 0.5 U/D. The instantaneous SPH force carries particle and acoustic noise
//! of the order of the lift itself (the periodic box rings at c0/L_y = 1.25 U/D
//! and its harmonics), so neither the crossings nor the extremes of C_L measure
//! the shedding; its spectral peak does. Averages are taken over the second half
//! of the run, after the street has formed. Figures: `drag_coefficient` (mean
//! C_D), `lift_amplitude` (the amplitude of the sine at the peak), `strouhal`, and their errors
//! against the reference, `drag_error` = |C_D − C_D,ref|/C_D,ref and
//! `strouhal_error` likewise. The reference values are read from the case's
//! `reference.ron` (each with its source).

use super::acoustic::windowed;
use super::{CaseInfo, CaseModel, Curve, CurvePlot, Scores};
use serde::Deserialize;
use sph_scene::{BodyForce, Scene, Wall};
use sph_solver::Recorder;
use std::path::Path;

/// Published figures at one Reynolds number (`reference.ron`).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields, rename = "CylinderReference")]
pub struct CylinderReference {
    /// Reynolds number U D/ν.
    pub re: f64,
    /// Mean drag coefficient.
    pub drag: f64,
    /// Lift amplitude.
    pub lift_amplitude: f64,
    /// Strouhal number.
    pub strouhal: f64,
    /// Where the numbers come from.
    pub sources: Vec<String>,
}

/// The scales and the reference of a cylinder scene.
#[derive(Clone, Debug)]
pub struct Cylinder {
    /// Free-stream speed U.
    pub u: f64,
    /// Diameter D.
    pub d: f64,
    /// ρ0.
    pub rho0: f64,
    /// The reference figures.
    pub reference: CylinderReference,
}

impl Cylinder {
    /// From the scene (first Relaxation body force, first Disc wall) and the
    /// folder's `reference.ron`, whose Reynolds number must be the scene's.
    pub fn new(folder: &Path, scene: &Scene) -> Result<Cylinder, String> {
        let u = scene
            .body_forces
            .iter()
            .find_map(|b| match b {
                BodyForce::Relaxation { velocity, .. } => {
                    Some(velocity.iter().map(|v| v * v).sum::<f64>().sqrt())
                }
                _ => None,
            })
            .ok_or("cylinder: the scene has no Relaxation body force (the free stream)")?;
        let d = scene
            .walls
            .iter()
            .find_map(|w| match w {
                Wall::Disc { radius, .. } => Some(2.0 * radius),
                _ => None,
            })
            .ok_or("cylinder: the scene has no Disc wall")?;
        let file = folder.join("reference.ron");
        let text =
            std::fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display()))?;
        let reference: CylinderReference =
            sph_scene::parse_ron(&file.display().to_string(), &text).map_err(|e| e.to_string())?;
        let nu = scene.fluid.viscosity;
        let re = if nu > 0.0 { u * d / nu } else { f64::INFINITY };
        if (re - reference.re).abs() > 0.01 * reference.re {
            return Err(format!(
                "cylinder: the scene's Reynolds number U D/ν = {re:.1} has no reference ({} holds Re = {})",
                file.display(),
                reference.re
            ));
        }
        Ok(Cylinder {
            u,
            d,
            rho0: scene.fluid.rho0,
            reference,
        })
    }
}

impl CaseModel for Cylinder {
    fn ladder(&self, scene_dx: f64, quick: bool) -> Vec<f64> {
        if quick {
            vec![2.0 * scene_dx]
        } else {
            vec![2.0 * scene_dx, scene_dx]
        }
    }

    fn primary(&self) -> (String, String) {
        ("strouhal_error".into(), "|St − St_ref| / St_ref".into())
    }

    /// Scores the `drag` and `lift` probes over the second half of the run.
    fn score(&self, _: &CaseInfo, rec: &Recorder, s: &mut Scores) {
        // The relaxation zone does work on the fluid: no conserved energy.
        s.energy_error = None;
        let t = rec.times();
        let q = 0.5 * self.rho0 * self.u * self.u * self.d;
        let (Some(fx), Some(fy), Some(&t_end)) = (rec.probe("drag"), rec.probe("lift"), t.last())
        else {
            return;
        };
        let cd: Vec<f64> = fx.iter().map(|f| f / q).collect();
        let cl: Vec<f64> = fy.iter().map(|f| f / q).collect();
        let tu = self.d / self.u;
        for (name, c) in [("drag", &cd), ("lift", &cl)] {
            s.curves.push(Curve {
                name: name.into(),
                points: t.iter().zip(c).map(|(t, c)| (t / tu, *c)).collect(),
            });
        }
        let late: Vec<usize> = (0..t.len()).filter(|&k| t[k] >= 0.5 * t_end).collect();
        if late.len() < 8 {
            return;
        }
        let mean = |v: &[f64]| late.iter().map(|&k| v[k]).sum::<f64>() / late.len() as f64;
        let cd_mean = mean(&cd);
        let r = &self.reference;
        s.metrics.insert("drag_coefficient".into(), cd_mean);
        s.metrics
            .insert("drag_error".into(), (cd_mean - r.drag).abs() / r.drag);
        let tl: Vec<f64> = late.iter().map(|&k| t[k]).collect();
        let vl: Vec<f64> = late.iter().map(|&k| cl[k]).collect();
        let Some(w) = windowed(&tl, &vl, f64::NEG_INFINITY) else {
            return;
        };
        let (f_lo, f_hi) = (0.05 / tu, 0.5 / tu);
        let steps = 900;
        let (f, amp) = (0..=steps)
            .map(|k| {
                let f = f_lo + (f_hi - f_lo) * k as f64 / steps as f64;
                (f, w.sine_amplitude(f))
            })
            .fold((f_lo, 0.0), |best, x| if x.1 > best.1 { x } else { best });
        let st = f * tu;
        s.metrics.insert("lift_amplitude".into(), amp);
        s.metrics.insert("strouhal".into(), st);
        s.metrics.insert(
            "strouhal_error".into(),
            (st - r.strouhal).abs() / r.strouhal,
        );
    }

    /// Drag and lift coefficients against time, with the reference levels.
    fn plots(&self, case: &CaseInfo) -> Vec<CurvePlot> {
        let scene = case.scene;
        let t1 = scene.t_end * self.u / self.d;
        let r = &self.reference;
        // A reference level as a dotted line.
        let level =
            |label: String, v: f64| (label, (0..=60).map(|k| (t1 * k as f64 / 60.0, v)).collect());
        vec![
            CurvePlot {
                curve: "drag".into(),
                title: format!("cylinder, Re = {}: drag coefficient", r.re),
                x_label: "t U / D".into(),
                y_label: "C_D".into(),
                log_y: false,
                x_max: None,
                references: vec![level(format!("mean C_D = {}", r.drag), r.drag)],
            },
            CurvePlot {
                curve: "lift".into(),
                title: format!("cylinder, Re = {}: lift coefficient", r.re),
                x_label: "t U / D".into(),
                y_label: "C_L".into(),
                log_y: false,
                x_max: None,
                references: vec![
                    level(format!("+{}", r.lift_amplitude), r.lift_amplitude),
                    level(format!("−{}", r.lift_amplitude), -r.lift_amplitude),
                ],
            },
        ]
    }
}
