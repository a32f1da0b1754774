//! What the judge needs to know about a run before it starts: the limits, the obstacles, the
//! UAVs and their missions, and the faults the scenario scripted on purpose.

use serde::{Deserialize, Serialize};

use scenario::Obstacle;

/// A UAV of the run and what finishing its mission means.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UavPlan {
    /// UAV id.
    pub id: u32,
    /// Launch (and landing) point `[x, y]`.
    pub launch: [f64; 2],
    /// How far its farthest route point is from the launch point (m): a UAV much farther out
    /// than that has flown away.
    pub reach_m: f64,
}

/// A fault the scenario injects on purpose: events it explains are expected, not failures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScriptedFault {
    /// The UAV it concerns (`None`: every UAV).
    pub uav: Option<u32>,
    /// Start (sim s).
    pub from_s: f64,
    /// End (sim s).
    pub to_s: f64,
    /// How the summary names it (e.g. "outage of UAV 113, 20–22 s").
    pub what: String,
}

/// The judge's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct JudgeConfig {
    /// Pair safe distance `r_A + r_B` (m), horizontal.
    pub safe_distance_m: f64,
    /// Height difference beyond which a pair is not in conflict (the 3-D gate's rang2, m).
    pub max_height_diff_m: f64,
    /// At most this high a UAV is on the ground (m): pairs and obstacles count only airborne.
    pub ground_height_m: f64,
    /// Required clearance from every obstacle boundary (m): the paper's expansion width R.
    pub obstacle_clearance_m: f64,
    /// The static obstacles.
    pub obstacles: Vec<Obstacle>,
    /// The UAVs.
    pub uavs: Vec<UavPlan>,
    /// The mission ends with every UAV landed at its launch point (otherwise: one mission
    /// cycle each).
    pub recovers: bool,
    /// A UAV counts as landed at its launch point within this horizontal distance (m).
    pub landing_tolerance_m: f64,
    /// A UAV that sent no status for this long while others did went silent (sim s).
    pub silence_s: f64,
    /// An airborne UAV that stayed within [`JudgeConfig::stall_radius_m`] of one point this long
    /// is stalled there (sim s).
    pub stall_after_s: f64,
    /// See [`JudgeConfig::stall_after_s`] (m).
    pub stall_radius_m: f64,
    /// Rejected datagrams per second (all receivers) from which a second counts as stormy.
    pub storm_rate_per_s: u64,
    /// Stormy seconds in a row that make a rejected-datagram storm.
    pub storm_min_s: u32,
    /// The faults scripted on purpose.
    pub scripted: Vec<ScriptedFault>,
    /// How long after a scripted fault ends the events it caused may last (sim s).
    pub scripted_slack_s: f64,
    /// UAVs whose payload crashes on purpose, with the time (sim s): they are not required to
    /// finish (the others are, and every pair still counts).
    pub payload_crashes: Vec<(u32, f64)>,
}

impl JudgeConfig {
    /// The judge's defaults for these limits; obstacles, UAVs and faults are the caller's.
    pub fn new(safe_distance_m: f64, max_height_diff_m: f64, ground_height_m: f64) -> Self {
        Self {
            safe_distance_m,
            max_height_diff_m,
            ground_height_m,
            obstacle_clearance_m: safe_distance_m,
            obstacles: Vec::new(),
            uavs: Vec::new(),
            recovers: true,
            landing_tolerance_m: 10.0,
            silence_s: 5.0,
            stall_after_s: 60.0,
            stall_radius_m: 10.0,
            storm_rate_per_s: 10,
            storm_min_s: 3,
            scripted: Vec::new(),
            scripted_slack_s: 10.0,
            payload_crashes: Vec::new(),
        }
    }
}
