//! The recording indexed by UAV and time: what the causes of a close approach are looked up in.

use std::collections::BTreeMap;

use avoid::{Decision, RouteState};
use proto::air_to_recorder::AirReport;
use proto::gcs_to_uav::{Command, GcsCommand};
use proto::plant_to_uav::StateSample;
use proto::uav_to_uav::Heartbeat;
use record::RecordedMessage;
use record::topics::Topic;

/// The parts of a recorded decision the replay reads (the inputs are for `--verify`).
#[derive(serde::Deserialize)]
struct DecisionMessage {
    #[serde(flatten)]
    decision: Decision,
    #[serde(default)]
    route: Option<RouteState>,
}

/// Per UAV and per kind, the recorded messages in time order (seconds of sim time).
#[derive(Debug, Default)]
pub struct Timeline {
    /// True states from the plant (`/plant/<id>/truth`; in a recording without ground truth,
    /// the states the UAVs were given).
    pub states: BTreeMap<u32, Vec<(f64, StateSample)>>,
    /// The states the UAVs were given (`/plant/<id>/state`: GPS noise included).
    pub reported: BTreeMap<u32, Vec<(f64, StateSample)>>,
    /// Heartbeats each UAV sent (`/uav/<id>/heartbeat`): its own entry, then what it knew.
    pub heartbeats: BTreeMap<u32, Vec<(f64, Heartbeat)>>,
    /// Avoidance decisions (`/uav/<id>/decision`).
    pub decisions: BTreeMap<u32, Vec<(f64, Decision)>>,
    /// The route layer's state recorded with a decision (`route` of `/uav/<id>/decision`;
    /// recordings made before it was recorded have none).
    pub routes: BTreeMap<u32, Vec<(f64, RouteState)>>,
    /// Times of status reports (`/uav/<id>/status`).
    pub status_times: BTreeMap<u32, Vec<f64>>,
    /// The air's fate of every heartbeat copy (`/air/delivery`).
    pub air: Vec<AirReport>,
    /// Messages whose JSON did not decode (a damaged or foreign recording), by topic.
    pub undecodable: BTreeMap<String, u64>,
    /// When the GCS first sent Recover (`/gcs/command`), if it did.
    pub recover_at_s: Option<f64>,
    /// Log time of the last message (s).
    pub end_s: f64,
}

impl Timeline {
    /// Indexes `messages` (any order; each series ends up sorted by log time).
    pub fn new(messages: &[RecordedMessage]) -> Self {
        let mut t = Self::default();
        for m in messages {
            let at = m.log_time_ns as f64 * 1e-9;
            t.end_s = t.end_s.max(at);
            let Some(topic) = Topic::parse(&m.topic) else {
                continue;
            };
            let ok = match topic {
                Topic::AirDelivery => m.json::<AirReport>().map(|r| t.air.push(r)).is_ok(),
                Topic::GcsCommand => m
                    .json::<GcsCommand>()
                    .map(|c| {
                        if matches!(c.command, Command::Recover) {
                            t.recover_at_s = Some(t.recover_at_s.map_or(at, |r: f64| r.min(at)));
                        }
                    })
                    .is_ok(),
                Topic::PlantTruth(id) => m
                    .json()
                    .map(|s| t.states.entry(id).or_default().push((at, s)))
                    .is_ok(),
                Topic::PlantState(id) => m
                    .json()
                    .map(|s| t.reported.entry(id).or_default().push((at, s)))
                    .is_ok(),
                Topic::UavHeartbeat(id) => m
                    .json()
                    .map(|h| t.heartbeats.entry(id).or_default().push((at, h)))
                    .is_ok(),
                Topic::UavDecision(id) => m
                    .json::<DecisionMessage>()
                    .map(|d| {
                        t.decisions.entry(id).or_default().push((at, d.decision));
                        if let Some(r) = d.route {
                            t.routes.entry(id).or_default().push((at, r));
                        }
                    })
                    .is_ok(),
                Topic::UavStatus(id) => {
                    t.status_times.entry(id).or_default().push(at);
                    true
                }
                // Not on the timeline: commands (the decision records say more), raw bytes
                // and rejects (the verdict counts them), Foxglove's views, the scenario.
                Topic::UavCmd(_)
                | Topic::NetRaw
                | Topic::NetRejected
                | Topic::Tf
                | Topic::Scene
                | Topic::RunScenario => true,
            };
            if !ok {
                t.bad(&m.topic);
            }
        }
        // An older recording has no ground truth: its given states are the best there is.
        if t.states.is_empty() {
            t.states = t.reported.clone();
        }
        // A live recorder interleaves processes; sort once so every lookup can bisect.
        for v in t.reported.values_mut() {
            v.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        for v in t.states.values_mut() {
            v.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        for v in t.heartbeats.values_mut() {
            v.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        for v in t.decisions.values_mut() {
            v.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        for v in t.routes.values_mut() {
            v.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        for v in t.status_times.values_mut() {
            v.sort_by(f64::total_cmp);
        }
        t.air.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
        t
    }

    fn bad(&mut self, topic: &str) {
        *self.undecodable.entry(topic.to_string()).or_default() += 1;
    }

    /// The last true state of `id` at or before `t_s`.
    pub fn state_at(&self, id: u32, t_s: f64) -> Option<&StateSample> {
        last_at(self.states.get(&id)?, t_s)
    }

    /// The last heartbeat `id` sent at or before `t_s`, with its time.
    pub fn heartbeat_at(&self, id: u32, t_s: f64) -> Option<(f64, &Heartbeat)> {
        let v = self.heartbeats.get(&id)?;
        let i = v.partition_point(|(t, _)| *t <= t_s);
        i.checked_sub(1).map(|i| (v[i].0, &v[i].1))
    }

    /// `id`'s decisions with `from_s <= t <= to_s`.
    pub fn decisions_in(&self, id: u32, from_s: f64, to_s: f64) -> &[(f64, Decision)] {
        let Some(v) = self.decisions.get(&id) else {
            return &[];
        };
        let lo = v.partition_point(|(t, _)| *t < from_s);
        let hi = v.partition_point(|(t, _)| *t <= to_s);
        &v[lo..hi.max(lo)]
    }

    /// Air reports of copies from `from` to `to` decided in `from_s <= t <= to_s`.
    pub fn air_in(
        &self,
        from: u32,
        to: u32,
        from_s: f64,
        to_s: f64,
    ) -> impl Iterator<Item = &AirReport> {
        let lo = self.air.partition_point(|r| r.t_s < from_s);
        let hi = self.air.partition_point(|r| r.t_s <= to_s);
        self.air[lo..hi.max(lo)]
            .iter()
            .filter(move |r| r.from == from && r.to == to)
    }

    /// The time of `id`'s last heartbeat or status report.
    pub fn last_heard(&self, id: u32) -> Option<f64> {
        let hb = self
            .heartbeats
            .get(&id)
            .and_then(|v| v.last())
            .map(|(t, _)| *t);
        let st = self.status_times.get(&id).and_then(|v| v.last()).copied();
        match (hb, st) {
            (Some(a), Some(b)) => Some(a.max(b)),
            (a, b) => a.or(b),
        }
    }

    /// Every UAV with any recorded message.
    pub fn uavs(&self) -> Vec<u32> {
        let mut ids: Vec<u32> = self
            .states
            .keys()
            .chain(self.heartbeats.keys())
            .chain(self.status_times.keys())
            .copied()
            .collect();
        ids.sort_unstable();
        ids.dedup();
        ids
    }
}

fn last_at(v: &[(f64, StateSample)], t_s: f64) -> Option<&StateSample> {
    let i = v.partition_point(|(t, _)| *t <= t_s);
    i.checked_sub(1).map(|i| &v[i].1)
}
