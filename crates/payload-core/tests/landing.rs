//! Landing after a dodge, pure loop: a neighbour crosses the pad while the UAV descends; the
//! UAV gives way, holds its height while off the pad, re-centres and lands within the arrival
//! radius (the judge's `landed_off_pad` tolerance is wider, 10 m).

mod common;

use payload_core::{Event, Payload, PayloadConfig, Transmit};
use proto::gcs_to_uav::{Command, GcsCommand, Target};
use proto::plant_to_uav::StateSample;
use proto::uav_to_uav::{Entry, Heartbeat, UavMode};

const ID: u32 = 5;
const T: f64 = 0.1;

fn neighbour(position: [f64; 3], velocity: [f64; 3], t_s: f64) -> Heartbeat {
    Heartbeat {
        entries: vec![Entry {
            target_id: 1,
            want_target_id: 1,
            ..common::entry(9, position, velocity, t_s)
        }],
    }
}

#[test]
fn a_uav_dodging_while_it_descends_lands_on_its_pad() {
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
    // The crossing neighbour: set off once the UAV is descending over its pad.
    let mut other: Option<([f64; 3], f64)> = None;
    let mut next_heartbeat = 0.0;
    let mut off_pad_descent_m = 0.0_f64;
    let mut widest_m = 0.0_f64;
    let mut closest_m = f64::INFINITY;
    let mut landed_at = None;
    while t < 400.0 && landed_at.is_none() {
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
                    Command::Params(common::goto_mission(ID, vec![[40.0, 0.0]])),
                );
                send(&mut uav, t, Command::Launch);
            }
            UavMode::Launch if uav.status().at_altitude => send(&mut uav, t, Command::StartMission),
            UavMode::Mission if uav.status().patrol_cycles_done >= 1 => {
                send(&mut uav, t, Command::Recover)
            }
            UavMode::Land if other.is_none() && p[2] < 18.0 => {
                other = Some(([60.0, 0.0, p[2]], t));
            }
            _ => {}
        }
        if let Some((start, since)) = other
            && t >= next_heartbeat
        {
            // West at 5 m/s over the pad, at the UAV's height (inside the 3-D gate).
            let x = start[0] - 5.0 * (t - since);
            uav.handle_heartbeat(t, 9, &neighbour([x, 0.0, p[2]], [-5.0, 0.0, 0.0], t));
            next_heartbeat = t + 1.0;
        }
        while let Some(tx) = uav.poll_transmit() {
            if let Transmit::VelocityCommand(c) = tx {
                v = c.velocity;
            }
        }
        while let Some(e) = uav.poll_event() {
            if let Event::ModeChanged {
                to: UavMode::Landed,
                ..
            } = e
            {
                landed_at = Some(p);
            }
        }
        let off_pad = p[0].hypot(p[1]);
        if let Some((start, since)) = other {
            let x = start[0] - 5.0 * (t - since);
            closest_m = closest_m.min((p[0] - x).hypot(p[1]));
            widest_m = widest_m.max(off_pad);
        }
        let z_before = p[2];
        for i in 0..3 {
            p[i] += T * v[i];
        }
        p[2] = p[2].max(0.0);
        if off_pad > 5.0 {
            off_pad_descent_m += (z_before - p[2]).max(0.0);
        }
        t += T;
    }
    let at = landed_at.expect("the UAV lands");
    assert!(other.is_some(), "the neighbour crossed during the descent");
    assert!(
        widest_m > 10.0,
        "the UAV gave way: {widest_m:.1} m off the pad"
    );
    assert!(closest_m >= 15.0, "separation kept: {closest_m:.1} m");
    assert!(
        off_pad_descent_m < 0.5,
        "descended {off_pad_descent_m:.2} m while off the pad"
    );
    let from_pad = at[0].hypot(at[1]);
    assert!(from_pad <= 5.0, "landed {from_pad:.1} m from the pad");
}
