//! `checkpoint.bin`: the whole state of a run between two steps
//! ([`sph_solver::Checkpoint`]), what it was started from (scene and scheme
//! texts) and how far its outputs had got, so that `sph run --restart DIR`
//! goes on into the same outputs.
//!
//! Layout (little-endian):
//!
//! | bytes | what |
//! |---|---|
//! | 8 | magic `SPHCKPT\n` |
//! | 4 | format version (u32, [`VERSION`]) |
//! | 8 | header length H (u64) |
//! | H | header: JSON — `meta`, `source`, `outputs` and `columns` (name, type, entries of each array, in file order) |
//! | … | the arrays, one after the other (f64, u32 or u8 entries) |
//! | 4 | CRC-32 of everything before it |
//!
//! The file is written beside its place and renamed over it, so a reader sees
//! the previous checkpoint or the new one, never a half-written file.

use serde::{Deserialize, Serialize};
use sph_solver::{Checkpoint, CheckpointMeta, Column};
use std::io::{BufWriter, Write};
use std::path::Path;

/// The file name in a run's output folder.
pub const FILE_NAME: &str = "checkpoint.bin";

/// Format version written and read.
pub const VERSION: u32 = 1;

const MAGIC: &[u8; 8] = b"SPHCKPT\n";

/// What a run was started from, enough to build it again.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunSource {
    /// The scene file as given.
    pub scene_file: String,
    /// Its text after the `--set` overrides.
    pub scene_text: String,
    /// The scheme's file (or `schemes/NAME.ron` of a preset).
    pub scheme_file: String,
    /// Its text after the overrides.
    pub scheme_text: String,
}

/// How far the outputs had got at the checkpoint.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct OutputMarks {
    /// Bytes of `series.csv`.
    pub series_bytes: u64,
    /// Messages in `run.mcap`.
    pub mcap_messages: u32,
    /// `/particles` snapshots among them.
    pub snapshots: usize,
    /// Bytes of each line probe's `probes/NAME.csv`, in the scene's order.
    #[serde(default)]
    pub line_bytes: Vec<u64>,
}

#[derive(Serialize, Deserialize)]
struct ColumnInfo {
    name: String,
    #[serde(rename = "type")]
    ty: String,
    entries: usize,
}

#[derive(Serialize, Deserialize)]
struct Header {
    meta: CheckpointMeta,
    source: RunSource,
    outputs: OutputMarks,
    columns: Vec<ColumnInfo>,
}

/// A checkpoint as read back.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckpointFile {
    /// The run's state.
    pub checkpoint: Checkpoint,
    /// What the run was started from.
    pub source: RunSource,
    /// How far its outputs had got.
    pub outputs: OutputMarks,
}

/// Passes every byte written on, adding it to a CRC-32.
struct Crc<W: Write> {
    w: W,
    crc: crc32fast::Hasher,
}

impl<W: Write> Write for Crc<W> {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        let n = self.w.write(b)?;
        self.crc.update(&b[..n]);
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.w.flush()
    }
}

fn column_bytes(c: &Column, w: &mut impl Write) -> std::io::Result<()> {
    match c {
        Column::F64(v) => v.iter().try_for_each(|x| w.write_all(&x.to_le_bytes())),
        Column::U32(v) => v.iter().try_for_each(|x| w.write_all(&x.to_le_bytes())),
        Column::U8(v) => w.write_all(v),
    }
}

/// Writes `path` (atomically: beside it, synced, then renamed over it).
pub fn write(
    path: &Path,
    ck: &Checkpoint,
    source: &RunSource,
    outputs: &OutputMarks,
) -> std::io::Result<()> {
    let header = Header {
        meta: ck.meta.clone(),
        source: source.clone(),
        outputs: outputs.clone(),
        columns: ck
            .columns
            .iter()
            .map(|(name, c)| ColumnInfo {
                name: name.clone(),
                ty: c.type_name().into(),
                entries: c.len(),
            })
            .collect(),
    };
    let json = serde_json::to_vec(&header).map_err(std::io::Error::other)?;
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = std::path::PathBuf::from(tmp);
    let file = std::fs::File::create(&tmp)?;
    let mut w = Crc {
        w: BufWriter::with_capacity(1 << 20, file),
        crc: crc32fast::Hasher::new(),
    };
    w.write_all(MAGIC)?;
    w.write_all(&VERSION.to_le_bytes())?;
    w.write_all(&(json.len() as u64).to_le_bytes())?;
    w.write_all(&json)?;
    for (_, c) in &ck.columns {
        column_bytes(c, &mut w)?;
    }
    let crc = w.crc.clone().finalize();
    let mut inner = w.w;
    inner.write_all(&crc.to_le_bytes())?;
    let file = inner.into_inner().map_err(|e| e.into_error())?;
    file.sync_data()?;
    drop(file);
    std::fs::rename(&tmp, path)
}

/// Reads `path`, checking its magic, version, length and checksum.
pub fn read(path: &Path) -> Result<CheckpointFile, String> {
    let err = |m: String| format!("{}: {m}", path.display());
    let bytes = std::fs::read(path).map_err(|e| err(e.to_string()))?;
    if bytes.len() < 24 || &bytes[..8] != MAGIC {
        return Err(err(
            "not a checkpoint (no `SPHCKPT` magic bytes at its start)".into(),
        ));
    }
    let u32_at = |k: usize| u32::from_le_bytes(bytes[k..k + 4].try_into().expect("4 bytes"));
    let version = u32_at(8);
    if version != VERSION {
        return Err(err(format!(
            "checkpoint format version {version}; this build reads version {VERSION}"
        )));
    }
    let body = bytes.len() - 4;
    let stored = u32_at(body);
    let crc = crc32fast::hash(&bytes[..body]);
    let h_len = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes")) as usize;
    let header: Header = (20usize.checked_add(h_len).filter(|e| *e <= body))
        .and_then(|e| serde_json::from_slice(&bytes[20..e]).ok())
        .ok_or_else(|| {
            err("truncated or corrupted: its header cannot be read (run it again from an earlier checkpoint or from the start)".into())
        })?;
    let mut at = 20 + h_len;
    let mut columns = Vec::with_capacity(header.columns.len());
    for c in &header.columns {
        let size = match c.ty.as_str() {
            "f64" => 8,
            "u32" => 4,
            "u8" => 1,
            t => return Err(err(format!("column `{}` of unknown type `{t}`", c.name))),
        };
        let end = c
            .entries
            .checked_mul(size)
            .and_then(|n| n.checked_add(at))
            .filter(|e| *e <= body)
            .ok_or_else(|| {
                err(format!(
                    "truncated: {} bytes, column `{}` ends past them",
                    bytes.len(),
                    c.name
                ))
            })?;
        let raw = &bytes[at..end];
        let col = match size {
            8 => Column::F64(
                raw.chunks_exact(8)
                    .map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes")))
                    .collect(),
            ),
            4 => Column::U32(
                raw.chunks_exact(4)
                    .map(|b| u32::from_le_bytes(b.try_into().expect("4 bytes")))
                    .collect(),
            ),
            _ => Column::U8(raw.to_vec()),
        };
        columns.push((c.name.clone(), col));
        at = end;
    }
    if at != body {
        return Err(err(format!(
            "truncated or corrupted: {} bytes, its header accounts for {}",
            bytes.len(),
            at + 4
        )));
    }
    if crc != stored {
        return Err(err(format!(
            "corrupted: checksum {crc:08x} of its contents, {stored:08x} stored"
        )));
    }
    Ok(CheckpointFile {
        checkpoint: Checkpoint {
            meta: header.meta,
            columns,
        },
        source: header.source,
        outputs: header.outputs,
    })
}
