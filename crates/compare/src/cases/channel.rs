//! Start-up of the plane Couette and Poiseuille flows between two plates a
//! distance L apart (y = 0 and y = L), fluid initially at rest, kinematic
//! viscosity ν; the series solutions of Morris, Fox & Zhu (1997), eqs. (20)–(21):
//!
//! Couette (upper plate moving at V0 from t = 0):
//!   v_x(y, t) = V0 y/L + Σ_{n≥1} (2 V0 / nπ) (−1)ⁿ sin(nπ y/L) exp(−ν n²π² t/L²)
//!
//! Poiseuille (body force F along x, both plates at rest):
//!   v_x(y, t) = F y (L − y)/(2ν)
//!              − Σ_{n≥0} 4 F L² / (ν π³ (2n+1)³) sin((2n+1)π y/L) exp(−(2n+1)²π² ν t/L²)
//!
//! Reference: J. P. Morris, P. J. Fox, Y. Zhu, "Modeling low Reynolds number
//! incompressible flows using SPH", J. Comput. Phys. 136 (1997) 214–226.
//!
//! Figures of the cases `Couette` and `Poiseuille`: `l1_velocity`, the L1 error of
//! v_x over the fluid particles at the last snapshot, Σ_i |v_x,i − v_x(y_i, t)| / N,
//! over the steady peak speed (V0, or F L²/(8ν)), and `l1_velocity_max`, the largest
//! of it over every snapshot of the start-up; `centre_error`, the mean error of v_x
//! on the centre line at the last snapshot over the same scale. Curves: the final profile v_x(y) and
//! the mid-channel speed against time, each with the series solution.

use super::{refined, CaseInfo, CaseModel, Curve, CurvePlot, Scores};
use sph_scene::{Block, BodyForce, Scene, Wall};
use sph_solver::{FluidFields, Recorder};
use std::f64::consts::PI;

/// Which flow, with its parameters.
#[derive(Copy, Clone, Debug)]
pub enum ChannelFlow {
    /// Upper plate sliding at `wall_speed`.
    Couette {
        /// V0.
        wall_speed: f64,
        /// ν.
        nu: f64,
        /// L.
        width: f64,
    },
    /// Driven by the body force `force` along x.
    Poiseuille {
        /// F.
        force: f64,
        /// ν.
        nu: f64,
        /// L.
        width: f64,
    },
}

/// Terms of the series kept; the n-th decays like n⁻¹ (Couette, at t = 0) or n⁻³.
const TERMS: usize = 400;

impl ChannelFlow {
    /// v_x at height `y` above the lower plate and time `t`.
    pub fn velocity(&self, y: f64, t: f64) -> f64 {
        match *self {
            ChannelFlow::Couette {
                wall_speed: v0,
                nu,
                width: l,
            } => {
                let mut v = v0 * y / l;
                for n in 1..=TERMS {
                    let k = n as f64 * PI / l;
                    let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
                    v +=
                        2.0 * v0 / (n as f64 * PI) * sign * (k * y).sin() * (-nu * k * k * t).exp();
                }
                v
            }
            ChannelFlow::Poiseuille {
                force: f,
                nu,
                width: l,
            } => {
                let mut v = f * y * (l - y) / (2.0 * nu);
                for n in 0..TERMS {
                    let m = (2 * n + 1) as f64;
                    let k = m * PI / l;
                    v -= 4.0 * f * l * l / (nu * PI.powi(3) * m.powi(3))
                        * (k * y).sin()
                        * (-nu * k * k * t).exp();
                }
                v
            }
        }
    }

    /// The steady peak speed: V0 or F L²/(8ν).
    pub fn scale(&self) -> f64 {
        match *self {
            ChannelFlow::Couette { wall_speed, .. } => wall_speed.abs(),
            ChannelFlow::Poiseuille { force, nu, width } => {
                (force * width * width / (8.0 * nu)).abs()
            }
        }
    }

    /// The plate distance L.
    pub fn width(&self) -> f64 {
        match *self {
            ChannelFlow::Couette { width, .. } | ChannelFlow::Poiseuille { width, .. } => width,
        }
    }

    /// L1 error of v_x over the fluid particles of `f` (lower plate at `y0`), over
    /// [`ChannelFlow::scale`]; `None` for an empty snapshot.
    pub fn l1_error(&self, f: &FluidFields, y0: f64) -> Option<f64> {
        if f.x.is_empty() {
            return None;
        }
        let sum: f64 =
            f.x.iter()
                .zip(&f.u)
                .map(|(x, u)| (u[0] - self.velocity(x[1] - y0, f.t)).abs())
                .sum();
        Some(sum / f.x.len() as f64 / self.scale())
    }

    /// |mean (v_x,i − v_x(y_i, t))| over V of the fluid particles on the
    /// centre line (within Δx/2 of y = L/2: the middle row, or the two rows
    /// around it); `None` without such particles.
    pub fn centre_error(&self, f: &FluidFields, y0: f64, dx: f64) -> Option<f64> {
        let mid = 0.5 * self.width();
        let e: Vec<f64> =
            f.x.iter()
                .zip(&f.u)
                .filter(|(x, _)| (x[1] - y0 - mid).abs() <= 0.51 * dx)
                .map(|(x, u)| u[0] - self.velocity(x[1] - y0, f.t))
                .collect();
        (!e.is_empty()).then(|| (e.iter().sum::<f64>() / e.len() as f64).abs() / self.scale())
    }
}

/// Lower and upper face of the first fluid box along y.
fn fluid_span(scene: &Scene) -> Option<(f64, f64)> {
    scene.blocks.iter().find_map(|b| match b {
        Block::Box { min, max, .. } => Some((min[1], max[1])),
        _ => None,
    })
}

/// The largest prescribed wall speed along x, and the lid (or plate) speed.
pub(super) fn wall_speed(scene: &Scene) -> f64 {
    scene
        .walls
        .iter()
        .filter_map(|w| match w {
            Wall::Block {
                velocity: Some(v), ..
            } => v.first().copied(),
            _ => None,
        })
        .fold(0.0, |a: f64, v| if v.abs() > a.abs() { v } else { a })
}

/// A channel case: the flow and the height y0 of its lower plate.
#[derive(Copy, Clone, Debug)]
pub struct Channel {
    /// The exact solution.
    pub flow: ChannelFlow,
    /// Height of the lower plate.
    pub y0: f64,
}

impl Channel {
    /// The plate distance and ν of the scene (fluid box, `fluid.viscosity`).
    fn span(scene: &Scene, case: &str) -> Result<(f64, f64, f64), String> {
        let (y0, y1) = fluid_span(scene).ok_or(format!("{case}: the scene has no fluid box"))?;
        let nu = scene.fluid.viscosity;
        if nu <= 0.0 {
            return Err(format!("{case}: the scene needs fluid.viscosity > 0"));
        }
        Ok((y0, y1 - y0, nu))
    }

    /// Couette: the upper plate is the wall `Block` with the largest speed along x.
    pub fn couette(scene: &Scene) -> Result<Channel, String> {
        let (y0, width, nu) = Self::span(scene, "Couette")?;
        let v0 = wall_speed(scene);
        if v0 == 0.0 {
            return Err("Couette: no wall Block with a velocity along x".into());
        }
        let flow = ChannelFlow::Couette {
            wall_speed: v0,
            nu,
            width,
        };
        Ok(Channel { flow, y0 })
    }

    /// Poiseuille: driven by the x component of the scene's gravity.
    pub fn poiseuille(scene: &Scene) -> Result<Channel, String> {
        let (y0, width, nu) = Self::span(scene, "Poiseuille")?;
        let force: f64 = scene
            .body_forces
            .iter()
            .filter_map(|b| match b {
                BodyForce::Gravity(g) => g.first().copied(),
                _ => None,
            })
            .sum();
        if force == 0.0 {
            return Err("Poiseuille: no body force along x".into());
        }
        let flow = ChannelFlow::Poiseuille { force, nu, width };
        Ok(Channel { flow, y0 })
    }
}

/// Mean x velocity of the fluid in layers of thickness Δx: (y, v_x) points.
fn layer_profile(f: &FluidFields, y0: f64, dx: f64, layers: usize) -> Vec<(f64, f64)> {
    let mut sum = vec![(0.0, 0usize); layers];
    for (x, u) in f.x.iter().zip(&f.u) {
        let k = ((x[1] - y0) / dx).floor();
        if k >= 0.0 && (k as usize) < layers {
            sum[k as usize].0 += u[0];
            sum[k as usize].1 += 1;
        }
    }
    sum.iter()
        .enumerate()
        .filter(|(_, (_, n))| *n > 0)
        .map(|(k, (s, n))| (y0 + (k as f64 + 0.5) * dx, s / *n as f64))
        .collect()
}

impl CaseModel for Channel {
    fn ladder(&self, scene_dx: f64, quick: bool) -> Vec<f64> {
        refined(scene_dx, quick)
    }

    fn keep_history(&self) -> bool {
        // Scored at every snapshot of the start-up.
        true
    }

    fn primary(&self) -> (String, String) {
        (
            "l1_velocity".into(),
            "L1 velocity error / V at t_end".into(),
        )
    }

    fn score(&self, case: &CaseInfo, rec: &Recorder, s: &mut Scores) {
        // The body force of the Poiseuille flow does work on the periodic fluid: the
        // mechanical energy is not a conserved figure here.
        s.energy_error = None;
        let (flow, y0, scene) = (&self.flow, self.y0, case.scene);
        let l = flow.width();
        let u = flow.scale();
        if let Some(last) = &rec.last {
            if let Some(e) = flow.l1_error(last, y0) {
                s.metrics.insert("l1_velocity".into(), e);
            }
            if let Some(e) = flow.centre_error(last, y0, scene.dx) {
                s.metrics.insert("centre_error".into(), e);
            }
            let layers = (l / scene.dx).round() as usize;
            s.curves.push(Curve {
                name: "profile".into(),
                points: layer_profile(last, y0, scene.dx, layers)
                    .into_iter()
                    .map(|(y, v)| ((y - y0) / l, v / u))
                    .collect(),
            });
        }
        let worst = rec
            .history
            .iter()
            .filter(|f| f.t > 0.0)
            .filter_map(|f| flow.l1_error(f, y0))
            .reduce(f64::max);
        if let Some(e) = worst {
            s.metrics.insert("l1_velocity_max".into(), e);
        }
        let mid: Vec<(f64, f64)> = rec
            .history
            .iter()
            .filter_map(|f| {
                let near: Vec<f64> =
                    f.x.iter()
                        .zip(&f.u)
                        .filter(|(x, _)| (x[1] - y0 - 0.5 * l).abs() < scene.dx)
                        .map(|(_, v)| v[0])
                        .collect();
                (!near.is_empty()).then(|| (f.t, near.iter().sum::<f64>() / near.len() as f64 / u))
            })
            .collect();
        if !mid.is_empty() {
            s.curves.push(Curve {
                name: "start_up".into(),
                points: mid,
            });
        }
    }

    fn plots(&self, case: &CaseInfo) -> Vec<CurvePlot> {
        let (flow, name, scene) = (&self.flow, case.name, case.scene);
        let l = flow.width();
        let u = flow.scale();
        let t_end = scene.t_end;
        let profile = (0..=50)
            .map(|k| {
                let y = l * k as f64 / 50.0;
                (y / l, flow.velocity(y, t_end) / u)
            })
            .collect();
        let start = (0..=100)
            .map(|k| {
                let t = t_end * k as f64 / 100.0;
                (t, flow.velocity(0.5 * l, t) / u)
            })
            .collect();
        vec![
            CurvePlot {
                curve: "profile".into(),
                title: format!("{name}: velocity profile at t = {t_end} s"),
                x_label: "y / L".into(),
                y_label: "v_x / V".into(),
                log_y: false,
                x_max: None,
                references: vec![("Morris et al. 1997 series".into(), profile)],
            },
            CurvePlot {
                curve: "start_up".into(),
                title: format!("{name}: mid-channel speed"),
                x_label: "t (s)".into(),
                y_label: "v_x(L/2) / V".into(),
                log_y: false,
                x_max: None,
                references: vec![("Morris et al. 1997 series".into(), start)],
            },
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn start_from_rest_and_reach_the_steady_profiles() {
        let c = ChannelFlow::Couette {
            wall_speed: 2.5e-5,
            nu: 1e-6,
            width: 1e-3,
        };
        let p = ChannelFlow::Poiseuille {
            force: 2e-4,
            nu: 1e-6,
            width: 1e-3,
        };
        for k in 1..10 {
            let y = k as f64 * 1e-4;
            // At rest at t = 0 (Couette's series converges slowly: n⁻¹ terms).
            assert!(
                c.velocity(y, 0.0).abs() < 2e-2 * 2.5e-5,
                "{}",
                c.velocity(y, 0.0)
            );
            // Poiseuille: the truncated tail Σ_{m > 800} m⁻³ bounds it by ~4e-7 of the peak.
            assert!(p.velocity(y, 0.0).abs() < 1e-6 * 2.5e-5);
            // Steady after many diffusion times L²/ν = 1 s.
            assert_relative_eq!(c.velocity(y, 50.0), 2.5e-5 * y / 1e-3, max_relative = 1e-12);
            let steady = 2e-4 * y * (1e-3 - y) / 2e-6;
            assert_relative_eq!(p.velocity(y, 50.0), steady, max_relative = 1e-12);
        }
        assert_relative_eq!(p.scale(), 2.5e-5, max_relative = 1e-12);
        // The peak grows monotonically towards the steady value.
        let mid: Vec<f64> = (0..6).map(|k| p.velocity(5e-4, 0.05 * k as f64)).collect();
        assert!(mid.windows(2).all(|w| w[1] > w[0]));
    }
}
