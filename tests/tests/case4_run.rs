//! Paper Case 4 (seven UAVs crossing a 200 m circle past a 30 m obstacle) as real processes:
//! every UAV reaches its target, no pair comes closer than the safe distance and none enters
//! the obstacle's safety circle; and the run lies within the spread of `hil sim`s of the same scenario.

mod common;

use std::time::Duration;

#[test]
fn case4_under_hil_run_arrives_without_violation() {
    let out = common::out_dir("case4");
    let r = common::run_hil(
        &common::run_args(Some("paper-case4"), &out, &[]),
        &out,
        Duration::from_secs(400),
    );
    common::assert_run_left_nothing(&out);
    let s = common::summary(&out);
    assert!(
        r.status.success(),
        "hil run paper-case4 exited {}:\n{}\n{}",
        r.status,
        r.stdout,
        common::tail(&r.stderr, 20)
    );
    assert_eq!(s["kind"], "run");
    assert_eq!(s["all_completed"], true, "{s:#}");
    assert_eq!(
        s["violations"].as_array().map(Vec::len),
        Some(0),
        "{:#}",
        s["violations"]
    );
    let min = s["min_separation_m"]["horizontal"]
        .as_f64()
        .expect("a minimum separation");
    assert!(min >= 15.0, "minimum separation {min} m");
    let clearance = s["min_obstacle_clearance_m"]
        .as_f64()
        .expect("an obstacle clearance");
    assert!(
        clearance >= 15.0,
        "closest approach to the obstacle {clearance} m (safe distance 15 m)"
    );
    let uavs = s["uavs"].as_array().expect("uavs");
    assert_eq!(uavs.len(), 7);
    for u in uavs {
        assert!(
            u["cycles_done"].as_u64() >= Some(1),
            "UAV {} did not arrive: {u:#}",
            u["id"]
        );
    }
    let sim_out = common::out_dir("case4-sim");
    let sims = common::sim_spread::sim_spread("paper-case4", &sim_out);
    common::sim_spread::assert_run_within_sims(&s, &sims);
    let _ = std::fs::remove_dir_all(&sim_out);
    let _ = std::fs::remove_dir_all(&out);
}
