//! The payload core through its public API, driven by a tiny kinematic plant in the test.

mod common;

use payload_core::{Event, GcsSilencePolicy, Payload, PayloadConfig, Transmit};
use proto::gcs_to_uav::{Command, GcsCommand, MissionParams, RouteMode, Target};
use proto::plant_to_uav::StateSample;
use proto::uav_to_uav::{Heartbeat, UavMode, status};

const ID: u32 = 113;
const T: f64 = 0.1;

fn mission(route: Vec<[f64; 2]>, mode: RouteMode) -> MissionParams {
    MissionParams {
        mission_id: 7,
        route_mode: mode,
        gcs_silence_s: 30.0,
        ..common::goto_mission(ID, route)
    }
}

fn gcs(seq: u32, command: Command) -> GcsCommand {
    GcsCommand {
        target: Target::All,
        command_seq: seq,
        command,
    }
}

/// The payload and a point-mass plant that holds the last velocity command.
struct Bench {
    uav: Payload,
    t: f64,
    position: [f64; 3],
    velocity: [f64; 3],
    events: Vec<Event>,
    transmits: Vec<Transmit>,
}

impl Bench {
    fn new() -> Self {
        Self::with(PayloadConfig::new(ID))
    }

    fn with(config: PayloadConfig) -> Self {
        Self {
            uav: Payload::new(config).unwrap(),
            t: 0.0,
            position: [0.0; 3],
            velocity: [0.0; 3],
            events: vec![],
            transmits: vec![],
        }
    }

    fn step(&mut self) {
        let sample = StateSample {
            t_s: self.t,
            position: self.position,
            velocity: self.velocity,
        };
        self.uav.handle_state(self.t, sample);
        while let Some(tx) = self.uav.poll_transmit() {
            if let Transmit::VelocityCommand(c) = &tx {
                self.velocity = c.velocity;
            }
            self.transmits.push(tx);
        }
        while let Some(e) = self.uav.poll_event() {
            self.events.push(e);
        }
        for i in 0..3 {
            self.position[i] += T * self.velocity[i];
        }
        self.position[2] = self.position[2].max(0.0);
        self.t += T;
    }

    /// Steps until `done` or `limit_s` of sim time; panics with the mode if it never happens.
    fn run_until(&mut self, limit_s: f64, done: impl Fn(&Self) -> bool) {
        let end = self.t + limit_s;
        while !done(self) {
            assert!(
                self.t < end,
                "not reached by t = {:.1} s; mode {:?} at {:?}",
                self.t,
                self.uav.mode(),
                self.position
            );
            self.step();
        }
    }

    fn gcs(&mut self, seq: u32, command: Command) {
        self.uav.handle_gcs(self.t, &gcs(seq, command));
    }

    /// The usual start: a first sample, the mission (seq 1), launch (2), climb to altitude, and
    /// the mission started (3).
    fn start_mission(&mut self, route: Vec<[f64; 2]>, mode: RouteMode) {
        self.step();
        self.gcs(1, Command::Params(mission(route, mode)));
        self.gcs(2, Command::Launch);
        self.run_until(30.0, |b| b.uav.status().at_altitude);
        self.gcs(3, Command::StartMission);
    }
}

#[test]
fn a_patrol_mission_launches_patrols_recovers_and_lands_at_launch() {
    let mut b = Bench::new();
    b.step();
    b.gcs(
        1,
        Command::Params(mission(vec![[30.0, 0.0], [80.0, 0.0]], RouteMode::Patrol)),
    );
    assert!(b.uav.mission().is_some());
    assert_eq!(b.uav.status().mission_id, 7);
    b.gcs(2, Command::Launch);
    assert_eq!(b.uav.mode(), UavMode::Launch);
    b.run_until(30.0, |b| b.uav.status().at_altitude);
    assert!((b.position[0]).abs() < 0.5, "the climb is vertical");
    b.gcs(3, Command::StartMission);
    b.run_until(120.0, |b| b.uav.status().patrol_cycles_done >= 1);
    b.gcs(4, Command::Recover);
    b.run_until(120.0, |b| b.uav.mode() == UavMode::Landed);
    let from_launch = b.position[0].hypot(b.position[1]);
    assert!(
        from_launch < 5.0,
        "landed {from_launch:.1} m from the launch point"
    );
    assert!(b.position[2] < 0.3);
    let modes: Vec<UavMode> = b
        .events
        .iter()
        .filter_map(|e| match e {
            Event::ModeChanged { to, .. } => Some(*to),
            _ => None,
        })
        .collect();
    use UavMode::*;
    assert_eq!(modes, vec![Launch, Mission, Recover, Land, Landed]);
}

#[test]
fn rates_follow_the_mission_command_4_hz_and_heartbeat_1_hz() {
    let mut b = Bench::new();
    b.run_until(10.05, |b| b.t >= 10.0);
    let commands = b
        .transmits
        .iter()
        .filter(|t| matches!(t, Transmit::VelocityCommand(_)))
        .count();
    let heartbeats = b
        .transmits
        .iter()
        .filter(|t| matches!(t, Transmit::Heartbeat(_)))
        .count();
    // 10 s of samples at 10 Hz: 4 Hz commands on the sample instants, 1 Hz heartbeats.
    assert!((38..=41).contains(&commands), "{commands} commands in 10 s");
    assert!(
        (9..=11).contains(&heartbeats),
        "{heartbeats} heartbeats in 10 s"
    );
}

#[test]
fn a_repeated_command_is_applied_once() {
    let mut b = Bench::new();
    b.step();
    b.gcs(
        1,
        Command::Params(mission(vec![[30.0, 0.0]], RouteMode::Goto)),
    );
    b.gcs(2, Command::Launch);
    b.run_until(30.0, |b| b.uav.status().at_altitude);
    b.gcs(3, Command::Hold);
    assert_eq!(b.uav.mode(), UavMode::Hold);
    b.gcs(4, Command::Resume);
    assert_eq!(b.uav.mode(), UavMode::Launch);
    // The GCS repeats its last command until it sees the effect: a repeat changes nothing.
    b.gcs(4, Command::Resume);
    assert_eq!(b.uav.mode(), UavMode::Launch);
    assert_eq!(
        b.uav.counters().commands_received,
        5,
        "every copy is counted"
    );
}

#[test]
fn commands_for_other_uavs_are_ignored() {
    let mut b = Bench::new();
    b.step();
    b.uav.handle_gcs(
        0.1,
        &GcsCommand {
            target: Target::Ids(vec![112]),
            command_seq: 1,
            command: Command::Launch,
        },
    );
    assert_eq!(b.uav.mode(), UavMode::Ground);
    assert_eq!(b.uav.counters().commands_received, 0);
}

#[test]
fn an_invalid_mission_is_refused_and_the_old_one_kept() {
    let mut b = Bench::new();
    b.step();
    b.gcs(
        1,
        Command::Params(mission(vec![[30.0, 0.0]], RouteMode::Goto)),
    );
    let mut bad = mission(vec![[30.0, 0.0]], RouteMode::Goto);
    bad.mission_id = 8;
    bad.command_hz = 0.0;
    b.gcs(2, Command::Params(bad));
    assert_eq!(b.uav.status().mission_id, 7);
    b.step();
    assert!(
        b.events
            .iter()
            .any(|e| matches!(e, Event::MissionRejected { mission_id: 8, .. }))
    );
}

#[test]
fn a_mission_with_an_unknown_avoidance_variant_is_refused_not_flown_as_vo() {
    let mut b = Bench::new();
    b.step();
    b.gcs(
        1,
        Command::Params(mission(vec![[30.0, 0.0]], RouteMode::Goto)),
    );
    let mut newer = mission(vec![[30.0, 0.0]], RouteMode::Goto);
    newer.mission_id = 8;
    newer.avoidance.variant = 7;
    b.gcs(2, Command::Params(newer));
    assert_eq!(b.uav.status().mission_id, 7, "the old mission is kept");
    b.step();
    let reason = b.events.iter().find_map(|e| match e {
        Event::MissionRejected {
            mission_id: 8,
            reason,
        } => Some(reason.clone()),
        _ => None,
    });
    assert!(
        reason.as_deref().is_some_and(|r| r.contains("variant 7")),
        "{reason:?}"
    );
    for (wire, variant) in [
        (0, avoid::Variant::Vo),
        (1, avoid::Variant::Rvo),
        (2, avoid::Variant::Orca),
    ] {
        assert_eq!(payload_core::variant_from_wire(wire).unwrap(), variant);
    }
}

#[test]
fn a_stale_plant_commands_zero_velocity_and_recovers() {
    let mut b = Bench::new();
    b.start_mission(vec![[300.0, 0.0]], RouteMode::Goto);
    b.run_until(5.0, |b| b.t > b.t.floor() + 0.85);
    // No state sample for 2 s: the driver calls handle_timeout.
    let t = b.t + 2.0;
    let deadline = b.uav.poll_timeout();
    assert!(
        deadline <= b.t + 1.0 + 1e-9,
        "the stale deadline {deadline} is part of the next timeout"
    );
    b.uav.handle_timeout(t);
    assert_eq!(b.uav.mode(), UavMode::Failsafe);
    // The stale deadline has passed and its failsafe is taken: the next wake-up is the next
    // command, not "now" again (a driver would spin).
    assert!(
        b.uav.poll_timeout() > t,
        "poll_timeout {} not after {t} in failsafe",
        b.uav.poll_timeout()
    );
    let mut last = None;
    while let Some(tx) = b.uav.poll_transmit() {
        if let Transmit::VelocityCommand(c) = tx {
            last = Some(c.velocity);
        }
    }
    assert_eq!(last, Some([0.0; 3]), "failsafe commands zero velocity");
    assert_ne!(b.uav.status().mode, UavMode::Mission);
    b.t = t;
    b.step();
    assert_eq!(
        b.uav.mode(),
        UavMode::Mission,
        "back to the mission once the plant is heard"
    );
}

#[test]
fn a_landed_uav_whose_plant_falls_silent_stays_landed() {
    let mut b = Bench::new();
    b.start_mission(vec![[20.0, 0.0]], RouteMode::Goto);
    b.run_until(120.0, |b| b.uav.mode() == UavMode::Mission);
    b.gcs(4, Command::Recover);
    b.run_until(200.0, |b| b.uav.mode() == UavMode::Landed);
    // The bench's plant stops at the end of a run while a board runs on: no failsafe on the
    // ground (it would be the board's last word in the recording).
    b.uav.handle_timeout(b.t + 10.0);
    assert_eq!(b.uav.mode(), UavMode::Landed);
}

#[test]
fn another_board_with_the_same_id_is_reported_and_the_uav_keeps_flying() {
    let mut b = Bench::new();
    b.run_until(3.0, |b| b.t > 2.0);
    let foreign = common::entry(ID, [500.0, 500.0, 60.0], [0.0; 3], b.t);
    b.uav.handle_heartbeat(
        b.t,
        ID,
        &Heartbeat {
            entries: vec![foreign],
        },
    );
    b.run_until(3.0, |b| b.t > 4.5);
    assert!(
        b.events
            .iter()
            .any(|e| matches!(e, Event::DuplicateId { .. }))
    );
    assert_eq!(b.uav.counters().duplicate_id_events, 1);
    let own = b.transmits.iter().rev().find_map(|t| match t {
        Transmit::Heartbeat(hb) => Some(hb.entries[0]),
        _ => None,
    });
    let own = own.unwrap();
    assert_ne!(
        own.status & status::DUPLICATE_ID,
        0,
        "the heartbeat says so"
    );
    assert!(
        own.position[0].abs() < 1.0,
        "it keeps its own position, not the foreign one"
    );
}

#[test]
fn decisions_are_made_only_in_the_air() {
    let mut b = Bench::new();
    b.run_until(3.0, |b| b.t > 2.0);
    assert!(!b.events.iter().any(|e| matches!(e, Event::Decision { .. })));
    b.gcs(
        1,
        Command::Params(mission(vec![[30.0, 0.0]], RouteMode::Goto)),
    );
    b.gcs(2, Command::Launch);
    b.run_until(5.0, |b| b.t > 5.0);
    assert!(b.events.iter().any(|e| matches!(e, Event::Decision { .. })));
}

/// The mission's `gcs_silence_s` (30 s) passes with no command while patrolling: each policy
/// does what it says, and the default carries on.
#[test]
fn a_silent_gcs_is_met_with_the_configured_policy() {
    for (policy, want) in [
        (GcsSilencePolicy::Continue, UavMode::Mission),
        (GcsSilencePolicy::Hold, UavMode::Hold),
        (GcsSilencePolicy::Recover, UavMode::Recover),
    ] {
        let mut config = PayloadConfig::new(ID);
        config.gcs_silence = policy;
        let mut b = Bench::with(config);
        b.start_mission(vec![[300.0, 0.0], [600.0, 0.0]], RouteMode::Patrol);
        let silent_from = b.t;
        b.run_until(29.0, |b| b.t > silent_from + 28.0);
        assert_eq!(
            b.uav.mode(),
            UavMode::Mission,
            "{policy:?}: before the limit"
        );
        b.run_until(5.0, |b| b.t > silent_from + 31.0);
        assert_eq!(b.uav.mode(), want, "{policy:?}: after 31 s of silence");
        assert!(
            b.events
                .iter()
                .any(|e| matches!(e, Event::GcsSilent { .. })),
            "{policy:?}: the silence is reported"
        );
    }
}

/// The board-side arrival radius decides when a waypoint counts as reached.
#[test]
fn the_arrival_radius_is_the_configured_one() {
    let reached_at = |radius: f64| {
        let mut config = PayloadConfig::new(ID);
        config.arrival_radius_m = radius;
        let mut b = Bench::with(config);
        b.start_mission(vec![[100.0, 0.0]], RouteMode::Goto);
        b.run_until(60.0, |b| b.uav.status().patrol_cycles_done >= 1);
        b.position[0]
    };
    let (near, far) = (reached_at(2.0), reached_at(30.0));
    assert!(near > 97.0, "2 m radius: reached at x = {near:.1}");
    assert!(
        (69.0..=71.5).contains(&far),
        "30 m radius: reached at x = {far:.1}"
    );
}

/// The GCS's keep-alives between phases keep it heard; they are not commands.
#[test]
fn keep_alives_keep_the_gcs_heard_and_change_nothing() {
    let mut config = PayloadConfig::new(ID);
    config.gcs_silence = GcsSilencePolicy::Hold;
    let mut b = Bench::with(config);
    b.start_mission(vec![[300.0, 0.0], [600.0, 0.0]], RouteMode::Patrol);
    let commands = b.uav.counters().commands_received;
    // 90 s with a keep-alive every 10 s (100 steps of T).
    for step in 0..900 {
        if step % 100 == 0 {
            b.gcs(0, Command::KeepAlive);
        }
        b.step();
    }
    assert_eq!(b.uav.mode(), UavMode::Mission);
    assert!(
        !b.events
            .iter()
            .any(|e| matches!(e, Event::GcsSilent { .. })),
        "silence reported despite keep-alives"
    );
    assert_eq!(b.uav.counters().commands_received, commands);
    assert_eq!(
        b.uav.status().last_command_seq,
        3,
        "a keep-alive is not a command"
    );
}

#[test]
fn the_same_mission_sent_again_by_a_new_gcs_keeps_the_patrol_going() {
    let mut b = Bench::new();
    let route = vec![[30.0, 0.0], [80.0, 0.0]];
    b.start_mission(route.clone(), RouteMode::Patrol);
    b.run_until(120.0, |b| b.uav.status().patrol_cycles_done >= 1);
    // A GCS restarted after a crash: new command seqs, the same mission.
    b.gcs(100, Command::Params(mission(route, RouteMode::Patrol)));
    assert_eq!(b.uav.mode(), UavMode::Mission);
    assert_eq!(
        b.uav.status().patrol_cycles_done,
        1,
        "the route's progress was kept"
    );
    assert_eq!(b.uav.status().last_command_seq, 100, "acknowledged");
}
