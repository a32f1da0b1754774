//! Errors of encoding, decoding and message validation.

use thiserror::Error;

/// A message that is well framed but not acceptable (checked on decode and on encode).
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum Invalid {
    /// A number is NaN or infinite.
    #[error("non-finite number in {field}")]
    NonFinite {
        /// Which field.
        field: &'static str,
    },
    /// A number is outside its documented range (e.g. a negative radius or latency).
    #[error("{field} out of range")]
    OutOfRange {
        /// Which field.
        field: &'static str,
    },
    /// A heartbeat without entries (the sender's own entry is required).
    #[error("heartbeat has no entries")]
    EmptyHeartbeat,
    /// The first heartbeat entry is not the sender's.
    #[error("heartbeat from {sender} starts with the entry of {first_entry}")]
    SenderMismatch {
        /// Envelope sender.
        sender: u32,
        /// Id of `entries[0]`.
        first_entry: u32,
    },
    /// An id appears twice in a heartbeat or a target list.
    #[error("duplicate id {id}")]
    DuplicateId {
        /// The repeated id.
        id: u32,
    },
    /// `Target::Ids` with no id.
    #[error("empty target list")]
    EmptyTarget,
    /// A polygon obstacle with fewer than 3 vertices.
    #[error("polygon with {vertices} vertices (at least 3 needed)")]
    DegeneratePolygon {
        /// Number of vertices found.
        vertices: usize,
    },
}

/// Why bytes could not be decoded into a message.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum DecodeError {
    /// The datagram does not start with [`crate::MAGIC`].
    #[error("bad magic (not a swarm-hil datagram)")]
    BadMagic,
    /// Protocol version other than [`crate::VERSION`].
    #[error("protocol version {found}, expected {}", crate::VERSION)]
    BadVersion {
        /// Version byte found.
        found: u8,
    },
    /// The datagram is longer than the limit.
    #[error("datagram of {len} bytes exceeds the limit of {max}")]
    TooBig {
        /// Datagram length.
        len: usize,
        /// Limit.
        max: usize,
    },
    /// The datagram ends before the header, body or tag it announces.
    #[error("truncated: {needed} bytes needed, {len} present")]
    Truncated {
        /// Bytes the envelope announces.
        needed: usize,
        /// Bytes present.
        len: usize,
    },
    /// Bytes after the announced end (after the body, or after the tag).
    #[error("{extra} trailing bytes")]
    TrailingBytes {
        /// How many.
        extra: usize,
    },
    /// Unknown message kind byte.
    #[error("unknown message kind {0}")]
    UnknownKind(u8),
    /// Flag bits this version does not define.
    #[error("unknown flag bits {0:#04x}")]
    UnknownFlags(u8),
    /// The body does not decode as the message of its kind.
    #[error("body does not decode: {reason}")]
    Body {
        /// The bincode error, as text.
        reason: String,
    },
    /// The body decodes but is not acceptable.
    #[error(transparent)]
    Invalid(#[from] Invalid),
}

/// Why a message could not be encoded.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum EncodeError {
    /// The message would be rejected by a receiver (encode refuses what decode refuses).
    #[error(transparent)]
    Invalid(#[from] Invalid),
    /// The datagram would exceed [`crate::MAX_DATAGRAM`].
    #[error("datagram of {len} bytes exceeds the limit of {max}")]
    TooBig {
        /// Datagram length.
        len: usize,
        /// Limit.
        max: usize,
    },
    /// A heartbeat datagram would exceed the budget given to the encoder.
    #[error("heartbeat of {len} bytes exceeds the budget of {budget} ({fit} entries fit)")]
    OverBudget {
        /// Datagram length.
        len: usize,
        /// Budget.
        budget: usize,
        /// Entries that fit in the budget.
        fit: usize,
    },
    /// bincode failed to serialize the body.
    #[error("body does not encode: {reason}")]
    Body {
        /// The bincode error, as text.
        reason: String,
    },
    /// The sender's timestamp reached `u64::MAX` and cannot increase further.
    #[error("timestamp exhausted")]
    TimestampExhausted,
}
