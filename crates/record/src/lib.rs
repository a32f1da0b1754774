//! MCAP recording and reading for swarm-hil runs.
//!
//! One MCAP file per run; log time is sim time in nanoseconds. Decoded messages are `json`
//! with `jsonschema` schemas, so Foxglove and the official MCAP readers open them without
//! plugins; the exact datagram bytes go to schema-less raw channels (encoding
//! [`RAW_ENCODING`]) so replay is byte-faithful. `/tf` and `/scene` carry Foxglove's
//! `FrameTransforms` and `SceneUpdate` for the 3-D panel (see [`foxglove`]).
//!
//! Chunks are closed by size, every `flush_every_ms_of_log_time` and on
//! [`Recorder::flush_chunk`]; a file cut short by a crash reads up to its last complete chunk.
//! The crate knows none of the swarm's message types: anything `serde::Serialize` is recorded.
//!
//! ```
//! use record::{JsonSchema, Recorder, RecorderConfig, read_all, topics};
//!
//! #[derive(serde::Serialize)]
//! struct State { position: [f64; 3] }
//!
//! let mut rec = Recorder::new(std::io::Cursor::new(Vec::new()), RecorderConfig::default())?;
//! let topic = topics::plant_state(113);
//! rec.write_json(&topic, "swarm.PlantState", &JsonSchema::ANY_OBJECT, 1_000, &State { position: [0.0; 3] })?;
//! rec.write_raw(topics::NET_RAW, 1_000, &[0xAB, 0xCD])?;
//! let bytes = rec.finish()?.into_inner();
//!
//! let read = read_all(&bytes)?;
//! assert!(!read.truncated);
//! assert_eq!(read.messages.len(), 2);
//! assert_eq!(read.messages[1].data, [0xAB, 0xCD]);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod error;
pub mod foxglove;
pub mod fuzzing;
mod reader;
mod sane;
mod schema;
pub mod topics;
mod writer;

pub use error::{ReadError, RecordError};
pub use mcap::write::NoSeek;
pub use reader::{
    MAX_RECORD_BYTES, ReadOutcome, RecordedMessage, read_all, read_file, read_metadata,
    summary_counts, topic_counts,
};
pub use schema::{JsonSchema, schema_for};
pub use schemars;
pub use writer::{Recorder, RecorderConfig, create_file};

/// Message encoding of the decoded channels (MCAP well-known encoding).
pub const JSON_ENCODING: &str = "json";
/// Schema encoding of their schemas (MCAP well-known encoding).
pub const JSONSCHEMA_ENCODING: &str = "jsonschema";
/// Message encoding of the raw datagram channels: the swarm-hil wire format, version 1. The
/// channels have no schema (schema id 0), which the MCAP spec allows for custom encodings.
pub const RAW_ENCODING: &str = "swarm-hil/v1";
