//! Two real payload processes on a head-on course, with the plant and the recorder started by
//! hand and the test itself acting as the GCS over the multicast groups: both launch, pass
//! each other on the right, reach the far side, land, and never come closer than the safe
//! distance. Nothing is left running and no shared memory is left behind.

mod common;

use std::collections::BTreeMap;
use std::net::SocketAddr;
use std::path::Path;
use std::time::{Duration, Instant};

use proto::gcs_to_uav::{Command, GcsCommand, Target};
use proto::uav_to_uav::UavMode;
use proto::{Message, Signer};

const SCENARIO: &str = r#"
name = "head-on"
description = "Two UAVs on one line, flying at each other."
duration_s = 400.0
seed = 3

[params]
safe_distance_m = 15.0
max_speed_mps = 5.0
cruise_altitude_m = 20.0

[gcs]
launch_at_s = 0.0
start_mission = "at_altitude"

[[uav]]
id = 7
start = [-150.0, 0.0]
route = [[150.0, 0.0]]
mode = "goto"

[[uav]]
id = 9
start = [150.0, 0.0]
route = [[-150.0, 0.0]]
mode = "goto"
"#;

/// The test's GCS: it numbers its commands and sends them signed to the downlink group.
struct TestGcs {
    signer: Signer,
    socket: std::net::UdpSocket,
    group: SocketAddr,
}

impl TestGcs {
    fn send(&mut self, target: Target, command_seq: u32, command: Command) {
        let msg = Message::Gcs(GcsCommand {
            target,
            command_seq,
            command,
        });
        let bytes = self
            .signer
            .seal(net::wall_us(), &msg)
            .expect("sealing a command");
        self.socket
            .send_to(&bytes, self.group)
            .expect("sending a command");
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Phase {
    Params,
    Launch,
    Start,
    Fly,
    Land,
    Done,
}

#[test]
fn two_payloads_pass_head_on_on_the_right_and_land() {
    let dir = common::out_dir("head-on");
    let scenario_path = common::write_file(&dir, "head-on.toml", SCENARIO);
    let scenario = scenario::load(&scenario_path).expect("the head-on scenario is valid");
    let key_path = dir.join("swarm.key");
    net::write_key(&key_path, &net::generate_key().expect("a key")).expect("writing the key");
    let key = net::read_key(&key_path).expect("reading the key back");
    let layout = net::RunLayout::local(common::free_base_port());
    let ns = link::Namespace::unique();
    let b = common::bins();
    let ids = [7u32, 9];
    let s = |v: &dyn std::fmt::Display| v.to_string();
    let scen = s(&scenario_path.display());
    let key_arg = s(&key_path.display());
    let mcap = dir.join("run.mcap");
    let log = |name: &str| dir.join(format!("{name}.log"));

    let mut uplink = common::Uplink::join(layout.uplink);
    let mut guard = common::Guard::default();
    let groups = [
        "--downlink".to_string(),
        s(&layout.downlink),
        "--uplink".into(),
        s(&layout.uplink),
        "--interface".into(),
        "127.0.0.1".into(),
    ];
    let mut rec = vec![
        "record".to_string(),
        scen.clone(),
        "--listen".into(),
        s(&layout.recorder),
        "--out".into(),
        s(&mcap.display()),
        "--key".into(),
        key_arg.clone(),
    ];
    rec.extend(groups.iter().cloned());
    guard.spawn("recorder", &b.hil, &rec, &log("recorder"));
    let plant = vec![
        "plant".to_string(),
        scen.clone(),
        "--namespace".into(),
        s(&ns),
        "--air".into(),
        s(&layout.air),
        "--bridge".into(),
        s(&layout.bridge),
        "--recorder".into(),
        s(&layout.recorder),
        "--speed".into(),
        common::SPEED.into(),
        "--key".into(),
        key_arg.clone(),
    ];
    guard.spawn("plant", &b.hil, &plant, &log("plant"));
    for id in ids {
        let mut a = vec![
            "--id".to_string(),
            s(&id),
            "--plant".into(),
            "shm".into(),
            "--namespace".into(),
            s(&ns),
            "--radio".into(),
            format!("air://{}", layout.air),
            "--recorder".into(),
            s(&layout.recorder),
            "--key".into(),
            key_arg.clone(),
            "--speed".into(),
            common::SPEED.into(),
        ];
        a.extend(groups.iter().cloned());
        guard.spawn(
            &format!("payload-{id}"),
            &b.payload,
            &a,
            &log(&format!("payload-{id}")),
        );
    }

    let mut gcs = TestGcs {
        signer: Signer::new(gcs_core::GCS_ID, Some(key)),
        socket: net::multicast_sender(layout.interface).expect("downlink socket"),
        group: SocketAddr::V4(layout.downlink),
    };
    let missions: BTreeMap<u32, _> = gcs_core::missions(&scenario, 1)
        .into_iter()
        .map(|m| (m.uav_id, m))
        .collect();
    // One seq per command: a payload ignores a repeat of the seq it applied last.
    let (launch_seq, start_seq, land_seq) = (10, 11, 12);
    let mut phase = Phase::Params;
    let started = Instant::now();
    let watchdog = Duration::from_secs(300);
    let mut last_send = Instant::now() - Duration::from_secs(1);
    while phase != Phase::Done {
        assert!(
            started.elapsed() < watchdog,
            "watchdog: still in phase {phase:?} after {watchdog:?}; statuses {:?}; plant log:\n{}",
            uplink.statuses,
            common::tail(
                &std::fs::read_to_string(log("plant")).unwrap_or_default(),
                10
            )
        );
        for name in ["recorder", "plant", "payload-7", "payload-9"] {
            if let Some(status) = guard.try_wait(name) {
                panic!(
                    "{name} ended early ({status}) in phase {phase:?}:\n{}",
                    common::tail(&std::fs::read_to_string(log(name)).unwrap_or_default(), 20)
                );
            }
        }
        std::thread::sleep(Duration::from_millis(50));
        uplink.poll();
        let st = |id: u32| uplink.statuses.get(&id);
        phase = match phase {
            Phase::Params
                if ids
                    .iter()
                    .all(|&i| st(i).is_some_and(|s| s.mission_id == 1)) =>
            {
                Phase::Launch
            }
            Phase::Launch
                if ids.iter().all(|&i| {
                    st(i).is_some_and(|s| s.mode == UavMode::Launch && s.at_altitude)
                }) =>
            {
                Phase::Start
            }
            Phase::Start if uplink.all_in(&ids, UavMode::Mission) => Phase::Fly,
            Phase::Fly
                if ids
                    .iter()
                    .all(|&i| st(i).is_some_and(|s| s.patrol_cycles_done >= 1)) =>
            {
                Phase::Land
            }
            Phase::Land if uplink.all_in(&ids, UavMode::Landed) => Phase::Done,
            p => p,
        };
        // Each phase's command again every half second until it shows (as the GCS does).
        if last_send.elapsed() < Duration::from_millis(500) {
            continue;
        }
        last_send = Instant::now();
        match phase {
            Phase::Params => {
                for (i, (id, m)) in missions.iter().enumerate() {
                    gcs.send(
                        Target::Ids(vec![*id]),
                        1 + i as u32,
                        Command::Params(m.clone()),
                    );
                }
            }
            Phase::Launch => gcs.send(Target::All, launch_seq, Command::Launch),
            Phase::Start | Phase::Fly => gcs.send(Target::All, start_seq, Command::StartMission),
            Phase::Land => gcs.send(Target::All, land_seq, Command::Land),
            Phase::Done => {}
        }
    }
    let pids = guard.pids();
    let stopped = guard.stop_all(Duration::from_secs(10));
    for (name, status) in &stopped {
        assert!(
            status.is_some_and(|s| s.success()),
            "{name} did not stop cleanly on SIGTERM: {status:?}"
        );
    }
    assert!(
        pids.iter().all(|p| !common::alive(*p)),
        "a child is still running"
    );
    common::assert_namespace_clean(&ns);

    check_flight(&scenario, &mcap);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The recorded plant states: launch, pass on the right, arrival, landing, separation.
fn check_flight(scenario: &scenario::Scenario, mcap: &Path) {
    let read = record::read_file(mcap).expect("reading the recording");
    assert!(!read.truncated, "the recorder did not finish its file");
    let tracks = common::plant_tracks(&read.messages);
    let track = |id: u32| {
        tracks
            .get(&id)
            .unwrap_or_else(|| panic!("no states of UAV {id}"))
    };
    let at = |id: u32| -> BTreeMap<i64, [f64; 3]> {
        track(id)
            .iter()
            .map(|(t, p)| ((t * 1e3).round() as i64, *p))
            .collect()
    };
    let (a, b) = (at(7), at(9));
    let unit = |u: &scenario::Uav| {
        let (s, t) = (u.start, u.route[0]);
        let (dx, dy) = (t[0] - s[0], t[1] - s[1]);
        let n = dx.hypot(dy);
        [dx / n, dy / n]
    };
    let u7 = scenario.uavs.iter().find(|u| u.id == 7).expect("UAV 7");
    let u9 = scenario.uavs.iter().find(|u| u.id == 9).expect("UAV 9");
    let (d7, d9) = (unit(u7), unit(u9));

    // Separation of the airborne pair at every common sampling instant.
    let mut min = f64::INFINITY;
    // Passing: the first instant at which 9 is no longer ahead of 7 along 7's course.
    // "Pass on the right" means each UAV turned right, so at that instant each one has the
    // other on its LEFT: with d its course (unit vector start -> target) and r the vector to
    // the other, the cross product d.x * r.y - d.y * r.x is positive.
    let mut pass: Option<(f64, f64, f64)> = None;
    for (t, p7) in &a {
        let Some(p9) = b.get(t) else { continue };
        if p7[2] > 1.0 && p9[2] > 1.0 {
            min = min.min((p7[0] - p9[0]).hypot(p7[1] - p9[1]));
        }
        let r79 = [p9[0] - p7[0], p9[1] - p7[1]];
        let ahead = r79[0] * d7[0] + r79[1] * d7[1];
        if pass.is_none() && ahead <= 0.0 {
            let left_of_7 = d7[0] * r79[1] - d7[1] * r79[0];
            let left_of_9 = d9[0] * (-r79[1]) - d9[1] * (-r79[0]);
            pass = Some((*t as f64 * 1e-3, left_of_7, left_of_9));
        }
    }
    assert!(
        min >= 15.0,
        "the pair came {min:.1} m close (safe distance 15 m)"
    );
    let (t_pass, left7, left9) = pass.expect("the two UAVs never passed each other");
    assert!(
        left7 > 0.0 && left9 > 0.0,
        "at t = {t_pass:.1} s they did not pass on the right: the other is {left7:.1} m to the left of 7 and {left9:.1} m to the left of 9 (negative: right)"
    );

    for u in [u7, u9] {
        let tr = track(u.id);
        let top = tr.iter().map(|(_, p)| p[2]).fold(f64::MIN, f64::max);
        assert!(
            top >= 19.0,
            "UAV {} never reached 20 m (top {top:.1} m)",
            u.id
        );
        let target = u.route[0];
        let closest = tr
            .iter()
            .map(|(_, p)| (p[0] - target[0]).hypot(p[1] - target[1]))
            .fold(f64::INFINITY, f64::min);
        assert!(
            closest <= 6.0,
            "UAV {} came no closer than {closest:.1} m to its target",
            u.id
        );
        let (_, last) = tr.last().expect("a state");
        let off = (last[0] - target[0]).hypot(last[1] - target[1]);
        assert!(
            last[2] <= 0.2,
            "UAV {} did not land: z = {:.1}",
            u.id,
            last[2]
        );
        assert!(
            off <= 10.0,
            "UAV {} landed {off:.1} m from its target",
            u.id
        );
    }
}
