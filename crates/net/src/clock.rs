//! Clocks of the real processes (the cores never read one).

use std::time::{Instant, SystemTime, UNIX_EPOCH};

/// Wall-clock microseconds since the Unix epoch: the signing timestamp of real processes
/// (boards on a LAN keep their clocks within the verifier's window with NTP).
pub fn wall_us() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_micros() as u64)
}

/// Sim time between two plant samples: the last sample's time plus the wall time since,
/// scaled by the run's speed.
#[derive(Clone, Copy, Debug)]
pub struct SimClock {
    speed: f64,
    last_sim_s: f64,
    at: Option<Instant>,
}

impl SimClock {
    /// A clock for a run at `speed` × real time.
    pub fn new(speed: f64) -> Self {
        Self {
            speed,
            last_sim_s: 0.0,
            at: None,
        }
    }

    /// A sample of sim time `t_s` arrived now.
    pub fn observe(&mut self, t_s: f64) {
        if t_s >= self.last_sim_s || self.at.is_none() {
            self.last_sim_s = t_s;
            self.at = Some(Instant::now());
        }
    }

    /// Estimated sim time now.
    pub fn now_s(&self) -> f64 {
        match self.at {
            Some(at) => self.last_sim_s + at.elapsed().as_secs_f64() * self.speed,
            None => 0.0,
        }
    }

    /// Wall time to wait for `sim_s` of sim time.
    pub fn wall_for(&self, sim_s: f64) -> std::time::Duration {
        std::time::Duration::from_secs_f64((sim_s / self.speed).clamp(0.0, 3600.0))
    }

    /// True once a sample was seen.
    pub fn started(&self) -> bool {
        self.at.is_some()
    }
}
