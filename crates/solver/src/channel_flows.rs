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
//! The error figure of a run is the L1 error of v_x over the fluid particles,
//! Σ_i |v_x,i − v_x(y_i, t)| / N, over the steady peak speed (V0, or F L²/(8ν)).

use crate::recorder::FluidFields;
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
