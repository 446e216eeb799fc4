//! Core of the SPH workspace: the spatial dimension, struct-of-arrays particle
//! storage, equations of state, and the term traits through which every
//! physical and numerical model plugs into the fused pair pass.

pub mod dim;
mod enum_term;
pub mod eos;
pub mod rates;
pub mod rhs;
pub mod state;
pub mod system;
pub mod term;

pub use dim::{Dim, Matrix, Vector, D2, D3};
pub use eos::{Eos, EquationOfState, LinearEos, TaitEos};
pub use rates::{RateArray, RateChunk, RATE_CHUNK};
pub use rhs::{RateOut, RatePair, RhsPass};
pub use state::{permute_in_place, retain_mask, Evolved, Kind, Rates, State};
pub use system::{Parts, System};
pub use term::{
    Aux, Derived, EvalMode, Fields, Needs, PairGeom, PairPass, Param, ShapeVisitor, Shaped, Term,
    TermClass, TermInfo,
};
