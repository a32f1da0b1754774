//! The verdict of real processes: judged on the plant's ground truth (GPS noise does not make
//! violations that never happened), and a failsafe nobody scripted fails the run with the
//! event named.

mod common;

use std::time::Duration;

use nix::sys::signal::{Signal, kill};
use nix::unistd::Pid;

#[test]
fn noisy_gps_under_hil_run_is_judged_on_truth() {
    let out = common::out_dir("verdict-gps");
    let mut s = scenario::builtin("paper-case4").unwrap();
    s.plant.gps_noise_m = 3.0;
    let file = out.join("case4-gps.toml");
    std::fs::write(&file, s.to_toml()).unwrap();
    let r = common::run_hil(
        &common::run_args(Some(&file.display().to_string()), &out, &[]),
        &out,
        Duration::from_secs(400),
    );
    common::assert_run_left_nothing(&out);
    let summary = common::summary(&out);
    assert_eq!(summary["judged_on"], "ground truth");
    assert_eq!(
        summary["violations"].as_array().map(Vec::len),
        Some(0),
        "{summary:#}"
    );
    assert!(summary["min_separation_m"]["horizontal"].as_f64().unwrap() >= 15.0);
    assert!(
        r.status.success(),
        "hil run exited {}:\n{}\n{}",
        r.status,
        r.stdout,
        common::tail(&r.stderr, 20)
    );
    // Replay of the same recording judges alike.
    let b = common::bins();
    let replay = std::process::Command::new(&b.hil)
        .args(["replay", "--json"])
        .arg(out.join("run.mcap"))
        .output()
        .unwrap();
    let d: serde_json::Value = serde_json::from_slice(&replay.stdout).expect("replay --json");
    assert_eq!(d["judgement"]["violations"], summary["violations"]);
    assert_eq!(
        d["judgement"]["min_separation_m"],
        summary["min_separation_m"]
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_plant_stall_that_nobody_scripted_fails_the_run() {
    let s = scenario::builtin("paper-case4").unwrap();
    let ids: Vec<u32> = s.uavs.iter().map(|u| u.id).collect();
    let out = common::out_dir("verdict-stall");
    let (r, acted) = common::run_hil_acting_on_mission(
        &common::run_args(Some("paper-case4"), &out, &[]),
        &out,
        &ids,
        20.0,
        |p| {
            // The plant stops for 3 s of wall time: every payload goes into failsafe.
            let pid = Pid::from_raw(common::pid_of(p, "plant"));
            kill(pid, Signal::SIGSTOP).expect("SIGSTOP the plant");
            std::thread::sleep(Duration::from_secs(3));
            kill(pid, Signal::SIGCONT).expect("SIGCONT the plant");
        },
    );
    assert!(acted.is_some(), "the swarm never was on mission");
    common::assert_run_left_nothing(&out);
    let summary = common::summary(&out);
    assert!(
        !r.status.success(),
        "hil run exited 0 after a plant stall:\n{}",
        r.stdout
    );
    assert_eq!(summary["verdict"], "FAIL");
    let events = summary["events"].as_array().expect("events");
    let failsafe = events
        .iter()
        .find(|e| e["kind"] == "failsafe" || e["kind"] == "plant_stale")
        .unwrap_or_else(|| panic!("no failsafe event: {events:#?}"));
    assert!(failsafe["expected_by"].is_null(), "{failsafe:#}");
    assert!(
        summary["failures"].to_string().contains("unexpected event"),
        "{:#}",
        summary["failures"]
    );
    let _ = std::fs::remove_dir_all(&out);
}
