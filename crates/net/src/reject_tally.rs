//! Rejected datagrams said once per interval and reason, never once each: a flood of forged or
//! malformed datagrams must not grow a process's log by a line per datagram.

use std::collections::BTreeMap;
use std::fmt::Display;
use std::time::{Duration, Instant};

/// How often a process says what it rejected.
pub const REJECT_LOG_EVERY: Duration = Duration::from_secs(5);

/// Rejections counted by reason since the last line.
#[derive(Debug)]
pub struct RejectTally {
    every: Duration,
    since: Instant,
    counts: BTreeMap<String, u64>,
}

impl RejectTally {
    /// A tally that gives a line at most every `every`.
    pub fn new(every: Duration) -> Self {
        Self {
            every,
            since: Instant::now(),
            counts: BTreeMap::new(),
        }
    }

    /// One datagram rejected for `reason`.
    pub fn note(&mut self, reason: impl Display) {
        *self.counts.entry(reason.to_string()).or_default() += 1;
    }

    /// The line for the interval that ended, once it has (`None` before, or if nothing was
    /// rejected).
    pub fn take_due(&mut self) -> Option<String> {
        if self.since.elapsed() < self.every {
            return None;
        }
        let wall_s = self.since.elapsed().as_secs_f64();
        self.since = Instant::now();
        if self.counts.is_empty() {
            return None;
        }
        let total: u64 = self.counts.values().sum();
        let reasons: Vec<String> = std::mem::take(&mut self.counts)
            .into_iter()
            .map(|(reason, n)| format!("{reason} {n}"))
            .collect();
        Some(format!(
            "{total} datagram(s) rejected in the last {wall_s:.0} s: {}",
            reasons.join(", ")
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_line_per_interval_with_the_count_of_each_reason() {
        let mut tally = RejectTally::new(Duration::ZERO);
        assert_eq!(tally.take_due(), None, "nothing rejected: nothing said");
        for _ in 0..1000 {
            tally.note("bad authentication tag");
        }
        tally.note("replay");
        let line = tally.take_due().expect("a line");
        assert!(
            line.starts_with("1001 datagram(s) rejected")
                && line.contains("bad authentication tag 1000, replay 1"),
            "{line}"
        );
        assert_eq!(tally.take_due(), None, "counted once");
    }

    #[test]
    fn nothing_is_said_before_the_interval_ends() {
        let mut tally = RejectTally::new(Duration::from_secs(3600));
        tally.note("replay");
        assert_eq!(tally.take_due(), None);
    }
}
