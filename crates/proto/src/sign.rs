//! Sending side: HMAC-SHA256 tags, and the [`Signer`] that numbers and stamps datagrams.

use hmac::{Hmac, KeyInit, Mac};
use sha2::Sha256;

use crate::envelope::{HEADER_LEN, encode_with};
use crate::error::EncodeError;
use crate::uav_to_uav::{ENTRY_WIRE_LEN, HEARTBEAT_BODY_OVERHEAD, Heartbeat};
use crate::{Key, Message};

/// Bytes of the tag: HMAC-SHA256 truncated to its first 128 bits (RFC 2104 §5 allows truncation
/// to the left half; MAVLink 2 uses 48 bits).
pub const TAG_LEN: usize = 16;

/// HMAC state keyed once, cloned per datagram (saves hashing the key blocks every time).
#[derive(Clone)]
pub(crate) struct Tagger(Hmac<Sha256>);

impl Tagger {
    pub(crate) fn new(key: &Key) -> Self {
        // HMAC pads a key shorter than the 64-byte block with zeros: doing it here lets us use
        // the infallible constructor.
        let mut block = [0u8; 64];
        block[..32].copy_from_slice(key.as_bytes());
        Tagger(<Hmac<Sha256> as KeyInit>::new(&block.into()))
    }

    pub(crate) fn tag(&self, covered: &[u8]) -> [u8; TAG_LEN] {
        let mut mac = self.0.clone();
        mac.update(covered);
        let full = mac.finalize().into_bytes();
        let mut tag = [0u8; TAG_LEN];
        tag.copy_from_slice(&full[..TAG_LEN]);
        tag
    }

    /// Constant-time comparison of the truncated tag.
    pub(crate) fn verify(&self, covered: &[u8], tag: &[u8]) -> bool {
        if tag.len() != TAG_LEN {
            return false;
        }
        let mut mac = self.0.clone();
        mac.update(covered);
        mac.verify_truncated_left(tag).is_ok()
    }
}

/// Bytes of a signed heartbeat datagram with `entries` entries.
pub const fn heartbeat_datagram_len(entries: usize) -> usize {
    HEADER_LEN + HEARTBEAT_BODY_OVERHEAD + entries * ENTRY_WIRE_LEN + TAG_LEN
}

/// How many entries fit in one signed heartbeat datagram of at most `budget_bytes`
/// (envelope and tag included): `(budget - 31 - 8 - 16) / 89`, so 15 for the default 1400.
pub const fn heartbeat_entries_for_budget(budget_bytes: usize) -> usize {
    budget_bytes.saturating_sub(heartbeat_datagram_len(0)) / ENTRY_WIRE_LEN
}

/// Numbers, stamps and (with a key) signs the datagrams of one sender.
///
/// `seq` counts datagrams from 0; timestamps are strictly increasing across all kinds: if
/// `now_us` did not advance past the last one, the last one plus 1 µs is used.
pub struct Signer {
    sender: u32,
    tagger: Option<Tagger>,
    next_seq: u64,
    last_timestamp_us: Option<u64>,
}

impl Signer {
    /// A signer for `sender`; `None` sends unsigned datagrams.
    pub fn new(sender: u32, key: Option<Key>) -> Self {
        Signer {
            sender,
            tagger: key.as_ref().map(Tagger::new),
            next_seq: 0,
            last_timestamp_us: None,
        }
    }

    /// The sender id in every datagram.
    pub fn sender(&self) -> u32 {
        self.sender
    }

    /// The sequence number the next datagram will carry.
    pub fn next_seq(&self) -> u64 {
        self.next_seq
    }

    /// Whether datagrams are signed.
    pub fn is_signed(&self) -> bool {
        self.tagger.is_some()
    }

    /// Encode (and sign) `msg` as the next datagram. On error nothing is consumed.
    pub fn seal(&mut self, now_us: u64, msg: &Message) -> Result<Vec<u8>, EncodeError> {
        let timestamp_us = match self.last_timestamp_us {
            Some(last) if now_us <= last => {
                last.checked_add(1).ok_or(EncodeError::TimestampExhausted)?
            }
            _ => now_us,
        };
        let bytes = encode_with(
            self.sender,
            self.next_seq,
            timestamp_us,
            msg,
            self.tagger.as_ref(),
        )?;
        self.next_seq = self.next_seq.wrapping_add(1);
        self.last_timestamp_us = Some(timestamp_us);
        Ok(bytes)
    }

    /// Seal a heartbeat, refusing one whose datagram would exceed `budget_bytes`
    /// ([`EncodeError::OverBudget`]; choosing which entries to leave out is the caller's job).
    pub fn seal_heartbeat(
        &mut self,
        now_us: u64,
        heartbeat: &Heartbeat,
        budget_bytes: usize,
    ) -> Result<Vec<u8>, EncodeError> {
        let tag = if self.is_signed() { 0 } else { TAG_LEN };
        let len = heartbeat_datagram_len(heartbeat.entries.len()) - tag;
        if len > budget_bytes {
            return Err(EncodeError::OverBudget {
                len,
                budget: budget_bytes,
                fit: heartbeat_entries_for_budget(budget_bytes),
            });
        }
        // Clone of ≤ budget bytes of entries; heartbeats go out at 1 Hz.
        self.seal(now_us, &Message::Heartbeat(heartbeat.clone()))
    }
}
