//! The wind sweep under `hil sim`: Case 4 and the crossing patrol in steady wind from 0 to
//! 3 m/s (60 % of V_M) from several directions, and with gusts, a 0.5 s plant lag and a
//! 2 m/s² acceleration limit on top. Every run must complete with no pair and no obstacle
//! violation on ground truth, and take at most a bounded extra time over the same mission in
//! still air: the velocity loop cancels the wind instead of flying away with it.

use recorder::sink::NullSink;
use scenario::Scenario;
use sim::{SimOptions, simulate};
use verdict::summary::Summary;

/// Allowed time over the still-air run: the wind shifts the encounters, and at Case 4's
/// crowded targets another encounter can cost a UAV most of a minute (2 m/s from 180°: 188 s
/// against 141 s, the detour at the goal, not the wind).
const EXTRA_FACTOR: f64 = 1.5;

fn with_wind(name: &str, speed_mps: f64, from_deg: f64) -> Scenario {
    let mut s = scenario::builtin(name).expect("built-in");
    let (sin, cos) = from_deg.to_radians().sin_cos();
    s.plant.wind_mps = [speed_mps * cos, speed_mps * sin, 0.0];
    s
}

fn last_finish(summary: &Summary) -> f64 {
    summary
        .judgement
        .uavs
        .iter()
        .map(|u| u.finished_at_s.expect("every UAV finished"))
        .fold(0.0, f64::max)
}

fn assert_flies(s: &Scenario, what: &str, still_air_s: f64) {
    let summary = simulate(s, &SimOptions::default(), &mut NullSink).unwrap();
    let j = &summary.judgement;
    let what = format!("{what}: {}", summary.verdict());
    assert!(summary.passed(), "{what}");
    assert!(j.violations.is_empty(), "{what}");
    assert!(j.obstacle_violations.is_empty(), "{what}");
    let min = j.min_separation_m.as_ref().expect("pairs").horizontal;
    assert!(min >= s.params.safe_distance_m, "{what}: {min:.2} m");
    let finished = last_finish(&summary);
    assert!(
        finished <= EXTRA_FACTOR * still_air_s,
        "{what}: finished at {finished:.0} s, {still_air_s:.0} s in still air"
    );
}

fn still_air_finish(name: &str) -> f64 {
    let s = scenario::builtin(name).expect("built-in");
    let summary = simulate(&s, &SimOptions::default(), &mut NullSink).unwrap();
    assert!(
        summary.passed(),
        "{name} in still air: {}",
        summary.verdict()
    );
    last_finish(&summary)
}

#[test]
fn case4_flies_through_steady_wind_from_every_side() {
    let still = still_air_finish("paper-case4");
    for speed in [1.0, 2.0, 3.0] {
        for from_deg in [0.0, 90.0, 180.0, 270.0] {
            let s = with_wind("paper-case4", speed, from_deg);
            assert_flies(&s, &format!("Case 4, {speed} m/s at {from_deg}°"), still);
        }
    }
}

#[test]
fn case4_flies_through_gusts_with_a_lagging_plant() {
    let still = still_air_finish("paper-case4");
    for from_deg in [45.0, 225.0] {
        let mut s = with_wind("paper-case4", 3.0, from_deg);
        s.plant.gust_mps = 0.5;
        s.plant.lag_s = Some(0.5);
        s.plant.accel_limit_mps2 = Some(2.0);
        let what = format!("Case 4, 3 m/s at {from_deg}°, gusts 0.5 m/s, lag 0.5 s, 2 m/s²");
        assert_flies(&s, &what, still);
    }
}

#[test]
fn the_crossing_patrol_flies_through_a_strong_wind() {
    let still = still_air_finish("hils-crossing-patrol");
    for from_deg in [30.0, 210.0] {
        let s = with_wind("hils-crossing-patrol", 3.0, from_deg);
        assert_flies(&s, &format!("crossing patrol, 3 m/s at {from_deg}°"), still);
    }
}
