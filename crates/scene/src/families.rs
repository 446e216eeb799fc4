//! The model families a scheme selects from, each an enum of models that is
//! itself a term (one predicted `match` per pair) and that a scheme file names
//! by variant: `density_diffusion: Antuono(delta: 0.1)` deserialises into
//! [`DensityDiffusion::Antuono`] holding the model type itself. A new model of a
//! family is its own file in its crate, exported there, and its variant here;
//! a model defined outside the workspace registers its name instead
//! ([`crate::registry`]) and needs no variant: a scheme's `density_diffusion`
//! holds either ([`crate::DensityDiffusionChoice`]).

use serde::{Deserialize, Serialize};
use sph_core::enum_term;
use sph_diffusion::{
    Antuono, DeltaSphViscosity, Edac, FatehiManzari, Ferrari, Fourtakas, Green, MolteniColagrossi,
};
use sph_riemann::RiemannSph;
use sph_shifting::{LesDiffusion, LesViscosity};
use sph_terms::ArtificialViscosity;

enum_term!(
    /// Diffusion in the continuity equation (or, for EDAC, the pressure equation).
    #[derive(PartialEq, Serialize, Deserialize)]
    pub DensityDiffusion {
        /// Molteni & Colagrossi 2009.
        MolteniColagrossi(MolteniColagrossi),
        /// Ferrari et al. 2009 (no parameter: `density_diffusion: Ferrari`).
        Ferrari(#[serde(skip)] Ferrari),
        /// Antuono et al. (δ-SPH).
        Antuono(Antuono),
        /// Green, Vacondio & Peiró 2019.
        Green(Green),
        /// Fatehi & Manzari 2012.
        FatehiManzari(FatehiManzari),
        /// Fourtakas et al. 2019, between fluid particles.
        Fourtakas(Fourtakas),
        /// Fourtakas et al. 2019, full variant: wall neighbours take part too.
        #[serde(deserialize_with = "sph_diffusion::fourtakas_full")]
        FourtakasFull(Fourtakas),
        /// δ-LES-SPH: the coefficient from the velocity gradients.
        Les(LesDiffusion),
        /// EDAC: pressure equation with damping (Ramachandran & Puri 2019).
        Edac(Edac),
        /// Riemann-solver SPH: the Θ^ρ and Θ^u fluxes, set through the scheme's
        /// `riemann` field.
        #[serde(skip)]
        Riemann(RiemannSph),
    }
);

enum_term!(
    /// Numerical viscosity in the momentum equation.
    #[derive(PartialEq)]
    pub NumericalViscosity {
        /// Monaghan–Gingold (approaching pairs only).
        MonaghanGingold(ArtificialViscosity),
        /// The δ-SPH form (every pair).
        DeltaSph(DeltaSphViscosity),
        /// δ-LES-SPH Smagorinsky eddy viscosity.
        Les(LesViscosity),
    }
);
