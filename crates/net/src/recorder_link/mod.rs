//! The lossless, ordered link from a process to the recorder: TCP to the recorder's address
//! (the same port number as its UDP socket; TCP and UDP ports are separate), carrying the exact
//! signed datagrams as frames, so the recorder still verifies each one with the swarm key.
//!
//! A frame is `u32` body length (little endian), `u8` type, body. A data frame's body is one
//! datagram (at most [`MAX_UDP_PAYLOAD`](crate::MAX_UDP_PAYLOAD) bytes); the end frame's body is
//! `given: u64, dropped: u64` (little endian): how many datagrams the link was given and how
//! many it dropped, so the recorder can say exactly what is missing. The other direction carries
//! only the recorder's acknowledgements (see [`acks`]).

mod acks;
mod client;
mod listener;
#[cfg(test)]
mod tests;

use std::io::{self, Read, Write};

pub use acks::Taken;
pub use client::{CLOSE_WITHIN, LinkCounters, QUEUE_FRAMES, RecorderLink};
pub use listener::{ConnReport, EndClaims, LinkEvent, MAX_CONNECTIONS, spawn_link_listener};

const DATA: u8 = 0;
const END: u8 = 1;
const END_LEN: usize = 16;

/// What one frame carries.
#[derive(Debug, PartialEq, Eq)]
pub(crate) enum Frame {
    Data(Vec<u8>),
    End(EndClaims),
}

/// Why a connection's stream could not be read on.
#[derive(Debug, PartialEq, Eq)]
pub(crate) enum FrameError {
    /// A length over the maximum: the stream cannot be trusted further.
    Oversize(u32),
    BadType(u8),
    BadEnd(u32),
    /// The peer closed in the middle of a frame.
    Truncated,
    Io(String),
}

impl std::fmt::Display for FrameError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FrameError::Oversize(n) => write!(f, "oversize frame ({n} bytes)"),
            FrameError::BadType(t) => write!(f, "unknown frame type {t}"),
            FrameError::BadEnd(n) => write!(f, "end frame of {n} bytes"),
            FrameError::Truncated => write!(f, "closed in the middle of a frame"),
            FrameError::Io(e) => write!(f, "{e}"),
        }
    }
}

pub(crate) fn write_frame(w: &mut impl Write, kind: u8, body: &[u8]) -> io::Result<()> {
    let len = u32::try_from(body.len()).map_err(|_| io::ErrorKind::InvalidInput)?;
    let mut head = [0u8; 5];
    head[..4].copy_from_slice(&len.to_le_bytes());
    head[4] = kind;
    w.write_all(&head)?;
    w.write_all(body)
}

pub(crate) fn write_data(w: &mut impl Write, datagram: &[u8]) -> io::Result<()> {
    write_frame(w, DATA, datagram)
}

pub(crate) fn write_end(w: &mut impl Write, claims: EndClaims) -> io::Result<()> {
    let mut body = [0u8; END_LEN];
    body[..8].copy_from_slice(&claims.given.to_le_bytes());
    body[8..].copy_from_slice(&claims.dropped.to_le_bytes());
    write_frame(w, END, &body)
}

/// The next frame; `Ok(None)` on a clean end of stream (between frames).
pub(crate) fn read_frame(r: &mut impl Read) -> Result<Option<Frame>, FrameError> {
    let mut head = [0u8; 5];
    let mut got = 0;
    while got < head.len() {
        match r.read(&mut head[got..]) {
            Ok(0) if got == 0 => return Ok(None),
            Ok(0) => return Err(FrameError::Truncated),
            Ok(n) => got += n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => return Err(FrameError::Io(e.to_string())),
        }
    }
    let len = u32::from_le_bytes([head[0], head[1], head[2], head[3]]);
    // Checked before allocating: a hostile length must not make us reserve 4 GB.
    if len as usize > crate::MAX_UDP_PAYLOAD {
        return Err(FrameError::Oversize(len));
    }
    match head[4] {
        DATA => {}
        END if len as usize == END_LEN => {}
        END => return Err(FrameError::BadEnd(len)),
        t => return Err(FrameError::BadType(t)),
    }
    let mut body = vec![0u8; len as usize];
    r.read_exact(&mut body).map_err(|e| match e.kind() {
        io::ErrorKind::UnexpectedEof => FrameError::Truncated,
        _ => FrameError::Io(e.to_string()),
    })?;
    if head[4] == DATA {
        return Ok(Some(Frame::Data(body)));
    }
    let u = |b: &[u8]| u64::from_le_bytes(b.try_into().unwrap_or([0; 8]));
    Ok(Some(Frame::End(EndClaims {
        given: u(&body[..8]),
        dropped: u(&body[8..]),
    })))
}
