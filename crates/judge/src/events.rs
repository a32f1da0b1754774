//! What went wrong besides separation: failsafes, stale plant data, a silent GCS, UAVs that went
//! silent, processes that died, rejected-datagram storms. Each is an interval with a kind; one
//! that a scripted fault of the scenario explains is expected and says which fault.

use std::collections::BTreeMap;

use proto::uav_to_gcs::UavStatus;
use proto::uav_to_uav::{Heartbeat, UavMode, status};
use serde::{Deserialize, Serialize};

use crate::config::{JudgeConfig, ScriptedFault};

/// The kinds of event.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    /// The payload was in failsafe (no plant state: commanding zero velocity).
    Failsafe,
    /// The payload reported no fresh plant state.
    PlantStale,
    /// The payload heard nothing from the GCS for longer than its limit.
    GcsSilent,
    /// The UAV sent nothing while the others still did.
    WentSilent,
    /// The UAV's payload process ended during the run.
    PayloadDied,
    /// The GCS reported the UAV lost or not following a command.
    GcsReport,
    /// A process of the run (plant, recorder, GCS) failed.
    ProcessFailed,
    /// Receivers rejected datagrams (forged, replayed, malformed) at a sustained rate.
    RejectStorm,
}

/// One event of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Event {
    /// What happened.
    pub kind: EventKind,
    /// The UAV it concerns (`None`: the run or the swarm).
    pub uav: Option<u32>,
    /// Start (sim s).
    pub t_start_s: f64,
    /// End (sim s).
    pub t_end_s: f64,
    /// For a person.
    pub detail: String,
    /// The scripted fault that explains it (`None`: unexpected, so the run fails).
    pub expected_by: Option<String>,
}

impl Event {
    /// An event that nothing has explained yet.
    pub fn new(kind: EventKind, uav: Option<u32>, t_s: (f64, f64), detail: String) -> Self {
        Self {
            kind,
            uav,
            t_start_s: t_s.0,
            t_end_s: t_s.1,
            detail,
            expected_by: None,
        }
    }
}

/// Collects events from the statuses and heartbeats of a run.
#[derive(Clone, Debug, Default)]
pub struct EventLog {
    /// Open intervals per (UAV, kind): their start.
    open: BTreeMap<(u32, EventKind), f64>,
    /// Last time each UAV was heard (status or heartbeat).
    last_heard: BTreeMap<u32, f64>,
    /// Each UAV's cumulative rejected count at its last status.
    rejected_total: BTreeMap<u32, u64>,
    /// Rejected datagrams per whole sim second.
    rejected_per_s: BTreeMap<i64, u64>,
    events: Vec<Event>,
    silence_s: f64,
}

impl EventLog {
    /// A log with this silence limit.
    pub fn new(silence_s: f64) -> Self {
        Self {
            silence_s,
            ..Self::default()
        }
    }

    fn heard(&mut self, t_s: f64, id: u32) {
        if let Some(&last) = self.last_heard.get(&id)
            && t_s - last > self.silence_s
        {
            self.events.push(Event::new(
                EventKind::WentSilent,
                Some(id),
                (last, t_s),
                format!("nothing from UAV {id} for {:.1} s", t_s - last),
            ));
        }
        let last = self.last_heard.entry(id).or_insert(t_s);
        *last = last.max(t_s);
    }

    fn flag(&mut self, t_s: f64, id: u32, kind: EventKind, on: bool) {
        let key = (id, kind);
        match (on, self.open.get(&key).copied()) {
            (true, None) => {
                self.open.insert(key, t_s);
            }
            (false, Some(start)) => {
                self.open.remove(&key);
                self.events
                    .push(Event::new(kind, Some(id), (start, t_s), describe(kind, id)));
            }
            _ => {}
        }
    }

    /// A status report of UAV `id`.
    pub fn status(&mut self, t_s: f64, id: u32, s: &UavStatus) {
        self.heard(t_s, id);
        self.flag(t_s, id, EventKind::Failsafe, s.mode == UavMode::Failsafe);
        let total = s.counters.rejected.total();
        let before = self.rejected_total.insert(id, total).unwrap_or(0);
        self.rejections(t_s, total.saturating_sub(before));
    }

    /// A heartbeat of UAV `id`: its own entry's status bits.
    pub fn heartbeat(&mut self, t_s: f64, id: u32, hb: &Heartbeat) {
        self.heard(t_s, id);
        if let Some(own) = hb.entries.iter().find(|e| e.id == id) {
            self.flag(
                t_s,
                id,
                EventKind::PlantStale,
                own.status & status::PLANT_STALE != 0,
            );
            self.flag(
                t_s,
                id,
                EventKind::GcsSilent,
                own.status & status::GCS_SILENT != 0,
            );
        }
    }

    /// `n` datagrams rejected at `t_s` by some receiver.
    pub fn rejections(&mut self, t_s: f64, n: u64) {
        if n > 0 {
            *self.rejected_per_s.entry(t_s.floor() as i64).or_default() += n;
        }
    }

    /// An event from outside (a process that died, a GCS report).
    pub fn add(&mut self, event: Event) {
        self.events.push(event);
    }

    /// Every event, open ones closed at `end_s`, explained by `scripted` where they can be.
    /// What the payloads report from `shutdown_s` on (the plant has stopped stepping: the run is
    /// being stopped) is not an event of the flight and is left out.
    pub fn finish(mut self, end_s: f64, shutdown_s: f64, config: &JudgeConfig) -> Vec<Event> {
        for ((id, kind), start) in std::mem::take(&mut self.open) {
            self.events.push(Event::new(
                kind,
                Some(id),
                (start, end_s),
                describe(kind, id),
            ));
        }
        // A UAV that fell silent for good while the others went on.
        let swarm_last = self
            .last_heard
            .values()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        for (&id, &last) in &self.last_heard {
            if swarm_last - last > self.silence_s {
                self.events.push(Event::new(
                    EventKind::WentSilent,
                    Some(id),
                    (last, end_s),
                    format!("nothing from UAV {id} after t = {last:.1} s"),
                ));
            }
        }
        self.events.retain(|e| {
            let reported = matches!(
                e.kind,
                EventKind::Failsafe
                    | EventKind::PlantStale
                    | EventKind::GcsSilent
                    | EventKind::WentSilent
            );
            !(reported && e.t_start_s >= shutdown_s)
        });
        self.events.extend(storms(&self.rejected_per_s, config));
        for e in &mut self.events {
            if e.expected_by.is_none() {
                e.expected_by = explained_by(e, &config.scripted, config.scripted_slack_s);
            }
        }
        self.events.sort_by(|a, b| {
            a.t_start_s
                .total_cmp(&b.t_start_s)
                .then((a.kind, a.uav).cmp(&(b.kind, b.uav)))
        });
        self.events
    }
}

fn describe(kind: EventKind, id: u32) -> String {
    match kind {
        EventKind::Failsafe => format!("UAV {id} in failsafe (no plant state)"),
        EventKind::PlantStale => format!("UAV {id} had no fresh plant state"),
        EventKind::GcsSilent => format!("UAV {id} heard nothing from the GCS"),
        other => format!("UAV {id}: {other:?}"),
    }
}

/// Runs of stormy seconds.
fn storms(per_s: &BTreeMap<i64, u64>, config: &JudgeConfig) -> Vec<Event> {
    let mut out = Vec::new();
    let mut run: Option<(i64, i64, u64)> = None;
    let stormy = per_s.iter().filter(|(_, n)| **n >= config.storm_rate_per_s);
    let close = |run: (i64, i64, u64), out: &mut Vec<Event>| {
        let secs = run.1 - run.0 + 1;
        if secs >= i64::from(config.storm_min_s) {
            out.push(Event::new(
                EventKind::RejectStorm,
                None,
                (run.0 as f64, (run.1 + 1) as f64),
                format!("{} datagrams rejected in {secs} s", run.2),
            ));
        }
    };
    for (&s, &n) in stormy {
        run = match run {
            Some((a, b, total)) if s == b + 1 => Some((a, s, total + n)),
            Some(r) => {
                close(r, &mut out);
                Some((s, s, n))
            }
            None => Some((s, s, n)),
        };
    }
    if let Some(r) = run {
        close(r, &mut out);
    }
    out
}

fn explained_by(e: &Event, scripted: &[ScriptedFault], slack_s: f64) -> Option<String> {
    scripted
        .iter()
        .find(|f| {
            let same_uav = f.uav.is_none() || e.uav.is_none() || f.uav == e.uav;
            same_uav && e.t_start_s <= f.to_s + slack_s && e.t_end_s >= f.from_s - 1.0
        })
        .map(|f| f.what.clone())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn status(mode: UavMode) -> UavStatus {
        UavStatus {
            mode,
            mission_id: 1,
            last_command_seq: 0,
            patrol_cycles_done: 0,
            at_altitude: true,
            counters: Default::default(),
        }
    }

    #[test]
    fn a_failsafe_is_one_interval_and_a_script_can_explain_it() {
        let mut config = JudgeConfig::new(15.0, 10.0, 0.2);
        let mut log = EventLog::new(config.silence_s);
        for t in 0..10 {
            let mode = if (3..6).contains(&t) {
                UavMode::Failsafe
            } else {
                UavMode::Mission
            };
            log.status(t as f64, 7, &status(mode));
        }
        let events = log.clone().finish(10.0, 10.0, &config);
        assert_eq!(events.len(), 1);
        assert_eq!((events[0].t_start_s, events[0].t_end_s), (3.0, 6.0));
        assert_eq!(events[0].expected_by, None);
        config.scripted.push(ScriptedFault {
            uav: Some(7),
            from_s: 2.0,
            to_s: 4.0,
            what: "plant cut".into(),
        });
        let events = log.finish(10.0, 10.0, &config);
        assert_eq!(events[0].expected_by.as_deref(), Some("plant cut"));
    }

    #[test]
    fn a_uav_that_stops_reporting_went_silent() {
        let config = JudgeConfig::new(15.0, 10.0, 0.2);
        let mut log = EventLog::new(config.silence_s);
        for t in 0..30 {
            log.status(t as f64, 1, &status(UavMode::Mission));
            if t < 10 {
                log.status(t as f64, 2, &status(UavMode::Mission));
            }
        }
        let events = log.finish(30.0, 30.0, &config);
        assert_eq!(events.len(), 1);
        assert_eq!(events[0].kind, EventKind::WentSilent);
        assert_eq!(events[0].uav, Some(2));
    }

    #[test]
    fn a_sustained_rejection_rate_is_a_storm_a_few_are_not() {
        let config = JudgeConfig::new(15.0, 10.0, 0.2);
        let mut log = EventLog::new(config.silence_s);
        log.rejections(1.5, 5);
        for t in 10..15 {
            log.rejections(t as f64 + 0.2, 400);
        }
        let events = log.finish(30.0, 30.0, &config);
        assert_eq!(events.len(), 1);
        assert_eq!(events[0].kind, EventKind::RejectStorm);
        assert_eq!((events[0].t_start_s, events[0].t_end_s), (10.0, 15.0));
    }
}
