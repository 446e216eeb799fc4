//! What every model of a run shares, set once when the scheme is assembled: the
//! smoothing length, the kernel's support, the reference state and equation of
//! state, the particle spacing, gravity and the time-step coefficients of the
//! viscous bounds. Terms read it through [`crate::Fields::ctx`] and their
//! time-step bounds receive it ([`crate::Term::dt_bound`]), so that a model holds
//! only its own parameters (ξ, δ, α, a limiter, ...).

use crate::{Eos, EquationOfState};

/// K_α and K_ν of the viscous time-step bounds Δt_v = K_α h/(α c0) and
/// Δt_v = K_ν h²/ν (the seed: K_α = 1, K_ν = 0.125).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct BoundCoefficients {
    /// K_α of the artificial (and δ-SPH) viscosity's bound.
    pub k_alpha: f64,
    /// K_ν of the laminar (and eddy) viscosity's bound.
    pub k_nu: f64,
}

impl Default for BoundCoefficients {
    fn default() -> Self {
        BoundCoefficients {
            k_alpha: 1.0,
            k_nu: 0.125,
        }
    }
}

/// The quantities every model of a run shares.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Context {
    /// Smoothing length h.
    pub h: f64,
    /// Support radius of the kernel (κh).
    pub radius: f64,
    /// Reference sound speed c0.
    pub c0: f64,
    /// Reference density ρ0.
    pub rho0: f64,
    /// Equation of state.
    pub eos: Eos,
    /// Initial particle spacing Δx.
    pub dx: f64,
    /// Gravity as (x, y, z) (zero when the scene has none).
    pub gravity: [f64; 3],
    /// Coefficients of the viscous time-step bounds.
    pub bounds: BoundCoefficients,
}

impl Context {
    /// The context of a kernel of smoothing length `h` and support `radius`, an
    /// equation of state (which gives c0 and ρ0) and a spacing `dx`; no gravity
    /// and the default bound coefficients.
    pub fn new(h: f64, radius: f64, eos: Eos, dx: f64) -> Self {
        Context {
            h,
            radius,
            c0: eos.c0(),
            rho0: eos.rho0(),
            eos,
            dx,
            gravity: [0.0; 3],
            bounds: BoundCoefficients::default(),
        }
    }
}
