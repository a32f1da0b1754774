//! Per-source rate limits for a receiving socket, applied in its receiver thread before a
//! datagram is queued, verified or decoded: a flood from one socket costs the process a table
//! look-up per datagram and no more, and the main loop's queue keeps room for everyone else.
//!
//! Each source address (IP and port) has a token bucket: `per_s` datagrams a second, up to
//! `burst` at once. A legitimate sender stays far below its limit (the receiver sets it from
//! what that sender is specified to send, with room); what a source sends beyond it is dropped
//! and counted. The table holds at most [`MAX_SOURCES`] sources, so a flood from many ports
//! cannot grow it: an idle source's full bucket is forgotten first, and while the table is full
//! of busy sources a new one is refused (counted alike) until one falls idle.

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
            if self
                .swept
                .is_none_or(|at| now.saturating_duration_since(at) >= SWEEP_EVERY)
            {
                self.swept = Some(now);
                self.forget_idle(now);
            }
            if self.buckets.len() >= MAX_SOURCES {
                return false;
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
            .retain(|_, b| now.saturating_duration_since(b.at) < refill && b.tokens < burst);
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
    fn a_flood_from_many_ports_cannot_grow_the_table_or_evict_a_busy_sender() {
        let mut l = Limiter::new(SourceLimit::per_second(5.0));
        let t0 = Instant::now();
        assert!(l.admit(addr(7), t0));
        let mut refused = 0;
        for port in 10_000..(10_000 + 2 * MAX_SOURCES as u16) {
            if !l.admit(addr(port), t0) {
                refused += 1;
            }
        }
        assert_eq!(l.sources(), MAX_SOURCES);
        assert_eq!(refused, MAX_SOURCES + 1);
        // The busy sender kept its bucket (one token used, four left).
        assert_eq!((0..10).filter(|_| l.admit(addr(7), t0)).count(), 4);
        // Once the flood's sources have been idle for a refill, a new source gets in.
        let later = t0 + Duration::from_secs(2);
        assert!(l.admit(addr(9), later));
        assert!(l.sources() < MAX_SOURCES);
    }
}
