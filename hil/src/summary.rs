//! `summary.json`: the verdict of a run (fields as in DESIGN.md).

use std::collections::BTreeMap;

use proto::uav_to_uav::UavMode;
use serde::Serialize;

use crate::separation::{MinSeparation, Violation};

/// Per-UAV outcome.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct UavResult {
    /// UAV id.
    pub id: u32,
    /// Flight mode at the end of the run.
    pub final_mode: String,
    /// Landed within the landing tolerance of its launch point.
    pub landed: bool,
    /// Mission cycles done (patrol cycles; 1 for a goto that arrived).
    pub cycles_done: u32,
    /// Horizontal distance flown (m).
    pub path_length_m: f64,
    /// Where it ended up, horizontal distance from its launch point (m).
    pub distance_from_launch_m: f64,
    /// Its process died or it went silent (a lost UAV, not a lost run).
    pub lost: bool,
}

impl UavResult {
    /// The result of scenario UAV `u` that ended at `position` in `mode` (`None`: never heard)
    /// after `cycles_done` mission cycles and `path_length_m` of flight. Landed means: in mode
    /// Landed, on the ground (height at most `ground_m`: more than 0.2 m when `position` is a
    /// noisy GPS fix), within [`crate::LANDING_TOLERANCE_M`] of its launch point.
    pub fn new(
        u: &scenario::Uav,
        mode: Option<UavMode>,
        position: [f64; 3],
        ground_m: f64,
        (cycles_done, path_length_m): (u32, f64),
    ) -> Self {
        let from_launch = (position[0] - u.start[0]).hypot(position[1] - u.start[1]);
        let on_ground = position[2] <= ground_m;
        Self {
            id: u.id,
            final_mode: mode.map_or("never heard".into(), |m| format!("{m:?}")),
            landed: mode == Some(UavMode::Landed)
                && on_ground
                && from_launch <= crate::LANDING_TOLERANCE_M,
            cycles_done,
            path_length_m,
            distance_from_launch_m: from_launch,
            lost: mode.is_none(),
        }
    }
}

/// Counts of one MCAP topic over the run.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct TopicRecord {
    /// Messages the recording holds.
    pub recorded: u64,
    /// Messages its sender says it sent (`None`: the sender does not count this topic alone).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sent: Option<u64>,
}

/// The recorded count of every topic.
pub fn recorded_topics(counts: &BTreeMap<String, u64>) -> BTreeMap<String, TopicRecord> {
    counts
        .iter()
        .map(|(topic, &recorded)| {
            let r = TopicRecord {
                recorded,
                sent: None,
            };
            (topic.clone(), r)
        })
        .collect()
}

/// Counts of one kind of message over the run.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct TopicCount {
    /// Sent by the senders (their own counters).
    pub sent: u64,
    /// Delivered to receivers (copies).
    pub delivered: u64,
    /// Dropped by the air (copies).
    pub dropped: u64,
    /// Rejected by receivers' verification.
    pub rejected: u64,
    /// Written to the recording.
    pub recorded: u64,
}

/// The whole verdict.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// `sim` (one process, virtual time) or `run` (real processes).
    pub kind: String,
    /// Seed of the run's random models.
    pub seed: u64,
    /// Sim time at the end (s).
    pub duration_s: f64,
    /// Every UAV finished its mission (landed at its launch point when the mission recovers).
    pub all_completed: bool,
    /// Per-UAV results, by id.
    pub uavs: Vec<UavResult>,
    /// Closest approach of any co-altitude airborne pair.
    pub min_separation_m: Option<MinSeparation>,
    /// Safe distance the run was judged against (m).
    pub safe_distance_m: f64,
    /// Intervals in which a pair was closer than the safe distance.
    pub violations: Vec<Violation>,
    /// Closest any airborne UAV came to an obstacle's boundary (m; negative = inside).
    pub min_obstacle_clearance_m: Option<f64>,
    /// Message counts per kind.
    pub messages: BTreeMap<String, TopicCount>,
    /// Message counts per MCAP topic: what the recording holds, and what the sender counted
    /// where it counts per topic (each payload's commands, heartbeats and decisions, the GCS's
    /// commands, the air's reports in `hil run`).
    pub topics: BTreeMap<String, TopicRecord>,
    /// Where the GCS timeline ended.
    pub gcs_phase: String,
    /// Notes for a person (lost UAVs, process failures, forged datagrams...).
    pub notes: Vec<String>,
}

impl Summary {
    /// The run passed: all completed and no violation.
    pub fn passed(&self) -> bool {
        self.all_completed && self.violations.is_empty()
    }

    /// A few lines for the terminal.
    pub fn verdict(&self) -> String {
        let mut out = String::new();
        let landed = self.uavs.iter().filter(|u| u.landed).count();
        out += &format!(
            "{}: {} after {:.1} s sim time — {}/{} landed, mission {}\n",
            self.scenario,
            if self.passed() { "PASS" } else { "FAIL" },
            self.duration_s,
            landed,
            self.uavs.len(),
            if self.all_completed {
                "completed"
            } else {
                "NOT completed"
            },
        );
        match &self.min_separation_m {
            Some(m) => {
                out += &format!(
                    "minimum separation {:.1} m between {} and {} at t = {:.1} s (safe distance {:.1} m)\n",
                    m.horizontal, m.pair.0, m.pair.1, m.t_s, self.safe_distance_m
                )
            }
            None => out += "minimum separation: no co-altitude airborne pair\n",
        }
        if let Some(c) = self.min_obstacle_clearance_m {
            out += &format!("minimum obstacle clearance {c:.1} m\n");
        }
        out += &format!("violations: {}\n", self.violations.len());
        for v in &self.violations {
            out += &format!(
                "  {}–{}: {:.1}–{:.1} s, closest {:.1} m\n",
                v.pair.0, v.pair.1, v.t_start_s, v.t_end_s, v.min_distance_m
            );
        }
        out += "messages (sent / delivered / dropped / rejected / recorded):\n";
        for (topic, c) in &self.messages {
            out += &format!(
                "  {topic:<16} {} / {} / {} / {} / {}\n",
                c.sent, c.delivered, c.dropped, c.rejected, c.recorded
            );
        }
        for n in &self.notes {
            out += &format!("note: {n}\n");
        }
        out
    }
}
