//! The campaign report, made from the run records: `report.json` ([`Report`], [`build`]),
//! `report.md` ([`markdown`]) and the plots ([`write_plots`]).
//!
//! - [`stats`]: Wilson score intervals for proportions, exact Poisson intervals for counts.
//! - [`axes`]: the breakdown of failures by each campaign axis, and the grid cells.
//! - [`worst`]: the worst runs with the commands that re-run them.
//! - [`markdown`](mod@markdown): the page a person reads first.
//! - [`plot`]: PNG and SVG figures.
//!
//! Everything is a function of the set of records: [`build`] sorts them by index first, so the
//! report is the same whatever `--jobs` or shard produced them, in whatever order.
//!
//! The report does not know the sweep's output directory: the re-run commands use the literal
//! [`DIR_PLACEHOLDER`] (`<DIR>`), which the runner may replace in the markdown. The plots go to a
//! [`PLOTS_DIR`] directory next to `report.md`, which the markdown links to:
//!
//! ```no_run
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let out = std::path::PathBuf::from("out/sweep");
//! let records: Vec<sweep::RunRecord> = Vec::new(); // read from out/runs.jsonl
//! let report = sweep::report::build("crossing", &["uavs".to_string()], &records);
//! std::fs::write(out.join("report.json"), serde_json::to_string_pretty(&report)?)?;
//! let md = sweep::report::markdown(&report)
//!     .replace(sweep::report::DIR_PLACEHOLDER, &out.display().to_string());
//! std::fs::write(out.join("report.md"), md)?;
//! sweep::report::write_plots(&report, &records, &out.join(sweep::report::PLOTS_DIR))?;
//! # Ok(()) }
//! ```

pub mod axes;
pub mod markdown;
pub mod plot;
pub mod stats;
pub mod worst;

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::RunRecord;
pub use axes::{AxisBin, AxisBreakdown, AxisKind, Binning, Grid, GridCell};
pub use markdown::markdown;
pub use plot::{PLOTS_DIR, plot_names, write_plots};
pub use stats::{Intensity, Rate, wilson};
pub use worst::{DIR_PLACEHOLDER, Worst, WorstCase, rerun_commands};

/// The safe distance used when the records do not give one: the scenario default.
pub const DEFAULT_SAFE_DISTANCE_M: f64 = 15.0;

/// Why the report files could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// Creating the directory or writing a file failed.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The drawing backend (plotters) failed.
    #[error("drawing {path} failed: {message}")]
    Drawing {
        /// The plot being drawn.
        path: PathBuf,
        /// plotters' error.
        message: String,
    },
    /// The embedded font could not be registered (a broken build, not bad input).
    #[error("the embedded font could not be registered")]
    Font,
}

/// The campaign report (`report.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// Campaign name.
    pub campaign: String,
    /// The axes broken down: the campaign's, then any other `params` key of the records.
    pub axes: Vec<String>,
    /// What the re-run commands use for the sweep's output directory ([`DIR_PLACEHOLDER`]).
    pub dir_placeholder: String,
    /// Safe distance marked on the separation histogram (m), see `safe_distance_source`.
    pub safe_distance_m: Option<f64>,
    /// `"params:<key>"` when every run has the same value of an axis named `*safe_distance_m`,
    /// `"default"` ([`DEFAULT_SAFE_DISTANCE_M`]) otherwise, `"varies"` (none) when the axis
    /// varies. The runner may overwrite both fields with the campaign's value before writing.
    pub safe_distance_source: String,
    /// Counts of runs, UAVs and violations.
    pub counts: Counts,
    /// Proportions of runs with a 95 % Wilson interval.
    pub rates: Rates,
    /// Violations per run and per UAV-hour with a 95 % Poisson interval.
    pub intensities: Intensities,
    /// Incomplete UAVs by reason, summed over the runs.
    pub incomplete_by_reason: BTreeMap<String, u64>,
    /// Unexpected events by kind, summed over the runs.
    pub events_by_kind: BTreeMap<String, u64>,
    /// Runs with at least one event of each kind.
    pub event_runs_by_kind: BTreeMap<String, u64>,
    /// The extra time of the UAVs that finished.
    pub time_ratio: TimeRatio,
    /// Distribution of the runs' minimum separation (m).
    pub min_separation_m: Summary,
    /// Distribution of the runs' minimum obstacle clearance (m).
    pub min_obstacle_clearance_m: Summary,
    /// The failure classes: sets of classes and single classes.
    pub failures: Failures,
    /// Per axis, the failure rate and each class's rate, bin by bin.
    pub breakdown: Vec<AxisBreakdown>,
    /// The worst runs with their re-run commands.
    pub worst: Worst,
    /// The failure rate per cell when every axis has few values (a grid campaign).
    pub grid: Option<Grid>,
}

/// Counts over the campaign.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Counts {
    /// Run records.
    pub runs: u64,
    /// Verdict PASS.
    pub pass: u64,
    /// Verdict FAIL.
    pub fail: u64,
    /// Verdict CRASH (the simulation returned an error).
    pub crash: u64,
    /// Any other verdict (counted as a failure).
    pub other_verdict: u64,
    /// Runs that were judged (not CRASH): the denominator of the violation rates.
    pub judged_runs: u64,
    /// Records whose index another record already had (overlapping shards?); still counted.
    pub duplicate_indices: u64,
    /// UAVs over all runs.
    pub uavs: u64,
    /// UAVs that finished their mission.
    pub completed_uavs: u64,
    /// UAVs that did not (see [`Report::incomplete_by_reason`]).
    pub incomplete_uavs: u64,
    /// UAV-hours simulated (judged runs).
    pub uav_hours: f64,
    /// Sim time over all runs (s).
    pub sim_time_s: f64,
    /// Separation violations.
    pub violations: u64,
    /// Obstacle violations.
    pub obstacle_violations: u64,
    /// Obstacle intrusions.
    pub obstacle_intrusions: u64,
    /// Unexpected events.
    pub events: u64,
}

/// Proportions of runs with 95 % Wilson score intervals.
///
/// `pass`, `failure` and `crash` are over all runs; the others over the judged (non-CRASH) runs,
/// since a crashed run has no judgement.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rates {
    /// Verdict PASS.
    pub pass: Rate,
    /// Not PASS (FAIL, CRASH or other).
    pub failure: Rate,
    /// At least one separation violation.
    pub separation: Rate,
    /// At least one obstacle violation.
    pub obstacle: Rate,
    /// At least one obstacle intrusion.
    pub intrusion: Rate,
    /// At least one UAV that did not finish.
    pub incomplete: Rate,
    /// At least one unexpected event.
    pub event: Rate,
    /// Verdict CRASH.
    pub crash: Rate,
}

/// Violations per run and per UAV-hour (judged runs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Intensities {
    /// Separation (pair) violations per run.
    pub pair_per_run: Intensity,
    /// Obstacle violations per run.
    pub obstacle_per_run: Intensity,
    /// Separation (pair) violations per UAV-hour.
    pub pair_per_uav_hour: Intensity,
    /// Obstacle violations per UAV-hour.
    pub obstacle_per_uav_hour: Intensity,
}

/// The time ratio (time to finish ÷ straight-line time) of the UAVs that finished.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TimeRatio {
    /// Mean over the finished UAVs (each run's mean weighted by its finished UAVs).
    pub mean: Option<f64>,
    /// Finished UAVs in the mean.
    pub finished_uavs: u64,
    /// Runs with a time ratio.
    pub runs: u64,
    /// Lowest run mean.
    pub min_run_mean: Option<f64>,
    /// Highest run mean.
    pub max_run_mean: Option<f64>,
}

/// Min, quartiles and max of a per-run value (runs without the value left out).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Runs with a finite value.
    pub runs: u64,
    /// Smallest.
    pub min: Option<f64>,
    /// 25th percentile (nearest rank).
    pub q1: Option<f64>,
    /// Median (nearest rank).
    pub median: Option<f64>,
    /// 75th percentile (nearest rank).
    pub q3: Option<f64>,
    /// Largest.
    pub max: Option<f64>,
}

impl Summary {
    fn of(values: impl Iterator<Item = Option<f64>>) -> Self {
        let mut v: Vec<f64> = values.flatten().filter(|x| x.is_finite()).collect();
        v.sort_by(f64::total_cmp);
        let q = |p: f64| -> Option<f64> {
            if v.is_empty() {
                return None;
            }
            let rank = ((p * v.len() as f64).ceil() as usize).clamp(1, v.len());
            Some(v[rank - 1])
        };
        Self {
            runs: v.len() as u64,
            min: v.first().copied(),
            q1: q(0.25),
            median: q(0.5),
            q3: q(0.75),
            max: v.last().copied(),
        }
    }
}

/// Why runs failed.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Failures {
    /// The classes that occur, sorted.
    pub classes: Vec<String>,
    /// Per class, the runs that have it (of all runs).
    pub by_class: BTreeMap<String, Rate>,
    /// The distinct sets of classes of the failed runs, most frequent first.
    pub sets: Vec<ClassSet>,
}

/// One distinct set of failure classes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClassSet {
    /// The classes, sorted (`[]` for a failed run without a class).
    pub classes: Vec<String>,
    /// Runs with exactly this set (of all runs).
    pub runs: Rate,
    /// The first few of those runs (at most [`worst::WORST_N`]).
    pub examples: Vec<u64>,
}

fn sum_f(values: impl Iterator<Item = f64>) -> f64 {
    values.filter(|x| x.is_finite() && *x >= 0.0).sum()
}

/// Sorted by index (then by the remaining content, so even duplicates have one order).
fn sorted(records: &[RunRecord]) -> Vec<RunRecord> {
    let mut v = records.to_vec();
    v.sort_by_cached_key(|r| (r.index, serde_json::to_string(r).unwrap_or_default()));
    v
}

/// The safe distance from the records' params, if an axis gives it.
fn safe_distance(records: &[RunRecord]) -> (Option<f64>, String) {
    let keys: std::collections::BTreeSet<&String> = records
        .iter()
        .flat_map(|r| r.params.keys())
        .filter(|k| k.ends_with("safe_distance_m"))
        .collect();
    if let Some(key) = keys.into_iter().next() {
        let mut vals: Vec<f64> = records
            .iter()
            .filter_map(|r| r.params.get(key).and_then(|v| v.as_f64()))
            .collect();
        vals.sort_by(f64::total_cmp);
        vals.dedup();
        return match vals.as_slice() {
            [v] if v.is_finite() => (Some(*v), format!("params:{key}")),
            _ => (None, "varies".to_string()),
        };
    }
    (Some(DEFAULT_SAFE_DISTANCE_M), "default".to_string())
}

/// Builds the report of a campaign from its records, in any order.
pub fn build(campaign_name: &str, axes: &[String], records: &[RunRecord]) -> Report {
    let records = sorted(records);
    let judged: Vec<&RunRecord> = records.iter().filter(|r| r.verdict != "CRASH").collect();
    let n = records.len() as u64;
    let nj = judged.len() as u64;
    let count = |f: &dyn Fn(&RunRecord) -> bool| records.iter().filter(|r| f(r)).count() as u64;
    let count_j = |f: &dyn Fn(&RunRecord) -> bool| judged.iter().filter(|r| f(r)).count() as u64;

    let uav_hours = sum_f(judged.iter().map(|r| r.uav_hours));
    let mut incomplete_by_reason: BTreeMap<String, u64> = BTreeMap::new();
    let mut events_by_kind: BTreeMap<String, u64> = BTreeMap::new();
    let mut event_runs_by_kind: BTreeMap<String, u64> = BTreeMap::new();
    for r in &records {
        for (k, &v) in &r.incomplete {
            *incomplete_by_reason.entry(k.clone()).or_default() += v as u64;
        }
        for (k, &v) in &r.events {
            *events_by_kind.entry(k.clone()).or_default() += v as u64;
            if v > 0 {
                *event_runs_by_kind.entry(k.clone()).or_default() += 1;
            }
        }
    }
    let counts = Counts {
        runs: n,
        pass: count(&|r| r.verdict == "PASS"),
        fail: count(&|r| r.verdict == "FAIL"),
        crash: count(&|r| r.verdict == "CRASH"),
        other_verdict: count(&|r| !matches!(r.verdict.as_str(), "PASS" | "FAIL" | "CRASH")),
        judged_runs: nj,
        duplicate_indices: records
            .windows(2)
            .filter(|w| w[0].index == w[1].index)
            .count() as u64,
        uavs: records.iter().map(|r| r.uavs as u64).sum(),
        completed_uavs: records.iter().map(|r| r.completed as u64).sum(),
        incomplete_uavs: records.iter().map(worst::incomplete_uavs).sum(),
        uav_hours,
        sim_time_s: sum_f(records.iter().map(|r| r.sim_time_s)),
        violations: records.iter().map(|r| r.violations as u64).sum(),
        obstacle_violations: records.iter().map(|r| r.obstacle_violations as u64).sum(),
        obstacle_intrusions: records.iter().map(|r| r.obstacle_intrusions as u64).sum(),
        events: events_by_kind.values().sum(),
    };
    let rates = Rates {
        pass: Rate::new(counts.pass, n),
        failure: Rate::new(n - counts.pass, n),
        separation: Rate::new(count_j(&|r| r.violations > 0), nj),
        obstacle: Rate::new(count_j(&|r| r.obstacle_violations > 0), nj),
        intrusion: Rate::new(count_j(&|r| r.obstacle_intrusions > 0), nj),
        incomplete: Rate::new(count_j(&|r| worst::incomplete_uavs(r) > 0), nj),
        event: Rate::new(count_j(&|r| r.events.values().any(|&v| v > 0)), nj),
        crash: Rate::new(counts.crash, n),
    };
    let pair: u64 = judged.iter().map(|r| r.violations as u64).sum();
    let obst: u64 = judged.iter().map(|r| r.obstacle_violations as u64).sum();
    let intensities = Intensities {
        pair_per_run: Intensity::new(pair, nj as f64),
        obstacle_per_run: Intensity::new(obst, nj as f64),
        pair_per_uav_hour: Intensity::new(pair, uav_hours),
        obstacle_per_uav_hour: Intensity::new(obst, uav_hours),
    };

    let with_ratio: Vec<(f64, u64)> = judged
        .iter()
        .filter_map(|r| {
            worst::finite(r.mean_time_ratio)
                .filter(|_| r.completed > 0)
                .map(|m| (m, r.completed as u64))
        })
        .collect();
    let finished: u64 = with_ratio.iter().map(|x| x.1).sum();
    let time_ratio = TimeRatio {
        mean: (finished > 0)
            .then(|| with_ratio.iter().map(|(m, w)| m * *w as f64).sum::<f64>() / finished as f64),
        finished_uavs: finished,
        runs: with_ratio.len() as u64,
        min_run_mean: with_ratio.iter().map(|x| x.0).min_by(f64::total_cmp),
        max_run_mean: with_ratio.iter().map(|x| x.0).max_by(f64::total_cmp),
    };

    let mut classes: Vec<String> = records
        .iter()
        .flat_map(|r| r.failure_classes.iter().cloned())
        .collect();
    classes.sort();
    classes.dedup();
    let by_class = classes
        .iter()
        .map(|c| {
            (
                c.clone(),
                Rate::new(count(&|r| r.failure_classes.contains(c)), n),
            )
        })
        .collect();
    let mut sets: BTreeMap<Vec<String>, Vec<u64>> = BTreeMap::new();
    for r in records
        .iter()
        .filter(|r| r.verdict != "PASS" || !r.failure_classes.is_empty())
    {
        let mut s = r.failure_classes.clone();
        s.sort();
        s.dedup();
        sets.entry(s).or_default().push(r.index);
    }
    let mut sets: Vec<ClassSet> = sets
        .into_iter()
        .map(|(classes, idx)| ClassSet {
            classes,
            runs: Rate::new(idx.len() as u64, n),
            examples: idx.into_iter().take(worst::WORST_N).collect(),
        })
        .collect();
    sets.sort_by(|a, b| {
        b.runs
            .count
            .cmp(&a.runs.count)
            .then(a.classes.cmp(&b.classes))
    });

    let axis_list = axes::axis_names(axes, &records);
    let breakdown = axis_list
        .iter()
        .map(|a| axes::breakdown(a, &records, &classes))
        .collect();
    let (safe_distance_m, safe_distance_source) = safe_distance(&records);

    Report {
        campaign: campaign_name.to_string(),
        dir_placeholder: DIR_PLACEHOLDER.to_string(),
        safe_distance_m,
        safe_distance_source,
        counts,
        rates,
        intensities,
        incomplete_by_reason,
        events_by_kind,
        event_runs_by_kind,
        time_ratio,
        min_separation_m: Summary::of(judged.iter().map(|r| r.min_separation_m)),
        min_obstacle_clearance_m: Summary::of(judged.iter().map(|r| r.min_obstacle_clearance_m)),
        failures: Failures {
            classes,
            by_class,
            sets,
        },
        breakdown,
        worst: worst::worst(&records),
        grid: axes::grid(&axis_list, &records),
        axes: axis_list,
    }
}
