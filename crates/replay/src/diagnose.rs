//! From a recording's messages to a [`Diagnosis`]: every violation (or, in a clean run, the
//! closest approaches) with the causes the recording shows. Pure: no files, no clocks.

use std::collections::BTreeMap;

use record::RecordedMessage;
use serde::Serialize;

use super::evidence::{self, Cause, Context, Evidence};
use super::obstacles::{self, ObstacleViolation};
use super::timeline::Timeline;
use super::unfinished::{Unfinished, unfinished};
use judge::{Judgement, MinSeparation};

/// How the diagnosis looks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Only this pair (smaller id first).
    pub pair: Option<(u32, u32)>,
    /// How far back before an encounter the link and the decisions are looked at (s).
    pub window_s: f64,
    /// Closest approaches listed when the run has no violation.
    pub closest: usize,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            pair: None,
            window_s: 10.0,
            closest: 3,
        }
    }
}

/// Whether an encounter broke the safe distance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EncounterKind {
    /// Closer than the safe distance.
    Violation,
    /// One of the run's closest approaches (listed when there is no violation).
    ClosestApproach,
}

/// One close encounter of a pair, with its causes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Encounter {
    /// Violation or closest approach.
    pub kind: EncounterKind,
    /// The pair (smaller id first).
    pub pair: (u32, u32),
    /// Start (s): the violation's start, the closest approach's time.
    pub t_start_s: f64,
    /// End (s).
    pub t_end_s: f64,
    /// Closest horizontal distance (m).
    pub min_distance_m: f64,
    /// When it was closest (s).
    pub t_min_s: f64,
    /// Still closer than the safe distance when the recording ends.
    pub open_at_end: bool,
    /// What the recording shows, per UAV of the pair; `unexplained` if nothing.
    pub causes: Vec<Cause>,
}

/// The diagnosis of one recording.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Diagnosis {
    /// Scenario name.
    pub scenario: String,
    /// Sim time of the last message (s).
    pub duration_s: f64,
    /// The recording was cut short: only what was complete is diagnosed.
    pub truncated: bool,
    /// Why reading stopped, when truncated.
    pub truncation: Option<String>,
    /// The safe distance judged against (m).
    pub safe_distance_m: f64,
    /// The run's closest approach.
    pub min_separation: Option<MinSeparation>,
    /// Violations in the whole recording (whatever the pair filter).
    pub violations: usize,
    /// The pair filter, if any.
    pub pair_filter: Option<(u32, u32)>,
    /// Messages that did not decode, by topic.
    pub undecodable: BTreeMap<String, u64>,
    /// Violations, or the closest approaches when there are none (after the pair filter).
    pub encounters: Vec<Encounter>,
    /// Obstacle violations with their causes (after the pair filter: those of its two UAVs).
    pub obstacle_violations: Vec<ObstacleViolation>,
    /// Why UAVs did not finish their missions (`None`: all did).
    pub unfinished: Option<Unfinished>,
    /// The judge's verdict on the recording: the same as `hil run`'s and `hil sim`'s.
    pub judgement: Judgement,
}

impl Diagnosis {
    /// No separation and no obstacle violation in the whole recording (whatever the pair
    /// filter): what `hil replay`'s exit status 0 says.
    pub fn clean(&self) -> bool {
        self.violations == 0 && self.judgement.obstacle_violations.is_empty()
    }
}

/// Diagnoses the `messages` of a run of `scenario`. `truncation` is the reader's reason when
/// the file was cut short.
pub fn diagnose(
    messages: &[RecordedMessage],
    scenario: &scenario::Scenario,
    truncation: Option<String>,
    options: &Options,
) -> Diagnosis {
    let analysis = verdict::analysis::analyze(messages, scenario, Vec::new());
    let timeline = Timeline::new(messages);
    let violations = analysis.judgement.violations.clone();
    let wanted = |pair: (u32, u32)| options.pair.is_none_or(|p| p == pair);
    let mut encounters: Vec<Encounter> = violations
        .iter()
        .filter(|v| wanted(v.pair))
        .map(|v| Encounter {
            kind: EncounterKind::Violation,
            pair: v.pair,
            t_start_s: v.t_start_s,
            t_end_s: v.t_end_s,
            min_distance_m: v.min_distance_m,
            t_min_s: v.t_min_s,
            open_at_end: v.t_end_s >= analysis.end_s - 0.5,
            causes: Vec::new(),
        })
        .collect();
    if violations.is_empty() {
        let mut approaches: Vec<(f64, f64, (u32, u32))> = approaches(&timeline, scenario)
            .into_iter()
            .filter(|(_, _, pair)| wanted(*pair))
            .collect();
        approaches.sort_by(|a, b| a.1.total_cmp(&b.1));
        encounters = approaches
            .into_iter()
            .take(options.closest)
            .map(|(t, d, pair)| Encounter {
                kind: EncounterKind::ClosestApproach,
                pair,
                t_start_s: t,
                t_end_s: t,
                min_distance_m: d,
                t_min_s: t,
                open_at_end: false,
                causes: Vec::new(),
            })
            .collect();
    }
    for e in &mut encounters {
        e.causes = causes(&timeline, scenario, e, options.window_s);
    }
    let mut obstacle_violations = obstacles::diagnose(
        &timeline,
        scenario,
        &analysis.judgement,
        options.window_s,
        analysis.end_s,
    );
    obstacle_violations.retain(|o| {
        options
            .pair
            .is_none_or(|(a, b)| o.encounter.uav == a || o.encounter.uav == b)
    });
    Diagnosis {
        scenario: scenario.name.clone(),
        duration_s: analysis.end_s,
        truncated: truncation.is_some(),
        truncation,
        safe_distance_m: scenario.params.safe_distance_m,
        min_separation: analysis.judgement.min_separation_m.clone(),
        violations: violations.len(),
        pair_filter: options.pair,
        undecodable: timeline.undecodable.clone(),
        encounters,
        obstacle_violations,
        unfinished: unfinished(&timeline, &analysis.judgement),
        judgement: analysis.judgement,
    }
}

/// Every check, from both UAVs' side; `unexplained` when none finds anything.
fn causes(t: &Timeline, scenario: &scenario::Scenario, e: &Encounter, window_s: f64) -> Vec<Cause> {
    let cx = Context {
        timeline: t,
        scenario,
        at_s: e.t_start_s,
        t_min_s: e.t_min_s,
        t_end_s: e.t_end_s,
        window_s,
        violation: e.kind == EncounterKind::Violation,
    };
    let (a, b) = e.pair;
    let mut out = Vec::new();
    for (me, other) in [(a, b), (b, a)] {
        let found = [
            evidence::went_silent(&cx, me),
            evidence::dropped(&cx, me, other),
            evidence::stale(&cx, me, other),
            evidence::not_considered(&cx, me, other),
            evidence::no_admissible(&cx, me),
        ];
        for ev in found.into_iter().flatten() {
            out.push(cause(me, other, ev));
        }
    }
    // The side of the pass is one fact about the pair: report it once, from whichever UAV's
    // decisions show it (or from the geometry).
    if let Some(ev) = evidence::wrong_side(&cx, a, b).or_else(|| evidence::wrong_side(&cx, b, a)) {
        out.push(cause(a, b, ev));
    }
    if out.is_empty() {
        let nothing = if cx.violation {
            Evidence::Unexplained
        } else {
            Evidence::Nominal
        };
        out.push(cause(a, b, nothing));
    }
    out
}

fn cause(uav: u32, other: u32, evidence: Evidence) -> Cause {
    let text = super::print::cause_text(uav, other, &evidence);
    Cause {
        uav,
        other,
        text,
        evidence,
    }
}

/// The true horizontal distance of a pair at each of `a`'s state samples where both are
/// airborne and within the height gate (the judge's rule).
fn pair_distances(
    t: &Timeline,
    scenario: &scenario::Scenario,
    (a, b): (u32, u32),
) -> impl Iterator<Item = (f64, f64)> {
    let p = &scenario.params;
    let gate = judge::PairTracker::new(
        p.safe_distance_m,
        p.max_height_diff_m,
        models::GROUND_HEIGHT_M,
    );
    t.states
        .get(&a)
        .into_iter()
        .flatten()
        .filter_map(move |(ts, sa)| {
            let sb = t.state_at(b, *ts)?;
            gate.distance(sa.position, sb.position).map(|d| (*ts, d))
        })
}

/// Every distinct close approach of every pair as (time, distance, pair): a pair's approach
/// ends once it has moved a safe distance farther apart than its closest, so a patrol's
/// repeated crossings count separately.
fn approaches(t: &Timeline, scenario: &scenario::Scenario) -> Vec<(f64, f64, (u32, u32))> {
    let ids = t.uavs();
    let apart = scenario.params.safe_distance_m.max(1.0);
    let mut out = Vec::new();
    for (i, &a) in ids.iter().enumerate() {
        for &b in &ids[i + 1..] {
            // Hysteresis: a minimum counts once the pair has moved `apart` farther away, and
            // the next one only after the distance has fallen `apart` below the maximum since.
            let mut best: Option<(f64, f64)> = None;
            let mut peak = f64::NEG_INFINITY;
            for (ts, d) in pair_distances(t, scenario, (a, b)) {
                match best {
                    Some((_, m)) if d > m + apart => {
                        out.extend(best.take().map(|(bt, bd)| (bt, bd, (a, b))));
                        peak = d;
                    }
                    Some((_, m)) if d >= m => {}
                    Some(_) => best = Some((ts, d)),
                    None if d < peak - apart || peak == f64::NEG_INFINITY => best = Some((ts, d)),
                    None => peak = peak.max(d),
                }
            }
            out.extend(best.map(|(bt, bd)| (bt, bd, (a, b))));
        }
    }
    out
}
