//! A run where one UAV flies on the UDP plant bridge (as a board on the LAN would) and the
//! others on iceoryx2 shared memory: everyone completes, separation is kept.

mod common;

use std::time::Duration;

const SCENARIO: &str = r#"
name = "bridge-three"
description = "Three UAVs crossing; one of them flies on the UDP bridge."
duration_s = 400.0
seed = 5

[params]
safe_distance_m = 15.0
max_speed_mps = 5.0
cruise_altitude_m = 20.0

[gcs]
launch_at_s = 0.0
start_mission = "at_altitude"
recover_after_patrols = 1

[[uav]]
id = 21
start = [-120.0, 0.0]
route = [[120.0, 0.0]]
mode = "goto"

[[uav]]
id = 22
start = [0.0, -120.0]
route = [[0.0, 120.0]]
mode = "goto"

[[uav]]
id = 23
start = [120.0, 40.0]
route = [[-120.0, 40.0]]
mode = "goto"
"#;

#[test]
fn one_uav_on_the_udp_bridge_completes_with_the_others_on_shm() {
    let out = common::out_dir("bridge");
    let path = common::write_file(&out, "bridge-three.toml", SCENARIO);
    let scen = path.display().to_string();
    let mut cmdline_22 = None;
    let r = common::run_hil_watching(
        &common::run_args(Some(&scen), &out, &["--bridge-uav", "22"]),
        &out,
        Duration::from_secs(300),
        |out| {
            if cmdline_22.is_some() {
                return;
            }
            let Some(p) = common::processes(out) else {
                return;
            };
            let pid = p["processes"]
                .as_array()
                .and_then(|l| l.iter().find(|e| e["uav"] == 22))
                .and_then(|e| e["pid"].as_u64());
            if let Some(pid) = pid {
                cmdline_22 = std::fs::read(format!("/proc/{pid}/cmdline"))
                    .ok()
                    .map(|b| String::from_utf8_lossy(&b).replace('\0', " "));
            }
        },
    );
    assert!(
        r.status.success(),
        "hil run --bridge-uav 22 exited {}:\n{}\n{}",
        r.status,
        r.stdout,
        common::tail(&r.stderr, 20)
    );
    common::assert_run_left_nothing(&out);
    let cmd = cmdline_22.expect("the payload of UAV 22 was seen running");
    assert!(
        cmd.contains("--plant=udp://"),
        "UAV 22's payload did not use the bridge: {cmd}"
    );
    let s = common::summary(&out);
    assert_eq!(s["all_completed"], true, "{s:#}");
    for e in s["uavs"].as_array().expect("uavs") {
        assert_eq!(e["landed"], true, "{e}");
        assert!(e["cycles_done"].as_u64() >= Some(1), "{e}");
    }
    let min = s["min_separation_m"]["horizontal"]
        .as_f64()
        .expect("a minimum separation");
    assert!(min >= 15.0, "minimum separation {min} m");
    assert_eq!(
        s["violations"].as_array().map(Vec::len),
        Some(0),
        "{:#}",
        s["violations"]
    );
    // UAV 22 flew: its states on the recording climb to the cruise altitude.
    let tracks = common::plant_tracks(&common::recording(&out));
    let top = tracks[&22]
        .iter()
        .map(|(_, p)| p[2])
        .fold(f64::MIN, f64::max);
    assert!(
        top >= 19.0,
        "UAV 22 never reached its cruise altitude (top {top:.1} m)"
    );
    let _ = std::fs::remove_dir_all(&out);
}
