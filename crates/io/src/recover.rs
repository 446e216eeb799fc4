//! Rebuilding the summary section of a `run.mcap` cut short by a hard kill.
//!
//! A run writes its MCAP in closed chunks (one per snapshot, and one per second of
//! wall time for the diagnostics between them) and adds the summary section —
//! the index the seeking readers start from — when it ends. A run killed outright
//! leaves every closed chunk intact and no summary; [`recover`] reads the complete
//! chunks, writes them again into a complete file with its summary, and puts that
//! file in place of the cut one.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

/// What [`recover`] found and did.
#[derive(Clone, Debug, PartialEq)]
pub struct Recovered {
    /// The file already had its summary section: nothing was written.
    pub was_complete: bool,
    /// Messages kept.
    pub messages: usize,
    /// `/particles` snapshots among them.
    pub snapshots: usize,
    /// Log time of the last message kept, seconds.
    pub t_last: f64,
}

/// Rebuilds `path` (a `run.mcap`) with its summary section when it has none.
pub fn recover(path: &Path) -> Result<Recovered, String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let bytes = std::fs::read(path).map_err(|e| err(&e))?;
    if !bytes.starts_with(mcap::MAGIC) {
        return Err(err(&"not an MCAP file (no MCAP magic bytes at its start)"));
    }
    let complete =
        bytes.ends_with(mcap::MAGIC) && matches!(mcap::Summary::read(&bytes), Ok(Some(_)));
    let opts = mcap::read::Options::IgnoreEndMagic.into();
    let stream = mcap::MessageStream::new_with_options(&bytes, opts).map_err(|e| err(&e))?;
    let mut kept = Vec::new();
    for m in stream {
        match m {
            Ok(m) => kept.push(m),
            Err(_) => break,
        }
    }
    let metadata = crate::read::metadata(&bytes);
    let mut found = Recovered {
        was_complete: complete,
        messages: kept.len(),
        snapshots: kept
            .iter()
            .filter(|m| m.channel.topic == "/particles")
            .count(),
        t_last: kept.last().map_or(0.0, |m| {
            m.log_time.saturating_sub(crate::read::origin_of(&metadata)) as f64 / 1e9
        }),
    };
    if complete {
        return Ok(found);
    }
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".recovered");
    let tmp = std::path::PathBuf::from(tmp);
    let file = BufWriter::new(File::create(&tmp).map_err(|e| err(&e))?);
    let mut w = mcap::WriteOptions::new()
        .compression(Some(mcap::Compression::Zstd))
        .profile("")
        .create(file)
        .map_err(|e| err(&e))?;
    for m in &metadata {
        w.write_metadata(m).map_err(|e| err(&e))?;
    }
    // Source channel id -> new channel id.
    let mut channels: BTreeMap<u16, u16> = BTreeMap::new();
    for m in &kept {
        let id = match channels.get(&m.channel.id) {
            Some(id) => *id,
            None => {
                let schema = match &m.channel.schema {
                    Some(s) => w
                        .add_schema(&s.name, &s.encoding, &s.data)
                        .map_err(|e| err(&e))?,
                    None => 0,
                };
                let id = w
                    .add_channel(
                        schema,
                        &m.channel.topic,
                        &m.channel.message_encoding,
                        &m.channel.metadata,
                    )
                    .map_err(|e| err(&e))?;
                channels.insert(m.channel.id, id);
                id
            }
        };
        w.write_to_known_channel(
            &mcap::records::MessageHeader {
                channel_id: id,
                sequence: m.sequence,
                log_time: m.log_time,
                publish_time: m.publish_time,
            },
            &m.data,
        )
        .map_err(|e| err(&e))?;
    }
    w.finish().map_err(|e| err(&e))?;
    drop(w);
    std::fs::rename(&tmp, path).map_err(|e| err(&e))?;
    found.was_complete = false;
    Ok(found)
}
