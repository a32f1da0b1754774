//! Separation between every pair of UAVs on ground truth: the closest approach, and one
//! encounter per interval in which a pair was closer than the safe distance.
//!
//! The paper's separation profile (Figures 17, 21, 24) is the horizontal distance between pairs.
//! A pair counts only while both are airborne and within the 3-D gate's height difference: two
//! UAVs stacked 20 m apart are not in conflict (the avoidance's rang2 says so too). An encounter
//! ends only once the pair is [`HYSTERESIS_M`] beyond the limit again, so one close pass is one
//! encounter even when the distance wavers around the limit.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// How far beyond the limit a pair must get before its encounter is over (m).
pub const HYSTERESIS_M: f64 = 0.5;

/// The closest approach of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct MinSeparation {
    /// Horizontal distance (m).
    pub horizontal: f64,
    /// The pair (smaller id first).
    pub pair: (u32, u32),
    /// When (sim s).
    pub t_s: f64,
}

/// An interval in which a pair was closer than the safe distance: one separation violation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Encounter {
    /// The pair (smaller id first).
    pub pair: (u32, u32),
    /// Start (sim s).
    pub t_start_s: f64,
    /// End (sim s); the run's end if it never ended.
    pub t_end_s: f64,
    /// When the pair was closest (sim s).
    pub t_min_s: f64,
    /// The closest the pair came (m).
    pub min_distance_m: f64,
}

/// Watches every pair at every instant.
#[derive(Clone, Debug)]
pub struct PairTracker {
    limit_m: f64,
    max_height_diff_m: f64,
    ground_height_m: f64,
    min: Option<MinSeparation>,
    open: BTreeMap<(u32, u32), Encounter>,
    closed: Vec<Encounter>,
}

impl PairTracker {
    /// A tracker for this safe distance and 3-D gate.
    pub fn new(limit_m: f64, max_height_diff_m: f64, ground_height_m: f64) -> Self {
        Self {
            limit_m,
            max_height_diff_m,
            ground_height_m,
            min: None,
            open: BTreeMap::new(),
            closed: Vec::new(),
        }
    }

    /// The positions of all UAVs at `t_s`, sorted by id.
    pub fn observe(&mut self, t_s: f64, positions: &[(u32, [f64; 3])]) {
        let mut seen = Vec::new();
        for (i, &(a, pa)) in positions.iter().enumerate() {
            for &(b, pb) in &positions[i + 1..] {
                let Some(d) = self.distance(pa, pb) else {
                    continue;
                };
                let pair = (a.min(b), a.max(b));
                if self.min.as_ref().is_none_or(|m| d < m.horizontal) {
                    self.min = Some(MinSeparation {
                        horizontal: d,
                        pair,
                        t_s,
                    });
                }
                if let Some(e) = self.open.get_mut(&pair) {
                    if d < self.limit_m + HYSTERESIS_M {
                        seen.push(pair);
                        e.t_end_s = t_s;
                        if d < e.min_distance_m {
                            e.min_distance_m = d;
                            e.t_min_s = t_s;
                        }
                    }
                } else if d < self.limit_m {
                    seen.push(pair);
                    self.open.insert(
                        pair,
                        Encounter {
                            pair,
                            t_start_s: t_s,
                            t_end_s: t_s,
                            t_min_s: t_s,
                            min_distance_m: d,
                        },
                    );
                }
            }
        }
        let ended: Vec<(u32, u32)> = self
            .open
            .keys()
            .filter(|p| !seen.contains(p))
            .copied()
            .collect();
        for pair in ended {
            if let Some(e) = self.open.remove(&pair) {
                self.closed.push(e);
            }
        }
    }

    /// Horizontal distance of a pair that counts (both airborne, co-altitude).
    pub fn distance(&self, pa: [f64; 3], pb: [f64; 3]) -> Option<f64> {
        let airborne = pa[2] > self.ground_height_m && pb[2] > self.ground_height_m;
        if !airborne || (pa[2] - pb[2]).abs() > self.max_height_diff_m {
            return None;
        }
        Some((pa[0] - pb[0]).hypot(pa[1] - pb[1]))
    }

    /// The closest approach so far.
    pub fn min(&self) -> Option<&MinSeparation> {
        self.min.as_ref()
    }

    /// Every encounter so far, open ones included, in order of start.
    pub fn encounters(&self) -> Vec<Encounter> {
        let mut all: Vec<Encounter> = self
            .closed
            .iter()
            .chain(self.open.values())
            .cloned()
            .collect();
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
    fn a_close_pass_is_one_encounter_even_when_it_wavers() {
        let mut t = PairTracker::new(15.0, 10.0, 0.2);
        for (k, x) in [40.0, 14.0, 15.2, 10.0, 15.3, 12.0, 30.0]
            .iter()
            .enumerate()
        {
            t.observe(k as f64, &[(1, [0.0, 0.0, 60.0]), (2, [*x, 0.0, 60.0])]);
        }
        let e = t.encounters();
        assert_eq!(e.len(), 1, "{e:?}");
        assert_eq!(
            (e[0].t_start_s, e[0].t_end_s, e[0].t_min_s),
            (1.0, 5.0, 3.0)
        );
        assert_eq!(e[0].min_distance_m, 10.0);
        assert_eq!(t.min().unwrap().horizontal, 10.0);
    }

    #[test]
    fn two_passes_are_two_encounters() {
        let mut t = PairTracker::new(15.0, 10.0, 0.2);
        for (k, x) in [10.0, 20.0, 10.0].iter().enumerate() {
            t.observe(k as f64, &[(1, [0.0, 0.0, 60.0]), (2, [*x, 0.0, 60.0])]);
        }
        assert_eq!(t.encounters().len(), 2);
    }

    #[test]
    fn stacked_or_grounded_pairs_do_not_count() {
        let mut t = PairTracker::new(15.0, 10.0, 0.2);
        t.observe(0.0, &[(1, [0.0, 0.0, 60.0]), (2, [1.0, 0.0, 40.0])]);
        t.observe(1.0, &[(1, [0.0, 0.0, 0.0]), (2, [1.0, 0.0, 0.0])]);
        assert!(t.encounters().is_empty());
        assert!(t.min().is_none());
    }
}
