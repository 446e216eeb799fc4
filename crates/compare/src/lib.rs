//! Side-by-side comparison of schemes on a validation case: the (scheme,
//! resolution) grid is run in parallel ([`jobs`]), each run is scored against the
//! case's reference ([`cases`]), and the table, the accuracy-versus-cost Pareto
//! front and the plots are written to `report.md`, `metrics.json` and PNG files
//! ([`report`], [`plot`]); [`validate`] judges runs against a case's pass
//! thresholds. The `sph compare` and `sph validate` commands are thin layers over this.

pub mod cases;
pub mod jobs;
pub mod plot;
pub mod references;
pub mod report;
pub mod resume;
pub mod stability;
pub mod validate;

pub use cases::{Case, Curve, CurvePlot, Scores, Start};
pub use jobs::{run_all, run_all_kept, run_cases, time_terms, Job, RunRow};
pub use report::{pareto, table, write};
pub use resume::RunDir;
