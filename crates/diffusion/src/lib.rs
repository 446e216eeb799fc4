//! Numerical diffusion of weakly-compressible SPH, one file per model: the
//! density-diffusion family of the seed (Molteni & Colagrossi, Ferrari et al.,
//! δ-SPH of Antuono et al. with its Riemann-solver reading by Green et al., Fatehi
//! & Manzari, Fourtakas et al.), pressure diffusion (EDAC), the δ-SPH momentum
//! viscosity, the acoustic damper of δ⁺-SPH, and the earlier remedies (XSPH; Shepard and MLS density
//! re-initialisation).
//!
//! Every diffusion term shares the pairwise form of [`pairwise`]: a model gives
//! its difference ψ_ji and coefficient K_ij, the form does the rest, is of class
//! `Diffusive` (frozen in RK4 with frozen diffusion) and adds its Δt_δ bound.
//! Density diffusion acts between fluid particles unless a model says otherwise
//! (the full Fourtakas variant and EDAC take wall neighbours).

mod acoustic_damper;
mod antuono;
mod delta_sph_viscosity;
mod edac;
mod fatehi_manzari;
mod ferrari;
mod fourtakas;
mod green;
mod limiter;
mod mls;
mod molteni_colagrossi;
pub mod pairwise;
mod shepard;
mod xsph;

pub use acoustic_damper::{AcousticDamper, K_AD};
pub use antuono::{corrected_jump, Antuono};
pub use delta_sph_viscosity::{viscous_pair, viscous_pair_both, DeltaSphViscosity};
pub use edac::{Edac, EdacDamping, EdacPressure};
pub use fatehi_manzari::FatehiManzari;
pub use ferrari::Ferrari;
pub use fourtakas::{fourtakas_full, Fourtakas};
pub use green::Green;
pub use limiter::Limiter;
pub use mls::{Mls, MlsAcc};
pub use molteni_colagrossi::MolteniColagrossi;
pub use pairwise::{PairwiseDiffusion, Target};
pub use shepard::Shepard;
pub use xsph::Xsph;

/// The seed's diffusive time-step bound Δt_δ = 0.44/δ · h/c0.
pub fn delta_bound(delta: f64, h: f64, c0: f64) -> Option<f64> {
    (delta > 0.0).then(|| 0.44 / delta * h / c0)
}

/// Density re-initialisation filters, applied every `every` steps; a scheme file
/// selects one as `density_filter: Shepard(every: 30)`.
#[derive(Copy, Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum DensityFilter {
    /// Zeroth order: [`Shepard`].
    Shepard {
        /// Steps between filters.
        every: usize,
    },
    /// First order: [`Mls`].
    Mls {
        /// Steps between filters.
        every: usize,
    },
}

impl DensityFilter {
    /// Kebab-case name.
    pub fn name(self) -> &'static str {
        match self {
            DensityFilter::Shepard { .. } => "shepard",
            DensityFilter::Mls { .. } => "mls",
        }
    }
    /// Steps between filters.
    pub fn every(self) -> usize {
        match self {
            DensityFilter::Shepard { every } | DensityFilter::Mls { every } => every,
        }
    }
}

impl sph_core::Model for DensityFilter {
    fn check(&self) -> Vec<sph_core::ParamError> {
        (self.every() < 1)
            .then(|| sph_core::ParamError::new("every", "expected a period of at least 1 step"))
            .into_iter()
            .collect()
    }
}
