//! Run outputs.
//!
//! * `run.mcap`: particle snapshots as `foxglove.PointCloud` (JSON schema
//!   encoding) on `/particles`, and global diagnostics as JSON on
//!   `/diagnostics`, zstd-compressed chunks closed at every snapshot and at least
//!   once a second: a run stopped by a signal or an error finishes the file, and
//!   one killed outright leaves every closed chunk readable, its summary section
//!   rebuilt by [`recover`] (`sph recover DIR`).
//! * `series.csv`: one row per output time; `probes/NAME.csv` of each line
//!   probe, likewise.
//! * `summary.json`: status `running` while the run goes on, then the resolved
//!   scheme and the run's figures (replaced atomically).
//! * `checkpoint.bin`: the run's whole state, to go on from ([`checkpoint`]).
//! * VTK export of `run.mcap` for ParaView.

pub mod checkpoint;
mod mcap_out;
mod point_cloud;
mod read;
mod recover;
mod series;
mod summary;
mod vtk;

pub use checkpoint::{CheckpointFile, OutputMarks, RunSource};
pub use mcap_out::RunOutputs;
pub use point_cloud::{PointCloud, POINT_FIELDS};
pub use read::{read_run, RunRecording, SnapshotData};
pub use recover::{recover, Recovered};
pub use series::{ProbeLayout, SeriesWriter};
/// Figures computed from recorded series (re-exported from the solver).
pub use sph_solver::metrics;
pub use summary::{
    probe_index, write_atomic, write_json_atomic, ProbeEntry, RunningSummary, Summary, TimerShares,
};
pub use vtk::{export_vtk, VtkFormat};
