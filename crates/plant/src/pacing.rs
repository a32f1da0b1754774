//! The plant never outruns a payload that keeps up with it.
//!
//! Sim time in `hil run` is the plant's step count, and the plant steps on the wall clock scaled
//! by `--speed`. On a machine that cannot give every process its share at that speed (a debug
//! build at `--speed 20`, a CI runner, two CPU hogs), a payload starved of CPU for 0.3 s of wall
//! time would miss 6 s of sim time: no command, no heartbeat, a "silent" UAV the flight stack
//! never caused. So before each step the plant waits, for a bounded wall time, until every
//! payload it is pacing has sent a command at most one command period (plus one sample) old.
//! Waiting moves the plant's schedule: sim time slips behind `--speed` instead of catching up
//! in a burst. A payload that does not answer within [`PATIENCE`] (dead, stopped, a board off
//! the LAN) is no longer waited for until it commands again; that costs one wait, and the
//! plant's command-loss hold takes over. The counts go into the run's notes.

use std::collections::{BTreeMap, BTreeSet};
use std::time::Duration;

/// The longest the plant waits for a late payload. Below `net::STALL_WALL_S` (1 s): the other
/// payloads and the GCS extrapolate sim time freely after that much wall time without a sample,
/// and would take the wait for a stalled plant.
pub const PATIENCE: Duration = Duration::from_millis(800);

/// How often the plant looks for the commands it waits for.
pub const POLL: Duration = Duration::from_millis(1);

/// Which payloads the plant waits for, and how much it waited.
#[derive(Debug)]
pub struct Pacer {
    /// A payload keeps up while its latest command was decided at most this long before the
    /// plant's time: one command period and one sample period.
    allowed_lag_s: f64,
    /// The decision time of each UAV's latest command.
    decided_s: BTreeMap<u32, f64>,
    /// UAVs the plant waits for (they have commanded, and not been given up on since).
    paced: BTreeSet<u32>,
    /// What the pacing cost, for the counters.
    pub counters: PacingCounters,
}

/// What the pacing did in a run.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct PacingCounters {
    /// Steps before which the plant waited for a late payload.
    pub waits: u64,
    /// Wall time spent waiting, seconds.
    pub waited_wall_s: f64,
    /// Times a payload did not answer within the patience and was no longer waited for.
    pub gave_up: u64,
}

impl Pacer {
    /// A pacer for commands every `command_period_s` and samples every `sample_period_s`.
    pub fn new(command_period_s: f64, sample_period_s: f64) -> Self {
        Self {
            allowed_lag_s: command_period_s + sample_period_s,
            decided_s: BTreeMap::new(),
            paced: BTreeSet::new(),
            counters: PacingCounters::default(),
        }
    }

    /// UAV `id` sent a command decided at `decided_s`, received at plant time `now_s`: a
    /// payload not paced (new, or given up on) is paced again once it has caught up.
    pub fn commanded(&mut self, id: u32, decided_s: f64, now_s: f64) {
        let latest = self.decided_s.entry(id).or_insert(decided_s);
        *latest = latest.max(decided_s);
        if *latest >= now_s - self.allowed_lag_s {
            self.paced.insert(id);
        }
    }

    /// The paced UAVs whose latest command is too old to step past `now_s`.
    pub fn behind(&self, now_s: f64) -> Vec<u32> {
        self.paced
            .iter()
            .copied()
            .filter(|id| {
                self.decided_s
                    .get(id)
                    .is_none_or(|&d| d < now_s - self.allowed_lag_s)
            })
            .collect()
    }

    /// UAV `id`'s payload is known dead (a scripted crash): never waited for again.
    pub fn forget(&mut self, id: u32) {
        self.paced.remove(&id);
    }

    /// The plant waited `waited` before a step; `late` did not answer in time.
    pub fn waited(&mut self, waited: Duration, late: &[u32]) {
        if waited.is_zero() {
            return;
        }
        self.counters.waits += 1;
        self.counters.waited_wall_s += waited.as_secs_f64();
        for id in late {
            tracing::warn!(
                id,
                patience_ms = PATIENCE.as_millis() as u64,
                "payload did not keep up: no longer waited for until it commands again"
            );
            self.paced.remove(id);
            self.counters.gave_up += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_payload_is_waited_for_once_it_commands_and_until_given_up() {
        let mut p = Pacer::new(0.25, 0.1);
        assert!(p.behind(10.0).is_empty(), "nobody commanded yet");
        p.commanded(7, 9.9, 10.0);
        assert!(p.behind(10.0).is_empty());
        assert!(
            p.behind(10.2).is_empty(),
            "0.3 s old: within a period and a sample"
        );
        assert_eq!(p.behind(10.3), vec![7]);
        p.waited(PATIENCE, &[7]);
        assert!(p.behind(10.3).is_empty(), "given up on");
        assert_eq!(p.counters.gave_up, 1);
        p.commanded(7, 9.95, 12.0);
        assert!(
            p.behind(12.0).is_empty(),
            "an old command does not make it paced again"
        );
        p.commanded(7, 11.9, 12.0);
        assert_eq!(p.behind(12.5), vec![7], "caught up: waited for again");
    }

    #[test]
    fn an_older_command_arriving_late_does_not_move_the_latest_back() {
        let mut p = Pacer::new(0.25, 0.1);
        p.commanded(1, 5.0, 5.0);
        p.commanded(1, 4.0, 5.0);
        assert!(p.behind(5.3).is_empty());
    }
}
