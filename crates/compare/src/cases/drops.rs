//! Free drops with exact (ordinary-differential-equation) solutions for their
//! semi-axes, 2D, incompressible, inviscid:
//!
//! * the stretching ("elliptic") drop of Monaghan 1994: a circle of radius R with
//!   u = −A x, v = A y and no body force stays an ellipse with semi-axes a (x)
//!   and b = R²/a (y),
//!   dA/dt = A² (a⁴ − R⁴)/(a⁴ + R⁴),  da/dt = −a A;
//! * the drop in a central force field −Ω² r of Monaghan & Rafiee 2013: with
//!   u = σ x, v = −σ y the semi-axes A (x), B (y) obey
//!   dσ/dt = (σ² + Ω²)(B² − A²)/(A² + B²),  dA/dt = σ A,  dB/dt = −σ B,
//!   and the pressure is p = Q (1 − x²/A² − y²/B²), Q = ρ (σ² + Ω²) A² B²/(A² + B²).
//!
//! References: J. J. Monaghan, "Simulating free surface flows with SPH", J. Comput.
//! Phys. 110 (1994) 399–406; J. J. Monaghan, A. Rafiee, "A simple SPH algorithm for
//! multi-fluid flow with high density ratios", Int. J. Numer. Meth. Fluids 71 (2013)
//! 537–561.
//!
//! Both systems are integrated with classical RK4 at a fixed small step.
//!
//! The cases `EllipticDrop` and `OscillatingDrop` (`elliptic-drop`, `oscillating-drop`).
//!
//! The semi-axes of a run are measured from the second moments of the fluid
//! particles about their mean: a uniform ellipse with semi-axes a, b has
//! ⟨x²⟩ = a²/4, ⟨y²⟩ = b²/4, so a = 2√⟨x²⟩ (no dependence on the spacing at the edge):
//! the scene's `SemiAxis` probes along x and y, at every output time (a scene
//! without them is measured on the particle snapshots, which the comparison
//! then keeps).
//!
//! Figures:
//! * `semi_axis_error`: the largest |a − a_exact| or |b − b_exact| over the output times, over R;
//! * `major_axis_error` (elliptic drop): |b − b_exact|/b_exact at the last output time;
//! * `period_error` (oscillating drop): |T − T_exact|/T_exact, T the mean spacing of the
//!   up-crossings of a − R, both from the output times;
//! * `pressure_error` (oscillating drop): RMS of (p_c − Q(t))/Q(0) over the output rows,
//!   p_c the probe `p_centre` (the pressure-noise figure of this case).

use super::{refined, CaseInfo, CaseModel, Curve, CurvePlot, Scores};
use sph_scene::{Block, BodyForce, Probe, Scene, Velocity};
use sph_solver::{FluidFields, Recorder};

/// Which drop, with its initial state.
#[derive(Copy, Clone, Debug)]
pub enum FreeDrop {
    /// Monaghan 1994: initial radius R and stretch rate A₀.
    Elliptic {
        /// R.
        radius: f64,
        /// A₀.
        a0: f64,
    },
    /// Monaghan & Rafiee 2013: initial radius R, σ₀, Ω.
    Oscillating {
        /// R.
        radius: f64,
        /// σ₀.
        sigma0: f64,
        /// Ω.
        omega: f64,
    },
}

/// Semi-axes along x and y, and the rate (A or σ).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct DropState {
    /// Semi-axis along x.
    pub ax: f64,
    /// Semi-axis along y.
    pub ay: f64,
    /// A (elliptic) or σ (oscillating).
    pub rate: f64,
}

impl FreeDrop {
    fn rhs(&self, s: [f64; 3]) -> [f64; 3] {
        match *self {
            FreeDrop::Elliptic { radius: r, .. } => {
                let [a, _, big_a] = s;
                let (a4, r4) = (a.powi(4), r.powi(4));
                [-a * big_a, 0.0, big_a * big_a * (a4 - r4) / (a4 + r4)]
            }
            FreeDrop::Oscillating { omega, .. } => {
                let [ax, ay, sg] = s;
                let (a2, b2) = (ax * ax, ay * ay);
                [
                    sg * ax,
                    -sg * ay,
                    (sg * sg + omega * omega) * (b2 - a2) / (a2 + b2),
                ]
            }
        }
    }

    /// The state at time `t` (RK4, 2000 steps per [`FreeDrop::time_scale`]).
    pub fn state(&self, t: f64) -> DropState {
        let (r, rate) = match *self {
            FreeDrop::Elliptic { radius, a0 } => (radius, a0),
            FreeDrop::Oscillating { radius, sigma0, .. } => (radius, sigma0),
        };
        let mut s = [r, r, rate];
        let n = ((t.abs() / self.time_scale()) * 2000.0).ceil().max(1.0) as usize;
        let h = t / n as f64;
        let add =
            |s: [f64; 3], k: [f64; 3], f: f64| [s[0] + f * k[0], s[1] + f * k[1], s[2] + f * k[2]];
        for _ in 0..n {
            let k1 = self.rhs(s);
            let k2 = self.rhs(add(s, k1, 0.5 * h));
            let k3 = self.rhs(add(s, k2, 0.5 * h));
            let k4 = self.rhs(add(s, k3, h));
            for c in 0..3 {
                s[c] += h / 6.0 * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c]);
            }
        }
        let ay = match self {
            FreeDrop::Elliptic { radius, .. } => radius * radius / s[0],
            FreeDrop::Oscillating { .. } => s[1],
        };
        DropState {
            ax: s[0],
            ay,
            rate: s[2],
        }
    }

    /// 1/|A₀| or 1/Ω: the time scale of the motion.
    pub fn time_scale(&self) -> f64 {
        match *self {
            FreeDrop::Elliptic { a0, .. } => 1.0 / a0.abs(),
            FreeDrop::Oscillating { omega, .. } => 1.0 / omega.abs(),
        }
    }

    /// Centre pressure Q of the oscillating drop of density `rho` at time `t`;
    /// `None` for the elliptic drop (its pressure is not scored).
    pub fn centre_pressure(&self, t: f64, rho: f64) -> Option<f64> {
        match *self {
            FreeDrop::Oscillating { omega, .. } => {
                let s = self.state(t);
                let (a2, b2) = (s.ax * s.ax, s.ay * s.ay);
                Some(rho * (s.rate * s.rate + omega * omega) * a2 * b2 / (a2 + b2))
            }
            FreeDrop::Elliptic { .. } => None,
        }
    }
}

/// The first Ellipse block with a Linear velocity: its radius and ∂u/∂x.
fn ellipse(scene: &Scene, case: &str) -> Result<(f64, f64), String> {
    scene
        .blocks
        .iter()
        .find_map(|b| match b {
            Block::Ellipse {
                semi_axes,
                velocity: Velocity::Linear { gradient, .. },
                ..
            } => Some((semi_axes[0], gradient[0][0])),
            _ => None,
        })
        .ok_or(format!(
            "{case}: needs an Ellipse block with a Linear velocity"
        ))
}

/// A drop case: the drop and the names of the scene's `SemiAxis` probes along
/// x and y, when it has both.
#[derive(Clone, Debug)]
pub struct DropCase {
    /// The drop.
    pub drop: FreeDrop,
    /// The probes of a and b.
    pub semi_axes: Option<(String, String)>,
}

impl DropCase {
    /// A drop case of `scene`.
    pub fn new(drop: FreeDrop, scene: &Scene) -> DropCase {
        let along = |a: usize| {
            scene.probes.iter().find_map(|p| match p {
                Probe::SemiAxis { name, axis } if *axis == a => Some(name.clone()),
                _ => None,
            })
        };
        DropCase {
            drop,
            semi_axes: along(0).zip(along(1)),
        }
    }

    /// (t, (a, b)) at every output time from the probes, or at every snapshot.
    fn semi_axes(&self, rec: &Recorder) -> Vec<(f64, (f64, f64))> {
        if let Some((pa, pb)) = &self.semi_axes {
            if let (Some(a), Some(b)) = (rec.probe(pa), rec.probe(pb)) {
                return rec.times().into_iter().zip(a.into_iter().zip(b)).collect();
            }
        }
        rec.history
            .iter()
            .filter_map(|f| measured_axes(f).map(|ab| (f.t, ab)))
            .collect()
    }
}

impl FreeDrop {
    /// The stretching drop of a scene: u = −A₀ x.
    pub fn elliptic(scene: &Scene) -> Result<FreeDrop, String> {
        let (radius, grad) = ellipse(scene, "EllipticDrop")?;
        Ok(FreeDrop::Elliptic { radius, a0: -grad })
    }

    /// The drop of a scene with a Central body force: u = σ₀ x.
    pub fn oscillating(scene: &Scene) -> Result<FreeDrop, String> {
        let (radius, sigma0) = ellipse(scene, "OscillatingDrop")?;
        let omega = scene
            .body_forces
            .iter()
            .find_map(|b| match b {
                BodyForce::Central { omega, .. } => Some(*omega),
                _ => None,
            })
            .ok_or("OscillatingDrop: needs a Central body force")?;
        Ok(FreeDrop::Oscillating {
            radius,
            sigma0,
            omega,
        })
    }
}

fn radius(d: &FreeDrop) -> f64 {
    match *d {
        FreeDrop::Elliptic { radius, .. } | FreeDrop::Oscillating { radius, .. } => radius,
    }
}

/// (a, b) from the second moments of the fluid particles.
fn measured_axes(f: &FluidFields) -> Option<(f64, f64)> {
    let n = f.x.len() as f64;
    if n == 0.0 {
        return None;
    }
    let (mx, my) =
        f.x.iter()
            .fold((0.0, 0.0), |(a, b), x| (a + x[0] / n, b + x[1] / n));
    let (sx, sy) = f.x.iter().fold((0.0, 0.0), |(a, b), x| {
        (a + (x[0] - mx).powi(2) / n, b + (x[1] - my).powi(2) / n)
    });
    Some((2.0 * sx.sqrt(), 2.0 * sy.sqrt()))
}

impl CaseModel for DropCase {
    fn ladder(&self, scene_dx: f64, quick: bool) -> Vec<f64> {
        refined(scene_dx, quick)
    }

    fn keep_history(&self) -> bool {
        // Without the probes, scored at every snapshot.
        self.semi_axes.is_none()
    }

    fn primary(&self) -> (String, String) {
        (
            "semi_axis_error".into(),
            "largest semi-axis error / R".into(),
        )
    }

    fn score(&self, case: &CaseInfo, rec: &Recorder, s: &mut Scores) {
        let (d, scene) = (&self.drop, case.scene);
        let r = radius(d);
        let snaps = self.semi_axes(rec);
        let exact: Vec<_> = snaps.iter().map(|(t, _)| d.state(*t)).collect();
        let worst = snaps
            .iter()
            .zip(&exact)
            .map(|((_, (a, b)), e)| (a - e.ax).abs().max((b - e.ay).abs()) / r)
            .reduce(f64::max);
        if let Some(w) = worst {
            s.metrics.insert("semi_axis_error".into(), w);
        }
        let ts = d.time_scale();
        match d {
            FreeDrop::Elliptic { .. } => {
                if let (Some((_, (_, b))), Some(e)) = (snaps.last(), exact.last()) {
                    s.metrics
                        .insert("major_axis_error".into(), (b - e.ay).abs() / e.ay);
                }
                s.curves.push(Curve {
                    name: "semi_axes".into(),
                    points: snaps.iter().map(|(t, (_, b))| (t / ts, b / r)).collect(),
                });
            }
            FreeDrop::Oscillating { .. } => {
                let t: Vec<f64> = snaps.iter().map(|(t, _)| *t).collect();
                let a: Vec<f64> = snaps.iter().map(|(_, (a, _))| *a).collect();
                // The exact period from a fine sampling of the ODE over the same span.
                let fine: Vec<f64> = (0..=4000)
                    .map(|k| scene.t_end * k as f64 / 4000.0)
                    .collect();
                let fa: Vec<f64> = fine.iter().map(|t| d.state(*t).ax).collect();
                // Level slightly above R: the run starts on the level itself.
                let level = r * (1.0 + 1e-3);
                if let (Some(tp), Some(te)) = (
                    sph_solver::metrics::up_crossing_period(&t, &a, level),
                    sph_solver::metrics::up_crossing_period(&fine, &fa, level),
                ) {
                    s.metrics
                        .insert("period_error".into(), (tp - te).abs() / te);
                }
                let rho = scene.fluid.rho0;
                if let (Some(p), Some(q0)) = (rec.probe("p_centre"), d.centre_pressure(0.0, rho)) {
                    let times = rec.times();
                    let n = p.len().max(1) as f64;
                    let ms: f64 = times
                        .iter()
                        .zip(&p)
                        .filter_map(|(t, p)| {
                            d.centre_pressure(*t, rho).map(|q| ((p - q) / q0).powi(2))
                        })
                        .sum::<f64>()
                        / n;
                    s.metrics.insert("pressure_error".into(), ms.sqrt());
                }
                s.curves.push(Curve {
                    name: "semi_axes".into(),
                    points: t.iter().zip(&a).map(|(t, a)| (t / ts, a / r)).collect(),
                });
            }
        }
    }

    fn plots(&self, case: &CaseInfo) -> Vec<CurvePlot> {
        let (d, name, scene) = (&self.drop, case.name, case.scene);
        let (r, ts) = (radius(d), d.time_scale());
        let elliptic = matches!(d, FreeDrop::Elliptic { .. });
        let pts = (0..=200)
            .map(|k| {
                let t = scene.t_end * k as f64 / 200.0;
                let e = d.state(t);
                (t / ts, if elliptic { e.ay } else { e.ax } / r)
            })
            .collect();
        vec![CurvePlot {
            curve: "semi_axes".into(),
            title: format!(
                "{name}: semi-axis {}",
                if elliptic { "b (y)" } else { "A (x)" }
            ),
            x_label: if elliptic { "t A₀" } else { "t Ω" }.into(),
            y_label: "semi-axis / R".into(),
            log_y: false,
            x_max: None,
            references: vec![(
                if elliptic {
                    "exact ODE, Monaghan 1994"
                } else {
                    "exact ODE, Monaghan & Rafiee 2013"
                }
                .into(),
                pts,
            )],
        }]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_drops_keep_their_area_and_the_oscillating_one_returns() {
        let e = FreeDrop::Elliptic {
            radius: 1.0,
            a0: 100.0,
        };
        for t in [0.002, 0.004, 0.0076] {
            let s = e.state(t);
            assert_relative_eq!(s.ax * s.ay, 1.0, max_relative = 1e-12);
            assert!(s.ay > 1.0 && s.rate < 100.0);
        }
        let o = FreeDrop::Oscillating {
            radius: 1.0,
            sigma0: 1.0,
            omega: 1.0,
        };
        // Area π A B is conserved by the flow.
        let mut max_ax: f64 = 0.0;
        let mut back = None;
        for k in 1..2000 {
            let t = 0.01 * k as f64;
            let s = o.state(t);
            assert_relative_eq!(s.ax * s.ay, 1.0, max_relative = 1e-9);
            max_ax = max_ax.max(s.ax);
            if back.is_none() && k > 10 && s.ax <= 1.0 {
                back = Some(t);
            }
        }
        // It stretches, then comes back through the circle.
        assert!(max_ax > 1.2, "{max_ax}");
        assert!(back.is_some());
        // At t = 0, Q = ρ (σ² + Ω²) R²/2.
        assert_relative_eq!(
            o.centre_pressure(0.0, 1.0).unwrap(),
            1.0,
            max_relative = 1e-12
        );
    }
}
