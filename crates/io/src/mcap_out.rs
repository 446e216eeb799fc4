//! `run.mcap`, `series.csv` and the line probes' files as an [`Observer`] of the
//! time loop.

use crate::checkpoint::{OutputMarks, RunSource, FILE_NAME};
use crate::point_cloud::{PointCloud, SCHEMA};
use crate::series::{ProbeLayout, SeriesWriter};
use sph_core::Dim;
use sph_solver::{Checkpoint, Diagnostics, Observer, Snapshot};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{self, BufWriter};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn to_io(e: mcap::McapError) -> io::Error {
    io::Error::other(e.to_string())
}

/// Writes `run.mcap`, `series.csv` and `probes/NAME.csv` while a run goes.
pub struct RunOutputs {
    mcap: Option<mcap::Writer<BufWriter<File>>>,
    particles: u16,
    diagnostics: u16,
    seq: u32,
    series: SeriesWriter,
    /// Snapshots written.
    pub snapshots: usize,
    /// Optional progress callback (time, steps).
    pub on_progress: Option<Box<dyn FnMut(f64, usize) + Send>>,
    /// Every diagnostics row written: time and probe values (for the run's metrics).
    pub history: Vec<(f64, Vec<f64>)>,
    flushed: Instant,
    /// Log time of simulated time 0, ns ([`RunOutputs::anchor_at`]).
    origin_ns: u64,
    /// The output folder (where `checkpoint.bin` goes).
    dir: PathBuf,
    /// What the run was started from, written into its checkpoints.
    pub source: Option<RunSource>,
}

/// A new `run.mcap` with the schemas and channels of a run.
struct McapFile {
    w: mcap::Writer<BufWriter<File>>,
    particles: u16,
    diagnostics: u16,
}

impl McapFile {
    fn create(path: &Path, probe_names: &[String]) -> io::Result<Self> {
        let file = BufWriter::new(File::create(path)?);
        let mut w = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            // A chunk closes at 1 MiB of messages, at every snapshot and after a
            // second of wall time (`write`).
            .chunk_size(Some(1 << 20))
            .profile("")
            .create(file)
            .map_err(to_io)?;
        let pc = w
            .add_schema("foxglove.PointCloud", "jsonschema", SCHEMA.as_bytes())
            .map_err(to_io)?;
        let particles = w
            .add_channel(pc, "/particles", "json", &BTreeMap::new())
            .map_err(to_io)?;
        let mut props = String::from(
            r#""time":{"type":"number"},"dt":{"type":"number"},"kinetic_energy":{"type":"number"},"potential_energy":{"type":"number"},"mass":{"type":"number"}"#,
        );
        for n in probe_names {
            props.push_str(&format!(r#","{}":{{"type":"number"}}"#, n.replace('"', "")));
        }
        props.push_str(
            r#","lost_particles":{"type":"integer"},"lost_mass":{"type":"number"},"lost_energy":{"type":"number"}"#,
        );
        let ds =
            format!(r#"{{"title":"sph.Diagnostics","type":"object","properties":{{{props}}}}}"#);
        let dschema = w
            .add_schema("sph.Diagnostics", "jsonschema", ds.as_bytes())
            .map_err(to_io)?;
        let diagnostics = w
            .add_channel(dschema, "/diagnostics", "json", &BTreeMap::new())
            .map_err(to_io)?;
        w.flush().map_err(to_io)?;
        Ok(McapFile {
            w,
            particles,
            diagnostics,
        })
    }
}

/// Name of the MCAP metadata record that holds the time origin.
pub const TIME_METADATA: &str = "sph.time";

/// The longest wall time between two closed chunks.
const FLUSH_EVERY: Duration = Duration::from_secs(1);

impl RunOutputs {
    /// Creates `dir/run.mcap`, `dir/series.csv` and the line probes' files
    /// `dir/probes/NAME.csv` of `layout`.
    pub fn create(dir: &Path, layout: &ProbeLayout) -> io::Result<Self> {
        std::fs::create_dir_all(dir)?;
        let mcap = McapFile::create(&dir.join("run.mcap"), &layout.columns)?;
        let series = SeriesWriter::create(dir, layout)?;
        Ok(Self::with(dir, mcap, series))
    }

    fn with(dir: &Path, mcap: McapFile, series: SeriesWriter) -> Self {
        RunOutputs {
            mcap: Some(mcap.w),
            particles: mcap.particles,
            diagnostics: mcap.diagnostics,
            seq: 0,
            series,
            snapshots: 0,
            on_progress: None,
            history: Vec::new(),
            flushed: Instant::now(),
            origin_ns: 0,
            dir: dir.to_path_buf(),
            source: None,
        }
    }

    /// Opens the outputs of a run in `dir` to go on from its checkpoint:
    /// `series.csv` and the line probes' files cut back to the checkpoint's rows, `run.mcap` written again
    /// with its messages up to the checkpoint (also from a file a kill cut
    /// short), and the rows read back into [`RunOutputs::history`].
    pub fn resume(dir: &Path, layout: &ProbeLayout, marks: &OutputMarks) -> io::Result<Self> {
        let bad = |m: String| io::Error::new(io::ErrorKind::InvalidData, m);
        let series = SeriesWriter::resume(dir, layout, marks.series_bytes, &marks.line_bytes)?;
        let history = crate::series::read_rows(&dir.join("series.csv"), layout.columns.len())?;
        let path = dir.join("run.mcap");
        let bytes = std::fs::read(&path)?;
        let metadata = crate::read::metadata(&bytes);
        let kept: Vec<mcap::Message> = mcap::MessageStream::new_with_options(
            &bytes,
            mcap::read::Options::IgnoreEndMagic.into(),
        )
        .map_err(|e| bad(format!("{}: {e}", path.display())))?
        .map_while(Result::ok)
        .take(marks.mcap_messages as usize)
        .collect();
        if kept.len() < marks.mcap_messages as usize {
            return Err(bad(format!(
                "{}: {} messages, the checkpoint counts {}",
                path.display(),
                kept.len(),
                marks.mcap_messages
            )));
        }
        let tmp = dir.join("run.mcap.resumed");
        let mcap = McapFile::create(&tmp, &layout.columns)?;
        let mut out = Self::with(dir, mcap, series);
        out.history = history;
        if let Some(m) = metadata.iter().find(|m| m.name == TIME_METADATA) {
            out.anchor_at(crate::read::origin_of(std::slice::from_ref(m)))?;
        }
        for m in &kept {
            let ch = if m.channel.topic == "/particles" {
                out.snapshots += 1;
                out.particles
            } else {
                out.diagnostics
            };
            out.seq = m.sequence;
            out.write_at(ch, m.log_time, &m.data)?;
        }
        out.mcap
            .as_mut()
            .map_or(Ok(()), |w| w.flush().map_err(to_io))?;
        std::fs::rename(&tmp, &path)?;
        Ok(out)
    }

    /// Puts simulated time 0 at the log time `origin_ns` (nanoseconds since the
    /// UNIX epoch: the run's wall-clock start, so that Foxglove shows the run's
    /// date rather than 1970), recorded in the metadata record `sph.time`
    /// (`origin_ns`) that [`crate::read_run`] subtracts. Call before the first
    /// message; without it the log time is the simulated time.
    pub fn anchor_at(&mut self, origin_ns: u64) -> io::Result<()> {
        let w = self
            .mcap
            .as_mut()
            .ok_or_else(|| io::Error::other("run.mcap already finished"))?;
        let metadata = BTreeMap::from([
            ("origin_ns".to_string(), origin_ns.to_string()),
            (
                "meaning".to_string(),
                "log_time = origin_ns + simulated time in ns".to_string(),
            ),
        ]);
        w.write_metadata(&mcap::records::Metadata {
            name: TIME_METADATA.into(),
            metadata,
        })
        .map_err(to_io)?;
        self.origin_ns = origin_ns;
        Ok(())
    }

    fn write(&mut self, channel: u16, t: f64, data: &[u8]) -> io::Result<()> {
        let ns = self.origin_ns + (t.max(0.0) * 1e9).round() as u64;
        self.write_at(channel, ns, data)
    }

    fn write_at(&mut self, channel: u16, ns: u64, data: &[u8]) -> io::Result<()> {
        let w = self
            .mcap
            .as_mut()
            .ok_or_else(|| io::Error::other("run.mcap already finished"))?;
        w.write_to_known_channel(
            &mcap::records::MessageHeader {
                channel_id: channel,
                sequence: self.seq,
                log_time: ns,
                publish_time: ns,
            },
            data,
        )
        .map_err(to_io)?;
        self.seq += 1;
        // Close the chunk so that the file is readable up to here after a kill.
        if channel == self.particles || self.flushed.elapsed() >= FLUSH_EVERY {
            w.flush().map_err(to_io)?;
            self.flushed = Instant::now();
        }
        Ok(())
    }

    /// Writes `checkpoint.bin` with the outputs' marks, after closing the MCAP
    /// chunk so that every message it counts is on disk.
    fn write_checkpoint(&mut self, ck: &Checkpoint) -> io::Result<()> {
        if let Some(w) = self.mcap.as_mut() {
            w.flush().map_err(to_io)?;
            self.flushed = Instant::now();
        }
        let (series_bytes, line_bytes) = self.series.bytes()?;
        let marks = OutputMarks {
            series_bytes,
            mcap_messages: self.seq,
            snapshots: self.snapshots,
            line_bytes,
        };
        let source = self.source.clone().unwrap_or_default();
        crate::checkpoint::write(&self.dir.join(FILE_NAME), ck, &source, &marks)
    }

    /// Writes the MCAP summary and closes the files.
    pub fn finish(&mut self) -> io::Result<()> {
        if let Some(mut w) = self.mcap.take() {
            w.finish().map_err(to_io)?;
        }
        self.series.flush()
    }
}

impl<D: Dim> Observer<D> for RunOutputs {
    fn diagnostics(&mut self, d: &Diagnostics) -> io::Result<()> {
        self.series.row(d)?;
        self.history
            .push((d.time, d.probes.iter().map(|(_, v)| *v).collect()));
        let mut m = serde_json::Map::new();
        m.insert("time".into(), d.time.into());
        m.insert("dt".into(), d.dt.into());
        m.insert("kinetic_energy".into(), d.kinetic_energy.into());
        m.insert("potential_energy".into(), d.potential_energy.into());
        m.insert("mass".into(), d.mass.into());
        for (k, v) in &d.probes {
            m.insert(k.clone(), serde_json::Value::from(*v));
        }
        m.insert("lost_particles".into(), d.lost.particles.into());
        m.insert("lost_mass".into(), d.lost.mass.into());
        m.insert("lost_energy".into(), d.lost.energy.into());
        let bytes = serde_json::to_vec(&m).map_err(io::Error::other)?;
        let ch = self.diagnostics;
        self.write(ch, d.time, &bytes)
    }

    fn snapshot(&mut self, t: f64, s: &Snapshot<'_, D>) -> io::Result<()> {
        let mut pc = PointCloud::from_snapshot(t, s);
        pc.timestamp =
            crate::point_cloud::stamp_ns(self.origin_ns + (t.max(0.0) * 1e9).round() as u64);
        let bytes = serde_json::to_vec(&pc).map_err(io::Error::other)?;
        let ch = self.particles;
        self.snapshots += 1;
        self.write(ch, t, &bytes)
    }

    fn progress(&mut self, t: f64, steps: usize) {
        if let Some(f) = self.on_progress.as_mut() {
            f(t, steps);
        }
    }

    fn checkpoint(&mut self, ck: &Checkpoint) -> io::Result<()> {
        self.write_checkpoint(ck)
    }
}
