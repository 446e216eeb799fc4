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
