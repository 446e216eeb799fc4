//! Standard weakly-compressible SPH terms, one file per model.
//!
//! Every type here implements [`sph_core::Term`] (right-hand-side terms) or
//! [`sph_core::PairPass`] (pre-passes), and is composed by the solver into one
//! fused pair pass per stage.

mod adami_wall;
mod artificial_viscosity;
mod central_force;
mod continuity;
mod gravity;
mod morris_viscosity;
mod pressure_gradient;
mod renormalisation;
pub mod tensile_control;
mod velocity_relaxation;

pub use adami_wall::{AdamiWall, WallSlip, WallState};
pub use artificial_viscosity::ArtificialViscosity;
pub use central_force::CentralForce;
pub use continuity::Continuity;
pub use gravity::Gravity;
pub use morris_viscosity::{MorrisViscosity, ViscousRegularisation};
pub use pressure_gradient::{PressureForm, PressureGradient};
pub use renormalisation::{Renormalisation, RenormalisationOut};
pub use velocity_relaxation::VelocityRelaxation;
