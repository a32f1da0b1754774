//! The recorder's acknowledgements, the one stream back from the recorder to a link's process:
//! how many data frames of this connection the recorder has handled (recorded, not merely
//! read or queued), a `u64` (little endian), written by the connection's reader after each
//! frame it hands on and once more after the end frame, when everything is handled. A process
//! can then pace itself on what the recorder has really done, including what the kernel's
//! socket buffers and the recorder's queue hide ([`RecorderLink::backlog`](super::RecorderLink::backlog)),
//! and a closing link knows when the recorder has everything.

use std::io::{Read, Write};
use std::net::TcpStream;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, channel};
use std::sync::{Arc, Condvar, Mutex};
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

/// The recorder's side: hands out [`Taken`] tokens, and a thread of its own writes the
/// handled count whenever it changed (every [`ACK_POLL`]), so acknowledgements flow while the
/// sender is idle (a plant waiting for the recorder sends nothing until they do).
pub(crate) struct AckWriter {
    handled: Arc<AtomicU64>,
    /// Set when the connection ends: the frame count the last acknowledgement must reach.
    end: Arc<(Mutex<Option<u64>>, Condvar)>,
    thread: Option<std::thread::JoinHandle<()>>,
}

/// How often the acknowledging thread looks at the handled count.
const ACK_POLL: Duration = Duration::from_millis(2);

impl AckWriter {
    pub(crate) fn new(stream: &TcpStream) -> Self {
        let handled: Arc<AtomicU64> = Arc::default();
        let end: Arc<(Mutex<Option<u64>>, Condvar)> = Arc::default();
        let stream = stream
            .try_clone()
            .ok()
            .filter(|s| s.set_write_timeout(Some(ACK_WRITE_TIMEOUT)).is_ok());
        let thread = stream.and_then(|stream| {
            let (h, e) = (Arc::clone(&handled), Arc::clone(&end));
            std::thread::Builder::new()
                .name("link-acks".into())
                .spawn(move || acknowledge(stream, &h, &e))
                .ok()
        });
        Self {
            handled,
            end,
            thread,
        }
    }

    /// The token of the next frame handed on.
    pub(crate) fn taken(&self) -> Taken {
        Taken(Arc::clone(&self.handled))
    }

    /// The connection ended after `frames` frames: the last acknowledgement waits (bounded)
    /// until all of them are handled; with `wait`, so does this call (an end frame: the
    /// sender waits for that acknowledgement before it closes).
    pub(crate) fn finish(&mut self, frames: u64, wait: bool) {
        let (lock, wake) = &*self.end;
        *lock.lock().unwrap_or_else(|p| p.into_inner()) = Some(frames);
        wake.notify_one();
        if let Some(t) = self.thread.take()
            && wait
        {
            let _ = t.join();
        }
    }
}

impl Drop for AckWriter {
    fn drop(&mut self) {
        let frames = self.handled.load(Ordering::Acquire);
        self.finish(frames, false);
    }
}

/// The acknowledging thread: writes the handled count when it changed; after the end, once it
/// reached the end's frame count (or [`HANDLED_WITHIN`] passed), writes it a last time.
fn acknowledge(mut stream: TcpStream, handled: &AtomicU64, end: &(Mutex<Option<u64>>, Condvar)) {
    let mut last = 0u64;
    let mut deadline: Option<Instant> = None;
    loop {
        let ended = {
            let (lock, wake) = end;
            let guard = lock.lock().unwrap_or_else(|p| p.into_inner());
            let (guard, _) = wake
                .wait_timeout(guard, ACK_POLL)
                .unwrap_or_else(|p| p.into_inner());
            *guard
        };
        let now = handled.load(Ordering::Acquire);
        if now != last {
            last = now;
            if stream.write_all(&now.to_le_bytes()).is_err() {
                return;
            }
        }
        if let Some(frames) = ended {
            let d = *deadline.get_or_insert_with(|| Instant::now() + HANDLED_WITHIN);
            if now >= frames || Instant::now() >= d {
                return;
            }
        }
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
