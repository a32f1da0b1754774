//! A neighbour whose payload dies in the UAV's way, pure loop. Head-on, 60 m apart, the
//! neighbour falls silent; its flight controller's offboard-loss failsafe (the plant's
//! behaviour, modelled here) flies its last command for a second, brakes to a hold across the
//! UAV's path, holds, then lands. The UAV never hears of it again, yet keeps the safe distance
//! from where it really is until it is out of the height band, and still reaches its goal.

mod common;

use payload_core::{Payload, PayloadConfig, Transmit};
use proto::gcs_to_uav::{Command, GcsCommand, Target};
use proto::plant_to_uav::StateSample;
use proto::uav_to_plant::OFFBOARD_LOSS;
use proto::uav_to_uav::{Entry, Heartbeat, UavMode};

const ID: u32 = 5;
const T: f64 = 0.1;
const GOAL: [f64; 2] = [200.0, 0.0];
const CRUISE_M: f64 = 20.0;
const SPEED: f64 = 5.0;
const BRAKE_MPS2: f64 = 2.0;

/// The neighbour's true state: flying head-on along the x axis at cruise height until its
/// payload dies at `died_s` (mission time), then the failsafe.
struct Neighbour {
    position: [f64; 3],
    velocity: [f64; 3],
    died_s: f64,
}

impl Neighbour {
    fn step(&mut self, s: f64) {
        let loss = OFFBOARD_LOSS;
        let silent = s - self.died_s;
        if silent > loss.after_s + loss.hold_s {
            self.velocity = [0.0, 0.0, -loss.descent_mps];
        } else if silent > loss.after_s {
            // Brakes at the fleet's acceleration to a hold.
            let vx = self.velocity[0];
            let dv = (BRAKE_MPS2 * T).min(vx.abs());
            self.velocity = [vx - dv * vx.signum(), 0.0, 0.0];
        }
        for i in 0..3 {
            self.position[i] += T * self.velocity[i];
        }
        self.position[2] = self.position[2].max(0.0);
    }

    fn heartbeat(&self, t_s: f64) -> Heartbeat {
        Heartbeat {
            entries: vec![Entry {
                valency: 1,
                total_known: 2,
                ..common::entry(9, self.position, self.velocity, t_s)
            }],
        }
    }
}

#[test]
fn a_neighbour_that_fell_silent_in_the_way_is_kept_clear_of_until_it_has_landed() {
    let mut uav = Payload::new(PayloadConfig::new(ID)).unwrap();
    let (mut t, mut p, mut v) = (0.0, [0.0_f64; 3], [0.0_f64; 3]);
    let mut seq = 0;
    let mut send = |uav: &mut Payload, t: f64, command: Command| {
        seq += 1;
        uav.handle_gcs(
            t,
            &GcsCommand {
                target: Target::All,
                command_seq: seq,
                command,
            },
        );
    };
    let mut mission_from = None;
    let mut nb = Neighbour {
        position: [150.0, 0.0, CRUISE_M],
        velocity: [-SPEED, 0.0, 0.0],
        // Mission time when the pair is 60 m apart, closing at 10 m/s.
        died_s: 9.0,
    };
    let mut next_heartbeat = 0.0;
    let mut closest = f64::INFINITY;
    let mut arrived = None;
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
                let mut mission = common::goto_mission(ID, vec![GOAL]);
                mission.cruise_altitude_m = CRUISE_M;
                send(&mut uav, t, Command::Params(mission));
                send(&mut uav, t, Command::Launch);
            }
            UavMode::Launch if uav.status().at_altitude => {
                send(&mut uav, t, Command::StartMission);
                mission_from = Some(t);
            }
            UavMode::Mission if uav.status().patrol_cycles_done >= 1 => {
                arrived.get_or_insert(t);
            }
            _ => {}
        }
        if let Some(m) = mission_from {
            let s = t - m;
            if s < nb.died_s && t >= next_heartbeat {
                uav.handle_heartbeat(t, 9, &nb.heartbeat(t));
                next_heartbeat = t + 1.0;
            }
            // Pairs count while co-altitude (the judge's 3-D gate of 10 m).
            if (nb.position[2] - p[2]).abs() <= 10.0 {
                closest = closest.min((nb.position[0] - p[0]).hypot(nb.position[1] - p[1]));
            }
            nb.step(s);
        }
        while let Some(tx) = uav.poll_transmit() {
            if let Transmit::VelocityCommand(c) = tx {
                v = c.velocity;
            }
        }
        while uav.poll_event().is_some() {}
        for i in 0..3 {
            p[i] += T * v[i];
        }
        p[2] = p[2].max(0.0);
        t += T;
    }
    assert!(
        nb.position[2] == 0.0,
        "the neighbour landed: {:?}",
        nb.position
    );
    assert!(
        closest >= 15.0,
        "came within {closest:.2} m of the neighbour whose payload died"
    );
    let arrived = arrived.expect("the UAV reaches its goal");
    assert!(arrived < 200.0, "arrived only at {arrived:.1} s");
}
