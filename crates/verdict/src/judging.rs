//! Feeding the judge: the same observations from a live `hil sim` (a [`Sink`] in front of the
//! recording) and from a recording (`hil run`'s verdict, `hil replay`), so that the three judge a
//! run alike.

use judge::Judge;
use proto::plant_to_recorder::TruthSample;
use proto::uav_to_gcs::UavStatus;
use proto::uav_to_uav::Heartbeat;
use record::RecordedMessage;
use record::topics::Topic;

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
            Recorded::Rejected {
                receiver: Some(_), ..
            } => {}
            // Not what the judge weighs (as in `feed_recording`).
            Recorded::State { .. }
            | Recorded::Command { .. }
            | Recorded::Gcs { .. }
            | Recorded::Air(_)
            | Recorded::Decision { .. } => {}
        }
        self.inner.record(t_s, item);
    }
}

/// How many rejected datagrams a `/net/rejected` record gives the judge: its `count` (1 in
/// recordings older than `count`), or none for a payload's own rejections (`receiver` set:
/// `hil sim` records them), which reach the judge through the payload's status counters — as
/// in the live [`JudgeSink`], so a recording replayed is judged as it was live.
pub fn rejected_count(m: &RecordedMessage) -> u64 {
    let Ok(v) = m.json::<serde_json::Value>() else {
        return 1;
    };
    if v["receiver"].is_u64() {
        return 0;
    }
    v["count"].as_u64().unwrap_or(1)
}

/// Shows the judge a recording, in log-time order. Positions are the ground truth
/// (`/plant/<id>/truth`); a recording without it (older than the truth topic) is judged on the
/// states the UAVs were given, and the judgement says so.
pub fn feed_recording(judge: &mut Judge, messages: &[RecordedMessage]) {
    let has_truth = messages
        .iter()
        .any(|m| matches!(Topic::parse(&m.topic), Some(Topic::PlantTruth(_))));
    if !has_truth {
        judge.judged_on("reported states (GPS noise included): the recording has no ground truth");
    }
    let mut order: Vec<&RecordedMessage> = messages.iter().collect();
    order.sort_by_key(|m| m.log_time_ns);
    for m in order {
        let t = m.log_time_ns as f64 * 1e-9;
        let Some(topic) = Topic::parse(&m.topic) else {
            continue;
        };
        match topic {
            Topic::NetRejected => judge.rejected(t, rejected_count(m)),
            Topic::PlantTruth(id) | Topic::PlantState(id)
                if has_truth == matches!(topic, Topic::PlantTruth(_)) =>
            {
                if let Ok(s) = m.json::<TruthSample>() {
                    judge.truth_sample(t, id, s.position);
                }
            }
            Topic::UavStatus(id) => {
                if let Ok(s) = m.json::<UavStatus>() {
                    judge.status(t, id, &s);
                }
            }
            Topic::UavHeartbeat(id) => {
                if let Ok(h) = m.json::<Heartbeat>() {
                    judge.heartbeat(t, id, &h);
                }
            }
            // What the judge does not weigh: the other positions, commands, decisions (why,
            // not what), the air's bookkeeping, raw bytes, views and the scenario.
            Topic::PlantTruth(_)
            | Topic::PlantState(_)
            | Topic::UavCmd(_)
            | Topic::UavDecision(_)
            | Topic::GcsCommand
            | Topic::AirDelivery
            | Topic::NetRaw
            | Topic::Tf
            | Topic::Scene
            | Topic::RunScenario => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::rejected_count;
    use record::RecordedMessage;

    fn rejected(json: &str) -> RecordedMessage {
        RecordedMessage {
            topic: record::topics::NET_REJECTED.into(),
            log_time_ns: 1_000_000_000,
            encoding: "json".into(),
            schema_name: None,
            sequence: 0,
            data: json.as_bytes().to_vec(),
        }
    }

    #[test]
    fn a_payloads_own_rejections_are_left_to_its_status_counters() {
        let air = r#"{"receiver":null,"reason":"bad tag","len":40,"count":7}"#;
        let payload = r#"{"receiver":3,"reason":"bad tag","len":40,"count":7}"#;
        let old = r#"{"receiver":null,"reason":"bad tag","len":40}"#;
        assert_eq!(rejected_count(&rejected(air)), 7);
        assert_eq!(rejected_count(&rejected(payload)), 0);
        assert_eq!(rejected_count(&rejected(old)), 1);
    }
}
