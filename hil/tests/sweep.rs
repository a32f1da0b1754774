//! `hil sweep` through the real binary: the same runs and report whatever `--jobs` or shards,
//! a grid that finds its breaking point, a Ctrl-C that keeps what finished and `--resume`, run
//! k reproduced by `hil sweep show` + `hil sim`, and bad campaign files.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use nix::sys::signal::{Signal, kill};
use nix::unistd::Pid;

/// A small random campaign: 2–4 UAVs, short flights, some obstacles, loss and realism.
const SMALL: &str = r#"
name = "small"
description = "A few short random encounters for the tests."
kind = "random"
runs = 6
seed = 11
duration_factor = 3.0
max_duration_s = 400.0

[uavs]
count = [2, 4]
layout = ["antipodal", "random_square"]
area_m = [150, 200]
min_spacing_m = 18.0
patrol_share = 0.0

[obstacles]
count = [0, 1]
kinds = ["circle", "convex"]
size_m = [20, 30]

[network]
heartbeat_hz = 1.0
loss = [0.0, 0.2]

[plant]
realism_share = 0.5
accel_limit_mps2 = [2.0, 5.0]
"#;

/// Two UAVs head-on, 2 m apart sideways; the axis is the radio's latency: 20 s late, every
/// heartbeat is older than the mesh accepts, and neither knows of the other.
const HEAD_ON: &str = r#"
name = "grid-head-on"
description = "Two UAVs head-on."
duration_s = 200.0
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
start = [-100.0, 0.0]
route = [[100.0, 0.0]]
mode = "goto"

[[uav]]
id = 2
start = [100.0, 2.0]
route = [[-100.0, 2.0]]
mode = "goto"
"#;

const GRID: &str = r#"
name = "range-grid"
description = "Head-on pair over the avoidance range."
kind = "grid"
seed = 5
base = "head-on.toml"
seeds_per_cell = 2

[axes]
"network.latency_ms" = [5.0, 20000.0]
"#;

fn hil() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_hil"))
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hil-sweep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn sweep(args: &[&str]) -> Output {
    let out = Command::new(hil())
        .arg("sweep")
        .args(args)
        .output()
        .expect("running hil sweep");
    assert!(
        out.status.code().is_some(),
        "hil sweep {args:?} crashed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn jobs_and_shards_give_the_same_runs_and_report() {
    let d = dir("determinism");
    let campaign = d.join("small.toml");
    std::fs::write(&campaign, SMALL).unwrap();
    let c = path(&campaign);
    let one = d.join("one");
    let two = d.join("two");
    assert!(
        sweep(&[c, "--jobs", "1", "--out", path(&one)])
            .status
            .success()
    );
    assert!(
        sweep(&[c, "--jobs", "2", "--out", path(&two)])
            .status
            .success()
    );
    let mut shards = Vec::new();
    for i in 0..3 {
        let s = d.join(format!("shard-{i}"));
        let shard = format!("{i}/3");
        assert!(
            sweep(&[c, "--shard", &shard, "--out", path(&s)])
                .status
                .success()
        );
        shards.push(s);
    }
    let merged = d.join("merged");
    let mut args = vec!["merge"];
    args.extend(shards.iter().map(|s| path(s)));
    args.extend(["--out", path(&merged)]);
    let m = sweep(&args);
    assert!(m.status.success(), "{}", String::from_utf8_lossy(&m.stderr));
    for f in ["runs.jsonl", "report.json", "report.md"] {
        let a = read(&one.join(f));
        assert_eq!(a, read(&two.join(f)), "{f}: --jobs 1 vs --jobs 2");
        assert_eq!(a, read(&merged.join(f)), "{f}: one run vs 3 shards merged");
    }
    assert_eq!(read(&one.join("runs.jsonl")).lines().count(), 6);
    assert!(one.join("plots/min_separation.png").exists());

    // Run k again by hand: the scenario `show` gives is the one the sweep ran.
    let show = sweep(&["show", path(&one), "4"]);
    assert!(show.status.success());
    let file = d.join("run-4.toml");
    std::fs::write(&file, &show.stdout).unwrap();
    let sim_out = d.join("sim-4");
    let sim = Command::new(hil())
        .args(["sim", path(&file), "--out", path(&sim_out)])
        .stdout(Stdio::null())
        .status()
        .unwrap();
    let summary: serde_json::Value =
        serde_json::from_str(&read(&sim_out.join("summary.json"))).unwrap();
    let record: serde_json::Value =
        serde_json::from_str(read(&one.join("runs.jsonl")).lines().nth(4).unwrap()).unwrap();
    assert_eq!(summary["verdict"], record["verdict"]);
    assert_eq!(sim.success(), record["verdict"] == "PASS");
    assert_eq!(
        summary["min_separation_m"]["horizontal"].as_f64(),
        record["min_separation_m"].as_f64()
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_grid_finds_its_breaking_point() {
    let d = dir("grid");
    std::fs::write(d.join("head-on.toml"), HEAD_ON).unwrap();
    let campaign = d.join("grid.toml");
    std::fs::write(&campaign, GRID).unwrap();
    let out = d.join("out");
    let r = sweep(&[path(&campaign), "--out", path(&out)]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let runs: Vec<serde_json::Value> = read(&out.join("runs.jsonl"))
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(runs.len(), 4);
    for run in &runs {
        let latency = run["params"]["network.latency_ms"].as_f64().unwrap();
        let failed = run["verdict"] != "PASS";
        assert_eq!(failed, latency > 1000.0, "{latency} ms: {run:#}");
        if failed {
            assert!(
                run["failure_classes"].to_string().contains("separation"),
                "{run:#}"
            );
        }
    }
    let report: serde_json::Value = serde_json::from_str(&read(&out.join("report.json"))).unwrap();
    assert!(
        report["grid"].is_object(),
        "a grid report has cells: {report:#}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_scripted_payload_crash_is_excused_in_the_records_as_in_the_verdict() {
    let d = dir("crashes");
    let out = d.join("out");
    // The first two runs of the built-in campaign: UAV 113's payload crashes at 60 s, 75 s.
    let r = sweep(&["payload-crashes", "--runs", "2", "--out", path(&out)]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    for line in read(&out.join("runs.jsonl")).lines() {
        let run: serde_json::Value = serde_json::from_str(line).unwrap();
        assert_eq!(run["params"]["fault[0].uav"], 113, "{run:#}");
        assert_eq!(run["verdict"], "PASS", "{run:#}");
        // The dead UAV did not finish, and that is no failure of the run.
        assert_eq!(run["completed"], 7, "{run:#}");
        assert_eq!(run["incomplete"], serde_json::json!({}), "{run:#}");
        assert_eq!(run["failure_classes"], serde_json::json!([]), "{run:#}");
    }
    let report: serde_json::Value = serde_json::from_str(&read(&out.join("report.json"))).unwrap();
    assert_eq!(report["rates"]["incomplete"]["count"], 0, "{report:#}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn ctrl_c_keeps_what_finished_and_resume_completes() {
    let d = dir("resume");
    let campaign = d.join("small.toml");
    std::fs::write(&campaign, SMALL).unwrap();
    let out = d.join("out");
    let runs = out.join("runs.jsonl");
    let mut child = Command::new(hil())
        .args(["sweep", path(&campaign), "--jobs", "1", "--out", path(&out)])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Interrupt once two runs are on disk (whenever that is).
    let deadline = Instant::now() + Duration::from_secs(300);
    while std::fs::read_to_string(&runs).map_or(0, |t| t.lines().count()) < 2 {
        assert!(Instant::now() < deadline, "no two runs after 300 s");
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let interrupted = child.try_wait().unwrap().is_none();
    if interrupted {
        kill(Pid::from_raw(child.id() as i32), Signal::SIGINT).unwrap();
    }
    let status = child.wait().unwrap();
    let kept = read(&runs).lines().count();
    assert!(kept >= 2);
    if interrupted && kept < 6 {
        assert!(!status.success(), "a stopped sweep exits non-zero");
        let again = sweep(&[path(&campaign), "--out", path(&out)]);
        assert!(!again.status.success(), "no --resume: refused");
        assert!(String::from_utf8_lossy(&again.stderr).contains("--resume"));
    }
    let resumed = sweep(&[path(&campaign), "--out", path(&out), "--resume"]);
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    let fresh = d.join("fresh");
    assert!(
        sweep(&[path(&campaign), "--out", path(&fresh)])
            .status
            .success()
    );
    assert_eq!(read(&runs), read(&fresh.join("runs.jsonl")));
    assert_eq!(
        read(&out.join("report.json")),
        read(&fresh.join("report.json"))
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_campaign_files_name_the_place() {
    let d = dir("bad");
    let file = d.join("bad.toml");
    std::fs::write(
        &file,
        SMALL.replace("[uavs]\n", "[uavs]\ncolour = \"red\"\n"),
    )
    .unwrap();
    let r = sweep(&[path(&file), "--out", path(&d.join("out"))]);
    assert!(!r.status.success());
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(err.contains("bad.toml:") && err.contains("colour"), "{err}");
    let missing = sweep(&["no-such-campaign", "--out", path(&d.join("out2"))]);
    assert!(String::from_utf8_lossy(&missing.stderr).contains("built in"));
    let list = sweep(&["list"]);
    assert!(String::from_utf8_lossy(&list.stdout).contains("random-encounters"));
    let _ = std::fs::remove_dir_all(&d);
}
