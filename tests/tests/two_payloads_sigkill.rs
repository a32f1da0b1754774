//! Two payloads crash in the middle of the crossing patrol's first crossing, where the others
//! are about to pass them: one SIGKILLed by the test, one by `hil run` itself as the scenario's
//! `payload_crash` fault scripts. Their flight controllers' offboard-loss failsafe holds the two
//! UAVs, then lands them where they are, and the others — who no longer hear them — keep clear
//! of them while they are in the air: no violation among the rest, and none between a survivor
//! and a dead UAV.

mod common;

use nix::sys::signal::{Signal, kill};
use nix::unistd::Pid;

/// Two of the UAVs of the first crossing (`hil sim` of the patrol: 107 and 25600 pass at
/// 17.3 m at 105 s, 103 and 111 at 18.5 m at 105 s): the test kills the first, the scenario
/// the second.
const KILLED: u32 = 107;
const SCRIPTED: u32 = 103;
/// Sim time of both crashes: some ten seconds before those passes.
const CRASH_AT_S: f64 = 93.0;

#[test]
fn two_dead_payloads_are_landed_by_the_failsafe_and_the_others_keep_clear() {
    let scenario = scenario::builtin(scenario::DEFAULT_SCENARIO).expect("default scenario");
    let ids: Vec<u32> = scenario.uavs.iter().map(|u| u.id).collect();
    let safe = scenario.params.safe_distance_m;
    let out = common::out_dir("two-sigkill");
    std::fs::create_dir_all(&out).expect("out dir");
    let text = scenario::builtin_source(scenario::DEFAULT_SCENARIO).expect("default scenario");
    let crash = format!(
        "{text}\n[[fault]]\nkind = \"payload_crash\"\nuav = {SCRIPTED}\nfrom_s = {CRASH_AT_S:.1}\n"
    );
    let file = common::write_file(&out, "crossing-with-crash.toml", &crash);
    let (r, killed_at) = common::run_hil_acting_on_mission(
        &common::run_args(file.to_str(), &out, &[]),
        &out,
        &ids,
        CRASH_AT_S,
        |p| {
            let pid = common::pid_of(p, &format!("payload-{KILLED}"));
            kill(Pid::from_raw(pid), Signal::SIGKILL).expect("SIGKILL a payload");
        },
    );
    let t_kill = killed_at.expect("the swarm was never on mission: nothing killed");
    common::assert_run_left_nothing(&out);
    assert!(!r.status.success(), "hil run exited 0:\n{}", r.stdout);
    let s = common::summary(&out);
    let violations = s["violations"].as_array().expect("violations");
    assert!(
        violations.is_empty(),
        "separation violations after the kill at {t_kill:.1} s: {:#}",
        s["violations"]
    );
    let min = s["min_separation_m"]["horizontal"]
        .as_f64()
        .expect("a minimum separation");
    assert!(min >= safe, "minimum separation {min} m");
    for e in s["uavs"].as_array().expect("uavs") {
        let victim = e["id"] == KILLED || e["id"] == SCRIPTED;
        assert_eq!(e["completed"], !victim, "{e}");
    }
    // The scripted crash is excused and its death expected; the test's kill is neither.
    let scripted = s["uavs"]
        .as_array()
        .and_then(|l| l.iter().find(|e| e["id"] == SCRIPTED))
        .expect("the scripted victim");
    assert_eq!(
        scripted["reason_class"],
        judge::PAYLOAD_CRASHED,
        "{scripted}"
    );
    let died = |id: u32| {
        s["events"]
            .as_array()
            .expect("events")
            .iter()
            .find(|e| e["kind"] == "payload_died" && e["uav"] == id)
            .unwrap_or_else(|| panic!("no event names UAV {id}'s death: {:#}", s["events"]))
            .clone()
    };
    assert!(
        !died(SCRIPTED)["expected_by"].is_null(),
        "{}",
        died(SCRIPTED)
    );
    assert!(died(KILLED)["expected_by"].is_null(), "{}", died(KILLED));
    // The GCS ends with "not every UAV landed" (the dead never report Landed): finished, not
    // crashed, so it is not restarted to fly the mission again (it was, three times, before).
    let gcs_failures: Vec<_> = s["events"]
        .as_array()
        .expect("events")
        .iter()
        .filter(|e| e["kind"] == "process_failed")
        .collect();
    assert!(gcs_failures.is_empty(), "{gcs_failures:#?}");
    // The failsafe landed both where they were (the plant's truth ends on the ground).
    let messages = common::recording(&out);
    for id in [KILLED, SCRIPTED] {
        let topic = record::topics::plant_truth(id);
        let last = messages
            .iter()
            .rfind(|m| m.topic == topic)
            .unwrap_or_else(|| panic!("no truth of UAV {id}"));
        let truth: proto::plant_to_recorder::TruthSample = last.json().expect("truth JSON");
        assert!(
            truth.position[2] <= 0.2,
            "UAV {id} is still at {:.1} m at the end",
            truth.position[2]
        );
    }
    let launches = messages
        .iter()
        .filter(|m| m.topic == record::topics::GCS_COMMAND)
        .filter_map(|m| m.json::<proto::gcs_to_uav::GcsCommand>().ok())
        .filter(|c| c.command == proto::gcs_to_uav::Command::Launch)
        .map(|c| c.command_seq)
        .collect::<std::collections::BTreeSet<u32>>();
    assert_eq!(launches.len(), 1, "launch commands with seqs {launches:?}");
    let _ = std::fs::remove_dir_all(&out);
}
