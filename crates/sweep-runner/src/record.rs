//! A run's [`sweep::RunRecord`] from its [`Summary`]: the judge's verdict in the few numbers a
//! campaign counts.

use std::collections::BTreeMap;

use scenario::Scenario;
use sweep::{FailureClass, RunRecord};

use verdict::summary::Summary;

/// The record of run `index` of a campaign, from the judge's summary.
pub fn from_summary(
    index: u64,
    scenario: &Scenario,
    params: BTreeMap<String, serde_json::Value>,
    summary: &Summary,
) -> RunRecord {
    let j = &summary.judgement;
    let mut classes = Vec::new();
    if !j.violations.is_empty() {
        classes.push(FailureClass::Separation);
    }
    if !j.obstacle_violations.is_empty() {
        classes.push(FailureClass::Obstacle);
    }
    // A UAV whose payload crashed as the scenario scripted is excused, as in the verdict.
    if j.uavs.iter().any(|u| u.fails_the_run()) {
        classes.push(FailureClass::Incomplete);
    }
    if j.unexpected_events().next().is_some() {
        classes.push(FailureClass::Event);
    }
    let mut incomplete: BTreeMap<String, u32> = BTreeMap::new();
    for u in j.uavs.iter().filter(|u| u.fails_the_run()) {
        let class = u.reason_class.clone().unwrap_or_else(|| "unknown".into());
        *incomplete.entry(class).or_default() += 1;
    }
    let mut events: BTreeMap<String, u32> = BTreeMap::new();
    for e in j.unexpected_events() {
        let kind = serde_json::to_value(e.kind)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_else(|| format!("{:?}", e.kind));
        *events.entry(kind).or_default() += 1;
    }
    let ratios: Vec<f64> = j
        .uavs
        .iter()
        .filter_map(|u| {
            let plan = scenario.uavs.iter().find(|p| p.id == u.id)?;
            let ideal = straight_line_time_s(scenario, plan);
            u.finished_at_s.filter(|_| ideal > 0.0).map(|t| t / ideal)
        })
        .collect();
    let uavs = j.uavs.len() as u32;
    RunRecord {
        index,
        scenario: scenario.name.clone(),
        seed: summary.seed,
        params,
        verdict: j.verdict.clone(),
        failure_classes: classes.iter().map(|c| c.name().to_string()).collect(),
        uavs,
        completed: j.uavs.iter().filter(|u| u.completed).count() as u32,
        incomplete,
        violations: j.violations.len() as u32,
        obstacle_violations: j.obstacle_violations.len() as u32,
        obstacle_intrusions: j.obstacle_violations.iter().filter(|o| o.inside).count() as u32,
        min_separation_m: j.min_separation_m.as_ref().map(|m| m.horizontal),
        min_obstacle_clearance_m: j.min_obstacle_clearance_m,
        events,
        sim_time_s: summary.duration_s,
        uav_hours: f64::from(uavs) * summary.duration_s / 3600.0,
        mean_time_ratio: (!ratios.is_empty())
            .then(|| ratios.iter().sum::<f64>() / ratios.len() as f64),
        error: None,
    }
}

/// The record of a run whose simulation failed.
pub fn crashed(
    index: u64,
    name: String,
    seed: u64,
    params: BTreeMap<String, serde_json::Value>,
    error: String,
) -> RunRecord {
    RunRecord {
        index,
        scenario: name,
        seed,
        params,
        verdict: "CRASH".into(),
        failure_classes: vec![FailureClass::Crash.name().into()],
        uavs: 0,
        completed: 0,
        incomplete: BTreeMap::new(),
        violations: 0,
        obstacle_violations: 0,
        obstacle_intrusions: 0,
        min_separation_m: None,
        min_obstacle_clearance_m: None,
        events: BTreeMap::new(),
        sim_time_s: 0.0,
        uav_hours: 0.0,
        mean_time_ratio: None,
        error: Some(error),
    }
}

/// The time a UAV would take without anyone in its way: climb, its route's legs at V_M (each
/// patrol cycle, when the GCS recovers after patrols, and the way home), descent. The yardstick
/// of the extra time avoidance costs.
pub fn straight_line_time_s(scenario: &Scenario, uav: &scenario::Uav) -> f64 {
    let p = &scenario.params;
    let altitude = uav.altitude_m.unwrap_or(p.cruise_altitude_m);
    let climb = if p.climb_rate_mps > 0.0 {
        altitude / p.climb_rate_mps
    } else {
        0.0
    };
    let dist = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
    // The route as a polyline from the launch point; a patrol cycle is out and back.
    let mut legs = 0.0;
    let mut at = uav.start;
    for &w in &uav.route {
        legs += dist(at, w);
        at = w;
    }
    if matches!(uav.mode, scenario::RouteMode::Patrol)
        && let Some(&first) = uav.route.first()
    {
        let out = legs - dist(uav.start, first);
        let cycles = scenario.gcs.recover_after_patrols.unwrap_or(1).max(1);
        legs = dist(uav.start, first) + f64::from(cycles) * 2.0 * out;
        at = first;
    }
    let recovers = gcs_core::recovers(scenario);
    let mut total = climb + legs / p.max_speed_mps.max(1e-9);
    if recovers {
        total += dist(at, uav.start) / p.max_speed_mps.max(1e-9) + climb;
    }
    total
}
