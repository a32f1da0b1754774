//! The recorder's acknowledgements, the one stream back from the recorder to a link's process:
//! after each burst of frames it has taken (handed to the recorder's queue), and after the end
//! frame, the recorder writes how many data frames it has taken on this connection, a `u64`
//! (little endian). A process can then pace itself on what the recorder has really taken,
//! including what the kernel's socket buffers hide ([`RecorderLink::backlog`](super::RecorderLink::backlog)),
//! and a closing link knows when the recorder has everything.

use std::io::{Read, Write};
use std::net::TcpStream;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, channel};
use std::time::Duration;

/// Frames after which the recorder acknowledges even in the middle of a burst.
pub(crate) const ACK_EVERY: u64 = 1024;
/// A peer that does not read its acknowledgements for this long gets no more of them (its
/// frames are still read).
const ACK_WRITE_TIMEOUT: Duration = Duration::from_secs(1);

/// The recorder's side: writes the count of frames taken, when it changed.
pub(crate) struct AckWriter {
    stream: Option<TcpStream>,
    last: u64,
}

impl AckWriter {
    pub(crate) fn new(stream: &TcpStream) -> Self {
        let stream = stream
            .try_clone()
            .ok()
            .filter(|s| s.set_write_timeout(Some(ACK_WRITE_TIMEOUT)).is_ok());
        Self { stream, last: 0 }
    }

    pub(crate) fn ack(&mut self, taken: u64) {
        if taken == self.last {
            return;
        }
        self.last = taken;
        if let Some(s) = &mut self.stream
            && s.write_all(&taken.to_le_bytes()).is_err()
        {
            self.stream = None;
        }
    }
}

/// The process's side: a thread that reads one connection's acknowledgements into `acked` as
/// `base + taken` (`base`: frames written before this connection), until the connection ends.
/// The receiver says when it has ended.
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
                let taken = u64::from_le_bytes(word);
                acked.fetch_max(base.saturating_add(taken), Ordering::Relaxed);
            }
            let _ = done_tx.send(());
        })
        .ok()?;
    Some(done)
}
