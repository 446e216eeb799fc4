//! Core of the SPH workspace: the spatial dimension, struct-of-arrays particle
//! storage, equations of state, and the term traits through which every
//! physical and numerical model plugs into the fused pair pass.

pub mod boxed;
mod compose;
pub mod context;
pub mod dim;
mod enum_term;
pub mod eos;
pub mod model;
pub mod par;
pub mod rates;
pub mod rhs;
pub mod scatter;
pub mod shared;
pub mod state;
pub mod system;
pub mod term;
mod term_as;

pub use boxed::BoxedTerms;
pub use context::{BoundCoefficients, Context};
pub use dim::{Dim, Matrix, Vector, D2, D3};
pub use eos::{Eos, EquationOfState, LinearEos, TaitEos};
pub use model::{Model, ParamError};
pub use rates::{ChunkMax, RateArray, RateChunk, SharedRates, RATE_CHUNK};
pub use rhs::{finish_particle, RateOut, RatePair, RhsPass};
pub use scatter::{finish_scatter, fused_visits, PairScatter, RhsScatter};
pub use shared::{DynModel, SharedTerm};
pub use state::{permute_in_place, retain_mask, Evolved, Kind, Rates, State};
pub use system::{Parts, System};
pub use term::{
    Aux, Derived, EvalMode, Fields, Needs, PairGeom, PairPass, Param, ShapeVisitor, Shaped, Term,
    TermClass, TermInfo,
};
