//! Stuck detection: a UAV that has not got closer to its goal for a while knows it.

/// The remaining distance must shrink by this much to count as progress (m): more than GPS
/// noise and a hover's wobble.
pub const PROGRESS_STEP_M: f64 = 3.0;
/// No progress for this long is being stuck (sim s): long enough for a dodge round a neighbour
/// (which can take the UAV away from its goal for a while), far shorter than the judge's
/// minute of stall.
pub const STUCK_AFTER_S: f64 = 20.0;

/// Watches the remaining route length to one goal.
#[derive(Clone, Debug, PartialEq)]
pub struct Progress {
    best_m: f64,
    since_s: f64,
}

impl Progress {
    /// Starts watching at `now_s` with `remaining_m` to go.
    pub fn new(now_s: f64, remaining_m: f64) -> Self {
        Self {
            best_m: remaining_m,
            since_s: now_s,
        }
    }

    /// Starts over (a new goal or a new route): the time without progress counts from now.
    pub fn restart(&mut self, now_s: f64, remaining_m: f64) {
        *self = Self::new(now_s, remaining_m);
    }

    /// A new route from where the UAV is (it lost sight of the old one): its length is
    /// measured afresh, but the time without progress goes on. A UAV that keeps losing sight
    /// of its route without getting anywhere is stuck all the same.
    pub fn rebase(&mut self, remaining_m: f64) {
        self.best_m = remaining_m;
    }

    /// Seconds since the last progress.
    pub fn stalled_for_s(&self, now_s: f64) -> f64 {
        now_s - self.since_s
    }

    /// Records the remaining length at `now_s`; true when the UAV is stuck (no progress for
    /// [`STUCK_AFTER_S`]). The clock restarts then, so a UAV that stays stuck is told again
    /// every [`STUCK_AFTER_S`].
    pub fn update(&mut self, now_s: f64, remaining_m: f64) -> bool {
        if remaining_m <= self.best_m - PROGRESS_STEP_M {
            self.best_m = remaining_m;
            self.since_s = now_s;
            return false;
        }
        if now_s - self.since_s >= STUCK_AFTER_S {
            self.restart(now_s, remaining_m.min(self.best_m));
            return true;
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steady_progress_is_never_stuck() {
        let mut p = Progress::new(0.0, 400.0);
        for k in 0..800 {
            let t = k as f64 * 0.25;
            assert!(!p.update(t, 400.0 - 1.25 * t), "t = {t}");
        }
    }

    #[test]
    fn hovering_is_stuck_after_the_delay_and_again_later() {
        let mut p = Progress::new(0.0, 100.0);
        let stuck: Vec<f64> = (0..200)
            .map(|k| k as f64 * 0.25)
            .filter(|&t| p.update(t, 100.0 + (t * 3.0).sin()))
            .collect();
        assert_eq!(stuck, vec![STUCK_AFTER_S, 2.0 * STUCK_AFTER_S]);
    }

    #[test]
    fn a_detour_that_ends_closer_is_progress() {
        let mut p = Progress::new(0.0, 100.0);
        // Away from the goal for 15 s, then past the best distance: the clock restarts there.
        assert!(!p.update(15.0, 130.0));
        assert!(!p.update(19.0, 90.0));
        assert!(!p.update(19.0 + STUCK_AFTER_S - 1.0, 89.0));
        assert!(p.update(19.0 + STUCK_AFTER_S, 89.0));
    }
}
