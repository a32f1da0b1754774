//! Rejected datagrams recorded as evidence, in bounded space: per second of sim time and per
//! reason, the first [`KEEP_PER_S`] are recorded one by one (exact bytes on `/net/raw`), the
//! rest once, as one `/net/rejected` record whose `count` says how many it stands for (with the
//! last one's bytes). A flood of 100,000 datagrams/s then costs the recording a few hundred
//! records per second instead of all of them, and the judge still counts every one.

use std::collections::BTreeMap;

/// Rejected datagrams recorded one by one per sim second and reason.
pub const KEEP_PER_S: u64 = 32;

/// The datagrams of one (second, reason) beyond [`KEEP_PER_S`], not recorded yet.
pub struct Surplus {
    pub reason: String,
    pub count: u64,
    /// The last one's bytes, as a sample.
    pub bytes: Vec<u8>,
    /// Its sim time.
    pub t_s: f64,
}

/// What to do with one rejected datagram.
#[derive(Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Record it as it is.
    Record,
    /// Counted into the second's surplus.
    Counted,
}

#[derive(Default)]
pub struct RejectSampler {
    second: Option<i64>,
    kept: BTreeMap<String, u64>,
    surplus: BTreeMap<String, Surplus>,
}

impl RejectSampler {
    /// One rejected datagram at sim time `t_s`; the surplus of seconds that ended goes to
    /// `flush` first.
    pub fn note(
        &mut self,
        t_s: f64,
        reason: &str,
        bytes: &[u8],
        flush: &mut dyn FnMut(Surplus),
    ) -> Verdict {
        let second = t_s.floor() as i64;
        if self.second != Some(second) {
            self.finish(flush);
            self.second = Some(second);
        }
        let kept = self.kept.entry(reason.to_string()).or_default();
        if *kept < KEEP_PER_S {
            *kept += 1;
            return Verdict::Record;
        }
        let s = self
            .surplus
            .entry(reason.to_string())
            .or_insert_with(|| Surplus {
                reason: reason.to_string(),
                count: 0,
                bytes: Vec::new(),
                t_s,
            });
        s.count += 1;
        s.t_s = t_s;
        s.bytes.clear();
        s.bytes.extend_from_slice(bytes);
        Verdict::Counted
    }

    /// Hands over the surplus not recorded yet (at a new second, and at the end).
    pub fn finish(&mut self, flush: &mut dyn FnMut(Surplus)) {
        self.kept.clear();
        for (_, s) in std::mem::take(&mut self.surplus) {
            flush(s);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_rejection_is_counted_in_bounded_records() {
        let mut sampler = RejectSampler::default();
        let mut records: Vec<(f64, String, u64)> = Vec::new();
        let mut flushed = Vec::new();
        // 10,000 of one reason and 10 of another in second 3, then one in second 4.
        for i in 0..10_000u64 {
            let t = 3.0 + i as f64 * 1e-4;
            let mut flush = |s: Surplus| flushed.push((s.t_s, s.reason, s.count));
            if sampler.note(t, "bad tag", &i.to_le_bytes(), &mut flush) == Verdict::Record {
                records.push((t, "bad tag".into(), 1));
            }
        }
        for _ in 0..10 {
            let mut flush = |s: Surplus| flushed.push((s.t_s, s.reason, s.count));
            assert_eq!(
                sampler.note(3.5, "bad magic", b"x", &mut flush),
                Verdict::Record
            );
        }
        assert!(flushed.is_empty(), "second 3 has not ended");
        let mut flush = |s: Surplus| flushed.push((s.t_s, s.reason, s.count));
        assert_eq!(
            sampler.note(4.2, "bad tag", b"y", &mut flush),
            Verdict::Record
        );
        assert_eq!(records.len() as u64, KEEP_PER_S);
        assert_eq!(flushed.len(), 1);
        assert_eq!(flushed[0].1, "bad tag");
        assert_eq!(flushed[0].2, 10_000 - KEEP_PER_S);
        assert!((3.0..4.0).contains(&flushed[0].0));
        let mut rest = Vec::new();
        sampler.finish(&mut |s: Surplus| rest.push(s.count));
        assert!(
            rest.is_empty(),
            "one in second 4 was recorded, nothing left"
        );
    }
}
