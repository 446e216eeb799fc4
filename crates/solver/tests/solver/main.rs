//! The solver's integration tests, one test binary: each module is one subject
//! (conservation, diffusion, walls, …). One binary links and instantiates the
//! generic solver once instead of once per file. The allocation-counting test
//! (`../no_alloc.rs`) stays a binary of its own: it installs a global allocator.

mod common;

mod boxed;
mod coincident;
mod conservation;
mod diffusion;
mod hydrostatic;
mod les_bound;
mod lost;
mod overlap;
mod packing;
mod probes;
mod registered;
mod riemann;
mod scatter;
mod scheme;
mod shifting;
mod step_paths;
mod tensile_control;
mod viscosity;
mod walls;
