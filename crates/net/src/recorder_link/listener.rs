//! The receiving side: a listener thread and one reader thread per connection, handing frames
//! to the caller's channel. A hostile or broken peer only ends its own connection.

use std::io::BufReader;
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc::SyncSender;

use super::acks::{AckWriter, Taken};
use super::{Frame, FrameError, read_frame};

/// Connections read at once; more are closed at once (each costs a thread).
pub const MAX_CONNECTIONS: usize = 256;

/// What an end frame claims about its link.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct EndClaims {
    /// Datagrams the link was given by its process.
    pub given: u64,
    /// Of these, dropped by the link (queue full, oversize).
    pub dropped: u64,
}

/// How a connection ended.
#[derive(Clone, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct ConnReport {
    /// Data frames read.
    pub frames: u64,
    /// The end frame's claims; `None`: closed without one.
    pub end: Option<EndClaims>,
    /// Why reading stopped, when not at an end frame or a clean close.
    pub error: Option<String>,
    /// Frames whose length exceeded the maximum (the connection is closed at the first).
    pub oversize: u64,
}

/// One event of the listener, for the caller's loop.
#[derive(Debug)]
pub enum LinkEvent {
    /// A connection was accepted.
    Opened {
        /// Its number (from 1, in accept order).
        conn: u64,
        /// The peer's address.
        peer: SocketAddr,
    },
    /// One datagram.
    Data {
        /// The connection.
        conn: u64,
        /// The datagram's exact bytes.
        bytes: Vec<u8>,
        /// Dropped when the caller is done with the event: only then does the sender hear
        /// that the frame was taken (its backlog is what the caller has not handled yet).
        taken: Taken,
    },
    /// The connection ended (after its end frame, a close, or an error).
    Closed {
        /// The connection.
        conn: u64,
        /// What it sent.
        report: ConnReport,
    },
    /// A connection was refused: [`MAX_CONNECTIONS`] were open.
    Refused {
        /// The peer's address.
        peer: SocketAddr,
    },
}

/// Accepts connections on `listener` in a thread, reading each in a thread of its own; events
/// go to `tx` after `wrap`. Threads end when the receiving side is dropped.
/// A full `tx` holds the link threads back (TCP pushes back on the sender): nothing is lost.
pub fn spawn_link_listener<T: Send + 'static>(
    listener: TcpListener,
    tx: SyncSender<T>,
    wrap: fn(LinkEvent) -> T,
) -> std::io::Result<()> {
    let open = Arc::new(AtomicUsize::new(0));
    std::thread::Builder::new()
        .name("link-listener".into())
        .spawn(move || {
            let mut next = 0u64;
            for stream in listener.incoming() {
                let Ok(stream) = stream else { continue };
                let peer = stream
                    .peer_addr()
                    .unwrap_or_else(|_| SocketAddr::from(([0, 0, 0, 0], 0)));
                if open.load(Ordering::Relaxed) >= MAX_CONNECTIONS {
                    drop(stream);
                    if tx.send(wrap(LinkEvent::Refused { peer })).is_err() {
                        return;
                    }
                    continue;
                }
                next += 1;
                let conn = next;
                if tx.send(wrap(LinkEvent::Opened { conn, peer })).is_err() {
                    return;
                }
                open.fetch_add(1, Ordering::Relaxed);
                let (tx2, open2) = (tx.clone(), Arc::clone(&open));
                let spawned = std::thread::Builder::new()
                    .name(format!("link-{conn}"))
                    .spawn(move || {
                        let report = read_connection(stream, conn, &tx2, wrap);
                        open2.fetch_sub(1, Ordering::Relaxed);
                        let _ = tx2.send(wrap(LinkEvent::Closed { conn, report }));
                    });
                if spawned.is_err() {
                    open.fetch_sub(1, Ordering::Relaxed);
                    let report = ConnReport {
                        error: Some("no thread to read it".into()),
                        ..ConnReport::default()
                    };
                    let _ = tx.send(wrap(LinkEvent::Closed { conn, report }));
                }
            }
        })?;
    Ok(())
}

fn read_connection<T>(
    stream: TcpStream,
    conn: u64,
    tx: &SyncSender<T>,
    wrap: fn(LinkEvent) -> T,
) -> ConnReport {
    let mut report = ConnReport::default();
    let mut acks = AckWriter::new(&stream);
    let mut reader = BufReader::with_capacity(256 << 10, stream);
    loop {
        match read_frame(&mut reader) {
            Ok(Some(Frame::Data(bytes))) => {
                report.frames += 1;
                let taken = acks.taken();
                if tx
                    .send(wrap(LinkEvent::Data { conn, bytes, taken }))
                    .is_err()
                {
                    return report;
                }
            }
            Ok(Some(Frame::End(claims))) => {
                report.end = Some(claims);
                acks.finish(report.frames, true);
                return report;
            }
            Ok(None) => return report,
            Err(e) => {
                if matches!(e, FrameError::Oversize(_)) {
                    report.oversize += 1;
                }
                report.error = Some(e.to_string());
                return report;
            }
        }
    }
}
