//! The sending side: [`RecorderLink`] queues datagrams for a writer thread, so a slow or absent
//! recorder never blocks the caller's loop; what does not fit in the queue is dropped and counted.
//! The recorder's acknowledgements say how much of it the recorder has taken
//! ([`RecorderLink::backlog`]), so a process that must not outrun the recorder can wait for it.

use std::collections::VecDeque;
use std::io::{BufWriter, Write};
use std::net::{Shutdown, SocketAddr, TcpStream};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, channel};
use std::sync::{Arc, Condvar, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::acks::spawn_ack_reader;
use super::{EndClaims, write_data, write_end};

/// Frames a link holds while the recorder is slow or not there yet (≈ an hour of a payload's
/// traffic, minutes of the plant's at 10×).
pub const QUEUE_FRAMES: usize = 1 << 18;
/// How long [`RecorderLink::close`] (and drop) may take: below `hil run`'s 25 s grace. On a
/// loaded machine the recorder may need seconds to take a backlog; an unreachable recorder ends
/// the close at once.
pub const CLOSE_WITHIN: Duration = Duration::from_secs(20);
const CONNECT_TIMEOUT: Duration = Duration::from_millis(500);
const MAX_BACKOFF: Duration = Duration::from_millis(500);

/// What a link did, for the process's counters file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct LinkCounters {
    /// Datagrams handed to [`RecorderLink::send`].
    pub given: u64,
    /// Data frames written to a connection.
    pub written: u64,
    /// Dropped because the queue was full (the recorder was slow or absent for long).
    pub dropped_queue_full: u64,
    /// Dropped because they exceed `MAX_UDP_PAYLOAD`.
    pub dropped_oversize: u64,
    /// Connections made after the first (the recorder went away and came back).
    pub reconnects: u64,
    /// Data frames the recorder acknowledged having taken.
    pub acknowledged: u64,
    /// Still queued when the close deadline passed (never written).
    pub unsent_at_close: u64,
    /// Whether the end frame was written.
    pub end_sent: bool,
}

#[derive(Default)]
struct Counts {
    given: AtomicU64,
    written: AtomicU64,
    dropped_queue_full: AtomicU64,
    dropped_oversize: AtomicU64,
    reconnects: AtomicU64,
    end_sent: AtomicU64,
    /// Frames written and acknowledged by the recorder (see [`super::acks`]).
    acked: Arc<AtomicU64>,
}

struct Queue {
    frames: VecDeque<Vec<u8>>,
    /// Set by close: write what is queued, then the end frame, by this instant.
    closing: Option<Instant>,
}

struct Shared {
    queue: Mutex<Queue>,
    wake: Condvar,
    counts: Counts,
    capacity: usize,
}

/// A client of the recorder's TCP link. Never blocks the caller; see the module docs.
pub struct RecorderLink {
    shared: Arc<Shared>,
    writer: Option<(JoinHandle<()>, Receiver<()>)>,
}

impl RecorderLink {
    /// A link to the recorder at `addr` with a queue of [`QUEUE_FRAMES`]; it connects (and
    /// reconnects) in the background, so the recorder may start later.
    pub fn connect(addr: SocketAddr) -> std::io::Result<Self> {
        Self::with_capacity(addr, QUEUE_FRAMES)
    }

    /// The same with a queue of `capacity` frames.
    pub fn with_capacity(addr: SocketAddr, capacity: usize) -> std::io::Result<Self> {
        let shared = Arc::new(Shared {
            queue: Mutex::new(Queue {
                frames: VecDeque::new(),
                closing: None,
            }),
            wake: Condvar::new(),
            counts: Counts::default(),
            capacity,
        });
        let (done_tx, done) = channel();
        let s = Arc::clone(&shared);
        let thread = std::thread::Builder::new()
            .name("recorder-link".into())
            .spawn(move || {
                Writer::new(addr, s).run();
                let _ = done_tx.send(());
            })?;
        Ok(Self {
            shared,
            writer: Some((thread, done)),
        })
    }

    /// Queues one datagram; drops (and counts) it if the queue is full or the link is closed.
    pub fn send(&self, datagram: &[u8]) {
        let c = &self.shared.counts;
        c.given.fetch_add(1, Ordering::Relaxed);
        if datagram.len() > crate::MAX_UDP_PAYLOAD {
            c.dropped_oversize.fetch_add(1, Ordering::Relaxed);
            return;
        }
        let mut q = lock(&self.shared.queue);
        if q.frames.len() >= self.shared.capacity || q.closing.is_some() {
            c.dropped_queue_full.fetch_add(1, Ordering::Relaxed);
            return;
        }
        q.frames.push_back(datagram.to_vec());
        if q.frames.len() == 1 {
            self.shared.wake.notify_one();
        }
    }

    /// Datagrams given to the link that the recorder has not taken yet: queued, in flight, or
    /// in the socket buffers. Dropped ones are not counted.
    pub fn backlog(&self) -> u64 {
        let c = &self.shared.counts;
        let get = |a: &AtomicU64| a.load(Ordering::Relaxed);
        get(&c.given)
            .saturating_sub(get(&c.dropped_queue_full) + get(&c.dropped_oversize))
            .saturating_sub(get(&c.acked))
    }

    /// The counters so far.
    pub fn counters(&self) -> LinkCounters {
        let c = &self.shared.counts;
        let get = |a: &AtomicU64| a.load(Ordering::Relaxed);
        let given = get(&c.given);
        let (written, dq, dov) = (
            get(&c.written),
            get(&c.dropped_queue_full),
            get(&c.dropped_oversize),
        );
        LinkCounters {
            given,
            written,
            dropped_queue_full: dq,
            dropped_oversize: dov,
            reconnects: get(&c.reconnects),
            acknowledged: get(&c.acked).min(written),
            unsent_at_close: if self.writer.is_none() {
                given.saturating_sub(written + dq + dov)
            } else {
                0
            },
            end_sent: get(&c.end_sent) > 0,
        }
    }

    /// Writes what is queued and the end frame, within `within`, and shuts the connection down.
    /// Idempotent; drop does it with [`CLOSE_WITHIN`].
    pub fn close(&mut self, within: Duration) -> LinkCounters {
        if let Some((thread, done)) = self.writer.take() {
            lock(&self.shared.queue).closing = Some(Instant::now() + within);
            self.shared.wake.notify_one();
            // The writer bounds itself by the deadline; the margin covers its last syscalls.
            if done
                .recv_timeout(within + Duration::from_millis(500))
                .is_ok()
            {
                let _ = thread.join();
            }
        }
        self.counters()
    }
}

impl Drop for RecorderLink {
    fn drop(&mut self) {
        self.close(CLOSE_WITHIN);
    }
}

fn lock(m: &Mutex<Queue>) -> std::sync::MutexGuard<'_, Queue> {
    m.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

struct Writer {
    addr: SocketAddr,
    shared: Arc<Shared>,
    stream: Option<BufWriter<TcpStream>>,
    /// Ends when the current connection's acknowledgement reader has.
    acks_done: Option<Receiver<()>>,
    connected_once: bool,
    /// Taken from the queue, not yet written (kept across a reconnect).
    batch: VecDeque<Vec<u8>>,
}

impl Writer {
    fn new(addr: SocketAddr, shared: Arc<Shared>) -> Self {
        Self {
            addr,
            shared,
            stream: None,
            acks_done: None,
            connected_once: false,
            batch: VecDeque::new(),
        }
    }

    fn run(mut self) {
        let mut backoff = Duration::from_millis(20);
        loop {
            let deadline = lock(&self.shared.queue).closing;
            if let Some(d) = deadline {
                let left = d.saturating_duration_since(Instant::now());
                if left.is_zero() {
                    break;
                }
                // Only a closing link bounds its writes (a slow recorder must not cause
                // reconnects).
                if let Some(s) = &self.stream {
                    let _ = s.get_ref().set_write_timeout(Some(left));
                }
            }
            if self.stream.is_none() {
                if !self.connect(deadline) {
                    if deadline.is_some() {
                        // Closing and the recorder is not there: nothing more can reach it.
                        break;
                    }
                    let mut pause = backoff;
                    if let Some(d) = deadline {
                        pause = pause.min(d.saturating_duration_since(Instant::now()));
                    }
                    std::thread::sleep(pause);
                    backoff = (backoff * 2).min(MAX_BACKOFF);
                }
                continue;
            }
            backoff = Duration::from_millis(20);
            if self.batch.is_empty() && !self.take_batch() {
                // Closing and everything written: the end frame, then shut down.
                self.finish();
                break;
            }
            self.write_batch(deadline);
        }
        self.disconnect();
    }

    /// Ends the connection, for every handle of it (the acknowledgement reader's too).
    fn disconnect(&mut self) {
        if let Some(s) = self.stream.take() {
            let _ = s.get_ref().shutdown(Shutdown::Both);
        }
        self.acks_done = None;
    }

    fn connect(&mut self, deadline: Option<Instant>) -> bool {
        let Ok(stream) = TcpStream::connect_timeout(&self.addr, CONNECT_TIMEOUT) else {
            return false;
        };
        let _ = stream.set_nodelay(true);
        if let Some(d) = deadline {
            let left = d.saturating_duration_since(Instant::now());
            let _ = stream.set_write_timeout(Some(left.max(Duration::from_millis(1))));
        }
        if self.connected_once {
            self.shared
                .counts
                .reconnects
                .fetch_add(1, Ordering::Relaxed);
        }
        self.connected_once = true;
        let written = self.shared.counts.written.load(Ordering::Relaxed);
        self.acks_done = spawn_ack_reader(&stream, written, Arc::clone(&self.shared.counts.acked));
        self.stream = Some(BufWriter::with_capacity(64 << 10, stream));
        true
    }

    /// Moves every queued frame into the batch, waiting for one; false when closing with
    /// nothing left.
    fn take_batch(&mut self) -> bool {
        let mut q = lock(&self.shared.queue);
        loop {
            if !q.frames.is_empty() {
                std::mem::swap(&mut self.batch, &mut q.frames);
                return true;
            }
            if q.closing.is_some() {
                return false;
            }
            // Nothing to send: push out what is buffered before sleeping.
            if let Some(s) = self.stream.as_mut()
                && !s.buffer().is_empty()
            {
                drop(q);
                if s.flush().is_err() {
                    self.disconnect();
                }
                return true;
            }
            q = self
                .shared
                .wake
                .wait_timeout(q, Duration::from_millis(200))
                .map(|(g, _)| g)
                .unwrap_or_else(|p| p.into_inner().0);
        }
    }

    fn write_batch(&mut self, deadline: Option<Instant>) {
        let Some(stream) = self.stream.as_mut() else {
            return;
        };
        let mut n = 0u32;
        while let Some(frame) = self.batch.front() {
            n = n.wrapping_add(1);
            if n.is_multiple_of(1024) && deadline.is_some_and(|d| Instant::now() >= d) {
                return;
            }
            if write_data(stream, frame).is_err() {
                // The frame stays in the batch and goes out again on the next connection (the
                // recorder drops the copy if the first one arrived after all).
                self.disconnect();
                return;
            }
            self.batch.pop_front();
            self.shared.counts.written.fetch_add(1, Ordering::Relaxed);
        }
    }

    fn finish(&mut self) {
        let Some(stream) = self.stream.as_mut() else {
            return;
        };
        let c = &self.shared.counts;
        let claims = EndClaims {
            given: c.given.load(Ordering::Relaxed),
            dropped: c.dropped_queue_full.load(Ordering::Relaxed)
                + c.dropped_oversize.load(Ordering::Relaxed),
        };
        if write_end(stream, claims).is_ok() && stream.flush().is_ok() {
            c.end_sent.store(1, Ordering::Relaxed);
            // The recorder acknowledges the end frame and closes: wait for that (within the
            // deadline), so the connection is not reset with its last frames unread.
            let _ = stream.get_ref().shutdown(Shutdown::Write);
            let deadline = lock(&self.shared.queue).closing;
            if let (Some(done), Some(deadline)) = (&self.acks_done, deadline) {
                let _ = done.recv_timeout(deadline.saturating_duration_since(Instant::now()));
            }
        }
    }
}
