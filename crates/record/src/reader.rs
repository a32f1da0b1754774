//! Reading a recording back, whole or cut short.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufReader, Cursor, Read, Seek, SeekFrom};
use std::path::Path;

use mcap::io::MessageReader;
use mcap::sans_io::LinearReaderOptions;
use mcap::{MAGIC, Summary};
use serde::de::DeserializeOwned;

use crate::ReadError;

/// One message read back from a recording.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RecordedMessage {
    /// The channel's topic.
    pub topic: String,
    /// Log time (sim time) in nanoseconds.
    pub log_time_ns: u64,
    /// The channel's message encoding (`json`, or [`crate::RAW_ENCODING`] for raw datagrams).
    pub encoding: String,
    /// The channel's schema name, `None` for schema-less (raw) channels.
    pub schema_name: Option<String>,
    /// Per-channel sequence number, counting from 0.
    pub sequence: u32,
    /// The message bytes exactly as written.
    pub data: Vec<u8>,
}

impl RecordedMessage {
    /// Decodes a JSON message into `T`.
    pub fn json<T: DeserializeOwned>(&self) -> Result<T, serde_json::Error> {
        serde_json::from_slice(&self.data)
    }
}

/// What [`read_all`] could read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReadOutcome {
    /// Every message up to the end of the file, or up to the last complete chunk, in file order.
    pub messages: Vec<RecordedMessage>,
    /// The file did not end with a complete summary and footer: cut short (a crash, a kill,
    /// a full disk) or damaged after the last message returned.
    pub truncated: bool,
    /// Why reading stopped early, when `truncated` (the MCAP reader's message).
    pub stop_reason: Option<String>,
}

/// Reads every message of an MCAP recording held in memory.
///
/// A file cut short anywhere (by a crash or SIGKILL) returns the messages of every chunk that
/// is complete, with `truncated` set; so does a file damaged after some point: each chunk's CRC
/// is checked before any of its messages is returned, and the first bad chunk ends the reading.
/// Only bytes that are not MCAP at all are an error.
pub fn read_all(bytes: &[u8]) -> Result<ReadOutcome, ReadError> {
    check_magic(bytes)?;
    let sane = crate::sane::sane_prefix(bytes);
    let mut outcome = read_stream(Cursor::new(&bytes[..sane]));
    if sane < bytes.len() && outcome.stop_reason.is_none() {
        outcome.truncated = true;
        outcome.stop_reason = Some(format!(
            "the record at byte {sane} is cut short or has a length past its end"
        ));
    }
    Ok(outcome)
}

/// Reads every message of the recording at `path` (see [`read_all`]; the file is read whole,
/// so its records' lengths are checked before they are parsed).
pub fn read_file(path: &Path) -> Result<ReadOutcome, ReadError> {
    let mut file = File::open(path)?;
    let mut head = Vec::with_capacity(MAGIC.len());
    (&mut file)
        .take(MAGIC.len() as u64)
        .read_to_end(&mut head)?;
    check_magic(&head)?;
    file.seek(SeekFrom::Start(0))?;
    let mut bytes = Vec::new();
    BufReader::new(file).read_to_end(&mut bytes)?;
    read_all(&bytes)
}

/// `Err(NotMcap)` unless `bytes` starts with the MCAP magic, or is a prefix of it (a file
/// killed before its magic was complete is an empty recording, not garbage).
fn check_magic(bytes: &[u8]) -> Result<(), ReadError> {
    let n = bytes.len().min(MAGIC.len());
    if bytes[..n] == MAGIC[..n] {
        Ok(())
    } else {
        Err(ReadError::NotMcap)
    }
}

/// The largest record or chunk (compressed or not) the reader accepts: far above the chunks we
/// write (`chunk_size` plus one message), and a bound on what a damaged length field can make
/// the reader allocate (a chunk cut off mid-write has the placeholder length `u64::MAX`).
pub const MAX_RECORD_BYTES: usize = 256 * 1024 * 1024;

/// Reads messages until the end or the first error.
fn read_stream<R: Read>(source: R) -> ReadOutcome {
    let options = LinearReaderOptions::default()
        .with_prevalidate_chunk_crcs(true)
        .with_record_length_limit(MAX_RECORD_BYTES);
    let mut messages = Vec::new();
    let mut stop_reason = None;
    for item in MessageReader::new_with_options(source, options) {
        match item {
            Ok(m) => messages.push(RecordedMessage {
                topic: m.channel.topic.clone(),
                log_time_ns: m.log_time,
                encoding: m.channel.message_encoding.clone(),
                schema_name: m.channel.schema.as_ref().map(|s| s.name.clone()),
                sequence: m.sequence,
                data: m.data.into_owned(),
            }),
            Err(e) => {
                stop_reason = Some(e.to_string());
                break;
            }
        }
    }
    ReadOutcome {
        messages,
        truncated: stop_reason.is_some(),
        stop_reason,
    }
}

/// Messages per topic.
pub fn topic_counts(messages: &[RecordedMessage]) -> BTreeMap<String, u64> {
    let mut counts = BTreeMap::new();
    for m in messages {
        *counts.entry(m.topic.clone()).or_insert(0) += 1;
    }
    counts
}

/// Message counts per topic from the summary section (the statistics record) of a complete
/// recording, without reading the messages. `None` if the file has no summary (cut short, or
/// written without one).
pub fn summary_counts(bytes: &[u8]) -> Result<Option<BTreeMap<String, u64>>, ReadError> {
    if !bytes.starts_with(MAGIC) {
        return Err(ReadError::NotMcap);
    }
    if bytes.len() < 2 * MAGIC.len()
        || !bytes.ends_with(MAGIC)
        || crate::sane::sane_prefix(bytes) < bytes.len()
        || !crate::sane::summary_is_sane(bytes)
    {
        return Ok(None);
    }
    let Some(summary) = Summary::read(bytes).map_err(ReadError::Summary)? else {
        return Ok(None);
    };
    let Some(stats) = summary.stats else {
        return Ok(None);
    };
    let mut counts = BTreeMap::new();
    for (channel_id, n) in &stats.channel_message_counts {
        let topic = match summary.channels.get(channel_id) {
            Some(c) => c.topic.clone(),
            None => format!("<channel {channel_id}>"),
        };
        *counts.entry(topic).or_insert(0) += n;
    }
    Ok(Some(counts))
}

/// The metadata records of a recording (name, entries), in file order; a recording cut short
/// gives those before the cut.
pub fn read_metadata(bytes: &[u8]) -> Vec<(String, BTreeMap<String, String>)> {
    let sane = &bytes[..crate::sane::sane_prefix(bytes)];
    let Ok(reader) = mcap::read::LinearReader::new_with_options(
        sane,
        mcap::read::Options::IgnoreEndMagic.into(),
    ) else {
        return Vec::new();
    };
    reader
        .map_while(Result::ok)
        .filter_map(|r| match r {
            mcap::records::Record::Metadata(m) => Some((m.name, m.metadata)),
            _ => None,
        })
        .collect()
}
