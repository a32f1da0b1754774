//! The worst runs, with the commands that re-run and replay them.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::RunRecord;

/// Each worst-case list holds at most this many runs.
pub const WORST_N: usize = 10;

/// Stands for the sweep's output directory in the re-run commands (the report does not know it):
/// replace it, e.g. `markdown(&r).replace(DIR_PLACEHOLDER, "out/sweep")`.
pub const DIR_PLACEHOLDER: &str = "<DIR>";

/// The commands that write run `index`'s scenario, simulate it and replay it.
///
/// `dir` is the sweep's `--out` directory (or [`DIR_PLACEHOLDER`]).
pub fn rerun_commands(dir: &str, index: u64) -> Vec<String> {
    vec![
        format!("hil sweep show {dir} {index} > run-{index}.toml"),
        format!("hil sim run-{index}.toml --out out/run-{index}"),
        format!("hil replay out/run-{index}/run.mcap"),
    ]
}

/// One of the worst runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WorstCase {
    /// Run index k.
    pub index: u64,
    /// Scenario name.
    pub scenario: String,
    /// Its seed.
    pub seed: u64,
    /// PASS, FAIL or CRASH.
    pub verdict: String,
    /// Its failure classes.
    pub failure_classes: Vec<String>,
    /// Closest approach of any pair (m).
    pub min_separation_m: Option<f64>,
    /// Closest approach to an obstacle (m, negative inside).
    pub min_obstacle_clearance_m: Option<f64>,
    /// Separation violations.
    pub violations: u32,
    /// Obstacle violations.
    pub obstacle_violations: u32,
    /// Obstacle intrusions.
    pub obstacle_intrusions: u32,
    /// UAVs that did not finish, by reason.
    pub incomplete: BTreeMap<String, u32>,
    /// The axis values of the run.
    pub params: BTreeMap<String, serde_json::Value>,
    /// The error of a CRASH.
    pub error: Option<String>,
    /// [`rerun_commands`] with [`DIR_PLACEHOLDER`].
    pub commands: Vec<String>,
}

impl WorstCase {
    fn of(r: &RunRecord) -> Self {
        Self {
            index: r.index,
            scenario: r.scenario.clone(),
            seed: r.seed,
            verdict: r.verdict.clone(),
            failure_classes: r.failure_classes.clone(),
            min_separation_m: finite(r.min_separation_m),
            min_obstacle_clearance_m: finite(r.min_obstacle_clearance_m),
            violations: r.violations,
            obstacle_violations: r.obstacle_violations,
            obstacle_intrusions: r.obstacle_intrusions,
            incomplete: r.incomplete.clone(),
            params: r.params.clone(),
            error: r.error.clone(),
            commands: rerun_commands(DIR_PLACEHOLDER, r.index),
        }
    }
}

/// The worst runs of the campaign, [`WORST_N`] each, ties by run index.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Worst {
    /// The lowest minimum separation first.
    pub min_separation: Vec<WorstCase>,
    /// The lowest obstacle clearance (deepest intrusion) first.
    pub obstacle_clearance: Vec<WorstCase>,
    /// Runs with UAVs that did not finish, the most incomplete UAVs first.
    pub incomplete: Vec<WorstCase>,
    /// Crashed runs, by index.
    pub crashes: Vec<WorstCase>,
}

/// A value that can be reported (JSON has no NaN or infinity).
pub(crate) fn finite(v: Option<f64>) -> Option<f64> {
    v.filter(|x| x.is_finite())
}

/// Incomplete UAVs of a run: those that fail it, summed over their reasons.
pub(crate) fn incomplete_uavs(r: &RunRecord) -> u64 {
    // Every UAV that fails the run has a reason; one excused (its payload crashed as the
    // scenario scripted) did not complete and has none, so `uavs - completed` would count it.
    r.incomplete.values().map(|&n| n as u64).sum()
}

fn lowest(records: &[RunRecord], key: impl Fn(&RunRecord) -> Option<f64>) -> Vec<WorstCase> {
    let mut v: Vec<(f64, &RunRecord)> = records
        .iter()
        .filter_map(|r| finite(key(r)).map(|k| (k, r)))
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.index.cmp(&b.1.index)));
    v.into_iter()
        .take(WORST_N)
        .map(|(_, r)| WorstCase::of(r))
        .collect()
}

/// The worst cases of `records` (sorted by index).
pub fn worst(records: &[RunRecord]) -> Worst {
    let mut incomplete: Vec<(u64, &RunRecord)> = records
        .iter()
        .map(|r| (incomplete_uavs(r), r))
        .filter(|(n, _)| *n > 0)
        .collect();
    incomplete.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.index.cmp(&b.1.index)));
    Worst {
        min_separation: lowest(records, |r| r.min_separation_m),
        obstacle_clearance: lowest(records, |r| r.min_obstacle_clearance_m),
        incomplete: incomplete
            .into_iter()
            .take(WORST_N)
            .map(|(_, r)| WorstCase::of(r))
            .collect(),
        crashes: records
            .iter()
            .filter(|r| r.verdict == "CRASH")
            .take(WORST_N)
            .map(WorstCase::of)
            .collect(),
    }
}
