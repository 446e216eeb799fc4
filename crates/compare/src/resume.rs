//! What a comparison keeps of each run, so that `sph compare --resume` goes on
//! where an interrupted one stopped: each run of the grid has a folder under
//! `runs/` of the comparison's output folder, holding `row.json` once the run
//! has finished (its row and curves, kept as they are), and while it goes
//! `checkpoint.bin` and `recording.json` (what the comparison recorded of it up
//! to the checkpoint), from which an interrupted run goes on. Both are kept only
//! for the same run: the same scene and scheme texts (resolution, end time and
//! overrides included).

use crate::cases::Curve;
use crate::jobs::{Job, RunRow};
use serde::{Deserialize, Serialize};
use sph_io::{CheckpointFile, OutputMarks, RunSource};
use sph_solver::{Checkpoint, Recorder};
use std::borrow::Cow;
use std::path::{Path, PathBuf};

/// The folder of one run of a comparison.
#[derive(Clone, Debug)]
pub struct RunDir {
    dir: PathBuf,
}

/// `row.json` (borrowed when written, owned when read back).
#[derive(Serialize, Deserialize)]
struct SavedRow<'a> {
    source: Cow<'a, RunSource>,
    row: Cow<'a, RunRow>,
    curves: Cow<'a, [Curve]>,
}

/// `recording.json` (borrowed when written, owned when read back).
#[derive(Serialize, Deserialize)]
struct SavedRecording<'a> {
    /// The simulated time of the checkpoint it belongs to.
    t: f64,
    recording: Cow<'a, Recorder>,
}

const ROW: &str = "row.json";
const RECORDING: &str = "recording.json";

impl RunDir {
    /// The folder of `job` under `runs` (named after its scheme and spacing).
    pub fn new(runs: &Path, job: &Job) -> Self {
        let scheme: String = (job.scheme_name.chars())
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '-' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        let dx = crate::report::Dx(job.scene.dx);
        RunDir {
            dir: runs.join(format!("{scheme}-dx{dx}")),
        }
    }

    /// The row of the finished run of `job`, when this folder holds one.
    pub fn finished(&self, job: &Job) -> Option<RunRow> {
        let text = std::fs::read_to_string(self.dir.join(ROW)).ok()?;
        let saved: SavedRow = serde_json::from_str(&text).ok()?;
        (*saved.source == job.source).then(|| {
            let mut row = saved.row.into_owned();
            row.scores.curves = saved.curves.into_owned();
            row
        })
    }

    /// The checkpoint of an interrupted run of `job` and the recording up to it,
    /// when this folder holds both and they belong together.
    pub fn checkpoint(&self, job: &Job) -> Option<(CheckpointFile, Recorder)> {
        let file = sph_io::checkpoint::read(&self.dir.join(sph_io::checkpoint::FILE_NAME)).ok()?;
        let text = std::fs::read_to_string(self.dir.join(RECORDING)).ok()?;
        let rec: SavedRecording = serde_json::from_str(&text).ok()?;
        (file.source == job.source && rec.t == file.checkpoint.time())
            .then(|| (file, rec.recording.into_owned()))
    }

    /// Writes the checkpoint of a run and its recording up to it.
    pub fn save_checkpoint(
        &self,
        ck: &Checkpoint,
        source: &RunSource,
        rec: &Recorder,
    ) -> std::io::Result<()> {
        std::fs::create_dir_all(&self.dir)?;
        let saved = SavedRecording {
            t: ck.time(),
            recording: Cow::Borrowed(rec),
        };
        sph_io::write_json_atomic(&self.dir.join(RECORDING), &saved)?;
        let marks = OutputMarks::default();
        sph_io::checkpoint::write(
            &self.dir.join(sph_io::checkpoint::FILE_NAME),
            ck,
            source,
            &marks,
        )
    }

    /// Keeps the row of a finished run (and drops its checkpoint).
    pub fn save_row(&self, job: &Job, row: &RunRow) -> std::io::Result<()> {
        std::fs::create_dir_all(&self.dir)?;
        let saved = SavedRow {
            source: Cow::Borrowed(&job.source),
            row: Cow::Borrowed(row),
            curves: Cow::Borrowed(&row.scores.curves),
        };
        sph_io::write_json_atomic(&self.dir.join(ROW), &saved)?;
        for f in [sph_io::checkpoint::FILE_NAME, RECORDING] {
            let _ = std::fs::remove_file(self.dir.join(f));
        }
        Ok(())
    }
}
