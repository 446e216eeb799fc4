//! Tait equation of state (Cole 1948, as used in SPH by Monaghan 1994):
//!
//! p = (ρ0 c0² / γ) [ (ρ/ρ0)^γ − 1 ] + p_b,   c² = dp/dρ = c0² (ρ/ρ0)^(γ−1)
//!
//! with γ = 7 for water.
//! Reference: J. J. Monaghan, "Simulating free surface flows with SPH",
//! J. Comput. Phys. 110 (1994) 399–406.

use super::EquationOfState;

/// Tait law with exponent γ.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize)]
pub struct TaitEos {
    /// Reference density ρ0.
    pub rho0: f64,
    /// Reference sound speed c0.
    pub c0: f64,
    /// Exponent γ.
    pub gamma: f64,
    /// Background pressure p_b.
    pub background: f64,
}

impl EquationOfState for TaitEos {
    #[inline(always)]
    fn pressure(&self, rho: f64) -> f64 {
        let b = self.rho0 * self.c0 * self.c0 / self.gamma;
        b * ((rho / self.rho0).powf(self.gamma) - 1.0) + self.background
    }
    #[inline(always)]
    fn density(&self, p: f64) -> f64 {
        let b = self.rho0 * self.c0 * self.c0 / self.gamma;
        let base = (1.0 + (p - self.background) / b).max(0.0);
        self.rho0 * base.powf(1.0 / self.gamma)
    }
    #[inline(always)]
    fn sound_speed(&self, rho: f64) -> f64 {
        self.c0 * (rho / self.rho0).max(0.0).powf(0.5 * (self.gamma - 1.0))
    }
    fn c0(&self) -> f64 {
        self.c0
    }
    fn rho0(&self) -> f64 {
        self.rho0
    }
}
