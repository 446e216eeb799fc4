//! MUSCL reconstruction of the interface states of a particle pair, with the slope
//! of each side from its renormalised gradient (Randles & Libersky 1996) and a
//! limiter φ(θ) on the ratio θ of the slope-predicted jump to the actual one:
//!
//! φ_L = φ_i + ½ φ(θ_i) ∇φ_i · r_ji,   θ_i = ∇φ_i · r_ji / (φ_j − φ_i),
//! φ_R = φ_j − ½ φ(θ_j) ∇φ_j · r_ji,   θ_j = ∇φ_j · r_ji / (φ_j − φ_i),
//!
//! r_ji = x_j − x_i (van Leer 1979; in SPH after Vila 1999). A linear field with
//! exact gradients has θ = 1 on both sides: φ_L = φ_R, the jump the Riemann
//! solver sees vanishes and so does its dissipation — the dissipation acts on the
//! part of the jump that the gradients do not explain (second-order differences).
//! First order (no reconstruction): φ_L = φ_i, φ_R = φ_j. Swapping i and j maps
//! (φ_L, φ_R) to (φ_R, φ_L) for the odd limiters of `sph_diffusion::Limiter`.
//! References: B. van Leer, J. Comput. Phys. 32 (1979) 101–136; J.P. Vila, "On
//! particle weighted methods and smooth particle hydrodynamics", Math. Models
//! Methods Appl. Sci. 9 (1999) 161–209.

use serde::{Deserialize, Serialize};
use sph_diffusion::Limiter;

/// How the interface states are obtained.
/// Written in RON as `FirstOrder` or `Muscl(VanLeer)` (any limiter of
/// `sph_diffusion::Limiter`: `MinMod`, `VanLeer`, `VanAlbada`, `Unlimited`).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Reconstruction {
    /// The particle values (Vila 1999; Parshikov et al. 2000).
    FirstOrder,
    /// Linear reconstruction to the pair midpoint with a slope limiter.
    Muscl(Limiter),
}

impl Default for Reconstruction {
    fn default() -> Self {
        Reconstruction::Muscl(Limiter::VanLeer)
    }
}

impl Reconstruction {
    /// Kebab-case name.
    pub fn name(self) -> &'static str {
        match self {
            Reconstruction::FirstOrder => "first-order",
            Reconstruction::Muscl(_) => "muscl",
        }
    }

    /// (φ_L, φ_R) from the particle values and the slopes s = ∇φ · r_ji of each side.
    #[inline(always)]
    pub fn states(self, phi_i: f64, phi_j: f64, s_i: f64, s_j: f64) -> (f64, f64) {
        match self {
            Reconstruction::FirstOrder => (phi_i, phi_j),
            Reconstruction::Muscl(lim) => {
                let jump = phi_j - phi_i;
                (
                    phi_i + 0.5 * lim.limited(s_i, jump),
                    phi_j - 0.5 * lim.limited(s_j, jump),
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn linear_fields_meet_at_the_midpoint() {
        for lim in [
            Limiter::MinMod,
            Limiter::VanLeer,
            Limiter::VanAlbada,
            Limiter::Unlimited,
        ] {
            // φ = 2 + 3x, x_i = 0, x_j = 0.1: both slopes 0.3 = the jump.
            let (l, r) = Reconstruction::Muscl(lim).states(2.0, 2.3, 0.3, 0.3);
            assert_relative_eq!(l, 2.15, max_relative = 1e-14);
            assert_relative_eq!(r, 2.15, max_relative = 1e-14);
            // Swapping the pair swaps the states.
            let (l2, r2) = Reconstruction::Muscl(lim).states(2.3, 2.0, -0.3, -0.3);
            assert_relative_eq!(l2, r, max_relative = 1e-14);
            assert_relative_eq!(r2, l, max_relative = 1e-14);
        }
        assert_eq!(
            Reconstruction::FirstOrder.states(2.0, 2.3, 0.3, 0.3),
            (2.0, 2.3)
        );
    }

    #[test]
    fn an_extremum_is_not_reconstructed() {
        // Slopes against the jump (a local extremum at i): limited to zero.
        let (l, r) = Reconstruction::Muscl(Limiter::MinMod).states(1.0, 1.2, -0.5, 0.2);
        assert_eq!(l, 1.0);
        assert_relative_eq!(r, 1.1);
    }
}
