//! The campaign report: intervals, counts, classes, axis bins, worst cases, determinism,
//! markdown and plots.

use std::collections::BTreeMap;
use std::path::Path;

use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};
use sweep::RunRecord;
use sweep::report::{self, AxisKind, Binning, Rate, Report, build, markdown, wilson, write_plots};

fn base(index: u64, uavs: u32, params: BTreeMap<String, Value>) -> RunRecord {
    RunRecord {
        index,
        scenario: format!("c-{index}"),
        seed: 1000 + index,
        params,
        verdict: "PASS".into(),
        failure_classes: vec![],
        uavs,
        completed: uavs,
        incomplete: BTreeMap::new(),
        violations: 0,
        obstacle_violations: 0,
        obstacle_intrusions: 0,
        min_separation_m: Some(20.0 + index as f64),
        min_obstacle_clearance_m: Some(5.0 + index as f64),
        events: BTreeMap::new(),
        sim_time_s: 360.0,
        uav_hours: uavs as f64 * 0.1,
        mean_time_ratio: Some(1.1),
        error: None,
    }
}

/// 20 runs: uavs 4/8/12/16 (i % 4), loss 0.05 i, layout ring (even) / antipodal (odd), wind
/// on every fifth run only. Every run with 16 UAVs has 2 separation violations; 16 crashes,
/// 17 has a stalled UAV and 2 failsafes, 18 enters an obstacle.
fn hand_made() -> Vec<RunRecord> {
    (0..20u64)
        .map(|i| {
            let uavs = [4, 8, 12, 16][(i % 4) as usize];
            let mut p = BTreeMap::new();
            p.insert("uavs".to_string(), json!(uavs));
            p.insert("loss".to_string(), json!(i as f64 * 0.05));
            p.insert(
                "layout".to_string(),
                json!(if i % 2 == 0 { "ring" } else { "antipodal" }),
            );
            if i % 5 == 0 {
                p.insert("wind".to_string(), json!(i as f64));
            }
            let mut r = base(i, uavs, p);
            match i {
                16 => {
                    r.verdict = "CRASH".into();
                    r.failure_classes = vec!["crash".into()];
                    r.error = Some("plant diverged".into());
                    r.min_separation_m = None;
                    r.min_obstacle_clearance_m = None;
                    r.mean_time_ratio = None;
                    r.completed = 0;
                }
                17 => {
                    r.verdict = "FAIL".into();
                    r.failure_classes = vec!["incomplete".into(), "event".into()];
                    r.completed = uavs - 1;
                    r.incomplete.insert("stalled".into(), 1);
                    r.events.insert("failsafe".into(), 2);
                }
                18 => {
                    r.verdict = "FAIL".into();
                    r.failure_classes = vec!["obstacle".into()];
                    r.obstacle_violations = 1;
                    r.obstacle_intrusions = 1;
                    r.min_obstacle_clearance_m = Some(-2.0);
                }
                _ if uavs == 16 => {
                    r.verdict = "FAIL".into();
                    r.failure_classes = vec!["separation".into()];
                    r.violations = 2;
                    r.min_separation_m = Some(10.0 - i as f64 * 0.1);
                }
                _ => {}
            }
            r
        })
        .collect()
}

fn axes() -> Vec<String> {
    ["uavs", "loss", "layout"].map(String::from).to_vec()
}

/// 3 × 2 grid, 3 repetitions: only 12 UAVs on the antipodal layout fail.
fn grid_set() -> Vec<RunRecord> {
    let mut out = Vec::new();
    let mut k = 0;
    for uavs in [4u32, 8, 12] {
        for layout in ["ring", "antipodal"] {
            for _ in 0..3 {
                let mut p = BTreeMap::new();
                p.insert("uavs".to_string(), json!(uavs));
                p.insert("layout".to_string(), json!(layout));
                let mut r = base(k, uavs, p);
                if uavs == 12 && layout == "antipodal" {
                    r.verdict = "FAIL".into();
                    r.failure_classes = vec!["separation".into()];
                    r.violations = 1;
                    r.min_separation_m = Some(12.0);
                }
                out.push(r);
                k += 1;
            }
        }
    }
    out
}

fn random_set(n: u64) -> Vec<RunRecord> {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    (0..n)
        .map(|i| {
            let uavs: u32 = rng.random_range(2..30);
            let loss: f64 = rng.random_range(0.0..0.5);
            let wind: f64 = rng.random_range(0.0..12.0);
            let obstacles: u32 = rng.random_range(0..10);
            let mut p = BTreeMap::new();
            p.insert("uavs".to_string(), json!(uavs));
            p.insert("network.loss".to_string(), json!(loss));
            p.insert("wind".to_string(), json!(wind));
            p.insert("obstacles".to_string(), json!(obstacles));
            p.insert(
                "layout".to_string(),
                json!(["ring", "antipodal", "random"][rng.random_range(0..3)]),
            );
            let mut r = base(i, uavs, p);
            let sep = rng.random_range(5.0..40.0) - uavs as f64 * 0.3 - loss * 10.0;
            r.min_separation_m = Some(sep);
            r.min_obstacle_clearance_m = Some(rng.random_range(-3.0..20.0));
            if sep < 15.0 {
                r.verdict = "FAIL".into();
                r.failure_classes.push("separation".into());
                r.violations = 1 + (15.0 - sep) as u32;
            }
            if r.min_obstacle_clearance_m.unwrap() < 0.0 {
                r.verdict = "FAIL".into();
                r.failure_classes.push("obstacle".into());
                r.obstacle_violations = 1;
                r.obstacle_intrusions = 1;
            }
            r
        })
        .collect()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-4
}

fn ci(r: &Rate) -> (f64, f64) {
    r.ci95.expect("an interval")
}

#[test]
fn wilson_known_values() {
    let (lo, hi) = wilson(0, 10).unwrap();
    assert_eq!(lo, 0.0);
    assert!(close(hi, 0.277_53), "{hi}");
    let (lo, hi) = wilson(5, 10).unwrap();
    assert!(close(lo, 0.236_59) && close(hi, 0.763_41), "{lo} {hi}");
    let (lo, hi) = wilson(10, 10).unwrap();
    assert!(close(lo, 0.722_47), "{lo}");
    assert_eq!(hi, 1.0);
    let (lo, hi) = wilson(1, 100).unwrap();
    assert!(close(lo, 0.001_77) && close(hi, 0.054_50), "{lo} {hi}");
    assert_eq!(wilson(0, 0), None);
    assert_eq!(Rate::new(0, 0).rate, None);
}

#[test]
fn hand_made_counts_and_rates() {
    let r = build("hand", &axes(), &hand_made());
    let c = &r.counts;
    assert_eq!((c.runs, c.pass, c.fail, c.crash), (20, 12, 7, 1));
    assert_eq!(c.judged_runs, 19);
    assert_eq!(c.violations, 10);
    assert_eq!((c.obstacle_violations, c.obstacle_intrusions), (1, 1));
    assert_eq!(c.uavs, 5 * (4 + 8 + 12 + 16));
    // The crash (4 UAVs) has no UAV-hours counted; every other run has uavs × 0.1.
    assert!(close(c.uav_hours, 0.1 * (5 * 40 - 4) as f64));
    assert_eq!(c.incomplete_uavs, 1);
    assert_eq!(r.rates.pass.count, 12);
    assert_eq!(r.rates.pass.total, 20);
    assert_eq!(ci(&r.rates.pass), wilson(12, 20).unwrap());
    assert_eq!(
        (r.rates.separation.count, r.rates.separation.total),
        (5, 19)
    );
    assert_eq!(r.rates.obstacle.count, 1);
    assert_eq!(r.rates.intrusion.count, 1);
    assert_eq!(r.rates.incomplete.count, 1);
    assert_eq!(r.rates.event.count, 1);
    assert_eq!((r.rates.crash.count, r.rates.crash.total), (1, 20));
    assert_eq!(r.incomplete_by_reason.get("stalled"), Some(&1));
    assert_eq!(r.events_by_kind.get("failsafe"), Some(&2));
    assert!(close(r.intensities.pair_per_run.rate.unwrap(), 10.0 / 19.0));
    let (lo, hi) = r.intensities.pair_per_run.ci95.unwrap();
    assert!(
        close(lo * 19.0, 4.795_389) && close(hi * 19.0, 18.390_358),
        "{lo} {hi}"
    );
    assert_eq!(
        r.intensities.pair_per_run.method,
        report::stats::POISSON_EXACT
    );
    assert!(close(
        r.intensities.pair_per_uav_hour.rate.unwrap(),
        10.0 / c.uav_hours
    ));
    assert!(close(r.time_ratio.mean.unwrap(), 1.1));
    assert_eq!(r.safe_distance_m, Some(15.0));
    assert_eq!(r.min_separation_m.min, Some(10.0 - 1.9));
}

#[test]
fn hand_made_classes() {
    let r = build("hand", &axes(), &hand_made());
    assert_eq!(
        r.failures.classes,
        ["crash", "event", "incomplete", "obstacle", "separation"]
    );
    let sets: Vec<(Vec<&str>, u64)> = r
        .failures
        .sets
        .iter()
        .map(|s| (s.classes.iter().map(String::as_str).collect(), s.runs.count))
        .collect();
    assert_eq!(
        sets,
        vec![
            (vec!["separation"], 5),
            (vec!["crash"], 1),
            (vec!["event", "incomplete"], 1),
            (vec!["obstacle"], 1),
        ]
    );
    assert_eq!(r.failures.sets[0].examples, vec![3, 7, 11, 15, 19]);
    assert_eq!(r.failures.by_class["separation"].count, 5);
}

#[test]
fn hand_made_axis_bins() {
    let r = build("hand", &axes(), &hand_made());
    assert_eq!(r.axes, ["uavs", "loss", "layout", "wind"]);
    let by = |name: &str| r.breakdown.iter().find(|b| b.axis == name).unwrap();

    let uavs = by("uavs");
    assert_eq!(
        (uavs.kind, uavs.binning),
        (AxisKind::Numeric, Binning::Values)
    );
    let rows: Vec<(&str, u64, u64, u64)> = uavs
        .bins
        .iter()
        .map(|b| {
            (
                b.label.as_str(),
                b.runs,
                b.failure.count,
                b.classes["separation"].count,
            )
        })
        .collect();
    assert_eq!(
        rows,
        [
            ("4", 5, 1, 0),
            ("8", 5, 1, 0),
            ("12", 5, 1, 0),
            ("16", 5, 5, 5)
        ]
    );
    assert_eq!(ci(&uavs.bins[3].failure), wilson(5, 5).unwrap());

    let loss = by("loss");
    assert_eq!(loss.binning, Binning::EqualWidth);
    assert_eq!(loss.bins.len(), 5);
    let counts: Vec<(u64, u64)> = loss
        .bins
        .iter()
        .map(|b| (b.runs, b.failure.count))
        .collect();
    assert_eq!(counts, [(4, 1), (4, 1), (4, 1), (4, 1), (4, 4)]);
    assert_eq!(loss.bins[0].lo, Some(0.0));
    assert!(close(loss.bins[4].hi.unwrap(), 0.95));
    assert!(loss.bins[4].label.ends_with(']'));

    let layout = by("layout");
    assert_eq!(layout.kind, AxisKind::Categorical);
    let rows: Vec<(&str, u64, u64)> = layout
        .bins
        .iter()
        .map(|b| (b.label.as_str(), b.runs, b.failure.count))
        .collect();
    assert_eq!(rows, [("antipodal", 10, 6), ("ring", 10, 2)]);

    let wind = by("wind");
    let rows: Vec<(&str, u64)> = wind
        .bins
        .iter()
        .map(|b| (b.label.as_str(), b.runs))
        .collect();
    assert_eq!(
        rows,
        [("0", 1), ("5", 1), ("10", 1), ("15", 1), ("(missing)", 16)]
    );
    // loss has 20 distinct values: not a grid.
    assert!(r.grid.is_none());
}

#[test]
fn hand_made_worst_cases() {
    let r = build("hand", &axes(), &hand_made());
    let idx = |v: &[report::WorstCase]| v.iter().map(|w| w.index).collect::<Vec<_>>();
    assert_eq!(
        idx(&r.worst.min_separation),
        [19, 15, 11, 7, 3, 0, 1, 2, 4, 5]
    );
    assert_eq!(
        idx(&r.worst.obstacle_clearance),
        [18, 0, 1, 2, 3, 4, 5, 6, 7, 8]
    );
    assert_eq!(idx(&r.worst.incomplete), [17]);
    assert_eq!(idx(&r.worst.crashes), [16]);
    assert_eq!(
        r.worst.min_separation[0].commands,
        [
            "hil sweep show <DIR> 19 > run-19.toml",
            "hil sim run-19.toml --out out/run-19",
            "hil replay out/run-19/run.mcap",
        ]
    );
}

#[test]
fn report_is_identical_for_shuffled_records() {
    let records = hand_made();
    let a = build("hand", &axes(), &records);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..5 {
        let mut s = records.clone();
        s.shuffle(&mut rng);
        let b = build("hand", &axes(), &s);
        assert_eq!(a, b);
        assert_eq!(
            serde_json::to_string(&a).unwrap(),
            serde_json::to_string(&b).unwrap()
        );
        assert_eq!(markdown(&a), markdown(&b));
    }
    let mut rand_records = random_set(300);
    let a = build("rand", &[], &rand_records);
    rand_records.shuffle(&mut rng);
    assert_eq!(a, build("rand", &[], &rand_records));
}

/// JSON equality up to the last bit of a float (serde_json's default parser may be one ulp off).
fn json_close(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            (x - y).abs() <= 1e-12 * x.abs().max(y.abs()).max(1.0)
        }
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(a, b)| json_close(a, b))
        }
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len()
                && x.iter()
                    .all(|(k, v)| y.get(k).is_some_and(|w| json_close(v, w)))
        }
        _ => a == b,
    }
}

/// `report.json` reads back as a report, the same up to float rounding.
fn round_trips(r: &Report) {
    let s = serde_json::to_string_pretty(r).unwrap();
    let back: Report = serde_json::from_str(&s).unwrap();
    assert_eq!(back.counts.runs, r.counts.runs);
    let (a, b) = (
        serde_json::to_value(r).unwrap(),
        serde_json::to_value(&back).unwrap(),
    );
    assert!(json_close(&a, &b), "{s}");
}

#[test]
fn report_json_round_trips() {
    for r in [
        build("hand", &axes(), &hand_made()),
        build("grid", &[], &grid_set()),
        build("empty", &[], &[]),
    ] {
        round_trips(&r);
    }
}

#[test]
fn markdown_mentions_the_headline() {
    let r = build("hand", &axes(), &hand_made());
    let md = markdown(&r);
    assert!(md.contains("# Campaign report: hand"));
    assert!(md.contains("20 runs: 12 PASS, 7 FAIL, 1 CRASH"), "{md}");
    assert!(md.contains(&format!("**Pass rate: {}**", r.rates.pass.display())));
    assert!(md.contains("60.0 %"));
    assert!(md.contains(&r.rates.separation.display()));
    assert!(md.contains("| separation |") || md.contains("| separation (pair) |"));
    assert!(md.contains("### uavs"));
    assert!(md.contains("### layout (categorical)"));
    assert!(md.contains("hil sweep show <DIR> 19 > run-19.toml"));
    assert!(md.contains("(plots/min_separation.png)"));
    assert!(md.contains("(plots/rate_loss.svg)"));
    assert!(!md.contains("NaN"));
}

fn check_plots(report: &Report, records: &[RunRecord], dir: &Path) -> Vec<std::path::PathBuf> {
    let files = write_plots(report, records, dir).unwrap();
    assert_eq!(files.len(), 2 * report::plot_names(report).len());
    for f in &files {
        let bytes = std::fs::read(f).unwrap();
        match f.extension().and_then(|e| e.to_str()) {
            Some("png") => assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"), "{f:?}"),
            Some("svg") => {
                let s = String::from_utf8(bytes).unwrap();
                assert!(s.contains("<svg") && s.len() > 500, "{f:?}");
            }
            other => panic!("unexpected file {other:?}"),
        }
    }
    files
}

/// A fresh directory for the plots (`SWEEP_REPORT_PLOTS=DIR` keeps them there, to look at).
fn tmp(name: &str) -> std::path::PathBuf {
    if let Some(keep) = std::env::var_os("SWEEP_REPORT_PLOTS") {
        return Path::new(&keep).join(name);
    }
    let d = std::env::temp_dir().join(format!("sweep-report-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn cleanup(dir: &Path) {
    if std::env::var_os("SWEEP_REPORT_PLOTS").is_none() {
        let _ = std::fs::remove_dir_all(dir);
    }
}

#[test]
fn plots_random_campaign() {
    let records = random_set(400);
    let r = build("rand", &["uavs".to_string()], &records);
    assert!(r.grid.is_none());
    let dir = tmp("random");
    let files = check_plots(&r, &records, &dir);
    let names: Vec<String> = files
        .iter()
        .map(|f| f.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    for n in [
        "min_separation.png",
        "rate_uavs.svg",
        "rate_network_loss.png",
        "rate_wind.png",
        "rate_obstacles.png",
    ] {
        assert!(names.iter().any(|x| x == n), "{n} not in {names:?}");
    }
    assert!(!names.iter().any(|x| x.starts_with("heatmap")));
    cleanup(&dir);
}

#[test]
fn grid_campaign_cells_and_heat_map() {
    let records = grid_set();
    let r = build(
        "grid",
        &["uavs".to_string(), "layout".to_string()],
        &records,
    );
    let g = r.grid.as_ref().expect("a grid");
    assert_eq!(g.axes, ["uavs", "layout"]);
    assert_eq!(g.cells.len(), 6);
    for c in &g.cells {
        assert_eq!(c.failure.total, 3);
        let bad = c.values == [json!(12), json!("antipodal")];
        assert_eq!(c.failure.count, if bad { 3 } else { 0 }, "{:?}", c.values);
    }
    let md = markdown(&r);
    assert!(
        md.contains("## Grid: failure rate over uavs × layout"),
        "{md}"
    );
    let dir = tmp("grid");
    let files = check_plots(&r, &records, &dir);
    assert!(files.iter().any(|f| f.ends_with("heatmap.png")));
    assert!(files.iter().any(|f| f.ends_with("heatmap.svg")));
    cleanup(&dir);
}

#[test]
fn empty_single_and_nan_inputs_do_not_panic() {
    let empty = build("empty", &axes(), &[]);
    assert_eq!(empty.counts.runs, 0);
    assert_eq!(empty.rates.pass.rate, None);
    assert!(empty.grid.is_none());
    let md = markdown(&empty);
    assert!(md.contains("0 runs"));
    let dir = tmp("empty");
    check_plots(&empty, &[], &dir);

    let one = vec![hand_made().remove(3)];
    let r = build("one", &axes(), &one);
    assert_eq!(r.counts.runs, 1);
    markdown(&r);
    check_plots(&r, &one, &dir);

    let mut nan = hand_made();
    for r in nan.iter_mut().take(5) {
        r.min_separation_m = Some(f64::NAN);
        r.min_obstacle_clearance_m = Some(f64::INFINITY);
        r.uav_hours = f64::NAN;
        r.sim_time_s = f64::NEG_INFINITY;
        r.mean_time_ratio = Some(f64::NAN);
    }
    let mut all_nan = nan.clone();
    for r in &mut all_nan {
        r.min_separation_m = Some(f64::NAN);
        r.uav_hours = f64::NAN;
    }
    for set in [nan, all_nan] {
        let r = build("nan", &axes(), &set);
        round_trips(&r);
        assert!(!markdown(&r).contains("NaN"));
        check_plots(&r, &set, &dir);
    }
    cleanup(&dir);
}
