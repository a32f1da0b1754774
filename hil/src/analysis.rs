//! What a recording says about a run: separation over time, each UAV's path and last status,
//! rejected datagrams. `hil run` builds its verdict from the recording (what really flew), and
//! `hil replay` its diagnosis.

use std::collections::BTreeMap;

use proto::uav_to_gcs::UavStatus;
use record::RecordedMessage;

use crate::separation::SeparationTracker;

/// Everything measured from one recording.
pub struct Analysis {
    /// Separation of every co-altitude airborne pair.
    pub separation: SeparationTracker,
    /// Per UAV, its horizontal track (x, y) in time order.
    pub tracks: BTreeMap<u32, Vec<[f64; 2]>>,
    /// Per UAV, its last position.
    pub last_position: BTreeMap<u32, [f64; 3]>,
    /// Per UAV, horizontal distance flown (m).
    pub path_length_m: BTreeMap<u32, f64>,
    /// Per UAV, its last status report.
    pub last_status: BTreeMap<u32, UavStatus>,
    /// Per pair, the horizontal distance over time (both airborne, co-altitude).
    pub pair_series: BTreeMap<(u32, u32), Vec<(f64, f64)>>,
    /// Rejected datagrams by reason.
    pub rejected: BTreeMap<String, u64>,
    /// Sim time of the last message (s).
    pub end_s: f64,
    /// Closest any airborne UAV came to an obstacle boundary (m).
    pub min_obstacle_clearance_m: Option<f64>,
}

/// Keeps one point in this many of each pair's series (the plot downsamples further).
const SERIES_STRIDE: usize = 5;

/// Analyses `messages` (as read from the run's MCAP) of a run of `scenario`.
pub fn analyze(messages: &[RecordedMessage], scenario: &scenario::Scenario) -> Analysis {
    let p = &scenario.params;
    let obstacles = crate::models::obstacles(scenario).ok();
    let mut a = Analysis {
        separation: SeparationTracker::new(
            p.safe_distance_m,
            p.max_height_diff_m,
            crate::GROUND_HEIGHT_M,
        ),
        tracks: BTreeMap::new(),
        last_position: BTreeMap::new(),
        path_length_m: BTreeMap::new(),
        last_status: BTreeMap::new(),
        pair_series: BTreeMap::new(),
        rejected: BTreeMap::new(),
        end_s: 0.0,
        min_obstacle_clearance_m: None,
    };
    // State samples come per UAV; the swarm at one instant is all samples with one log time.
    let mut instant: Option<u64> = None;
    let mut batch: Vec<(u32, [f64; 3])> = Vec::new();
    let mut instants = 0usize;
    for m in messages {
        a.end_s = a.end_s.max(m.log_time_ns as f64 * 1e-9);
        if m.topic == record::topics::NET_REJECTED {
            if let Ok(v) = m.json::<serde_json::Value>() {
                let reason = v["reason"].as_str().unwrap_or("unknown").to_string();
                *a.rejected.entry(reason).or_default() += 1;
            }
            continue;
        }
        let Some(id) = uav_of(&m.topic) else { continue };
        if m.topic.ends_with("/status") {
            if let Ok(s) = m.json::<UavStatus>() {
                a.last_status.insert(id, s);
            }
            continue;
        }
        if !(m.topic.starts_with("/plant/") && m.topic.ends_with("/state")) {
            continue;
        }
        let Ok(sample) = m.json::<proto::plant_to_uav::StateSample>() else {
            continue;
        };
        if instant != Some(m.log_time_ns) {
            if let Some(t) = instant {
                a.observe_instant(
                    t as f64 * 1e-9,
                    &mut batch,
                    instants.is_multiple_of(SERIES_STRIDE),
                );
                instants += 1;
            }
            instant = Some(m.log_time_ns);
        }
        batch.push((id, sample.position));
        let pos = sample.position;
        if let Some(last) = a.last_position.insert(id, pos) {
            *a.path_length_m.entry(id).or_default() += (pos[0] - last[0]).hypot(pos[1] - last[1]);
        }
        a.tracks.entry(id).or_default().push([pos[0], pos[1]]);
        if let Some(o) = &obstacles
            && pos[2] > 0.2
        {
            let c = o.clearance(glam::DVec2::new(pos[0], pos[1]));
            if c.is_finite() {
                a.min_obstacle_clearance_m =
                    Some(a.min_obstacle_clearance_m.map_or(c, |m| m.min(c)));
            }
        }
    }
    if let Some(t) = instant {
        a.observe_instant(t as f64 * 1e-9, &mut batch, true);
    }
    a
}

impl Analysis {
    fn observe_instant(&mut self, t_s: f64, batch: &mut Vec<(u32, [f64; 3])>, keep_series: bool) {
        batch.sort_by_key(|(id, _)| *id);
        self.separation.observe(t_s, batch);
        if keep_series {
            let max_dz = self.max_height_diff();
            for (i, &(a, pa)) in batch.iter().enumerate() {
                for &(b, pb) in &batch[i + 1..] {
                    if pa[2] > 0.2 && pb[2] > 0.2 && (pa[2] - pb[2]).abs() <= max_dz {
                        let d = (pa[0] - pb[0]).hypot(pa[1] - pb[1]);
                        self.pair_series.entry((a, b)).or_default().push((t_s, d));
                    }
                }
            }
        }
        batch.clear();
    }

    fn max_height_diff(&self) -> f64 {
        self.separation.max_height_diff_m()
    }
}

/// The UAV id in a topic such as `/uav/113/status` or `/plant/113/state`.
pub fn uav_of(topic: &str) -> Option<u32> {
    let mut parts = topic.trim_start_matches('/').split('/');
    match (parts.next(), parts.next()) {
        (Some("uav" | "plant"), Some(id)) => id.parse().ok(),
        _ => None,
    }
}
