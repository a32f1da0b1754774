//! Ctrl-C of `hil run` mid-patrol: it stops every child in order, finishes the recording and the
//! summary (saying it was stopped), exits non-zero, and leaves no process and no shared memory.

mod common;

use nix::sys::signal::{Signal, kill};
use nix::unistd::Pid;

/// The parent of a process (`/proc/PID/stat` field 4): for a child of `hil run`, `hil run`.
fn parent_of(pid: u32) -> Option<i32> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    let (_, rest) = stat.rsplit_once(')')?;
    rest.split_whitespace().nth(1)?.parse().ok()
}

#[test]
fn ctrl_c_stops_the_run_cleanly() {
    let scenario = scenario::builtin(scenario::DEFAULT_SCENARIO).expect("default scenario");
    let ids: Vec<u32> = scenario.uavs.iter().map(|u| u.id).collect();
    let out = common::out_dir("ctrl-c");
    let (r, interrupted_at) = common::run_hil_acting_on_mission(
        &common::run_args(None, &out, &[]),
        &out,
        &ids,
        40.0,
        |p| {
            let child = p["processes"][0]["pid"].as_u64().expect("a child's pid") as u32;
            let hil = parent_of(child).expect("the parent of hil run's child");
            // What the terminal does on Ctrl-C: SIGINT to the foreground process, `hil run`
            // (its children are in a process group of their own).
            kill(Pid::from_raw(hil), Signal::SIGINT).expect("SIGINT to hil run");
        },
    );
    let t = interrupted_at.expect("the swarm never was on mission after 40 s: nothing sent");
    assert!(
        !r.status.success(),
        "hil run exited 0 although it was stopped at {t:.0} s:\n{}",
        r.stdout
    );
    common::assert_run_left_nothing(&out);
    let s = common::summary(&out);
    assert_eq!(s["all_completed"], false, "{s:#}");
    let notes = s["notes"].to_string();
    assert!(notes.contains("stopped by a signal"), "notes: {notes}");
    assert!(
        !notes.contains("recorder did not finish cleanly") && !notes.contains("cut short"),
        "the recording was not finished: {notes}"
    );
    let read = record::read_file(&out.join("run.mcap")).expect("run.mcap reads");
    assert!(!read.truncated, "run.mcap is cut short");
    let last_s = common::latest_log_time_s(&read.messages);
    assert!(
        last_s >= t - 1.0,
        "the recording ends at {last_s:.1} s, before the Ctrl-C at {t:.1} s"
    );
    let _ = std::fs::remove_dir_all(&out);
}
