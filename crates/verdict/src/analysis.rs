//! What a recording says about a run: the judge's verdict on it, each UAV's true track and the
//! separation of every pair over time (for the plots), rejected datagrams. `hil run` builds its
//! verdict from the recording (what really flew), `hil replay` its diagnosis.

use std::collections::BTreeMap;

use judge::{Event, Judge, Judgement, PairTracker};
use record::RecordedMessage;
use record::topics::Topic;

/// Everything measured from one recording.
pub struct Analysis {
    /// The judge's verdict.
    pub judgement: Judgement,
    /// Per UAV, its true horizontal track (x, y) in time order.
    pub tracks: BTreeMap<u32, Vec<[f64; 2]>>,
    /// Per pair, the true horizontal distance over time (both airborne, co-altitude).
    pub pair_series: BTreeMap<(u32, u32), Vec<(f64, f64)>>,
    /// Rejected datagrams by reason.
    pub rejected: BTreeMap<String, u64>,
    /// Sim time of the last message (s).
    pub end_s: f64,
}

/// Keeps one point in this many of each pair's series (the plot downsamples further).
const SERIES_STRIDE: usize = 5;

/// Analyses `messages` (as read from the run's MCAP) of a run of `scenario`; `external` are the
/// events seen outside the recording (processes that died, the GCS's reports).
pub fn analyze(
    messages: &[RecordedMessage],
    scenario: &scenario::Scenario,
    external: Vec<Event>,
) -> Analysis {
    let mut judge = Judge::new(models::judge_config(scenario));
    crate::judging::feed_recording(&mut judge, messages);
    for e in external {
        judge.event(e);
    }
    let mut end_s: f64 = 0.0;
    let mut rejected: BTreeMap<String, u64> = BTreeMap::new();
    for m in messages {
        end_s = end_s.max(m.log_time_ns as f64 * 1e-9);
        if m.topic == record::topics::NET_REJECTED
            && let Ok(v) = m.json::<serde_json::Value>()
        {
            let reason = v["reason"].as_str().unwrap_or("unknown").to_string();
            *rejected.entry(reason).or_default() += v["count"].as_u64().unwrap_or(1);
        }
    }
    let (tracks, pair_series) = tracks_and_pairs(messages, scenario);
    Analysis {
        judgement: judge.finish(end_s),
        tracks,
        pair_series,
        rejected,
        end_s,
    }
}

type Tracks = BTreeMap<u32, Vec<[f64; 2]>>;
type PairSeries = BTreeMap<(u32, u32), Vec<(f64, f64)>>;

/// The true tracks, and every counted pair's distance at every [`SERIES_STRIDE`]-th instant.
fn tracks_and_pairs(
    messages: &[RecordedMessage],
    scenario: &scenario::Scenario,
) -> (Tracks, PairSeries) {
    let p = &scenario.params;
    // The judge's own rule of which pairs count.
    let gate = PairTracker::new(
        p.safe_distance_m,
        p.max_height_diff_m,
        models::GROUND_HEIGHT_M,
    );
    let has_truth = messages
        .iter()
        .any(|m| matches!(Topic::parse(&m.topic), Some(Topic::PlantTruth(_))));
    let mut instants: BTreeMap<u64, Vec<(u32, [f64; 3])>> = BTreeMap::new();
    for m in messages {
        let id = match Topic::parse(&m.topic) {
            Some(Topic::PlantTruth(id)) if has_truth => id,
            Some(Topic::PlantState(id)) if !has_truth => id,
            _ => continue,
        };
        let Ok(s) = m.json::<proto::plant_to_recorder::TruthSample>() else {
            continue;
        };
        instants
            .entry(m.log_time_ns)
            .or_default()
            .push((id, s.position));
    }
    let mut tracks: Tracks = BTreeMap::new();
    let mut pairs: PairSeries = BTreeMap::new();
    for (k, (t_ns, mut batch)) in instants.into_iter().enumerate() {
        batch.sort_by_key(|(id, _)| *id);
        for &(id, p) in &batch {
            tracks.entry(id).or_default().push([p[0], p[1]]);
        }
        if !k.is_multiple_of(SERIES_STRIDE) {
            continue;
        }
        let t = t_ns as f64 * 1e-9;
        for (i, &(a, pa)) in batch.iter().enumerate() {
            for &(b, pb) in &batch[i + 1..] {
                if let Some(d) = gate.distance(pa, pb) {
                    pairs.entry((a, b)).or_default().push((t, d));
                }
            }
        }
    }
    (tracks, pairs)
}
