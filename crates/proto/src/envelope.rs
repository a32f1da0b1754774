//! The envelope around every message, and the one `encode` / `decode` pair.
//!
//! Layout (all integers little-endian, [`HEADER_LEN`] = 31 bytes):
//!
//! | offset | bytes | field |
//! |---|---|---|
//! | 0 | 4 | magic `SWHL` |
//! | 4 | 1 | protocol version |
//! | 5 | 1 | message kind ([`Kind`]) |
//! | 6 | 1 | flags (bit 0: signed; other bits must be 0) |
//! | 7 | 4 | sender id |
//! | 11 | 8 | sequence number |
//! | 19 | 8 | timestamp, µs of the driver's clock |
//! | 27 | 4 | body length |
//! | 31 | n | body: bincode 2, fixed-int little-endian, size-limited |
//! | 31 + n | 16 | tag (only if signed): HMAC-SHA256 of bytes `0 .. 31 + n`, first 16 bytes |
//!
//! The datagram must end exactly where the envelope says: trailing bytes are rejected, because
//! bytes nobody checks are room for smuggled data and make "the same message" ambiguous.
//! Fixed-int encoding (not varint) makes every message's size independent of its values, so a
//! heartbeat's size is exact: see [`crate::heartbeat_entries_for_budget`].

use bincode::config::{Configuration, Fixint, Limit, LittleEndian};
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::error::{DecodeError, EncodeError};
use crate::sign::{TAG_LEN, Tagger};
use crate::validate::validate;
use crate::{Kind, MAGIC, MAX_DATAGRAM, Message, VERSION};

/// Bytes of the envelope header before the body.
pub const HEADER_LEN: usize = 31;

const FLAG_SIGNED: u8 = 1;

/// Decoding never reads (nor preallocates for) more than this many body bytes.
const BODY_LIMIT: usize = 65_536;

type Codec = Configuration<LittleEndian, Fixint, Limit<BODY_LIMIT>>;

fn codec() -> Codec {
    bincode::config::standard()
        .with_little_endian()
        .with_fixed_int_encoding()
        .with_limit::<BODY_LIMIT>()
}

/// The envelope fields of a datagram.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Header {
    /// Message kind.
    pub kind: Kind,
    /// Sender id (a UAV id, or the id of the GCS, plant or air).
    pub sender: u32,
    /// Per-sender datagram counter.
    pub seq: u64,
    /// Sender's timestamp, µs; strictly increasing per sender.
    pub timestamp_us: u64,
    /// Whether a tag follows the body.
    pub signed: bool,
}

/// A datagram split into its parts (nothing verified or decoded beyond the header).
pub(crate) struct Frame<'a> {
    pub header: Header,
    /// Header and body: the bytes the tag covers.
    pub covered: &'a [u8],
    pub body: &'a [u8],
    pub tag: Option<&'a [u8]>,
}

/// Encode one datagram. `key` signs it (a tag is appended); without a key it is unsigned.
///
/// Refuses what [`decode`] would refuse (non-finite numbers, duplicate ids, a heartbeat whose
/// first entry is not `sender`'s, more than [`MAX_DATAGRAM`] bytes). Most callers want
/// [`crate::Signer::seal`], which also keeps `seq` and `timestamp_us` increasing.
pub fn encode(
    sender: u32,
    seq: u64,
    timestamp_us: u64,
    msg: &Message,
    key: Option<&crate::Key>,
) -> Result<Vec<u8>, EncodeError> {
    encode_with(
        sender,
        seq,
        timestamp_us,
        msg,
        key.map(Tagger::new).as_ref(),
    )
}

pub(crate) fn encode_with(
    sender: u32,
    seq: u64,
    timestamp_us: u64,
    msg: &Message,
    tagger: Option<&Tagger>,
) -> Result<Vec<u8>, EncodeError> {
    validate(sender, msg)?;
    let mut out = Vec::with_capacity(HEADER_LEN + 256);
    out.extend_from_slice(&MAGIC);
    out.push(VERSION);
    out.push(msg.kind() as u8);
    out.push(if tagger.is_some() { FLAG_SIGNED } else { 0 });
    out.extend_from_slice(&sender.to_le_bytes());
    out.extend_from_slice(&seq.to_le_bytes());
    out.extend_from_slice(&timestamp_us.to_le_bytes());
    out.extend_from_slice(&[0; 4]); // body length, filled in below
    match msg {
        Message::Gcs(m) => body_into(m, &mut out)?,
        Message::Heartbeat(m) => body_into(m, &mut out)?,
        Message::Status(m) => body_into(m, &mut out)?,
        Message::State(m) => body_into(m, &mut out)?,
        Message::VelocityCommand(m) => body_into(m, &mut out)?,
        Message::BridgeHello(m) => body_into(m, &mut out)?,
        Message::Air(m) => body_into(m, &mut out)?,
        Message::Decision(m) => body_into(m, &mut out)?,
        Message::Truth(m) => body_into(m, &mut out)?,
    }
    let body_len = out.len() - HEADER_LEN;
    let len = out.len() + if tagger.is_some() { TAG_LEN } else { 0 };
    if len > MAX_DATAGRAM {
        return Err(EncodeError::TooBig {
            len,
            max: MAX_DATAGRAM,
        });
    }
    // Cannot truncate: body_len < MAX_DATAGRAM < u32::MAX.
    out[27..31].copy_from_slice(&(body_len as u32).to_le_bytes());
    if let Some(t) = tagger {
        let tag = t.tag(&out);
        out.extend_from_slice(&tag);
    }
    Ok(out)
}

fn body_into<T: Serialize>(m: &T, out: &mut Vec<u8>) -> Result<(), EncodeError> {
    bincode::serde::encode_into_std_write(m, out, codec())
        .map(|_| ())
        .map_err(|e| EncodeError::Body {
            reason: e.to_string(),
        })
}

/// Decode a datagram structurally: envelope, body and validation, but no tag check and no
/// replay or staleness check (for the recorder and replay tools; receivers use
/// [`crate::Verifier::open`]). Signed datagrams must carry their tag, which is not checked.
pub fn decode(bytes: &[u8]) -> Result<(Header, Message), DecodeError> {
    let frame = split(bytes, MAX_DATAGRAM)?;
    let msg = decode_body(&frame.header, frame.body)?;
    Ok((frame.header, msg))
}

/// The header of a datagram, its framing checked, its body not decoded (a copy's sequence
/// number for the air's report costs no body decoding).
pub fn decode_header(bytes: &[u8]) -> Result<Header, DecodeError> {
    split(bytes, MAX_DATAGRAM).map(|frame| frame.header)
}

/// Split a datagram into header, body and tag, checking the framing.
pub(crate) fn split(bytes: &[u8], max: usize) -> Result<Frame<'_>, DecodeError> {
    let len = bytes.len();
    if len > max {
        return Err(DecodeError::TooBig { len, max });
    }
    let n = len.min(MAGIC.len());
    if bytes[..n] != MAGIC[..n] {
        return Err(DecodeError::BadMagic);
    }
    if len <= 4 {
        return Err(DecodeError::Truncated {
            needed: HEADER_LEN,
            len,
        });
    }
    if bytes[4] != VERSION {
        return Err(DecodeError::BadVersion { found: bytes[4] });
    }
    let Some(h) = bytes.first_chunk::<HEADER_LEN>() else {
        return Err(DecodeError::Truncated {
            needed: HEADER_LEN,
            len,
        });
    };
    let kind = Kind::from_u8(h[5]).ok_or(DecodeError::UnknownKind(h[5]))?;
    let flags = h[6];
    if flags & !FLAG_SIGNED != 0 {
        return Err(DecodeError::UnknownFlags(flags));
    }
    let signed = flags & FLAG_SIGNED != 0;
    let le4 = |i: usize| [h[i], h[i + 1], h[i + 2], h[i + 3]];
    let le8 = |i: usize| {
        [
            h[i],
            h[i + 1],
            h[i + 2],
            h[i + 3],
            h[i + 4],
            h[i + 5],
            h[i + 6],
            h[i + 7],
        ]
    };
    let header = Header {
        kind,
        sender: u32::from_le_bytes(le4(7)),
        seq: u64::from_le_bytes(le8(11)),
        timestamp_us: u64::from_le_bytes(le8(19)),
        signed,
    };
    // u64 arithmetic: a hostile u32 length cannot overflow it.
    let body_len = u64::from(u32::from_le_bytes(le4(27)));
    let tag_len = if signed { TAG_LEN as u64 } else { 0 };
    let needed = HEADER_LEN as u64 + body_len + tag_len;
    if needed > len as u64 {
        let needed = usize::try_from(needed).unwrap_or(usize::MAX);
        return Err(DecodeError::Truncated { needed, len });
    }
    if needed < len as u64 {
        return Err(DecodeError::TrailingBytes {
            extra: len - needed as usize,
        });
    }
    let body_end = HEADER_LEN + body_len as usize;
    Ok(Frame {
        header,
        covered: &bytes[..body_end],
        body: &bytes[HEADER_LEN..body_end],
        tag: signed.then(|| &bytes[body_end..]),
    })
}

/// Decode and validate the body of a framed datagram.
pub(crate) fn decode_body(header: &Header, body: &[u8]) -> Result<Message, DecodeError> {
    let msg = match header.kind {
        Kind::Gcs => Message::Gcs(body_from(body)?),
        Kind::Heartbeat => Message::Heartbeat(body_from(body)?),
        Kind::Status => Message::Status(body_from(body)?),
        Kind::State => Message::State(body_from(body)?),
        Kind::VelocityCommand => Message::VelocityCommand(body_from(body)?),
        Kind::BridgeHello => Message::BridgeHello(body_from(body)?),
        Kind::Air => Message::Air(body_from(body)?),
        Kind::Decision => Message::Decision(body_from(body)?),
        Kind::Truth => Message::Truth(body_from(body)?),
    };
    validate(header.sender, &msg)?;
    Ok(msg)
}

fn body_from<T: DeserializeOwned>(body: &[u8]) -> Result<T, DecodeError> {
    let (value, used) = bincode::serde::decode_from_slice::<T, _>(body, codec()).map_err(|e| {
        DecodeError::Body {
            reason: e.to_string(),
        }
    })?;
    if used != body.len() {
        return Err(DecodeError::TrailingBytes {
            extra: body.len() - used,
        });
    }
    Ok(value)
}
