//! The plant never outruns the recorder.
//!
//! The recorder takes everything over lossless links, but a machine that cannot give it its
//! share at `--speed` (two CPU hogs, a CI runner) leaves it behind: its links' queues grow,
//! the stop at the end cuts off what it has not taken, and what it records late is stamped
//! late (a heartbeat filed seconds after the states of its time reads as a UAV gone silent).
//! So before each step the plant looks at its own link's backlog — what the recorder has not
//! acknowledged handling; the plant's link carries most of a run's frames and shares the
//! recorder's one queue with every other link — and lets it be at most what the plant sent in
//! the last [`BEHIND_S`] of sim time. Above that it waits until the recorder is down to half,
//! for at most [`PATIENCE`] per step. Sim time slips behind `--speed`, as it does for a late
//! payload.

use std::collections::VecDeque;
use std::thread;
use std::time::{Duration, Instant};

/// How far (sim seconds of the plant's own traffic) the recorder may be behind: well below the
/// judge's 5 s of silence that makes a UAV "gone silent", above a moment's starvation.
pub const BEHIND_S: f64 = 2.0;

/// The smallest backlog ever waited for, frames (a step's worth for a few UAVs).
const MIN_BACKLOG: u64 = 64;

/// The longest the plant waits for the recorder before one step: below `net::STALL_WALL_S`
/// (1 s), so the payloads never take the wait for a stalled plant. A recorder that stays
/// behind gets one such wait per step, and the swarm flies at the recorder's pace.
pub const PATIENCE: Duration = Duration::from_millis(800);

const POLL: Duration = Duration::from_millis(1);

/// What waiting for the recorder cost in a run.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct RecorderPacingCounters {
    /// Steps before which the plant waited for the recorder.
    pub waits: u64,
    /// Wall time spent waiting, seconds.
    pub waited_wall_s: f64,
    /// Waits that ended at [`PATIENCE`] with the recorder still behind.
    pub patience_ran_out: u64,
    /// The largest backlog seen, frames.
    pub max_backlog: u64,
}

/// The plant's traffic of the last [`BEHIND_S`] and what waiting cost.
#[derive(Debug)]
pub struct RecorderPacer {
    /// Frames sent by the end of each of the last steps (oldest first).
    sent_by_step: VecDeque<u64>,
    window_steps: usize,
    pub counters: RecorderPacingCounters,
}

impl RecorderPacer {
    /// A pacer for steps of `sample_period_s`.
    pub fn new(sample_period_s: f64) -> Self {
        let window_steps = (BEHIND_S / sample_period_s).ceil().max(1.0) as usize;
        Self {
            sent_by_step: VecDeque::with_capacity(window_steps + 1),
            window_steps,
            counters: RecorderPacingCounters::default(),
        }
    }

    /// The plant has sent `sent` frames in all by the end of a step.
    pub fn stepped(&mut self, sent: u64) {
        self.sent_by_step.push_back(sent);
        if self.sent_by_step.len() > self.window_steps + 1 {
            self.sent_by_step.pop_front();
        }
    }

    /// The backlog allowed now: the frames of the last [`BEHIND_S`].
    pub fn allowed(&self) -> u64 {
        let (first, last) = (self.sent_by_step.front(), self.sent_by_step.back());
        let recent = match (first, last) {
            (Some(a), Some(b)) => b - a,
            _ => 0,
        };
        recent.max(MIN_BACKLOG)
    }

    /// Waits while `backlog()` is above [`Self::allowed`] (see the module docs); returns how
    /// long.
    pub fn wait(&mut self, backlog: impl Fn() -> u64) -> Duration {
        let allowed = self.allowed();
        let first = backlog();
        self.counters.max_backlog = self.counters.max_backlog.max(first);
        if first <= allowed {
            return Duration::ZERO;
        }
        let started = Instant::now();
        while backlog() > allowed / 2 {
            if started.elapsed() >= PATIENCE {
                self.counters.patience_ran_out += 1;
                break;
            }
            thread::sleep(POLL);
        }
        let waited = started.elapsed();
        self.counters.waits += 1;
        self.counters.waited_wall_s += waited.as_secs_f64();
        waited
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    /// A pacer that has seen 40 steps of 0.1 s with 30 frames each.
    fn pacer() -> RecorderPacer {
        let mut p = RecorderPacer::new(0.1);
        for step in 1..=40 {
            p.stepped(30 * step);
        }
        p
    }

    #[test]
    fn the_allowed_backlog_is_the_traffic_of_the_last_two_seconds() {
        assert_eq!(pacer().allowed(), 600);
        let mut quiet = RecorderPacer::new(0.1);
        quiet.stepped(0);
        assert_eq!(quiet.allowed(), MIN_BACKLOG);
    }

    #[test]
    fn waits_only_when_behind_and_until_half_way() {
        let mut p = pacer();
        assert_eq!(p.wait(|| 600), Duration::ZERO);
        assert_eq!(p.counters.waits, 0);
        // A recorder handling 20 frames per look, from twice the allowed backlog.
        let left = Cell::new(1200u64);
        p.wait(|| {
            let now = left.get();
            left.set(now.saturating_sub(20));
            now
        });
        assert!(left.get() <= 300 && left.get() + 40 > 300, "{}", left.get());
        assert_eq!((p.counters.waits, p.counters.patience_ran_out), (1, 0));
        assert_eq!(p.counters.max_backlog, 1200);
    }

    #[test]
    fn a_recorder_that_stays_behind_costs_one_patience_per_step() {
        let mut p = pacer();
        let waited = p.wait(|| 10_000);
        assert!(waited >= PATIENCE);
        assert_eq!((p.counters.waits, p.counters.patience_ran_out), (1, 1));
    }
}
