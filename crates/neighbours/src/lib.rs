//! Neighbour search and the pair loop.
//!
//! [`CellList`] bins particles into cells of edge ≥ support radius + skin,
//! sorted by cell with a counting sort, so that the particles of one cell are
//! contiguous (the solver reorders its arrays in the same order for cache
//! locality). Axes may be periodic. The list stays valid until some particle
//! has moved more than half the skin, so one build serves many stages.
//!
//! [`CellList::run_pass`] is the only neighbour loop of the workspace: every
//! term, pre-pass and probe is a [`sph_core::PairPass`] executed by it, in
//! parallel over particles (each particle gathers from its neighbours and
//! writes only its own output, so there are no data races).

mod build;
mod clock;
mod grid;
mod pass;
mod plan;
mod verlet;

pub use clock::ScatterTimes;
pub use grid::{BuildError, CellList, Grid, Motion};
pub use pass::ScatterSummary;
