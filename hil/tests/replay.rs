//! `hil replay` on real recordings made by `hil sim`: a head-on pair whose radio link is cut
//! (a violation with known causes), a clean paper case, a recording cut in half, and garbage.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

/// Two UAVs head-on, 2 m apart sideways; UAV 2's radio is silent from 8 s to 50 s, so neither
/// knows of the other when they meet (about 27 s) and they come within about 2 m.
const HEAD_ON: &str = r#"
name = "replay-headon-outage"
description = "Two UAVs fly head-on; UAV 2's radio is silent through the encounter."
duration_s = 60.0
seed = 7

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
start = [-100.0, 0.0]
route = [[100.0, 0.0]]
mode = "goto"

[[uav]]
id = 2
start = [100.0, 2.0]
route = [[-100.0, 2.0]]
mode = "goto"

[[fault]]
kind = "outage"
uav = 2
from_s = 8.0
to_s = 50.0
"#;

fn hil(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hil"))
        .args(args)
        .output()
        .expect("the hil binary starts")
}

fn fresh_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("replay-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// `hil sim` of `scenario` (a built-in name or a file) into `dir`; its summary.json.
fn simulate(scenario: &str, dir: &Path) -> Value {
    let out = hil(&["sim", scenario, "--out", dir.to_str().unwrap()]);
    assert!(
        dir.join("run.mcap").exists(),
        "hil sim wrote no recording: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&std::fs::read(dir.join("summary.json")).expect("summary.json"))
        .expect("summary JSON")
}

fn head_on(dir: &Path) -> Value {
    let file = dir.join("headon.toml");
    std::fs::write(&file, HEAD_ON).unwrap();
    simulate(file.to_str().unwrap(), &dir.join("sim"))
}

fn replay_json(mcap: &Path, extra: &[&str]) -> (Option<i32>, Value) {
    let mut args = vec!["replay", mcap.to_str().unwrap(), "--json"];
    args.extend_from_slice(extra);
    let out = hil(&args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "replay panicked: {stderr}");
    let json = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("replay JSON: {e}; stderr {stderr}"));
    (out.status.code(), json)
}

fn causes_of<'a>(encounter: &'a Value, cause: &str, uav: u64) -> Vec<&'a Value> {
    encounter["causes"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["cause"] == cause && c["uav"] == uav)
        .collect()
}

#[test]
fn a_violation_is_named_and_explained_by_the_cut_link() {
    let dir = fresh_dir("violation");
    let summary = head_on(&dir);
    let violations = summary["violations"].as_array().unwrap();
    assert_eq!(
        violations.len(),
        1,
        "the scenario must produce one violation: {summary}"
    );
    let v = &violations[0];

    let out_dir = dir.join("replay");
    let mcap = dir.join("sim/run.mcap");
    let (code, d) = replay_json(&mcap, &["--out", out_dir.to_str().unwrap()]);
    assert_eq!(code, Some(1), "a recording with a violation exits 1");
    assert_eq!(d["scenario"], "replay-headon-outage");
    assert_eq!(d["truncated"], false);
    assert_eq!(d["violations"], 1);
    let e = &d["encounters"][0];
    assert_eq!(e["kind"], "violation");
    assert_eq!(e["pair"], v["pair"]);
    assert_eq!(e["t_start_s"], v["t_start_s"]);
    assert_eq!(e["t_end_s"], v["t_end_s"]);
    assert_eq!(e["min_distance_m"], v["min_distance_m"]);
    let t_min = e["t_min_s"].as_f64().unwrap();
    assert!(t_min >= v["t_start_s"].as_f64().unwrap() && t_min <= v["t_end_s"].as_f64().unwrap());

    // UAV 1 heard nothing from 2: every copy in the window dropped for the sender's outage.
    let dropped = causes_of(e, "dropped_link", 1);
    assert_eq!(dropped.len(), 1, "{e:#}");
    let n = dropped[0]["dropped"]["SenderOutage"].as_u64().unwrap();
    assert!(n >= 9, "about one heartbeat a second for 10 s, got {n}");
    assert_eq!(dropped[0]["delivered"], 0);
    assert!(
        dropped[0]["faults"][0]
            .as_str()
            .unwrap()
            .contains("outage of UAV 2")
    );
    // ... and the other way round the receiver was out.
    assert!(
        causes_of(e, "dropped_link", 2)[0]["dropped"]["ReceiverOutage"]
            .as_u64()
            .unwrap()
            >= 9
    );
    // Its knowledge of 2 dated from before the outage (8 s), long expired.
    let stale = causes_of(e, "stale_heartbeat", 1);
    assert_eq!(stale.len(), 1, "{e:#}");
    assert!(stale[0]["age_s"].as_f64().unwrap() > 15.0);
    assert_eq!(stale[0]["expired"], true);
    assert_eq!(stale[0]["knowledge"]["via"], "direct");
    assert!(stale[0]["error_m"].as_f64().unwrap() > 30.0);
    // So its avoidance never saw 2.
    let unseen = causes_of(e, "not_considered", 1);
    assert_eq!(unseen[0]["why"], "unknown");
    assert!(causes_of(e, "unexplained", 1).is_empty());

    assert!(out_dir.join("diagnosis.json").exists());
    assert!(out_dir.join("separation.png").exists());
    let written: Value =
        serde_json::from_slice(&std::fs::read(out_dir.join("diagnosis.json")).unwrap()).unwrap();
    assert_eq!(written, d);

    // The text for a person says the same.
    let text = hil(&["replay", mcap.to_str().unwrap()]);
    assert_eq!(text.status.code(), Some(1));
    let text = String::from_utf8(text.stdout).unwrap();
    assert!(text.contains("VIOLATION 1-2"), "{text}");
    assert!(
        text.contains("dropped link:") && text.contains("SenderOutage"),
        "{text}"
    );
    assert!(text.contains("stale heartbeat:"), "{text}");

    // A pair filter that matches nothing still reports the run's violations (exit 1).
    let (code, d) = replay_json(&mcap, &["--pair", "2-7"]);
    assert_eq!(code, Some(1));
    assert_eq!(d["encounters"].as_array().unwrap().len(), 0);
}

#[test]
fn a_clean_run_exits_zero_and_lists_the_closest_approaches() {
    let dir = fresh_dir("clean");
    let summary = simulate("paper-case4", &dir);
    assert!(
        summary["violations"].as_array().unwrap().is_empty(),
        "paper-case4 should be clean"
    );
    let (code, d) = replay_json(&dir.join("run.mcap"), &[]);
    assert_eq!(code, Some(0));
    assert_eq!(d["violations"], 0);
    assert_eq!(d["min_separation"], summary["min_separation_m"]);
    let encounters = d["encounters"].as_array().unwrap();
    assert_eq!(encounters.len(), 3);
    assert!(encounters.iter().all(|e| e["kind"] == "closest_approach" && !e["causes"].as_array().unwrap().is_empty()));
    // The closest of them is the run's minimum separation.
    let first = &encounters[0];
    assert_eq!(first["pair"], summary["min_separation_m"]["pair"]);
    let (d0, dmin) = (
        first["min_distance_m"].as_f64().unwrap(),
        summary["min_separation_m"]["horizontal"].as_f64().unwrap(),
    );
    assert!((d0 - dmin).abs() < 1e-9, "{d0} vs {dmin}");
    let ds: Vec<f64> = encounters
        .iter()
        .map(|e| e["min_distance_m"].as_f64().unwrap())
        .collect();
    assert!(
        ds.windows(2).all(|w| w[0] <= w[1]),
        "sorted by distance: {ds:?}"
    );
}

#[test]
fn a_recording_cut_in_half_is_diagnosed_as_far_as_it_goes() {
    let dir = fresh_dir("truncated");
    head_on(&dir);
    let bytes = std::fs::read(dir.join("sim/run.mcap")).unwrap();
    let half = dir.join("half.mcap");
    std::fs::write(&half, &bytes[..bytes.len() / 2]).unwrap();
    let (code, d) = replay_json(&half, &[]);
    assert_eq!(d["truncated"], true);
    assert!(d["truncation"].as_str().is_some_and(|s| !s.is_empty()));
    let recorded = d["duration_s"].as_f64().unwrap();
    assert!(
        recorded > 0.0 && recorded < 47.0,
        "only part of the run: {recorded}"
    );
    // The encounter starts at about 26 s: if that part survived, it is diagnosed.
    if recorded > 27.0 {
        assert_eq!(code, Some(1));
        assert_eq!(d["encounters"][0]["pair"], serde_json::json!([1, 2]));
        assert_eq!(causes_of(&d["encounters"][0], "dropped_link", 1).len(), 1);
    } else {
        assert!(code == Some(0) || code == Some(1));
    }
    let text = String::from_utf8(hil(&["replay", half.to_str().unwrap()]).stdout).unwrap();
    assert!(text.contains("TRUNCATED"), "{text}");
}

#[test]
fn unreadable_files_exit_two_with_a_message() {
    let dir = fresh_dir("errors");
    let garbage = dir.join("garbage.mcap");
    std::fs::write(&garbage, b"this is not an mcap file").unwrap();
    for path in [garbage, dir.join("missing.mcap")] {
        let out = hil(&["replay", path.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(
            stderr.contains("hil replay: error:") && stderr.contains(path.to_str().unwrap()),
            "{stderr}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

/// ORCA's decisions (`variant = "orca"`) are made again by ORCA, not by the paper's method.
#[test]
fn verify_makes_orcas_decisions_again_with_orca() {
    let dir = fresh_dir("verify-orca");
    let shown = hil(&["scenario", "show", "paper-case4"]);
    let toml = String::from_utf8(shown.stdout).unwrap();
    assert!(toml.contains("\n[params]\n"), "{toml}");
    let file = dir.join("case4-orca.toml");
    std::fs::write(
        &file,
        toml.replacen("\n[params]\n", "\n[params]\nvariant = \"orca\"\n", 1),
    )
    .unwrap();
    simulate(file.to_str().unwrap(), &dir);
    let (code, d) = replay_json(&dir.join("run.mcap"), &["--verify"]);
    assert_eq!(code, Some(0), "{:#}", d["verify"]);
    let v = &d["verify"];
    let decisions = v["decisions"].as_u64().unwrap();
    assert!(decisions > 1000, "{v:#}");
    assert_eq!(v["identical"].as_u64(), Some(decisions), "{v:#}");
    let first = record::read_file(&dir.join("run.mcap"))
        .unwrap()
        .messages
        .into_iter()
        .find(|m| m.topic == "/uav/1/decision")
        .expect("a decision of UAV 1");
    let json: Value = serde_json::from_slice(&first.data).unwrap();
    assert_eq!(json["variant"], "orca");
}

#[test]
fn verify_makes_every_recorded_decision_again_bit_for_bit() {
    let dir = fresh_dir("verify");
    simulate("paper-case4", &dir);
    let (code, d) = replay_json(&dir.join("run.mcap"), &["--verify"]);
    assert_eq!(code, Some(0), "{:#}", d["verify"]);
    let v = &d["verify"];
    let decisions = v["decisions"].as_u64().unwrap();
    assert!(decisions > 1000, "{v:#}");
    assert_eq!(v["identical"].as_u64(), Some(decisions), "{v:#}");
    assert_eq!(
        (v["differ"].as_u64(), v["uavs"].as_u64()),
        (Some(0), Some(7))
    );

    // One decision altered in the recording (its chosen velocity): found, and named.
    let mut messages = record::read_file(&dir.join("run.mcap")).unwrap().messages;
    let target = messages
        .iter_mut()
        .filter(|m| m.topic == "/uav/3/decision")
        .nth(200)
        .expect("a decision of UAV 3");
    let mut json: Value = serde_json::from_slice(&target.data).unwrap();
    json["chosen"][0] = Value::from(json["chosen"][0].as_f64().unwrap() + 1e-9);
    target.data = serde_json::to_vec(&json).unwrap();
    let t = target.log_time_ns as f64 * 1e-9;
    let bytes = std::fs::read(dir.join("run.mcap")).unwrap();
    let report = replay::verify::verify(&messages, &record::read_metadata(&bytes));
    assert_eq!(report.differ, 1, "{}", report.render());
    // The recording says which build made it: this one.
    assert_eq!(report.recorded_by.as_deref(), Some(&report.verified_by[..]));
    let other = vec![(
        recorder::build::BUILD_METADATA.to_string(),
        [("version", "0.0.9"), ("git_revision", "0123456789ab")]
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .into(),
    )];
    let elsewhere = replay::verify::verify(&messages, &other);
    assert!(
        elsewhere.render().contains("another build"),
        "{}",
        elsewhere.render()
    );
    assert!(!report.reproduced());
    let first = &report.first_differences[0];
    assert_eq!(
        (first.uav, first.fields.clone()),
        (3, vec!["chosen".to_string()])
    );
    assert!((first.t_s - t).abs() < 1e-9);
}
