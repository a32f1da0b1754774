//! A payload that crashes mid-flight (SIGKILL): the run goes on, the others finish and land,
//! the summary names the lost UAV, `hil run` exits non-zero, and the others' heartbeats stop
//! carrying the dead UAV once its entry is older than the heartbeat max age.

mod common;

use nix::sys::signal::{Signal, kill};
use nix::unistd::Pid;

const VICTIM: u32 = 110;

#[test]
fn a_killed_payload_is_reported_and_the_others_finish() {
    let scenario = scenario::builtin(scenario::DEFAULT_SCENARIO).expect("default scenario");
    let ids: Vec<u32> = scenario.uavs.iter().map(|u| u.id).collect();
    let max_age = scenario.params.heartbeat_max_age_s;
    let out = common::out_dir("sigkill");
    let (r, killed_at) = common::run_hil_acting_on_mission(
        &common::run_args(None, &out, &[]),
        &out,
        &ids,
        60.0,
        |p| {
            let pid = common::pid_of(p, &format!("payload-{VICTIM}"));
            kill(Pid::from_raw(pid), Signal::SIGKILL).expect("SIGKILL the payload");
        },
    );
    let t_kill = killed_at.expect("the swarm never was on mission after 60 s: nothing killed");
    assert!(
        !r.status.success(),
        "hil run exited 0 although UAV {VICTIM}'s payload died:\n{}",
        r.stdout
    );
    common::assert_run_left_nothing(&out);
    let s = common::summary(&out);
    assert_eq!(s["all_completed"], false, "{s:#}");
    let died = s["events"]
        .as_array()
        .expect("events")
        .iter()
        .find(|e| e["kind"] == "payload_died" && e["uav"] == VICTIM)
        .unwrap_or_else(|| panic!("no event names UAV {VICTIM}'s death: {:#}", s["events"]));
    assert!(died["expected_by"].is_null(), "{died}");
    assert!(
        s["failures"].to_string().contains(&format!("UAV {VICTIM}")),
        "the failures do not name UAV {VICTIM}: {:#}",
        s["failures"]
    );
    for e in s["uavs"].as_array().expect("uavs") {
        if e["id"] == VICTIM {
            assert_eq!(e["landed"], false, "{e}");
        } else {
            assert_eq!(e["landed"], true, "a surviving UAV did not land: {e}");
        }
    }

    let messages = common::recording(&out);
    let tracks = common::plant_tracks(&messages);
    // The plant went on: the others' states are recorded long after the kill.
    for id in ids.iter().filter(|&&i| i != VICTIM) {
        let last = tracks[id].last().expect("states").0;
        assert!(
            last > t_kill + 60.0,
            "UAV {id}'s states end at {last:.1} s (kill at {t_kill:.1} s)"
        );
    }
    // The others forget the dead UAV: after its last own heartbeat plus the max age (and a
    // margin of two heartbeat periods), no heartbeat carries its entry.
    let victim_topic = record::topics::uav_heartbeat(VICTIM);
    let last_own = messages
        .iter()
        .filter(|m| m.topic == victim_topic)
        .map(|m| m.log_time_ns as f64 * 1e-9)
        .fold(0.0, f64::max);
    assert!(
        last_own >= t_kill - 5.0,
        "UAV {VICTIM} last heard at {last_own:.1} s, killed at {t_kill:.1} s"
    );
    let forget_by = last_own + max_age + 2.0;
    let mut checked = 0;
    for m in &messages {
        let t = m.log_time_ns as f64 * 1e-9;
        if !m.topic.ends_with("/heartbeat") || m.topic == victim_topic || t <= forget_by {
            continue;
        }
        let hb: proto::uav_to_uav::Heartbeat = m.json().expect("heartbeat JSON");
        assert!(
            hb.entries.iter().all(|e| e.id != VICTIM),
            "{} at {t:.1} s still carries UAV {VICTIM} (last heard {last_own:.1} s, max age {max_age} s)",
            m.topic
        );
        checked += 1;
    }
    assert!(
        checked > 100,
        "only {checked} heartbeats after {forget_by:.1} s"
    );
    let _ = std::fs::remove_dir_all(&out);
}
