//! Feeding the judge: the same observations from a live `hil sim` (a [`Sink`] in front of the
//! recording) and from a recording (`hil run`'s verdict, `hil replay`), so that the three judge a
//! run alike.

use judge::Judge;
use proto::plant_to_recorder::TruthSample;
use proto::uav_to_gcs::UavStatus;
use proto::uav_to_uav::Heartbeat;
use record::{RecordedMessage, topics};

use recorder::sink::{Recorded, Sink};

/// Passes everything on to `inner` and shows the judge what it needs.
pub struct JudgeSink<'a> {
    /// The judge.
    pub judge: Judge,
    inner: &'a mut dyn Sink,
}

impl<'a> JudgeSink<'a> {
    /// A judge in front of `inner`.
    pub fn new(judge: Judge, inner: &'a mut dyn Sink) -> Self {
        Self { judge, inner }
    }

    /// The judge, when the run is over.
    pub fn into_judge(self) -> Judge {
        self.judge
    }
}

impl Sink for JudgeSink<'_> {
    fn record(&mut self, t_s: f64, item: Recorded<'_>) {
        match &item {
            Recorded::Truth { id, sample } => self.judge.truth_sample(t_s, *id, sample.position),
            Recorded::Status { id, status, .. } => self.judge.status(t_s, *id, status),
            Recorded::Heartbeat { id, heartbeat, .. } => self.judge.heartbeat(t_s, *id, heartbeat),
            // A payload's rejections reach the judge through its status counters.
            Recorded::Rejected {
                receiver: None,
                count,
                ..
            } => self.judge.rejected(t_s, *count),
            _ => {}
        }
        self.inner.record(t_s, item);
    }
}

/// How many datagrams a `/net/rejected` record stands for (1 in recordings older than `count`).
pub fn rejected_count(m: &RecordedMessage) -> u64 {
    m.json::<serde_json::Value>()
        .ok()
        .and_then(|v| v["count"].as_u64())
        .unwrap_or(1)
}

/// The UAV id in a topic such as `/uav/113/status` or `/plant/113/truth`.
pub fn uav_of(topic: &str) -> Option<u32> {
    let mut parts = topic.trim_start_matches('/').split('/');
    match (parts.next(), parts.next()) {
        (Some("uav" | "plant"), Some(id)) => id.parse().ok(),
        _ => None,
    }
}

/// Shows the judge a recording, in log-time order. Positions are the ground truth
/// (`/plant/<id>/truth`); a recording without it (older than the truth topic) is judged on the
/// states the UAVs were given, and the judgement says so.
pub fn feed_recording(judge: &mut Judge, messages: &[RecordedMessage]) {
    let has_truth = messages
        .iter()
        .any(|m| m.topic.starts_with("/plant/") && m.topic.ends_with("/truth"));
    if !has_truth {
        judge.judged_on("reported states (GPS noise included): the recording has no ground truth");
    }
    let position_suffix = if has_truth { "/truth" } else { "/state" };
    let mut order: Vec<&RecordedMessage> = messages.iter().collect();
    order.sort_by_key(|m| m.log_time_ns);
    for m in order {
        let t = m.log_time_ns as f64 * 1e-9;
        if m.topic == topics::NET_REJECTED {
            judge.rejected(t, rejected_count(m));
            continue;
        }
        let Some(id) = uav_of(&m.topic) else { continue };
        if m.topic.starts_with("/plant/") && m.topic.ends_with(position_suffix) {
            if let Ok(s) = m.json::<TruthSample>() {
                judge.truth_sample(t, id, s.position);
            }
        } else if m.topic.ends_with("/status") {
            if let Ok(s) = m.json::<UavStatus>() {
                judge.status(t, id, &s);
            }
        } else if m.topic.ends_with("/heartbeat")
            && let Ok(h) = m.json::<Heartbeat>()
        {
            judge.heartbeat(t, id, &h);
        }
    }
}
