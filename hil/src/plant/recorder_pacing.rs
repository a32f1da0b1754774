//! The plant never outruns the recorder.
//!
//! The recorder takes everything over lossless links, but a machine that cannot give it its
//! share at `--speed` (two CPU hogs, a CI runner) leaves it behind: its links' queues grow,
//! the stop at the end cuts off what it has not taken, and the recording — the verdict's
//! evidence — misses the last seconds. So before each step the plant looks at its own link's
//! backlog (what the recorder has not acknowledged taking; the plant's link carries most of a
//! run's frames and shares the recorder's one queue with every other link): above
//! [`BACKLOG_FRAMES`] it waits until the recorder is down to half of that, for at most
//! [`PATIENCE`] per step. Sim time slips behind `--speed`, as it does for a late payload.

use std::thread;
use std::time::{Duration, Instant};

/// Frames the recorder may be behind the plant: under a second of wall time for eight UAVs at
/// `--speed 20`, a few steps for hundreds.
pub const BACKLOG_FRAMES: u64 = 8192;

/// The longest the plant waits for the recorder before one step: below `net::STALL_WALL_S`
/// (1 s), so the payloads never take the wait for a stalled plant. A recorder that stays
/// behind gets one such wait per step, and the swarm flies at the recorder's pace.
pub const PATIENCE: Duration = Duration::from_millis(800);

const POLL: Duration = Duration::from_millis(2);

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

/// Waits while `backlog()` is above [`BACKLOG_FRAMES`] (see the module docs); returns how long.
pub fn wait_for_recorder(
    backlog: impl Fn() -> u64,
    counters: &mut RecorderPacingCounters,
) -> Duration {
    let first = backlog();
    counters.max_backlog = counters.max_backlog.max(first);
    if first <= BACKLOG_FRAMES {
        return Duration::ZERO;
    }
    let started = Instant::now();
    while backlog() > BACKLOG_FRAMES / 2 {
        if started.elapsed() >= PATIENCE {
            counters.patience_ran_out += 1;
            break;
        }
        thread::sleep(POLL);
    }
    let waited = started.elapsed();
    counters.waits += 1;
    counters.waited_wall_s += waited.as_secs_f64();
    waited
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    #[test]
    fn waits_only_when_behind_and_until_half_way() {
        let mut c = RecorderPacingCounters::default();
        assert_eq!(wait_for_recorder(|| BACKLOG_FRAMES, &mut c), Duration::ZERO);
        assert_eq!(c.waits, 0);
        // A recorder taking 1,000 frames per look, from twice the bound.
        let left = Cell::new(2 * BACKLOG_FRAMES);
        let looks = Cell::new(0u64);
        wait_for_recorder(
            || {
                looks.set(looks.get() + 1);
                let now = left.get();
                left.set(now.saturating_sub(1000));
                now
            },
            &mut c,
        );
        assert!(left.get() <= BACKLOG_FRAMES / 2 + 1000, "{}", left.get());
        assert!(
            left.get() + 2000 > BACKLOG_FRAMES / 2,
            "stopped waiting late"
        );
        assert_eq!((c.waits, c.patience_ran_out), (1, 0));
        assert_eq!(c.max_backlog, 2 * BACKLOG_FRAMES);
    }

    #[test]
    fn a_recorder_that_stays_behind_costs_one_patience_per_step() {
        let mut c = RecorderPacingCounters::default();
        let waited = wait_for_recorder(|| 10 * BACKLOG_FRAMES, &mut c);
        assert!(waited >= PATIENCE);
        assert_eq!((c.waits, c.patience_ran_out), (1, 1));
    }
}
