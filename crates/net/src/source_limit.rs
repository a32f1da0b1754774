//! Per-source rate limits for a receiving socket, applied in its receiver thread before a
//! datagram is queued, verified or decoded: a flood from one socket costs the process a table
//! look-up per datagram and no more, and the main loop's queue keeps room for everyone else.
//!
//! Each source address (IP and port) has a token bucket: `per_s` datagrams a second, up to
//! `burst` at once. A legitimate sender stays far below its limit (the receiver sets it from
//! what that sender is specified to send, with room); what a source sends beyond it is dropped
//! and counted. The table holds at most [`MAX_SOURCES`] sources, so a flood from many ports
//! cannot grow it. A new source is never refused for want of room — it could be a payload
//! joining late, or one whose heartbeat period is longer than the table keeps an idle source:
//! when the table is full, the sources idle for a refill are forgotten (they come back with a
//! full bucket, as they would have), and if none is, the table starts again empty; between two
//! such sweeps (at most every 100 ms) a newcomer is let through untracked. A flood from more
//! than [`MAX_SOURCES`] ports is so not limited here; the bounded queue behind and the
//! verification still hold it.

use std::collections::HashMap;
use std::net::SocketAddr;
use std::time::{Duration, Instant};

/// Sources a limiter keeps at once.
pub const MAX_SOURCES: usize = 4096;

/// How fast one source may send.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SourceLimit {
    /// Datagrams per second, sustained.
    pub per_s: f64,
    /// Datagrams at once (the bucket's size), at least 1.
    pub burst: f64,
}

impl SourceLimit {
    /// `per_s` a second with a burst of one second's worth.
    pub fn per_second(per_s: f64) -> Self {
        Self {
            per_s,
            burst: per_s.max(1.0),
        }
    }
}

#[derive(Clone, Copy, Debug)]
struct Bucket {
    tokens: f64,
    at: Instant,
}

/// The buckets of one socket's sources.
#[derive(Debug)]
pub struct Limiter {
    limit: SourceLimit,
    buckets: HashMap<SocketAddr, Bucket>,
    /// When the table was last swept for idle sources: at most every [`SWEEP_EVERY`], so a
    /// flood of new sources against a full table costs a look-up each, not a sweep each.
    swept: Option<Instant>,
}

/// See [`Limiter::swept`].
const SWEEP_EVERY: Duration = Duration::from_millis(100);

impl Limiter {
    /// A limiter with no source yet.
    pub fn new(limit: SourceLimit) -> Self {
        Self {
            limit,
            buckets: HashMap::new(),
            swept: None,
        }
    }

    /// Whether a datagram from `src` at `now` is within its source's limit (and takes a token).
    pub fn admit(&mut self, src: SocketAddr, now: Instant) -> bool {
        if !self.buckets.contains_key(&src) && self.buckets.len() >= MAX_SOURCES {
            let due = self
                .swept
                .is_none_or(|at| now.saturating_duration_since(at) >= SWEEP_EVERY);
            if !due {
                return true;
            }
            self.swept = Some(now);
            self.forget_idle(now);
            if self.buckets.len() >= MAX_SOURCES {
                self.buckets.clear();
            }
        }
        let SourceLimit { per_s, burst } = self.limit;
        let bucket = self.buckets.entry(src).or_insert(Bucket {
            tokens: burst,
            at: now,
        });
        let elapsed = now.saturating_duration_since(bucket.at).as_secs_f64();
        bucket.tokens = (bucket.tokens + per_s * elapsed).min(burst);
        bucket.at = now;
        if bucket.tokens >= 1.0 {
            bucket.tokens -= 1.0;
            true
        } else {
            false
        }
    }

    /// Sources kept now.
    pub fn sources(&self) -> usize {
        self.buckets.len()
    }

    /// Drops the sources whose bucket has refilled by `now`: they sent nothing for as long as
    /// a full refill takes, and start again with a full bucket, as they would have.
    fn forget_idle(&mut self, now: Instant) {
        let SourceLimit { per_s, burst } = self.limit;
        let refill = Duration::from_secs_f64((burst / per_s.max(f64::MIN_POSITIVE)).min(3600.0));
        self.buckets
            .retain(|_, b| now.saturating_duration_since(b.at) < refill);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn addr(port: u16) -> SocketAddr {
        SocketAddr::from(([127, 0, 0, 1], port))
    }

    #[test]
    fn a_source_gets_its_burst_then_its_rate_and_others_are_untouched() {
        let mut l = Limiter::new(SourceLimit::per_second(10.0));
        let t0 = Instant::now();
        let admitted = (0..1000).filter(|_| l.admit(addr(1), t0)).count();
        assert_eq!(admitted, 10);
        // Another source is not charged for the first one's flood.
        assert!(l.admit(addr(2), t0));
        // Half a second later: five more tokens.
        let t1 = t0 + Duration::from_millis(500);
        assert_eq!((0..1000).filter(|_| l.admit(addr(1), t1)).count(), 5);
        // A sender within its rate is never refused.
        let mut t = t1;
        for _ in 0..100 {
            t += Duration::from_millis(100);
            assert!(l.admit(addr(3), t));
        }
    }

    #[test]
    fn a_flood_from_many_ports_neither_grows_the_table_nor_locks_out_a_slow_sender() {
        // 5,000 ports, each once a second, and a 1 Hz payload that joins when the table is
        // already full: the payload is never refused, the table never holds more than its room.
        let mut l = Limiter::new(SourceLimit::per_second(5.0));
        let t0 = Instant::now();
        let flood_ports = 5_000u16;
        for second in 0..10u32 {
            for k in 0..flood_ports {
                let at = t0
                    + Duration::from_secs(u64::from(second))
                    + Duration::from_micros(u64::from(k) * 190);
                l.admit(addr(20_000 + k), at);
                assert!(l.sources() <= MAX_SOURCES);
                if second >= 1 && k == 4_321 {
                    assert!(
                        l.admit(addr(7), at),
                        "the payload was refused at {second} s"
                    );
                }
            }
        }
    }

    #[test]
    fn a_single_socket_flood_is_still_cut_while_the_table_is_full() {
        let mut l = Limiter::new(SourceLimit::per_second(5.0));
        let t0 = Instant::now();
        for port in 0..MAX_SOURCES as u16 {
            l.admit(addr(10_000 + port), t0);
        }
        assert!(l.admit(addr(10_000), t0));
        let admitted = (0..1000).filter(|_| l.admit(addr(10_000), t0)).count();
        assert_eq!(admitted, 3);
    }
}
