//! Clearance of every airborne UAV from every obstacle on ground truth: the closest, and one
//! encounter per interval in which a UAV was closer than the required clearance (R, the width by
//! which the paper expands obstacles), "inside" when it was within the obstacle itself.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use scenario::Obstacle;

use crate::geometry::signed_distance;
use crate::pairs::HYSTERESIS_M;

/// The closest any airborne UAV came to an obstacle boundary.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct MinClearance {
    /// Distance to the boundary (m; negative: inside).
    pub clearance_m: f64,
    /// The UAV.
    pub uav: u32,
    /// The obstacle (index in the scenario's list).
    pub obstacle: usize,
    /// When (sim s).
    pub t_s: f64,
}

/// An interval in which a UAV was closer to an obstacle than the required clearance: one
/// obstacle violation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ObstacleEncounter {
    /// The UAV.
    pub uav: u32,
    /// The obstacle (index in the scenario's list).
    pub obstacle: usize,
    /// Start (sim s).
    pub t_start_s: f64,
    /// End (sim s).
    pub t_end_s: f64,
    /// When the UAV was closest (sim s).
    pub t_min_s: f64,
    /// The least clearance (m; negative: inside).
    pub min_clearance_m: f64,
    /// Where the UAV was then `[x, y]`.
    pub at: [f64; 2],
    /// The UAV was inside the obstacle.
    pub inside: bool,
}

/// Watches every UAV against every obstacle.
#[derive(Clone, Debug)]
pub struct ObstacleTracker {
    obstacles: Vec<Obstacle>,
    required_m: f64,
    ground_height_m: f64,
    min: Option<MinClearance>,
    open: BTreeMap<(u32, usize), ObstacleEncounter>,
    closed: Vec<ObstacleEncounter>,
}

impl ObstacleTracker {
    /// A tracker of these obstacles with this required clearance.
    pub fn new(obstacles: Vec<Obstacle>, required_m: f64, ground_height_m: f64) -> Self {
        Self {
            obstacles,
            required_m,
            ground_height_m,
            min: None,
            open: BTreeMap::new(),
            closed: Vec::new(),
        }
    }

    /// The positions of all UAVs at `t_s`.
    pub fn observe(&mut self, t_s: f64, positions: &[(u32, [f64; 3])]) {
        for &(uav, p) in positions {
            for k in 0..self.obstacles.len() {
                let key = (uav, k);
                let c = if p[2] > self.ground_height_m {
                    signed_distance(&self.obstacles[k], [p[0], p[1]])
                } else {
                    f64::INFINITY
                };
                if c.is_finite() && self.min.as_ref().is_none_or(|m| c < m.clearance_m) {
                    self.min = Some(MinClearance {
                        clearance_m: c,
                        uav,
                        obstacle: k,
                        t_s,
                    });
                }
                match self.open.get_mut(&key) {
                    Some(e) if c < self.required_m + HYSTERESIS_M => {
                        e.t_end_s = t_s;
                        e.inside |= c < 0.0;
                        if c < e.min_clearance_m {
                            e.min_clearance_m = c;
                            e.t_min_s = t_s;
                            e.at = [p[0], p[1]];
                        }
                    }
                    Some(_) => {
                        if let Some(e) = self.open.remove(&key) {
                            self.closed.push(e);
                        }
                    }
                    None if c < self.required_m => {
                        self.open.insert(
                            key,
                            ObstacleEncounter {
                                uav,
                                obstacle: k,
                                t_start_s: t_s,
                                t_end_s: t_s,
                                t_min_s: t_s,
                                min_clearance_m: c,
                                at: [p[0], p[1]],
                                inside: c < 0.0,
                            },
                        );
                    }
                    None => {}
                }
            }
        }
    }

    /// The closest approach to any obstacle so far.
    pub fn min(&self) -> Option<&MinClearance> {
        self.min.as_ref()
    }

    /// Every obstacle encounter so far, in order of start.
    pub fn encounters(&self) -> Vec<ObstacleEncounter> {
        let mut all: Vec<ObstacleEncounter> = self
            .closed
            .iter()
            .chain(self.open.values())
            .cloned()
            .collect();
        all.sort_by(|a, b| {
            a.t_start_s
                .total_cmp(&b.t_start_s)
                .then((a.uav, a.obstacle).cmp(&(b.uav, b.obstacle)))
        });
        all
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flight_through_a_circle_is_one_inside_encounter() {
        let circle = Obstacle::Circle {
            center: [0.0, 0.0],
            radius_m: 30.0,
        };
        let mut t = ObstacleTracker::new(vec![circle], 15.0, 0.2);
        for k in 0..=100 {
            let x = -100.0 + 2.0 * k as f64;
            t.observe(k as f64, &[(7, [x, 10.0, 60.0]), (8, [x, 200.0, 60.0])]);
        }
        let e = t.encounters();
        assert_eq!(e.len(), 1);
        assert_eq!(e[0].uav, 7);
        assert!(e[0].inside);
        assert!((e[0].min_clearance_m + 20.0).abs() < 1e-9);
        assert_eq!(e[0].at, [0.0, 10.0]);
        assert!((t.min().unwrap().clearance_m + 20.0).abs() < 1e-9);
    }

    #[test]
    fn on_the_ground_nothing_counts() {
        let circle = Obstacle::Circle {
            center: [0.0, 0.0],
            radius_m: 30.0,
        };
        let mut t = ObstacleTracker::new(vec![circle], 15.0, 0.2);
        t.observe(0.0, &[(7, [0.0, 0.0, 0.0])]);
        assert!(t.encounters().is_empty());
        assert!(t.min().is_none());
    }
}
