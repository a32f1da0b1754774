//! What failures have in common: rates broken down by each campaign axis, and the grid cells.

use std::cmp::Ordering;
use std::collections::{BTreeMap, BTreeSet};

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::stats::{Rate, bin_of};
use crate::RunRecord;

/// A numeric axis with at most this many distinct values gets one bin per value.
pub const MAX_VALUE_BINS: usize = 8;
/// Otherwise it gets this many equal-width bins over the observed range.
pub const NUMERIC_BINS: usize = 5;
/// A campaign is a grid when every axis has at most this many distinct values.
pub const GRID_MAX_VALUES: usize = 12;
/// Label of the bin of runs that do not have the axis (or have `null`).
pub const MISSING: &str = "(missing)";

/// Whether an axis holds numbers or other values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AxisKind {
    /// Every present value is a JSON number.
    Numeric,
    /// Strings, booleans, or a mix.
    Categorical,
}

/// How an axis was split into bins.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Binning {
    /// One bin per distinct value (categorical, or numeric with few values).
    Values,
    /// [`NUMERIC_BINS`] equal-width bins over the observed range, the last one closed.
    EqualWidth,
}

/// The rates of one axis, bin by bin.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AxisBreakdown {
    /// The axis (a `params` key).
    pub axis: String,
    /// Numeric or categorical.
    pub kind: AxisKind,
    /// One bin per value, or equal-width bins.
    pub binning: Binning,
    /// Observed `[min, max]` of a numeric axis.
    pub range: Option<(f64, f64)>,
    /// The bins in axis order; runs without the axis last, as [`MISSING`].
    pub bins: Vec<AxisBin>,
}

/// The runs of one bin of an axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AxisBin {
    /// `"12"`, `"antipodal"`, `"[0.2, 0.4)"`, `"[0.8, 1.0]"` or [`MISSING`].
    pub label: String,
    /// The value of a one-value bin.
    pub value: Option<Value>,
    /// Lower edge of a numeric bin (the value itself for a one-value bin).
    pub lo: Option<f64>,
    /// Upper edge of a numeric bin.
    pub hi: Option<f64>,
    /// Runs in the bin.
    pub runs: u64,
    /// Runs that did not PASS (FAIL or CRASH).
    pub failure: Rate,
    /// Per failure class of the campaign, the runs of the bin that have it.
    pub classes: BTreeMap<String, Rate>,
}

impl AxisBin {
    /// The x of the bin on a plot: its value or its centre.
    pub fn centre(&self) -> Option<f64> {
        match (self.lo, self.hi) {
            (Some(lo), Some(hi)) => Some(0.5 * (lo + hi)),
            _ => None,
        }
    }
}

/// The failure rate per cell of a grid campaign (every observed combination of axis values).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    /// The axes, in report order.
    pub axes: Vec<String>,
    /// Per axis, its distinct values in order (`null` for runs without it).
    pub values: Vec<Vec<Value>>,
    /// The observed cells, in value order.
    pub cells: Vec<GridCell>,
}

/// One cell of a [`Grid`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GridCell {
    /// One value per axis of [`Grid::axes`].
    pub values: Vec<Value>,
    /// Runs that did not PASS, of the runs in the cell.
    pub failure: Rate,
}

/// The failure rate over the first two axes of a grid, the other axes pooled.
#[derive(Clone, Debug, PartialEq)]
pub struct Heat {
    /// The x axis name and its values.
    pub x: (String, Vec<Value>),
    /// The y axis name and its values.
    pub y: (String, Vec<Value>),
    /// `rates[iy][ix]`.
    pub rates: Vec<Vec<Rate>>,
}

/// The axes of a report: the campaign's, in its order, then any other `params` key, sorted.
pub fn axis_names(axes: &[String], records: &[RunRecord]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for a in axes {
        if !out.contains(a) {
            out.push(a.clone());
        }
    }
    let extra: BTreeSet<&String> = records
        .iter()
        .flat_map(|r| r.params.keys())
        .filter(|k| !out.contains(k))
        .collect();
    out.extend(extra.into_iter().cloned());
    out
}

/// The value of `axis` in a run (`None` when absent or `null`).
pub fn value<'a>(r: &'a RunRecord, axis: &str) -> Option<&'a Value> {
    r.params.get(axis).filter(|v| !v.is_null())
}

/// A total order of JSON values: null, booleans, numbers (numerically), strings, then the rest
/// by their JSON text.
pub fn cmp_values(a: &Value, b: &Value) -> Ordering {
    fn rank(v: &Value) -> u8 {
        match v {
            Value::Null => 0,
            Value::Bool(_) => 1,
            Value::Number(_) => 2,
            Value::String(_) => 3,
            _ => 4,
        }
    }
    match (a, b) {
        (Value::Bool(x), Value::Bool(y)) => x.cmp(y),
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap_or(0.0), y.as_f64().unwrap_or(0.0));
            x.total_cmp(&y)
        }
        (Value::String(x), Value::String(y)) => x.cmp(y),
        _ => rank(a)
            .cmp(&rank(b))
            .then_with(|| a.to_string().cmp(&b.to_string())),
    }
}

/// A value as a person reads it: strings without quotes, `null` as [`MISSING`].
pub fn label(v: &Value) -> String {
    match v {
        Value::Null => MISSING.to_string(),
        Value::String(s) => s.clone(),
        Value::Number(n) => n
            .as_f64()
            .map(short_number)
            .unwrap_or_else(|| n.to_string()),
        other => other.to_string(),
    }
}

/// `12`, `0.25`, `1.234e-7`: as few digits as the number needs (at most 4 significant decimals).
pub fn short_number(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{v:.0}")
    } else if v.abs() >= 1e-3 {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.3e}")
    }
}

fn distinct(records: &[RunRecord], axis: &str) -> Vec<Value> {
    let mut vals: Vec<Value> = Vec::new();
    for r in records {
        let v = value(r, axis).cloned().unwrap_or(Value::Null);
        vals.push(v);
    }
    vals.sort_by(cmp_values);
    vals.dedup();
    vals
}

fn failed(r: &RunRecord) -> bool {
    r.verdict != "PASS"
}

fn bin_rates(members: &[&RunRecord], classes: &[String]) -> (Rate, BTreeMap<String, Rate>) {
    let n = members.len() as u64;
    let fails = members.iter().filter(|r| failed(r)).count() as u64;
    let per_class = classes
        .iter()
        .map(|c| {
            let k = members
                .iter()
                .filter(|r| r.failure_classes.contains(c))
                .count() as u64;
            (c.clone(), Rate::new(k, n))
        })
        .collect();
    (Rate::new(fails, n), per_class)
}

fn make_bin(
    label: String,
    value: Option<Value>,
    lo: Option<f64>,
    hi: Option<f64>,
    members: &[&RunRecord],
    classes: &[String],
) -> AxisBin {
    let (failure, classes) = bin_rates(members, classes);
    AxisBin {
        label,
        value,
        lo,
        hi,
        runs: members.len() as u64,
        failure,
        classes,
    }
}

/// The breakdown of one axis over `records` (sorted by index), with the campaign's `classes`.
pub fn breakdown(axis: &str, records: &[RunRecord], classes: &[String]) -> AxisBreakdown {
    let present: Vec<(&RunRecord, &Value)> = records
        .iter()
        .filter_map(|r| value(r, axis).map(|v| (r, v)))
        .collect();
    let missing: Vec<&RunRecord> = records
        .iter()
        .filter(|r| value(r, axis).is_none())
        .collect();
    let numeric = !present.is_empty() && present.iter().all(|(_, v)| v.as_f64().is_some());
    let mut bins = Vec::new();
    let (kind, binning, range) = if numeric {
        let xs: Vec<f64> = present.iter().filter_map(|(_, v)| v.as_f64()).collect();
        let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let values = distinct(records, axis)
            .into_iter()
            .filter(|v| !v.is_null())
            .collect::<Vec<_>>();
        if values.len() <= MAX_VALUE_BINS {
            for v in values {
                let x = v.as_f64();
                let members: Vec<&RunRecord> = present
                    .iter()
                    .filter(|(_, w)| w.as_f64() == x)
                    .map(|(r, _)| *r)
                    .collect();
                bins.push(make_bin(label(&v), Some(v), x, x, &members, classes));
            }
            (AxisKind::Numeric, Binning::Values, Some((lo, hi)))
        } else {
            let mut members: Vec<Vec<&RunRecord>> = vec![Vec::new(); NUMERIC_BINS];
            for (r, v) in &present {
                let x = v.as_f64().unwrap_or(lo);
                members[bin_of(x, lo, hi, NUMERIC_BINS)].push(r);
            }
            let w = (hi - lo) / NUMERIC_BINS as f64;
            for (i, m) in members.iter().enumerate() {
                let a = lo + w * i as f64;
                let b = if i + 1 == NUMERIC_BINS {
                    hi
                } else {
                    lo + w * (i + 1) as f64
                };
                let close = if i + 1 == NUMERIC_BINS { ']' } else { ')' };
                let l = format!("[{}, {}{close}", short_number(a), short_number(b));
                bins.push(make_bin(l, None, Some(a), Some(b), m, classes));
            }
            (AxisKind::Numeric, Binning::EqualWidth, Some((lo, hi)))
        }
    } else {
        for v in distinct(records, axis).into_iter().filter(|v| !v.is_null()) {
            let members: Vec<&RunRecord> = present
                .iter()
                .filter(|(_, w)| **w == v)
                .map(|(r, _)| *r)
                .collect();
            bins.push(make_bin(label(&v), Some(v), None, None, &members, classes));
        }
        (AxisKind::Categorical, Binning::Values, None)
    };
    if !missing.is_empty() {
        bins.push(make_bin(
            MISSING.to_string(),
            None,
            None,
            None,
            &missing,
            classes,
        ));
    }
    AxisBreakdown {
        axis: axis.to_string(),
        kind,
        binning,
        range,
        bins,
    }
}

/// The grid of a campaign whose every axis has few values ([`GRID_MAX_VALUES`]); `None` for a
/// random campaign, no axis, or no run.
pub fn grid(axes: &[String], records: &[RunRecord]) -> Option<Grid> {
    if axes.is_empty() || records.is_empty() {
        return None;
    }
    let values: Vec<Vec<Value>> = axes.iter().map(|a| distinct(records, a)).collect();
    if values.iter().any(|v| v.len() > GRID_MAX_VALUES) {
        return None;
    }
    let mut cells: BTreeMap<Vec<usize>, (u64, u64)> = BTreeMap::new();
    for r in records {
        let key: Vec<usize> = axes
            .iter()
            .zip(&values)
            .map(|(a, vals)| {
                let v = value(r, a).cloned().unwrap_or(Value::Null);
                vals.iter().position(|w| *w == v).unwrap_or(0)
            })
            .collect();
        let e = cells.entry(key).or_default();
        e.0 += 1;
        e.1 += failed(r) as u64;
    }
    let cells = cells
        .into_iter()
        .map(|(key, (n, k))| GridCell {
            values: key
                .iter()
                .zip(&values)
                .map(|(&i, vals)| vals[i].clone())
                .collect(),
            failure: Rate::new(k, n),
        })
        .collect();
    Some(Grid {
        axes: axes.to_vec(),
        values,
        cells,
    })
}

/// The failure rate over the first two axes of a grid (one axis: a single row).
pub fn heat(grid: &Grid) -> Option<Heat> {
    let xs = grid.values.first()?.clone();
    let (yname, ys) = match (grid.axes.get(1), grid.values.get(1)) {
        (Some(n), Some(v)) => (n.clone(), v.clone()),
        _ => (String::new(), vec![Value::Null]),
    };
    let mut counts = vec![vec![(0u64, 0u64); xs.len()]; ys.len()];
    for c in &grid.cells {
        let ix = xs.iter().position(|v| c.values.first() == Some(v));
        let iy = if grid.axes.len() > 1 {
            ys.iter().position(|v| c.values.get(1) == Some(v))
        } else {
            Some(0)
        };
        if let (Some(ix), Some(iy)) = (ix, iy) {
            counts[iy][ix].0 += c.failure.count;
            counts[iy][ix].1 += c.failure.total;
        }
    }
    Some(Heat {
        x: (grid.axes[0].clone(), xs),
        y: (yname, ys),
        rates: counts
            .into_iter()
            .map(|row| row.into_iter().map(|(k, n)| Rate::new(k, n)).collect())
            .collect(),
    })
}
