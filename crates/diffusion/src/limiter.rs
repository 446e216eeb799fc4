//! Slope limiters φ(θ) of a first-order (MUSCL) interface reconstruction, with θ
//! the ratio of the reconstructed jump g to the actual jump Δ between two
//! particles. The limited jump is Δ·φ(θ) (equivalently g·φ(1/θ): every limiter
//! here is symmetric, φ(θ) = θ φ(1/θ), so the limited jump is symmetric in g and
//! Δ and never exceeds twice the smaller of them). φ(1) = 1 for every limiter (a
//! linear field is reconstructed exactly), and φ(θ) = 0 for θ ≤ 0 (no new
//! extremum).
//! References: G.D. van Albada, B. van Leer, W.W. Roberts, Astron. Astrophys. 108
//! (1982) 76–84; B. van Leer, J. Comput. Phys. 14 (1974) 361–370; P.L. Roe, Annu.
//! Rev. Fluid Mech. 18 (1986) 337–365 (minmod).

use serde::{Deserialize, Serialize};

/// A slope limiter.
/// Written in RON as `Unlimited`, `VanAlbada`, `VanLeer` or `MinMod`.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Limiter {
    /// φ = 1: the unlimited reconstruction.
    Unlimited,
    /// φ = (θ² + θ)/(θ² + 1) for θ > 0 (smooth; the choice of Green et al. 2019).
    #[default]
    VanAlbada,
    /// φ = min(1, θ) for θ > 0 (the most diffusive TVD limiter).
    MinMod,
    /// φ = (θ + |θ|)/(1 + |θ|), i.e. 2θ/(1 + θ) for θ > 0 (van Leer 1974: smooth,
    /// φ → 2 for θ → ∞); the limited value is the harmonic mean 2gΔ/(g + Δ),
    /// at most twice the smaller of g and Δ.
    VanLeer,
}

impl Limiter {
    /// Kebab-case name.
    pub fn name(self) -> &'static str {
        match self {
            Limiter::Unlimited => "unlimited",
            Limiter::VanAlbada => "van-albada",
            Limiter::MinMod => "minmod",
            Limiter::VanLeer => "van-leer",
        }
    }

    /// The limited jump Δ·φ(θ) for θ = g/Δ, written without the division so that
    /// Δ = 0 is safe (the unlimited and zero-jump cases return g). Odd in (g, Δ)
    /// jointly, and symmetric under g ↔ Δ.
    #[inline(always)]
    pub fn limited(self, g: f64, jump: f64) -> f64 {
        if self == Limiter::Unlimited || jump == 0.0 {
            return g;
        }
        let gd = g * jump;
        if gd <= 0.0 {
            return 0.0;
        }
        match self {
            // Δ φ(g/Δ) = gΔ (g + Δ) / (g² + Δ²).
            Limiter::VanAlbada => gd * (g + jump) / (g * g + jump * jump),
            // Δ φ(g/Δ) = 2gΔ/(g + Δ) (g and Δ of one sign, both non-zero).
            Limiter::VanLeer => 2.0 * g * jump / (g + jump),
            // Δ φ(g/Δ) = the smaller of g and Δ (same sign).
            _ => {
                if g.abs() < jump.abs() {
                    g
                } else {
                    jump
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn limiters_keep_linear_fields_and_cut_extrema() {
        for l in [
            Limiter::Unlimited,
            Limiter::VanAlbada,
            Limiter::MinMod,
            Limiter::VanLeer,
        ] {
            // θ = 1: reconstructed exactly.
            assert_relative_eq!(l.limited(0.3, 0.3), 0.3, max_relative = 1e-15);
            // Odd in (g, Δ).
            assert_eq!(l.limited(-0.2, -0.5), -l.limited(0.2, 0.5));
        }
        // θ < 0: limited slopes vanish.
        assert_eq!(Limiter::VanAlbada.limited(0.2, -0.5), 0.0);
        assert_eq!(Limiter::MinMod.limited(0.2, -0.5), 0.0);
        assert_eq!(Limiter::VanLeer.limited(0.2, -0.5), 0.0);
        // g = 2Δ: van Leer gives Δ φ(2) = 0.5 · 4/3; g → ∞: 2Δ.
        assert_relative_eq!(Limiter::VanLeer.limited(1.0, 0.5), 2.0 / 3.0);
        assert_relative_eq!(
            Limiter::VanLeer.limited(1e12, 0.5),
            1.0,
            max_relative = 1e-9
        );
        // θ = 2: minmod keeps the jump, van Albada Δ φ(2) = 0.5 · 6/5.
        assert_relative_eq!(Limiter::MinMod.limited(1.0, 0.5), 0.5);
        assert_relative_eq!(Limiter::VanAlbada.limited(1.0, 0.5), 0.6);
        // A slope far steeper than the jump is limited (van Albada → Δ).
        assert_relative_eq!(
            Limiter::VanAlbada.limited(1e12, 0.5),
            0.5,
            max_relative = 1e-9
        );
    }

    proptest::proptest! {
        /// Every limiter is symmetric in (g, Δ), stays between the smaller of the
        /// two and twice it (TVD region), and is zero across an extremum.
        #[test]
        fn limiters_are_symmetric_and_tvd(g in -10.0f64..10.0, d in -10.0f64..10.0) {
            for l in [Limiter::VanAlbada, Limiter::MinMod, Limiter::VanLeer] {
                let a = l.limited(g, d);
                if g == 0.0 || d == 0.0 {
                    continue;
                }
                approx::assert_relative_eq!(a, l.limited(d, g), max_relative = 1e-14);
                if g * d < 0.0 {
                    proptest::prop_assert_eq!(a, 0.0);
                } else {
                    let small = g.abs().min(d.abs());
                    proptest::prop_assert!(a * g.signum() >= small * (1.0 - 1e-14));
                    proptest::prop_assert!(a.abs() <= 2.0 * small * (1.0 + 1e-14));
                }
            }
        }
    }
}
