//! The recorder: one MCAP file per run, chunked and flushed as it goes.

use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::Path;

use mcap::records::MessageHeader;
use mcap::write::NoSeek;
use mcap::{Compression, WriteOptions, Writer};
use serde::Serialize;

use crate::foxglove::{self, Obstacle};
use crate::{JSON_ENCODING, JSONSCHEMA_ENCODING, JsonSchema, RAW_ENCODING, RecordError};

/// How the recorder cuts and compresses chunks.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RecorderConfig {
    /// Target uncompressed chunk size in bytes: a chunk is closed once it grows past this.
    pub chunk_size: u64,
    /// Compress chunks with zstd.
    pub compression: bool,
    /// Also close the chunk (and flush the output) whenever log time has advanced this many
    /// milliseconds since the last flush, so a crash loses at most that much sim time.
    /// `None`: chunks are closed by size and by [`Recorder::flush_chunk`] only.
    pub flush_every_ms_of_log_time: Option<u64>,
}

impl Default for RecorderConfig {
    /// 256 KiB zstd chunks, flushed at least every second of log time.
    fn default() -> Self {
        Self {
            chunk_size: 256 * 1024,
            compression: true,
            flush_every_ms_of_log_time: Some(1000),
        }
    }
}

impl RecorderConfig {
    fn write_options(&self) -> WriteOptions {
        let compression = self.compression.then_some(Compression::Zstd);
        WriteOptions::new()
            .compression(compression)
            .chunk_size(Some(self.chunk_size))
            // Single-threaded zstd: no worker threads, and the same bytes on every machine
            // (`hil sim` compares recordings byte for byte).
            .compression_threads(0)
    }
}

/// One registered channel.
#[derive(Debug)]
struct ChannelEntry {
    id: u16,
    next_sequence: u32,
    /// Compared on each write to catch a topic reused with another schema or encoding.
    schema_name: String,
    message_encoding: String,
}

/// Writes one MCAP recording.
///
/// Channels are created on the first message of each topic. Messages are written in the order
/// given; MCAP allows log times out of order, and readers that need order sort by log time.
/// The summary (per-channel counts, chunk index) is written by [`Recorder::finish`]; without
/// it the file still reads up to its last complete chunk (see [`crate::read_all`]).
///
/// Dropping a recorder without `finish` still writes the summary (the `mcap` writer does it on
/// drop), but silently ignores errors: call `finish`.
pub struct Recorder<W: Write + Seek> {
    writer: Writer<W>,
    channels: HashMap<String, ChannelEntry>,
    counts: BTreeMap<String, u64>,
    flush_interval_ns: Option<u64>,
    /// Log time of the last flush (or of the first message), for `flush_every_ms_of_log_time`.
    last_flush_ns: Option<u64>,
    /// Reused serialization buffer: one allocation for the whole run.
    json_buf: Vec<u8>,
}

impl<W: Write + Seek> Recorder<W> {
    /// Starts a recording on `writer` (writes the MCAP magic and header).
    pub fn new(writer: W, config: RecorderConfig) -> Result<Self, RecordError> {
        Self::with_options(writer, &config, config.write_options())
    }

    fn with_options(
        writer: W,
        config: &RecorderConfig,
        options: WriteOptions,
    ) -> Result<Self, RecordError> {
        Ok(Self {
            writer: Writer::with_options(writer, options)?,
            channels: HashMap::new(),
            counts: BTreeMap::new(),
            flush_interval_ns: config
                .flush_every_ms_of_log_time
                .map(|ms| ms.saturating_mul(1_000_000)),
            last_flush_ns: None,
            json_buf: Vec::with_capacity(1024),
        })
    }

    /// Writes an MCAP metadata record `name` (e.g. the build that made the recording; `mcap
    /// info` and [`crate::read_metadata`] show it).
    pub fn write_metadata(
        &mut self,
        name: &str,
        entries: BTreeMap<String, String>,
    ) -> Result<(), RecordError> {
        let metadata = mcap::records::Metadata {
            name: name.to_owned(),
            metadata: entries,
        };
        Ok(self.writer.write_metadata(&metadata)?)
    }

    /// Writes `msg` as JSON on `topic`, with schema `schema_name` (encoding `jsonschema`).
    ///
    /// The schema and channel are registered on the first use of the topic; later calls must
    /// give the same `schema_name` ([`RecordError::TopicConflict`] otherwise; the schema text
    /// is not compared again, for speed).
    pub fn write_json<T: Serialize + ?Sized>(
        &mut self,
        topic: &str,
        schema_name: &str,
        schema: &JsonSchema,
        log_time_ns: u64,
        msg: &T,
    ) -> Result<(), RecordError> {
        let mut buf = std::mem::take(&mut self.json_buf);
        buf.clear();
        let serialized = serde_json::to_writer(&mut buf, msg);
        let result = match serialized {
            Ok(()) => self
                .channel_id(topic, schema_name, JSON_ENCODING, || Some(schema.as_str()))
                .and_then(|id| self.write_message(topic, id, log_time_ns, &buf)),
            Err(source) => Err(RecordError::Serialize {
                topic: topic.to_owned(),
                source,
            }),
        };
        self.json_buf = buf;
        result
    }

    /// Writes `bytes` unchanged on `topic`, a schema-less channel with message encoding
    /// [`RAW_ENCODING`]: the exact datagram, for byte-faithful replay.
    pub fn write_raw(
        &mut self,
        topic: &str,
        log_time_ns: u64,
        bytes: &[u8],
    ) -> Result<(), RecordError> {
        self.write_raw_with_encoding(topic, RAW_ENCODING, log_time_ns, bytes)
    }

    /// Like [`Recorder::write_raw`] with another message encoding (any non-empty string; the
    /// MCAP spec allows custom encodings on channels without a schema).
    pub fn write_raw_with_encoding(
        &mut self,
        topic: &str,
        message_encoding: &str,
        log_time_ns: u64,
        bytes: &[u8],
    ) -> Result<(), RecordError> {
        let id = self.channel_id(topic, "", message_encoding, || None)?;
        self.write_message(topic, id, log_time_ns, bytes)
    }

    /// Writes a `foxglove.FrameTransforms` message on `/tf`: one frame per UAV under `world`
    /// (see [`foxglove::frame_transforms`]).
    pub fn write_frame_transforms(
        &mut self,
        t_ns: u64,
        frames: &[(String, [f64; 3])],
    ) -> Result<(), RecordError> {
        let msg = foxglove::frame_transforms(t_ns, frames);
        self.write_json(
            foxglove::TF_TOPIC,
            foxglove::FRAME_TRANSFORMS_NAME,
            &foxglove::FRAME_TRANSFORMS_SCHEMA,
            t_ns,
            &msg,
        )
    }

    /// Writes a `foxglove.SceneUpdate` message on `/scene` (see [`foxglove::scene_update`]).
    pub fn write_scene_update<I: std::fmt::Display>(
        &mut self,
        t_ns: u64,
        uavs: &[(I, [f64; 3], f64)],
        obstacles: &[Obstacle],
    ) -> Result<(), RecordError> {
        let msg = foxglove::scene_update(t_ns, uavs, obstacles);
        self.write_json(
            foxglove::SCENE_TOPIC,
            foxglove::SCENE_UPDATE_NAME,
            &foxglove::SCENE_UPDATE_SCHEMA,
            t_ns,
            &msg,
        )
    }

    /// Ends the current chunk and flushes the output, so a crash after this returns loses
    /// nothing written before it.
    pub fn flush_chunk(&mut self) -> Result<(), RecordError> {
        self.writer.flush()?;
        Ok(())
    }

    /// Messages written so far, per topic.
    pub fn counts(&self) -> &BTreeMap<String, u64> {
        &self.counts
    }

    /// Ends the last chunk, writes the summary and footer, flushes, and returns the output.
    pub fn finish(mut self) -> Result<W, RecordError> {
        self.writer.finish()?;
        let mut out = self.writer.into_inner();
        out.flush()?;
        Ok(out)
    }

    /// The channel of `topic`, registering it (and its schema) on first use.
    fn channel_id<'s>(
        &mut self,
        topic: &str,
        schema_name: &str,
        message_encoding: &str,
        schema_text: impl FnOnce() -> Option<&'s str>,
    ) -> Result<u16, RecordError> {
        if let Some(entry) = self.channels.get(topic) {
            if entry.schema_name == schema_name && entry.message_encoding == message_encoding {
                return Ok(entry.id);
            }
            return Err(RecordError::TopicConflict {
                topic: topic.to_owned(),
                registered: format!("{} ({})", entry.schema_name, entry.message_encoding),
                requested: format!("{schema_name} ({message_encoding})"),
            });
        }
        let schema_id = match schema_text() {
            Some(text) => {
                self.writer
                    .add_schema(schema_name, JSONSCHEMA_ENCODING, text.as_bytes())?
            }
            None => 0,
        };
        let id = self
            .writer
            .add_channel(schema_id, topic, message_encoding, &BTreeMap::new())?;
        self.channels.insert(
            topic.to_owned(),
            ChannelEntry {
                id,
                next_sequence: 0,
                schema_name: schema_name.to_owned(),
                message_encoding: message_encoding.to_owned(),
            },
        );
        Ok(id)
    }

    fn write_message(
        &mut self,
        topic: &str,
        channel_id: u16,
        log_time_ns: u64,
        data: &[u8],
    ) -> Result<(), RecordError> {
        let sequence = match self.channels.get_mut(topic) {
            Some(entry) => {
                let s = entry.next_sequence;
                entry.next_sequence = s.wrapping_add(1);
                s
            }
            None => 0,
        };
        let header = MessageHeader {
            channel_id,
            sequence,
            log_time: log_time_ns,
            publish_time: log_time_ns,
        };
        self.writer.write_to_known_channel(&header, data)?;
        match self.counts.get_mut(topic) {
            Some(n) => *n += 1,
            None => {
                self.counts.insert(topic.to_owned(), 1);
            }
        }
        self.maybe_flush(log_time_ns)
    }

    fn maybe_flush(&mut self, log_time_ns: u64) -> Result<(), RecordError> {
        let Some(interval) = self.flush_interval_ns else {
            return Ok(());
        };
        match self.last_flush_ns {
            None => self.last_flush_ns = Some(log_time_ns),
            Some(last) if log_time_ns.saturating_sub(last) >= interval => {
                self.last_flush_ns = Some(log_time_ns);
                self.flush_chunk()?;
            }
            Some(_) => {}
        }
        Ok(())
    }
}

impl<W: Write> Recorder<NoSeek<W>> {
    /// Starts a recording on a plain [`Write`] (a pipe, a socket): each chunk is built in memory
    /// and written whole, so the output never holds half a chunk. The result is the same MCAP.
    pub fn new_streaming(writer: W, config: RecorderConfig) -> Result<Self, RecordError> {
        let options = config.write_options().disable_seeking(true);
        Self::with_options(NoSeek::new(writer), &config, options)
    }
}

/// Creates (truncating) the file at `path` and starts a recording in it.
pub fn create_file(
    path: &Path,
    config: RecorderConfig,
) -> Result<Recorder<BufWriter<File>>, RecordError> {
    let file = File::create(path)?;
    Recorder::new(BufWriter::new(file), config)
}
