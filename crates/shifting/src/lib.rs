//! Particle shifting and the quasi-Lagrangian family of the seed's Part II.
//!
//! * [`free_surface`]: free-surface detection from λ_i and the umbrella scan
//!   (Marrone et al. 2010), a pre-pass.
//! * [`delta_plus`]: the δ⁺-SPH shifting velocity δu (Sun et al. 2017), a pre-pass
//!   that fills `Aux::delta_u`; particles then move with u + δu.
//! * [`quasi_lagrangian`]: the consistent ALE terms (and the δ-ALE mass equation),
//!   a [`sph_core::Term`]. Without it the shifting is the plain, inconsistent one
//!   (positions moved, equations untouched).
//! * [`delta_les`]: δ-LES-SPH eddy viscosity and velocity-gradient density diffusion.

pub mod delta_les;
pub mod delta_plus;
pub mod free_surface;
pub mod quasi_lagrangian;

pub use delta_les::{LesDiffusion, LesViscosity};
pub use delta_plus::{DeltaPlus, DeltaPlusParams, NearWalls};
pub use free_surface::{unit_normal, FreeSurfaceDetection, FreeSurfacePass, SurfaceRegion};
pub use quasi_lagrangian::QuasiLagrangian;
