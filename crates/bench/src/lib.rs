//! Measuring the solver: the benchmark of `sph bench` (a preset warmed up, then
//! timed in rounds that alternate the thread counts), the host's reference loops
//! that tell the solver's losses from the host's, the steal and memory readings
//! of the operating system, and the per-term cost by knock-out. The solver is
//! driven through [`sph_solver::Stepper`], so nothing here compiles the time
//! loop again.

mod bench;
pub mod host_reference;
pub mod memory;
pub mod steal;
pub mod term_cost;

pub use bench::{bench_scene, bench_scene_rounds, BenchResult, REFERENCE_ITEMS};
pub use term_cost::term_costs;
