//! One line of `runs.jsonl`: what one run of a campaign gave. Everything in it is deterministic
//! for a campaign and run index (wall time is kept apart, in `timing.jsonl`), so the lines of
//! one campaign are identical whatever `--jobs`, shard or machine ran them.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// The outcome of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// Run index k in the campaign (0-based).
    pub index: u64,
    /// The generated scenario's name (`<campaign>-<k>`).
    pub scenario: String,
    /// The scenario's seed.
    pub seed: u64,
    /// The value of every campaign axis for this run, by axis name (e.g. `"uavs": 12`,
    /// `"network.loss": 0.2`, `"layout": "antipodal"`): what the report breaks rates down by.
    pub params: BTreeMap<String, serde_json::Value>,
    /// "PASS", "FAIL", or "CRASH" (the simulation itself returned an error).
    pub verdict: String,
    /// Why it failed, as classes (see [`FailureClass`]); empty on PASS.
    pub failure_classes: Vec<String>,
    /// Number of UAVs.
    pub uavs: u32,
    /// UAVs that finished their mission.
    pub completed: u32,
    /// UAVs that did not finish, by reason class (`stalled`, `lost`, `failsafe`,
    /// `still_flying`, `landed_off_pad`, `landed_in_the_air`, `never_heard`).
    pub incomplete: BTreeMap<String, u32>,
    /// Separation violations (pair encounters below the safe distance).
    pub violations: u32,
    /// Obstacle violations (closer than R to an obstacle, inside included).
    pub obstacle_violations: u32,
    /// Obstacle violations with the UAV inside the obstacle.
    pub obstacle_intrusions: u32,
    /// Closest approach of any pair, on ground truth (m).
    pub min_separation_m: Option<f64>,
    /// Closest approach to an obstacle, on ground truth (m; negative: inside).
    pub min_obstacle_clearance_m: Option<f64>,
    /// Unexpected events, by kind.
    pub events: BTreeMap<String, u32>,
    /// Sim time of the run (s).
    pub sim_time_s: f64,
    /// UAV-hours simulated (UAVs × sim time).
    pub uav_hours: f64,
    /// Mean over the UAVs that finished of (time to finish ÷ straight-line time at V_M), the
    /// extra time avoidance and guidance cost; `None` when none finished.
    pub mean_time_ratio: Option<f64>,
    /// The error of a CRASH.
    pub error: Option<String>,
}

/// The failure classes of a run, as strings in [`RunRecord::failure_classes`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureClass {
    /// A pair came closer than the safe distance.
    Separation,
    /// A UAV came closer to an obstacle than R, or entered it.
    Obstacle,
    /// A mission did not complete.
    Incomplete,
    /// An unexpected event (failsafe, silent UAV, ...).
    Event,
    /// The simulation failed.
    Crash,
}

impl FailureClass {
    /// Its name in records and reports.
    pub fn name(self) -> &'static str {
        match self {
            FailureClass::Separation => "separation",
            FailureClass::Obstacle => "obstacle",
            FailureClass::Incomplete => "incomplete",
            FailureClass::Event => "event",
            FailureClass::Crash => "crash",
        }
    }
}

/// Wall time of one run, kept out of [`RunRecord`] so that records stay deterministic.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunTiming {
    /// Run index k.
    pub index: u64,
    /// Wall time of the simulation (s).
    pub wall_s: f64,
}
