//! The recorder killed mid-patrol (SIGKILL: nothing is flushed on the way out): `hil run` says
//! so and stops the run, and `run.mcap` still reads up to its last complete chunk — everything
//! that was readable before the kill is still there; nothing is left running.
//!
//! The kill waits until the recording itself (not the live swarm) shows every UAV on mission: a
//! recorder that lags behind a loaded machine loses only what it had not written yet, and the
//! test does not depend on how far behind it was.

mod common;

use std::time::{Duration, Instant};

use nix::sys::signal::{Signal, kill};
use nix::unistd::Pid;
use proto::uav_to_uav::UavMode;

/// Every UAV's latest recorded status is Mission in the readable part of a live recording:
/// returns the latest log time of the readable part.
fn on_mission_in(path: &std::path::Path, ids: &[u32]) -> Option<f64> {
    let read = record::read_file(path).ok()?;
    let mut modes = std::collections::BTreeMap::new();
    for m in &read.messages {
        if let Some(id) = ids
            .iter()
            .find(|id| m.topic == record::topics::uav_status(**id))
            && let Ok(s) = m.json::<proto::uav_to_gcs::UavStatus>()
        {
            modes.insert(*id, s.mode);
        }
    }
    let all = ids
        .iter()
        .all(|id| modes.get(id) == Some(&UavMode::Mission));
    all.then(|| common::latest_log_time_s(&read.messages))
}

#[test]
fn a_killed_recorder_leaves_a_readable_recording() {
    let scenario = scenario::builtin(scenario::DEFAULT_SCENARIO).expect("default scenario");
    let ids: Vec<u32> = scenario.uavs.iter().map(|u| u.id).collect();
    let out = common::out_dir("recorder-sigkill");
    let mcap = out.join("run.mcap");
    let mut readable_before: Option<f64> = None;
    let mut last_look = Instant::now();
    let r = common::run_hil_watching(
        &common::run_args(None, &out, &[]),
        &out,
        Duration::from_secs(600),
        |out| {
            // Reading the growing file costs: look once a second.
            if readable_before.is_some() || last_look.elapsed() < Duration::from_secs(1) {
                return;
            }
            last_look = Instant::now();
            let Some(p) = common::processes(out) else {
                return;
            };
            if let Some(t) = on_mission_in(&mcap, &ids) {
                let pid = common::pid_of(&p, "recorder");
                kill(Pid::from_raw(pid), Signal::SIGKILL).expect("SIGKILL the recorder");
                readable_before = Some(t);
            }
        },
    );
    let before = readable_before.expect("the recording never showed the swarm on mission");
    assert!(
        !r.status.success(),
        "hil run exited 0 without its recorder:\n{}",
        r.stdout
    );
    common::assert_run_left_nothing(&out);
    let s = common::summary(&out);
    let notes = s["notes"].to_string();
    assert!(notes.contains("recorder died"), "notes: {notes}");
    let read = record::read_file(&mcap).expect("the cut run.mcap reads");
    assert!(
        read.truncated,
        "a SIGKILLed recorder cannot have finished the file"
    );
    let last_s = common::latest_log_time_s(&read.messages);
    assert!(
        last_s >= before,
        "the readable part ends at {last_s:.1} s, but {before:.1} s was readable before the kill"
    );
    let _ = std::fs::remove_dir_all(&out);
}
