//! The route layer's state is recorded beside every decision a UAV makes on its route
//! (`/uav/<id>/decision`, field `route`): the waypoint, the route left, the time without
//! progress, whether it is stuck, and for whom a holder stands aside. A `hil sim` run where UAV 2's
//! goal is 10 m from UAV 1's, so UAV 1, holding there, makes way for it.

use std::path::Path;
use std::process::Command;

use serde_json::Value;

const GOALS_10_M_APART: &str = r#"
name = "making-way-recorded"
description = "UAV 2's goal is 10 m from UAV 1's: UAV 1, holding there, makes way."
duration_s = 150.0
seed = 3

[params]
safe_distance_m = 15.0
max_speed_mps = 5.0
cruise_altitude_m = 10.0
heartbeat_hz = 1.0

[network]
topology = "full"

[gcs]
launch_at_s = 0.0
start_mission = "at_altitude"

[[uav]]
id = 1
start = [-60.0, 0.0]
route = [[0.0, 0.0]]
mode = "goto"

[[uav]]
id = 2
start = [-60.0, 40.0]
route = [[10.0, 0.0]]
mode = "goto"
"#;

/// The `route` of every decision of `uav` that has one.
fn routes(messages: &[record::RecordedMessage], uav: u32) -> Vec<Value> {
    let topic = format!("/uav/{uav}/decision");
    messages
        .iter()
        .filter(|m| m.topic == topic)
        .filter_map(|m| {
            let json: Value = serde_json::from_slice(&m.data).expect("decision JSON");
            json.get("route").cloned()
        })
        .collect()
}

#[test]
fn each_decision_on_a_route_records_the_route_layer_and_a_holder_says_whom_it_makes_way_for() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("decision-records-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("scenario.toml");
    std::fs::write(&file, GOALS_10_M_APART).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_hil"))
        .args(["sim", file.to_str().unwrap(), "--out"])
        .arg(dir.join("sim"))
        .output()
        .expect("hil runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let messages = record::read_file(&dir.join("sim/run.mcap"))
        .expect("the recording reads")
        .messages;
    let (one, two) = (routes(&messages, 1), routes(&messages, 2));
    assert!(
        one.len() > 20 && two.len() > 20,
        "{} {}",
        one.len(),
        two.len()
    );
    for r in one.iter().chain(&two) {
        assert!(
            r["waypoint"].as_array().is_some_and(|w| w.len() == 2),
            "{r}"
        );
        assert!(r["remaining_m"].as_f64().is_some_and(|m| m >= 0.0), "{r}");
        assert_eq!(r["stuck"], false, "nobody is stuck here: {r}");
    }
    let aside = |rs: &[Value], for_id: u64| rs.iter().any(|r| r["making_way_for"] == for_id);
    assert!(aside(&one, 2), "UAV 1 records that it makes way for 2");
    assert!(!aside(&two, 1), "UAV 2 never holds aside");
    // UAV 2 flies to its goal: the route left shrinks to the arrival radius.
    let left = |r: &Value| r["remaining_m"].as_f64().unwrap();
    assert!(left(&two[0]) > 60.0 && left(two.last().unwrap()) < 6.0);
    std::fs::remove_dir_all(&dir).unwrap();
}
