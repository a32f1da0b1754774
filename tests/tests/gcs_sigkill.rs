//! The ground station crashes mid-patrol (SIGKILL): the UAVs fly on, `hil run` reports the
//! death and starts a GCS with `--resume`, which takes the mission up from the statuses
//! (no new launch, the patrol cycles counted on) and lands everyone.

mod common;

use nix::sys::signal::{Signal, kill};
use nix::unistd::Pid;

#[test]
fn a_killed_gcs_is_restarted_and_the_mission_completes() {
    let scenario = scenario::builtin(scenario::DEFAULT_SCENARIO).expect("default scenario");
    let ids: Vec<u32> = scenario.uavs.iter().map(|u| u.id).collect();
    let out = common::out_dir("gcs-sigkill");
    let (r, killed_at) = common::run_hil_acting_on_mission(
        &common::run_args(None, &out, &[]),
        &out,
        &ids,
        80.0,
        |p| {
            let pid = common::pid_of(p, "gcs");
            kill(Pid::from_raw(pid), Signal::SIGKILL).expect("SIGKILL the GCS");
        },
    );
    killed_at.expect("the swarm never was on mission after 80 s: nothing killed");
    common::assert_run_left_nothing(&out);
    let s = common::summary(&out);
    assert_eq!(
        s["all_completed"], true,
        "the mission did not complete after the GCS was restarted:\n{}",
        r.stdout
    );
    assert_eq!(s["violations"].as_array().map(Vec::len), Some(0), "{s:#}");
    let death = s["events"]
        .as_array()
        .expect("events")
        .iter()
        .find(|e| e["kind"] == "process_failed")
        .unwrap_or_else(|| panic!("no event names the GCS's death: {:#}", s["events"]));
    let detail = death["detail"].as_str().unwrap_or_default();
    assert!(
        detail.contains("GCS") && detail.contains("restarted"),
        "{death}"
    );
    assert!(
        !r.status.success(),
        "an unscripted process death must not pass:\n{}",
        r.stdout
    );
    // The new GCS took the mission up instead of starting it over: every UAV launched once.
    let launches = common::recording(&out)
        .iter()
        .filter(|m| m.topic == record::topics::GCS_COMMAND)
        .filter(|m| {
            m.json::<proto::gcs_to_uav::GcsCommand>()
                .is_ok_and(|c| c.command == proto::gcs_to_uav::Command::Launch)
        })
        .map(|m| {
            m.json::<proto::gcs_to_uav::GcsCommand>()
                .expect("command")
                .command_seq
        })
        .collect::<std::collections::BTreeSet<u32>>();
    assert_eq!(launches.len(), 1, "launch commands with seqs {launches:?}");
    let _ = std::fs::remove_dir_all(&out);
}
