//! The whole state of a run between two steps, from which it goes on exactly as
//! it would have: a restarted run takes the same steps, with the same neighbour
//! list, sums in the same order, and writes the same `series.csv`, bit for bit
//! at the same thread count.
//!
//! What it holds: every per-particle array the next step reads (the fields, the
//! kinds and original indices, the rates of the latest evaluation that
//! kick–drift–kick starts from, the pre-pass results a time-step bound reads,
//! the positions the neighbour list was built from), the step's flags, and the
//! time loop's own progress (output schedule, counters, lost particles). The
//! neighbour list itself is not stored: it is built again from the stored
//! positions of its last build, which gives the same list. The file format
//! (version, checksum) is the writer's (`sph_io::checkpoint`).

use crate::lost::Lost;
use serde::{Deserialize, Serialize};

/// One per-particle array.
#[derive(Clone, Debug, PartialEq)]
pub enum Column {
    /// Floating-point values (vectors flattened, D entries per particle;
    /// matrices row by row, D² entries).
    F64(Vec<f64>),
    /// Indices.
    U32(Vec<u32>),
    /// Kinds and flags.
    U8(Vec<u8>),
}

impl Column {
    /// Entries.
    pub fn len(&self) -> usize {
        match self {
            Column::F64(v) => v.len(),
            Column::U32(v) => v.len(),
            Column::U8(v) => v.len(),
        }
    }

    /// Whether it has no entries.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The name of its element type (`f64`, `u32`, `u8`).
    pub fn type_name(&self) -> &'static str {
        match self {
            Column::F64(_) => "f64",
            Column::U32(_) => "u32",
            Column::U8(_) => "u8",
        }
    }
}

/// The flags and scalars of a simulation between two steps.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepFlags {
    /// Simulated time.
    pub t: f64,
    /// The last step's size.
    pub dt: f64,
    /// The list was rebuilt in the middle of the last step (the next step starts
    /// with a full rebuild).
    pub rebuilt_mid_step: bool,
    /// The positions have not moved since a list check found it fresh.
    pub x_checked: bool,
    /// Largest displacement since the list's build at its last check.
    pub list_disp_last: f64,
    /// A check predicted that the list expires before the next one.
    pub list_ahead: bool,
    /// Neighbour-list builds so far.
    pub list_builds: usize,
    /// The far walls' state is due at the next wall pass.
    pub far_walls_due: bool,
    /// The stored rates are the combined rates of the current state.
    pub rates_valid: bool,
    /// The stored frozen D belongs to the current step.
    pub frozen_current: bool,
    /// max |du/dt|² of the stored rates, when known.
    pub max_acc2: Option<f64>,
    /// Right-hand-side evaluations so far.
    pub evaluations: usize,
}

/// The time loop's progress.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Progress {
    /// Steps taken.
    pub steps: usize,
    /// Time of the next diagnostics row.
    pub next_output: f64,
    /// Time of the next snapshot.
    pub next_snapshot: f64,
    /// Time of the next periodic checkpoint.
    pub next_checkpoint: f64,
    /// The last step's size (reported in the next diagnostics row).
    pub last_dt: f64,
    /// Smallest and largest step so far.
    pub dt_range: (f64, f64),
    /// Fluid mass at the start of the run.
    pub mass0: f64,
    /// Fluid particles at the start of the run.
    pub fluid0: usize,
    /// The particles taken out so far.
    pub lost: Lost,
    /// Wall-clock seconds of the time loop before this part of the run.
    pub wall_seconds: f64,
}

/// What a checkpoint describes itself with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CheckpointMeta {
    /// Spatial dimension.
    pub dimension: usize,
    /// Kernel name.
    pub kernel: String,
    /// Particles (fluid and wall) in the run at the checkpoint.
    pub particles: usize,
    /// The simulation's flags.
    pub step: StepFlags,
    /// The time loop's progress.
    pub progress: Progress,
}

/// The state of a run between two steps ([`crate::runner::Observer::checkpoint`]
/// receives it; [`crate::resume_scene`] goes on from it).
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoint {
    /// Scalars and flags.
    pub meta: CheckpointMeta,
    /// Per-particle arrays by name.
    pub columns: Vec<(String, Column)>,
}

impl Checkpoint {
    /// The column `name`, when stored.
    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|(n, _)| n == name).map(|(_, c)| c)
    }

    /// The simulated time of the checkpoint.
    pub fn time(&self) -> f64 {
        self.meta.step.t
    }
}
