//! One error enum per operation: writing a recording, reading one.

/// Why writing to a recording failed.
///
/// After an error the underlying [`mcap::Writer`] refuses further writes (it cannot know how much
/// of a record reached the output), so treat the recorder as dead and keep what was flushed.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The output file could not be created or flushed.
    #[error("I/O error on the recording output: {0}")]
    Io(#[from] std::io::Error),
    /// The MCAP writer failed (I/O underneath, too many channels, a write after a failure).
    #[error("MCAP writer error: {0}")]
    Mcap(#[from] mcap::McapError),
    /// A message could not be serialized to JSON (for example a map with non-string keys).
    #[error("cannot serialize the message for topic `{topic}` to JSON: {source}")]
    Serialize {
        /// The topic being written.
        topic: String,
        /// What serde_json reported.
        source: serde_json::Error,
    },
    /// A topic was first registered with one schema or encoding and then written with another:
    /// one MCAP channel has exactly one schema, so this is a caller bug.
    #[error(
        "topic `{topic}` was registered as {registered} and is now written as {requested}; \
         use one schema per topic"
    )]
    TopicConflict {
        /// The topic.
        topic: String,
        /// Schema name / encoding it was registered with.
        registered: String,
        /// Schema name / encoding of the rejected write.
        requested: String,
    },
}

/// Why a recording could not be read at all.
///
/// A file that is readable up to some point (cut short by a crash, or damaged later on) is not
/// an error: [`crate::read_all`] returns what it could read with
/// [`ReadOutcome::truncated`](crate::ReadOutcome::truncated) set.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file could not be opened or read.
    #[error("cannot read the recording: {0}")]
    Io(#[from] std::io::Error),
    /// The bytes do not start with the MCAP magic: this is not an MCAP file.
    #[error("not an MCAP file (bad magic at the start)")]
    NotMcap,
    /// The summary section at the end of a complete file is damaged.
    #[error("damaged MCAP summary: {0}")]
    Summary(#[source] mcap::McapError),
}
