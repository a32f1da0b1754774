//! After a command beyond one period's acceleration (the avoidance's safety-first fallback),
//! the next decision plans from where the UAV can have got to, not from the far command as if
//! it were flown already.

mod common;

use avoid::Fallback;
use payload_core::{Event, Payload, PayloadConfig, Transmit};
use proto::gcs_to_uav::{Command, GcsCommand, Target};
use proto::plant_to_uav::StateSample;
use proto::uav_to_uav::{Entry, Heartbeat, UavMode};

const ID: u32 = 5;
const T: f64 = 0.1;

fn oncoming(position: [f64; 3], t_s: f64) -> Heartbeat {
    Heartbeat {
        entries: vec![Entry {
            id: 9,
            valency: 1,
            total_known: 2,
            position,
            velocity: [-5.0, 0.0, 0.0],
            gps_time_s: t_s,
            mode: UavMode::Mission,
            replacement_id: 0,
            target_id: 0,
            want_target_id: 0,
            cost: 0.0,
            // Above every other priority: the own UAV takes all of the avoidance.
            priority: 0,
            status: 0,
        }],
    }
}

#[test]
fn after_a_command_beyond_reach_the_next_plans_from_what_is_reachable() {
    let mut uav = Payload::new(PayloadConfig::new(ID)).unwrap();
    let (mut t, mut p, mut v) = (0.0, [0.0_f64; 3], [0.0_f64; 3]);
    let mut seq = 0;
    let mut send = |uav: &mut Payload, t: f64, command: Command| {
        seq += 1;
        let target = Target::All;
        uav.handle_gcs(
            t,
            &GcsCommand {
                target,
                command_seq: seq,
                command,
            },
        );
    };
    let mut flying_since = None;
    let mut neighbour: Option<[f64; 3]> = None;
    let mut decisions = Vec::new();
    while t < 80.0 {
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
                    Command::Params(common::goto_mission(ID, vec![[2000.0, 0.0]])),
                );
                send(&mut uav, t, Command::Launch);
            }
            UavMode::Launch if uav.status().at_altitude => {
                send(&mut uav, t, Command::StartMission);
                flying_since = Some(t);
            }
            _ => {}
        }
        // Up to speed, then a faster UAV appears 35 m dead ahead, head-on: no turn within one
        // period's acceleration keeps clear of it, flying away from it does.
        if flying_since.is_some_and(|s| t >= s + 15.0) && neighbour.is_none() {
            neighbour = Some([p[0] + 35.0, p[1], p[2]]);
        }
        if let Some(n) = &mut neighbour {
            if ((t * 10.0).round() as i64) % 10 == 0 {
                uav.handle_heartbeat(t, 9, &oncoming(*n, t));
            }
            n[0] -= 5.0 * T;
        }
        while let Some(tx) = uav.poll_transmit() {
            if let Transmit::Command(c) = tx {
                v = c.velocity;
            }
        }
        while let Some(e) = uav.poll_event() {
            if let Event::Decision {
                decision, inputs, ..
            } = e
            {
                decisions.push((decision, inputs));
            }
        }
        for i in 0..3 {
            p[i] += T * v[i];
        }
        t += T;
    }
    let step = 2.0 * 0.25; // max_accel_mps2 × command period
    let beyond: Vec<usize> = (0..decisions.len() - 1)
        .filter(|&k| {
            matches!(
                decisions[k].0.fallback,
                Some(Fallback::AccelerationLimitExceeded { .. })
            )
        })
        .collect();
    assert!(
        !beyond.is_empty(),
        "the encounter needs a command beyond reach"
    );
    for k in beyond {
        let (decision, inputs) = &decisions[k];
        let from = inputs.own.velocity.truncate();
        let chosen = decision.chosen.truncate();
        let next = decisions[k + 1].1.own.velocity.truncate();
        assert!(
            chosen.distance(from) > step + 0.1,
            "beyond reach: {from} → {chosen}"
        );
        assert!(
            next.distance(from) <= step + 1e-9,
            "decision {k}: planned from {next} after {from} → {chosen} (one period reaches {step} m/s)"
        );
        assert!(
            next.distance(chosen) < chosen.distance(from),
            "towards the command"
        );
    }
}
