//! Reading `run.mcap` back (also a file cut short by an interruption).

use crate::point_cloud::PointCloud;
use std::path::Path;

/// One decoded particle snapshot.
#[derive(Clone, Debug)]
pub struct SnapshotData {
    /// Simulated time.
    pub t: f64,
    /// Columns by field name.
    pub columns: Vec<(String, Vec<f64>)>,
}

impl SnapshotData {
    /// A column by name.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, c)| c.as_slice())
    }
    /// Number of points.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, |c| c.1.len())
    }
    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The decoded contents of a run file.
#[derive(Clone, Debug, Default)]
pub struct RunRecording {
    /// Particle snapshots in time order.
    pub snapshots: Vec<SnapshotData>,
    /// Diagnostics messages as JSON objects.
    pub diagnostics: Vec<serde_json::Value>,
    /// Set when the file ended early (no summary, or a cut record); what came before is kept.
    pub truncated: Option<String>,
}

/// Reads every message of `run.mcap`; a truncated tail is reported, not fatal.
pub fn read_run(path: &Path) -> Result<RunRecording, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    if !bytes.starts_with(mcap::MAGIC) {
        return Err(format!(
            "{}: not an MCAP file (it does not start with the MCAP magic bytes); expected the run.mcap of a run",
            path.display()
        ));
    }
    let origin = time_origin(&bytes);
    let opts = mcap::read::Options::IgnoreEndMagic.into();
    let stream = mcap::MessageStream::new_with_options(&bytes, opts)
        .map_err(|e| format!("{}: not an MCAP file: {e}", path.display()))?;
    let mut rec = RunRecording::default();
    for m in stream {
        let m = match m {
            Ok(m) => m,
            Err(e) => {
                rec.truncated = Some(e.to_string());
                break;
            }
        };
        // Division (correctly rounded) keeps 0.05 s as 0.05, not 0.05000000000000001.
        let t = m.log_time.saturating_sub(origin) as f64 / 1e9;
        match m.channel.topic.as_str() {
            "/particles" => {
                let pc: PointCloud = serde_json::from_slice(&m.data)
                    .map_err(|e| format!("/particles at t = {t}: {e}"))?;
                rec.snapshots.push(SnapshotData {
                    t,
                    columns: pc.columns()?,
                });
            }
            "/diagnostics" => {
                rec.diagnostics.push(
                    serde_json::from_slice(&m.data)
                        .map_err(|e| format!("/diagnostics at t = {t}: {e}"))?,
                );
            }
            _ => {}
        }
    }
    Ok(rec)
}

/// The metadata records of a run file (the top-level records before a cut, for a
/// file cut short).
pub fn metadata(bytes: &[u8]) -> Vec<mcap::records::Metadata> {
    let opts = mcap::read::Options::IgnoreEndMagic.into();
    let Ok(reader) = mcap::read::LinearReader::new_with_options(bytes, opts) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for r in reader {
        match r {
            Ok(mcap::records::Record::Metadata(m)) => out.push(m),
            Ok(_) => {}
            Err(_) => break,
        }
    }
    out
}

/// Log time of simulated time 0 (the `sph.time` metadata; 0 without it).
pub fn time_origin(bytes: &[u8]) -> u64 {
    origin_of(&metadata(bytes))
}

/// Log time of simulated time 0 from a file's metadata records.
pub fn origin_of(metadata: &[mcap::records::Metadata]) -> u64 {
    metadata
        .iter()
        .find(|m| m.name == crate::mcap_out::TIME_METADATA)
        .and_then(|m| m.metadata.get("origin_ns"))
        .and_then(|v| v.parse().ok())
        .unwrap_or(0)
}
