//! The judge of a swarm-hil run: the one place where a run's verdict is decided, the same for
//! `hil sim`, `hil run` and `hil replay`.
//!
//! It is fed what happened, in time order, and says whether the run passed:
//! - **separation** on ground truth: the closest approach of any co-altitude airborne pair and
//!   one [`Encounter`] per interval a pair spent below the safe distance ([`pairs`]);
//! - **obstacle clearance** on ground truth: one [`ObstacleEncounter`] per interval a UAV spent
//!   closer to an obstacle than the required clearance R — the width by which the paper (§3.3.2,
//!   Figure 11) expands obstacles, the safe distance — "inside" when it entered it ([`obstacles`]);
//! - **events**: failsafes, stale plant data, a silent GCS, UAVs that went silent, processes
//!   that died, rejected-datagram storms; those a scripted `[[fault]]` explains are expected
//!   ([`events`]);
//! - **completion** per UAV, with the reason when it did not finish ([`completion`]).
//!
//! PASS means: no separation violation, no obstacle violation, every mission complete, and no
//! unexpected event. A pure library: no clock, no I/O.
//!
//! ```
//! use judge::{Judge, JudgeConfig, UavPlan};
//!
//! let mut config = JudgeConfig::new(15.0, 10.0, 0.2);
//! config.uavs = vec![
//!     UavPlan { id: 1, launch: [0.0, 0.0], reach_m: 200.0 },
//!     UavPlan { id: 2, launch: [100.0, 0.0], reach_m: 200.0 },
//! ];
//! let mut judge = Judge::new(config);
//! judge.truth(10.0, &[(1, [0.0, 0.0, 60.0]), (2, [12.0, 0.0, 60.0])]);
//! let j = judge.finish(10.0);
//! assert!(!j.passed());
//! assert_eq!(j.violations.len(), 1);
//! ```

mod completion;
mod config;
pub mod events;
mod geometry;
pub mod obstacles;
pub mod pairs;

use std::collections::BTreeMap;

use proto::uav_to_gcs::UavStatus;
use proto::uav_to_uav::Heartbeat;
use serde::{Deserialize, Serialize};

pub use completion::{PAYLOAD_CRASHED, UavProgress, UavVerdict};
pub use config::{JudgeConfig, ScriptedFault, UavPlan};
pub use events::{Event, EventKind, EventLog};
pub use geometry::signed_distance;
pub use obstacles::{MinClearance, ObstacleEncounter, ObstacleTracker};
pub use pairs::{Encounter, MinSeparation, PairTracker};

/// Events the payloads report within this long of the plant's last step are taken for the
/// run's stop (s of sim time).
pub const SHUTDOWN_GUARD_S: f64 = 1.0;

/// Everything the judge decided about a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Judgement {
    /// "PASS" or "FAIL".
    pub verdict: String,
    /// Why it failed, one line per reason (empty on PASS).
    pub failures: Vec<String>,
    /// What positions were judged: "ground truth", or the states the UAVs were given when a
    /// recording holds no truth.
    pub judged_on: String,
    /// Every UAV finished its mission.
    pub all_completed: bool,
    /// Per-UAV outcomes, by id.
    pub uavs: Vec<UavVerdict>,
    /// The pair safe distance judged against (m).
    pub safe_distance_m: f64,
    /// Closest approach of any co-altitude airborne pair.
    pub min_separation_m: Option<MinSeparation>,
    /// Separation violations: one per interval a pair spent below the safe distance.
    pub violations: Vec<Encounter>,
    /// Required clearance from every obstacle (m).
    pub required_obstacle_clearance_m: f64,
    /// How the required clearance is defined.
    pub obstacle_clearance_rule: String,
    /// Closest any airborne UAV came to an obstacle boundary.
    pub min_obstacle_clearance: Option<MinClearance>,
    /// The same distance alone (m; negative: inside).
    pub min_obstacle_clearance_m: Option<f64>,
    /// Obstacle violations: one per interval a UAV spent closer than the required clearance.
    pub obstacle_violations: Vec<ObstacleEncounter>,
    /// Events, expected (scripted) or not.
    pub events: Vec<Event>,
}

impl Judgement {
    /// The run passed.
    pub fn passed(&self) -> bool {
        self.verdict == "PASS"
    }

    /// The events no scripted fault explains.
    pub fn unexpected_events(&self) -> impl Iterator<Item = &Event> {
        self.events.iter().filter(|e| e.expected_by.is_none())
    }
}

/// The positions of the UAVs at one instant, by id.
type Positions = Vec<(u32, [f64; 3])>;

/// Follows one run.
#[derive(Clone, Debug)]
pub struct Judge {
    config: JudgeConfig,
    pairs: PairTracker,
    obstacles: ObstacleTracker,
    events: EventLog,
    uavs: BTreeMap<u32, UavProgress>,
    judged_on: String,
    /// Truth samples of the current instant, gathered one UAV at a time.
    instant: Option<(f64, Positions)>,
    /// The last instant of ground truth: the plant's last step.
    last_truth_s: Option<f64>,
    /// Each UAV's latest reported mode.
    modes: BTreeMap<u32, proto::uav_to_uav::UavMode>,
    /// Since when every UAV has reported Landed (`None` while one has not, or took off again).
    all_landed_s: Option<f64>,
}

impl Judge {
    /// A judge for a run with these settings.
    pub fn new(config: JudgeConfig) -> Self {
        let uavs = config
            .uavs
            .iter()
            .map(|u| (u.id, UavProgress::new(u.clone())))
            .collect();
        Self {
            pairs: PairTracker::new(
                config.safe_distance_m,
                config.max_height_diff_m,
                config.ground_height_m,
            ),
            obstacles: ObstacleTracker::new(
                config.obstacles.clone(),
                config.obstacle_clearance_m,
                config.ground_height_m,
            ),
            events: EventLog::new(config.silence_s),
            uavs,
            judged_on: "ground truth".into(),
            instant: None,
            last_truth_s: None,
            modes: BTreeMap::new(),
            all_landed_s: None,
            config,
        }
    }

    /// Says what the positions given to [`Judge::truth`] really are, when they are not the
    /// ground truth (an old recording).
    pub fn judged_on(&mut self, what: &str) {
        self.judged_on = what.to_string();
    }

    /// The true positions of every UAV at one instant, sorted by id.
    pub fn truth(&mut self, t_s: f64, positions: &[(u32, [f64; 3])]) {
        self.last_truth_s = Some(self.last_truth_s.map_or(t_s, |l| l.max(t_s)));
        self.pairs.observe(t_s, positions);
        self.obstacles.observe(t_s, positions);
        for &(id, p) in positions {
            if let Some(u) = self.uavs.get_mut(&id) {
                u.truth(t_s, p, &self.config);
            }
        }
    }

    /// The true position of one UAV at `t_s`: samples of one instant (the same `t_s`) are
    /// judged together once the next instant begins (or at [`Judge::finish`]).
    pub fn truth_sample(&mut self, t_s: f64, id: u32, position: [f64; 3]) {
        if self.instant.as_ref().is_some_and(|(t, _)| *t != t_s) {
            self.end_instant();
        }
        self.instant
            .get_or_insert_with(|| (t_s, Vec::new()))
            .1
            .push((id, position));
    }

    fn end_instant(&mut self) {
        if let Some((t, mut batch)) = self.instant.take() {
            batch.sort_by_key(|(id, _)| *id);
            batch.dedup_by_key(|(id, _)| *id);
            self.truth(t, &batch);
        }
    }

    /// A status report of UAV `id` (as its payload sent it).
    pub fn status(&mut self, t_s: f64, id: u32, s: &UavStatus) {
        self.events.status(t_s, id, s);
        self.modes.insert(id, s.mode);
        let landed = |id: &u32| self.modes.get(id) == Some(&proto::uav_to_uav::UavMode::Landed);
        if !self.uavs.is_empty() && self.uavs.keys().all(landed) {
            self.all_landed_s.get_or_insert(t_s);
        } else {
            self.all_landed_s = None;
        }
        if let Some(u) = self.uavs.get_mut(&id) {
            u.status(t_s, s, &self.config);
        }
    }

    /// A heartbeat of UAV `id` (as it sent it).
    pub fn heartbeat(&mut self, t_s: f64, id: u32, hb: &Heartbeat) {
        self.events.heartbeat(t_s, id, hb);
    }

    /// `n` datagrams rejected by a receiver whose counters the statuses do not carry (the
    /// recorder, the GCS).
    pub fn rejected(&mut self, t_s: f64, n: u64) {
        self.events.rejections(t_s, n);
    }

    /// An event seen from outside the recording (a process that died, a GCS report).
    pub fn event(&mut self, e: Event) {
        self.events.add(e);
    }

    /// The closest approach so far (for progress lines).
    pub fn min_separation(&self) -> Option<&MinSeparation> {
        self.pairs.min()
    }

    /// The verdict of the run that ended at `end_s`.
    pub fn finish(mut self, end_s: f64) -> Judgement {
        self.end_instant();
        let config = self.config;
        // Once the plant has made its last step the run is being stopped: what the payloads
        // report then (failsafe, a silent GCS) is the stop, not the flight. So is what they
        // report once everyone has landed: the GCS ends when its mission is done, and a
        // supervisor stops the rest a moment later (seconds of sim time on a loaded machine).
        let shutdown_s = self
            .last_truth_s
            .map_or(f64::INFINITY, |t| t - SHUTDOWN_GUARD_S)
            .min(self.all_landed_s.unwrap_or(f64::INFINITY));
        let events = self.events.finish(end_s, shutdown_s, &config);
        let silent_for_good = |id: u32| {
            events
                .iter()
                .filter(|e| e.uav == Some(id) && e.t_end_s >= end_s)
                .find(|e| matches!(e.kind, EventKind::WentSilent | EventKind::PayloadDied))
                .map(|e| e.t_start_s)
        };
        let uavs: Vec<UavVerdict> = self
            .uavs
            .iter()
            .map(|(&id, u)| {
                let mut v = u.verdict(end_s, silent_for_good(id), &config);
                if let Some(&(_, at_s)) = config.payload_crashes.iter().find(|(c, _)| *c == id)
                    && at_s <= end_s
                {
                    v.excuse_crash(at_s);
                }
                v
            })
            .collect();
        let violations = self.pairs.encounters();
        let obstacle_violations = self.obstacles.encounters();
        let all_completed = uavs.iter().all(|u| u.completed);
        let mut failures = Vec::new();
        for v in &violations {
            failures.push(format!(
                "UAVs {} and {} {:.1} m apart at t = {:.1} s (safe distance {:.1} m; below it {:.1}–{:.1} s)",
                v.pair.0,
                v.pair.1,
                v.min_distance_m,
                v.t_min_s,
                config.safe_distance_m,
                v.t_start_s,
                v.t_end_s
            ));
        }
        for o in &obstacle_violations {
            failures.push(format!(
                "UAV {} {} obstacle {} at t = {:.1} s: clearance {:.1} m (required {:.1} m; {:.1}–{:.1} s)",
                o.uav,
                if o.inside { "INSIDE" } else { "too close to" },
                o.obstacle,
                o.t_min_s,
                o.min_clearance_m,
                config.obstacle_clearance_m,
                o.t_start_s,
                o.t_end_s
            ));
        }
        for u in uavs.iter().filter(|u| u.fails_the_run()) {
            let why = u.reason.as_deref().unwrap_or("did not finish");
            failures.push(format!("UAV {} did not finish its mission: {why}", u.id));
        }
        for e in events.iter().filter(|e| e.expected_by.is_none()) {
            failures.push(format!(
                "unexpected event {:?} at {:.1}–{:.1} s: {}",
                e.kind, e.t_start_s, e.t_end_s, e.detail
            ));
        }
        let min_obstacle_clearance = self.obstacles.min().cloned();
        Judgement {
            verdict: if failures.is_empty() { "PASS" } else { "FAIL" }.into(),
            failures,
            judged_on: self.judged_on,
            all_completed,
            uavs,
            safe_distance_m: config.safe_distance_m,
            min_separation_m: self.pairs.min().cloned(),
            violations,
            required_obstacle_clearance_m: config.obstacle_clearance_m,
            obstacle_clearance_rule: format!(
                "an airborne UAV's true position must stay at least R = {:.1} m from every obstacle boundary (R: the width by which the avoidance expands obstacles, the paper's Figure 11); closer is an obstacle violation, inside is always one",
                config.obstacle_clearance_m
            ),
            min_obstacle_clearance_m: min_obstacle_clearance.as_ref().map(|m| m.clearance_m),
            min_obstacle_clearance,
            obstacle_violations,
            events,
        }
    }
}

#[cfg(test)]
mod stop_tests {
    use super::*;
    use proto::uav_to_uav::{Entry, UavMode, status};

    fn heartbeat(id: u32, bits: u32) -> Heartbeat {
        let e = Entry {
            id,
            valency: 1,
            total_known: 2,
            position: [0.0; 3],
            velocity: [0.0; 3],
            gps_time_s: 0.0,
            mode: UavMode::Landed,
            replacement_id: 0,
            target_id: 0,
            want_target_id: 0,
            cost: 0.0,
            status: bits,
            priority: 1,
        };
        Heartbeat { entries: vec![e] }
    }

    fn landed() -> UavStatus {
        UavStatus {
            mode: UavMode::Landed,
            mission_id: 1,
            last_command_seq: 0,
            patrol_cycles_done: 1,
            at_altitude: false,
            counters: Default::default(),
        }
    }

    /// Two UAVs; a silent GCS reported from `silent_from_s` to the end at 100 s; UAV 2 lands at
    /// `second_lands_s`.
    fn judge_with(silent_from_s: f64, second_lands_s: f64) -> Judgement {
        let mut config = JudgeConfig::new(15.0, 10.0, 0.2);
        config.uavs = (1..=2)
            .map(|id| config::UavPlan {
                id,
                launch: [0.0, 40.0 * id as f64],
                reach_m: 100.0,
            })
            .collect();
        let mut j = Judge::new(config);
        let mut t = 0.0;
        while t <= 100.0 {
            for id in 1..=2u32 {
                j.truth_sample(t, id, [0.0, 40.0 * id as f64, 0.0]);
                let bits = if t >= silent_from_s {
                    status::GCS_SILENT
                } else {
                    0
                };
                j.heartbeat(t, id, &heartbeat(id, bits));
                if id == 1 || t >= second_lands_s {
                    j.status(t, id, &landed());
                }
            }
            t += 0.5;
        }
        j.finish(100.0)
    }

    #[test]
    fn a_uav_that_says_landed_above_the_ground_has_not_landed() {
        let mut config = JudgeConfig::new(15.0, 10.0, 0.2);
        config.recovers = true;
        config.uavs = vec![config::UavPlan {
            id: 1,
            launch: [0.0, 0.0],
            reach_m: 100.0,
        }];
        let judge_at = |z: f64| {
            let mut j = Judge::new(config.clone());
            j.truth_sample(10.0, 1, [0.3, 0.0, z]);
            j.status(10.0, 1, &landed());
            j.finish(10.0).uavs.remove(0)
        };
        let down = judge_at(0.1);
        assert!(down.completed && down.landed, "{down:?}");
        let up = judge_at(0.29);
        assert!(!up.completed, "{up:?}");
        assert_eq!(up.reason_class.as_deref(), Some("landed_in_the_air"));
        assert!(up.reason.unwrap().contains("0.29 m above the ground"));
    }

    #[test]
    fn a_silent_gcs_after_everyone_landed_is_the_end_of_the_run() {
        let after = judge_with(80.0, 70.0);
        assert!(
            !after.events.iter().any(|e| e.kind == EventKind::GcsSilent),
            "{:?}",
            after.events
        );
        // While a UAV is still out, the same silence is an event.
        let before = judge_with(60.0, 70.0);
        assert!(
            before.events.iter().any(|e| e.kind == EventKind::GcsSilent),
            "{:?}",
            before.events
        );
    }
}
