//! Making way, pure loop: a UAV holding at the goal of its `goto` and a neighbour that stopped
//! 18 m short of its own waypoint (next to that goal) face each other; neither VO moves (the
//! holder is not threatened, the neighbour may not approach). The holder steps aside for the
//! neighbour, says so, and goes back once the neighbour reports it has arrived.

mod common;

use payload::{Event, Payload, PayloadConfig, Transmit, YIELD_S};
use proto::gcs_to_uav::{Command, GcsCommand, Target};
use proto::plant_to_uav::StateSample;
use proto::uav_to_uav::{Entry, Heartbeat, UavMode, status};

const ID: u32 = 5;
const T: f64 = 0.1;
const GOAL: [f64; 2] = [40.0, 0.0];
/// Where the neighbour waits, 18 m from the holder's goal; its waypoint is 2 m from that goal.
const WAITING: [f64; 2] = [58.0, 0.0];

fn waiting_neighbour(t_s: f64, arrived: bool) -> Heartbeat {
    Heartbeat {
        entries: vec![Entry {
            id: 9,
            valency: 0,
            total_known: 1,
            position: [WAITING[0], WAITING[1], 20.0],
            velocity: [0.0; 3],
            gps_time_s: t_s,
            mode: UavMode::Mission,
            replacement_id: 0,
            target_id: 1,
            want_target_id: 1,
            cost: if arrived { 2.0 } else { 16.0 },
            status: if arrived { status::ARRIVED } else { 0 },
            priority: 2,
        }],
    }
}

#[test]
fn a_holder_steps_aside_for_a_neighbour_that_needs_its_spot_and_comes_back() {
    let mut uav = Payload::new(PayloadConfig::new(ID)).unwrap();
    let (mut t, mut p, mut v) = (0.0, [0.0_f64; 3], [0.0_f64; 3]);
    let mut seq = 0;
    let mut send = |uav: &mut Payload, t: f64, command: Command| {
        seq += 1;
        let c = GcsCommand {
            target: Target::All,
            command_seq: seq,
            command,
        };
        uav.handle_gcs(t, &c);
    };
    let from_goal = |p: [f64; 3]| (p[0] - GOAL[0]).hypot(p[1] - GOAL[1]);
    let mut holding_since = None;
    let mut made_way = None;
    let mut farthest_aside_m = 0.0_f64;
    let mut next_heartbeat = 0.0;
    while t < 300.0 {
        uav.handle_state(
            t,
            StateSample {
                t_s: t,
                position: p,
                velocity: v,
            },
        );
        match uav.mode() {
            UavMode::Ground if uav.mission().is_none() => {
                send(
                    &mut uav,
                    t,
                    Command::Params(common::goto_mission(ID, vec![GOAL])),
                );
                send(&mut uav, t, Command::Launch);
            }
            UavMode::Launch if uav.status().at_altitude => send(&mut uav, t, Command::StartMission),
            UavMode::Mission if uav.status().patrol_cycles_done >= 1 => {
                holding_since.get_or_insert(t);
            }
            _ => {}
        }
        // The neighbour turns up 10 s after the UAV arrived, and arrives 60 s later.
        let shown_up = holding_since.is_some_and(|h| t >= h + 10.0);
        let arrived = holding_since.is_some_and(|h| t >= h + 70.0);
        if shown_up && t >= next_heartbeat {
            uav.handle_heartbeat(t, 9, &waiting_neighbour(t, arrived));
            next_heartbeat = t + 1.0;
        }
        while let Some(tx) = uav.poll_transmit() {
            if let Transmit::Command(c) = tx {
                v = c.velocity;
            }
        }
        while let Some(e) = uav.poll_event() {
            if let Event::MakingWay { for_id, .. } = e {
                assert_eq!(for_id, 9);
                made_way.get_or_insert(t);
            }
        }
        if shown_up && !arrived {
            farthest_aside_m = farthest_aside_m.max(from_goal(p));
        }
        for i in 0..3 {
            p[i] += T * v[i];
        }
        p[2] = p[2].max(0.0);
        t += T;
    }
    let holding_since = holding_since.expect("the UAV arrives at its goal");
    let made_way = made_way.expect("it makes way");
    assert!(made_way >= holding_since + 10.0 && made_way < holding_since + 15.0);
    assert!(
        farthest_aside_m >= 25.0,
        "stepped {farthest_aside_m:.1} m aside"
    );
    assert!(
        t > holding_since + 70.0 + YIELD_S + 30.0,
        "the run saw the return"
    );
    // Back towards its goal (the VO keeps it 18 m from the neighbour now parked there).
    let back_m = from_goal(p);
    assert!(back_m < 10.0, "{back_m:.1} m from its goal at the end");
}
