//! Separation between every pair of UAVs over a run: the minimum, and the violations.
//!
//! The paper's separation profile (Figures 17, 21, 24) is the horizontal distance between pairs.
//! A pair counts only while both are airborne and within the 3-D gate's height difference: two
//! UAVs stacked 20 m apart are not in conflict (that is what the avoidance's rang2 says too), and
//! on the ground the launch points are what they are.

use serde::Serialize;

/// The closest approach of a run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MinSeparation {
    /// Horizontal distance (m).
    pub horizontal: f64,
    /// The pair (smaller id first).
    pub pair: (u32, u32),
    /// When (sim s).
    pub t_s: f64,
}

/// A time interval in which a pair was closer than the safe distance.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Violation {
    /// The pair (smaller id first).
    pub pair: (u32, u32),
    /// Start (sim s).
    pub t_start_s: f64,
    /// End (sim s); the run's end if it never ended.
    pub t_end_s: f64,
    /// The closest the pair came in this interval (m).
    pub min_distance_m: f64,
}

/// Watches every pair at every step.
#[derive(Clone, Debug)]
pub struct SeparationTracker {
    safe_distance_m: f64,
    max_height_diff_m: f64,
    ground_height_m: f64,
    min: Option<MinSeparation>,
    open: Vec<Violation>,
    closed: Vec<Violation>,
}

impl SeparationTracker {
    /// A tracker for this safe distance and 3-D gate.
    pub fn new(safe_distance_m: f64, max_height_diff_m: f64, ground_height_m: f64) -> Self {
        Self {
            safe_distance_m,
            max_height_diff_m,
            ground_height_m,
            min: None,
            open: Vec::new(),
            closed: Vec::new(),
        }
    }

    /// The true positions of all UAVs at sim time `t_s`, sorted by id.
    pub fn observe(&mut self, t_s: f64, positions: &[(u32, [f64; 3])]) {
        let mut still_open = Vec::with_capacity(self.open.len());
        for (i, &(a, pa)) in positions.iter().enumerate() {
            for &(b, pb) in &positions[i + 1..] {
                let airborne = pa[2] > self.ground_height_m && pb[2] > self.ground_height_m;
                if !airborne || (pa[2] - pb[2]).abs() > self.max_height_diff_m {
                    continue;
                }
                let d = (pa[0] - pb[0]).hypot(pa[1] - pb[1]);
                let pair = (a.min(b), a.max(b));
                if self.min.as_ref().is_none_or(|m| d < m.horizontal) {
                    self.min = Some(MinSeparation {
                        horizontal: d,
                        pair,
                        t_s,
                    });
                }
                if d < self.safe_distance_m {
                    still_open.push(pair);
                    match self.open.iter_mut().find(|v| v.pair == pair) {
                        Some(v) => {
                            v.t_end_s = t_s;
                            v.min_distance_m = v.min_distance_m.min(d);
                        }
                        None => self.open.push(Violation {
                            pair,
                            t_start_s: t_s,
                            t_end_s: t_s,
                            min_distance_m: d,
                        }),
                    }
                }
            }
        }
        let (keep, done): (Vec<_>, Vec<_>) = self
            .open
            .drain(..)
            .partition(|v| still_open.contains(&v.pair));
        self.open = keep;
        self.closed.extend(done);
    }

    /// The height difference beyond which a pair is not in conflict (m).
    pub fn max_height_diff_m(&self) -> f64 {
        self.max_height_diff_m
    }

    /// The closest approach so far.
    pub fn min(&self) -> Option<&MinSeparation> {
        self.min.as_ref()
    }

    /// Every violation so far, open ones included, in order of start.
    pub fn violations(&self) -> Vec<Violation> {
        let mut all: Vec<Violation> = self.closed.iter().chain(&self.open).cloned().collect();
        all.sort_by(|a, b| {
            a.t_start_s
                .total_cmp(&b.t_start_s)
                .then(a.pair.cmp(&b.pair))
        });
        all
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_close_pass_is_one_violation_with_its_minimum() {
        let mut t = SeparationTracker::new(15.0, 10.0, 0.2);
        for (k, x) in [40.0, 20.0, 10.0, 12.0, 30.0].iter().enumerate() {
            t.observe(k as f64, &[(1, [0.0, 0.0, 60.0]), (2, [*x, 0.0, 60.0])]);
        }
        let v = t.violations();
        assert_eq!(v.len(), 1);
        assert_eq!(v[0].pair, (1, 2));
        assert_eq!((v[0].t_start_s, v[0].t_end_s), (2.0, 3.0));
        assert_eq!(v[0].min_distance_m, 10.0);
        assert_eq!(t.min().unwrap().horizontal, 10.0);
    }

    #[test]
    fn stacked_or_grounded_pairs_do_not_count() {
        let mut t = SeparationTracker::new(15.0, 10.0, 0.2);
        t.observe(0.0, &[(1, [0.0, 0.0, 60.0]), (2, [1.0, 0.0, 40.0])]);
        t.observe(1.0, &[(1, [0.0, 0.0, 0.0]), (2, [1.0, 0.0, 0.0])]);
        assert!(t.violations().is_empty());
        assert!(t.min().is_none());
    }
}
