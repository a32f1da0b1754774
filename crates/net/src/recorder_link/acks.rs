//! The recorder's acknowledgements, the one stream back from the recorder to a link's process:
//! how many data frames of this connection the recorder has handled (recorded, not merely
//! read or queued), a `u64` (little endian), written by the connection's reader after each
//! frame it hands on and once more after the end frame, when everything is handled. A process
//! can then pace itself on what the recorder has really done, including what the kernel's
//! socket buffers and the recorder's queue hide ([`RecorderLink::backlog`](super::RecorderLink::backlog)),
//! and a closing link knows when the recorder has everything.

use std::io::{Read, Write};
use std::net::TcpStream;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, channel};
use std::time::{Duration, Instant};

/// A peer that does not read its acknowledgements for this long gets no more of them (its
/// frames are still read).
const ACK_WRITE_TIMEOUT: Duration = Duration::from_secs(1);
/// After the end frame, how long the reader waits for the caller to handle the last frames.
const HANDLED_WITHIN: Duration = Duration::from_secs(30);

/// Counts one handled frame when dropped (see `LinkEvent::Data`).
#[derive(Debug)]
pub struct Taken(Arc<AtomicU64>);

impl Drop for Taken {
    fn drop(&mut self) {
        self.0.fetch_add(1, Ordering::Release);
    }
}

/// The recorder's side: hands out [`Taken`] tokens and writes the handled count, when it
/// changed.
pub(crate) struct AckWriter {
    stream: Option<TcpStream>,
    handled: Arc<AtomicU64>,
    last: u64,
}

impl AckWriter {
    pub(crate) fn new(stream: &TcpStream) -> Self {
        let stream = stream
            .try_clone()
            .ok()
            .filter(|s| s.set_write_timeout(Some(ACK_WRITE_TIMEOUT)).is_ok());
        Self {
            stream,
            handled: Arc::default(),
            last: 0,
        }
    }

    /// The token of the next frame handed on.
    pub(crate) fn taken(&self) -> Taken {
        Taken(Arc::clone(&self.handled))
    }

    /// Acknowledges what has been handled so far.
    pub(crate) fn ack_handled(&mut self) {
        let handled = self.handled.load(Ordering::Acquire);
        if handled == self.last {
            return;
        }
        self.last = handled;
        if let Some(s) = &mut self.stream
            && s.write_all(&handled.to_le_bytes()).is_err()
        {
            self.stream = None;
        }
    }

    /// At the end frame: waits (bounded) until all `frames` are handled, then acknowledges.
    pub(crate) fn ack_all(&mut self, frames: u64) {
        let deadline = Instant::now() + HANDLED_WITHIN;
        while self.handled.load(Ordering::Acquire) < frames && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(1));
        }
        self.ack_handled();
    }
}

/// The process's side: a thread that reads one connection's acknowledgements into `acked` as
/// `base + handled` (`base`: frames written before this connection), until the connection
/// ends. The receiver says when it has ended.
pub(crate) fn spawn_ack_reader(
    stream: &TcpStream,
    base: u64,
    acked: Arc<AtomicU64>,
) -> Option<Receiver<()>> {
    let mut stream = stream.try_clone().ok()?;
    acked.fetch_max(base, Ordering::Relaxed);
    let (done_tx, done) = channel();
    std::thread::Builder::new()
        .name("recorder-acks".into())
        .spawn(move || {
            let mut word = [0u8; 8];
            while stream.read_exact(&mut word).is_ok() {
                let handled = u64::from_le_bytes(word);
                acked.fetch_max(base.saturating_add(handled), Ordering::Relaxed);
            }
            let _ = done_tx.send(());
        })
        .ok()?;
    Some(done)
}
