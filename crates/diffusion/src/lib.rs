//! Numerical diffusion in the continuity and momentum equations, one file per
//! model. Every model is a [`sph_core::Term`] of class `Diffusive` (frozen in RK4
//! with frozen diffusion) and adds its Δt_δ = 0.44/δ · h/c0 bound.
//!
//! Density diffusion acts between fluid particles only: across a wall the
//! extrapolated wall density carries the hydrostatic jump, which the diffusion
//! would smear into the fluid.

mod antuono;
mod delta_sph_viscosity;
mod molteni_colagrossi;

pub use antuono::Antuono;
pub use delta_sph_viscosity::DeltaSphViscosity;
pub use molteni_colagrossi::MolteniColagrossi;

/// The seed's diffusive time-step bound Δt_δ = 0.44/δ · h/c0.
pub fn delta_bound(delta: f64, h: f64, c0: f64) -> Option<f64> {
    (delta > 0.0).then(|| 0.44 / delta * h / c0)
}
