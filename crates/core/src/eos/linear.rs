//! Linear equation of state, as written in the seed document:
//!
//! p = c0² (ρ − ρ0) + p_b
//!
//! with c0 the reference sound speed, ρ0 the reference density and p_b an
//! optional background pressure (zero by default).
//! Reference: Antuono, Colagrossi, Marrone & Molteni, "Free-surface flows solved by
//! means of SPH schemes with numerical diffusive terms", Comput. Phys. Commun. 181 (2010) 532–549.

use super::EquationOfState;

/// p = c0²(ρ − ρ0) + p_b.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize)]
pub struct LinearEos {
    /// Reference density ρ0.
    pub rho0: f64,
    /// Reference sound speed c0.
    pub c0: f64,
    /// Background pressure p_b.
    pub background: f64,
}

impl EquationOfState for LinearEos {
    #[inline(always)]
    fn pressure(&self, rho: f64) -> f64 {
        self.c0 * self.c0 * (rho - self.rho0) + self.background
    }
    #[inline(always)]
    fn density(&self, p: f64) -> f64 {
        self.rho0 + (p - self.background) / (self.c0 * self.c0)
    }
    #[inline(always)]
    fn sound_speed(&self, _rho: f64) -> f64 {
        self.c0
    }
    fn c0(&self) -> f64 {
        self.c0
    }
    fn rho0(&self) -> f64 {
        self.rho0
    }
    fn uniform_sound_speed(&self) -> Option<f64> {
        Some(self.c0)
    }
}
