//! `hil sim --no-recording`: the verdict without run.mcap or plots, the same as a recorded run's.

use std::path::{Path, PathBuf};
use std::process::Command;

fn sim(out: &Path, extra: &[&str]) -> (Option<i32>, serde_json::Value) {
    let status = Command::new(env!("CARGO_BIN_EXE_hil"))
        .args(["sim", "paper-case2", "--out"])
        .arg(out)
        .args(extra)
        .output()
        .expect("hil runs");
    let summary = std::fs::read(out.join("summary.json")).expect("summary.json is written");
    (
        status.status.code(),
        serde_json::from_slice(&summary).expect("summary.json parses"),
    )
}

#[test]
fn without_recording_the_verdict_is_the_recorded_runs() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("sim-no-recording-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (recorded_code, recorded) = sim(&dir.join("recorded"), &[]);
    let (bare_code, bare) = sim(&dir.join("bare"), &["--no-recording"]);

    assert!(dir.join("recorded/run.mcap").exists());
    let left: Vec<_> = std::fs::read_dir(dir.join("bare"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(left, ["summary.json"], "only the summary is written");
    assert_eq!(bare_code, recorded_code);
    // The judgement (flattened into the summary) and the run's end are the same; only what
    // the recorder counted and the notes may differ.
    let recorded = recorded.as_object().unwrap();
    for key in [
        "verdict",
        "uavs",
        "min_separation_m",
        "violations",
        "events",
        "duration_s",
    ] {
        assert!(!recorded[key].is_null(), "the summary has {key}");
    }
    for (key, value) in recorded {
        if !["messages", "topics", "notes"].contains(&key.as_str()) {
            assert_eq!(&bare[key], value, "{key}");
        }
    }
    assert!(
        bare["notes"]
            .as_array()
            .unwrap()
            .iter()
            .any(|n| n.as_str().unwrap().contains("--no-recording")),
        "{}",
        bare["notes"]
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
