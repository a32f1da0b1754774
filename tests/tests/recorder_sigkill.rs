//! The recorder killed mid-patrol (SIGKILL: nothing is flushed on the way out): `hil run` says
//! so and stops the run, and `run.mcap` still reads up to its last complete chunk, about the
//! moment of the crash; nothing is left running.

mod common;

use nix::sys::signal::{Signal, kill};
use nix::unistd::Pid;

#[test]
fn a_killed_recorder_leaves_a_readable_recording() {
    let scenario = scenario::builtin(scenario::DEFAULT_SCENARIO).expect("default scenario");
    let ids: Vec<u32> = scenario.uavs.iter().map(|u| u.id).collect();
    let out = common::out_dir("recorder-sigkill");
    let (r, killed_at) = common::run_hil_acting_on_mission(
        &common::run_args(None, &out, &[]),
        &out,
        &ids,
        40.0,
        |p| {
            let pid = common::pid_of(p, "recorder");
            kill(Pid::from_raw(pid), Signal::SIGKILL).expect("SIGKILL the recorder");
        },
    );
    let t = killed_at.expect("the swarm never was on mission after 40 s: nothing killed");
    assert!(
        !r.status.success(),
        "hil run exited 0 without its recorder:\n{}",
        r.stdout
    );
    common::assert_run_left_nothing(&out);
    let s = common::summary(&out);
    let notes = s["notes"].to_string();
    assert!(notes.contains("recorder died"), "notes: {notes}");
    let read = record::read_file(&out.join("run.mcap")).expect("the cut run.mcap reads");
    assert!(
        read.truncated,
        "a SIGKILLed recorder cannot have finished the file"
    );
    let last_s = common::latest_log_time_s(&read.messages);
    // Chunks close every second of log time; the uplink's clock is a little behind the plant.
    assert!(
        last_s >= t - 5.0,
        "the readable part ends at {last_s:.1} s, the recorder died at about {t:.1} s"
    );
    let _ = std::fs::remove_dir_all(&out);
}
