//! Making way, pure loop: a UAV flies a `goto` to its goal and holds there, beside one scripted
//! neighbour whose heartbeats the test writes.
//! - A neighbour that stopped 18 m short of its own waypoint (next to the holder's goal): neither
//!   VO moves (the holder is not threatened, the neighbour may not approach). The holder steps
//!   aside, says so, and goes back once the neighbour reports it has arrived.
//! - A neighbour stuck beside the holder, far from its waypoint (a line of holders is a wall): the
//!   holder steps further from it, and goes back once it is no longer stuck.
//! - The other side: a UAV whose goal a parked neighbour blocks says it is stuck in its
//!   heartbeats, and stops saying so once it gets closer.

mod common;

use payload_core::{Event, Payload, PayloadConfig, STUCK_AFTER_S, Transmit, YIELD_S};
use proto::gcs_to_uav::{Command, GcsCommand, Target};
use proto::plant_to_uav::StateSample;
use proto::uav_to_uav::{Entry, Heartbeat, UavMode, status};

const ID: u32 = 5;
const T: f64 = 0.1;
const GOAL: [f64; 2] = [40.0, 0.0];

/// The scripted neighbour (id 9), standing at `at`.
fn neighbour(t_s: f64, at: [f64; 2], cost: f32, status: u32) -> Heartbeat {
    Heartbeat {
        entries: vec![Entry {
            target_id: 1,
            want_target_id: 1,
            cost,
            status,
            ..common::entry(9, [at[0], at[1], 20.0], [0.0; 3], t_s)
        }],
    }
}

/// UAV `ID` on an ideal plant, flying a goto to `GOAL`, with the neighbour heard at 1 Hz.
struct Flight {
    uav: Payload,
    t: f64,
    p: [f64; 3],
    v: [f64; 3],
    seq: u32,
    next_heartbeat: f64,
    /// When it first held at its goal.
    holding_since: Option<f64>,
}

impl Flight {
    fn new() -> Self {
        Self {
            uav: Payload::new(PayloadConfig::new(ID)).unwrap(),
            t: 0.0,
            p: [0.0; 3],
            v: [0.0; 3],
            seq: 0,
            next_heartbeat: 0.0,
            holding_since: None,
        }
    }

    fn send(&mut self, command: Command) {
        self.seq += 1;
        let c = GcsCommand {
            target: Target::All,
            command_seq: self.seq,
            command,
        };
        self.uav.handle_gcs(self.t, &c);
    }

    fn distance_to_goal_m(&self) -> f64 {
        (self.p[0] - GOAL[0]).hypot(self.p[1] - GOAL[1])
    }

    /// One plant step with the neighbour's heartbeat (when it is due and `heard` gives one);
    /// returns the own heartbeats and events of the step.
    fn step(&mut self, heard: Option<Heartbeat>) -> (Vec<Heartbeat>, Vec<Event>) {
        let state = StateSample {
            t_s: self.t,
            position: self.p,
            velocity: self.v,
        };
        self.uav.handle_state(self.t, state);
        match self.uav.mode() {
            UavMode::Ground if self.uav.mission().is_none() => {
                self.send(Command::Params(common::goto_mission(ID, vec![GOAL])));
                self.send(Command::Launch);
            }
            UavMode::Launch if self.uav.status().at_altitude => self.send(Command::StartMission),
            UavMode::Mission if self.uav.status().patrol_cycles_done >= 1 => {
                self.holding_since.get_or_insert(self.t);
            }
            _ => {}
        }
        if let Some(h) = heard
            && self.t >= self.next_heartbeat
        {
            self.uav.handle_heartbeat(self.t, 9, &h);
            self.next_heartbeat = self.t + 1.0;
        }
        let mut sent = Vec::new();
        while let Some(tx) = self.uav.poll_transmit() {
            match tx {
                Transmit::VelocityCommand(c) => self.v = c.velocity,
                Transmit::Heartbeat(h) => sent.push(h),
                _ => {}
            }
        }
        let events = std::iter::from_fn(|| self.uav.poll_event()).collect();
        for i in 0..3 {
            self.p[i] += T * self.v[i];
        }
        self.p[2] = self.p[2].max(0.0);
        self.t += T;
        (sent, events)
    }
}

fn made_way_for_9(events: &[Event]) -> bool {
    events
        .iter()
        .any(|e| matches!(e, Event::MakingWay { for_id: 9, .. }))
}

#[test]
fn a_holder_steps_aside_for_a_neighbour_that_needs_its_spot_and_comes_back() {
    // The neighbour waits 18 m from the holder's goal; its waypoint is 2 m from that goal. It
    // turns up 10 s after the UAV arrived, and arrives 60 s later.
    let waiting = [58.0, 0.0];
    let mut f = Flight::new();
    let mut made_way = None;
    let mut farthest_aside_m = 0.0_f64;
    while f.t < 300.0 {
        let shown_up = f.holding_since.is_some_and(|h| f.t >= h + 10.0);
        let arrived = f.holding_since.is_some_and(|h| f.t >= h + 70.0);
        let heard = shown_up.then(|| match arrived {
            true => neighbour(f.t, waiting, 2.0, status::ARRIVED),
            false => neighbour(f.t, waiting, 16.0, 0),
        });
        if shown_up && !arrived {
            farthest_aside_m = farthest_aside_m.max(f.distance_to_goal_m());
        }
        let (_, events) = f.step(heard);
        if made_way_for_9(&events) {
            made_way.get_or_insert(f.t);
        }
    }
    let holding_since = f.holding_since.expect("the UAV arrives at its goal");
    let made_way = made_way.expect("it makes way");
    assert!(made_way >= holding_since + 10.0 && made_way < holding_since + 15.0);
    assert!(
        farthest_aside_m >= 25.0,
        "stepped {farthest_aside_m:.1} m aside"
    );
    assert!(
        f.t > holding_since + 70.0 + YIELD_S + 30.0,
        "the run saw the return"
    );
    // Back towards its goal (the VO keeps it 18 m from the neighbour now parked there).
    let back_m = f.distance_to_goal_m();
    assert!(back_m < 10.0, "{back_m:.1} m from its goal at the end");
}

#[test]
fn a_holder_opens_the_way_for_a_stuck_neighbour_beside_it_and_comes_back() {
    // 24 m from the goal, 300 m from its own waypoint, stuck for 60 s after the UAV arrived.
    let beside = [40.0, 24.0];
    let mut f = Flight::new();
    let mut made_way = None;
    let mut farthest_aside_m = 0.0_f64;
    while f.t < 300.0 {
        let shown_up = f.holding_since.is_some_and(|h| f.t >= h + 10.0);
        let stuck = f.holding_since.is_some_and(|h| f.t < h + 70.0);
        let heard = shown_up.then(|| match stuck {
            true => neighbour(f.t, beside, 300.0, status::STUCK),
            false => neighbour(f.t, beside, 300.0, 0),
        });
        if shown_up && stuck {
            farthest_aside_m = farthest_aside_m.max(f.distance_to_goal_m());
        }
        let (_, events) = f.step(heard);
        if made_way_for_9(&events) {
            made_way.get_or_insert(f.t);
        }
    }
    let holding_since = f.holding_since.expect("the UAV arrives at its goal");
    let made_way = made_way.expect("it makes way for the stuck neighbour");
    assert!(made_way < holding_since + 15.0);
    // A step of 30 m further from the neighbour than it was (24 m): 30 m from its goal.
    assert!(
        (25.0..=35.0).contains(&farthest_aside_m),
        "stepped {farthest_aside_m:.1} m aside"
    );
    let back_m = f.distance_to_goal_m();
    assert!(back_m < 5.0, "{back_m:.1} m from its goal at the end");
}

#[test]
fn a_uav_whose_goal_is_blocked_says_it_is_stuck_until_it_gets_closer() {
    // A neighbour parked 6 m beyond the goal: the VO keeps the UAV 18 m from it, 12 m short.
    // After 150 s the neighbour has gone on (heard 500 m away).
    let parked = [46.0, 0.0];
    let mut f = Flight::new();
    let mut stuck_from = None;
    let mut stuck_until = None;
    while f.t < 260.0 {
        let at = if f.t < 150.0 { parked } else { [500.0, 500.0] };
        let (sent, _) = f.step(Some(neighbour(f.t, at, 0.0, status::ARRIVED)));
        for h in sent {
            let own = h.entries.iter().find(|e| e.id == ID).expect("own entry");
            match (own.status & status::STUCK != 0, stuck_from) {
                (true, None) => stuck_from = Some(f.t),
                (false, Some(_)) if stuck_until.is_none() => stuck_until = Some(f.t),
                _ => {}
            }
        }
    }
    let from = stuck_from.expect("it says it is stuck");
    let until = stuck_until.expect("and stops saying so");
    assert!(
        from > STUCK_AFTER_S && from < 150.0,
        "stuck from {from:.1} s"
    );
    assert!(
        (150.0..160.0).contains(&until),
        "stuck until {until:.1} s, the way opened at 150 s"
    );
    assert!(f.holding_since.is_some(), "it reaches its goal");
}

#[test]
fn the_route_state_says_making_way_only_while_in_mission() {
    // Stuck beside the holder for the whole flight; the GCS recovers the holder while aside.
    let beside = [40.0, 24.0];
    let mut f = Flight::new();
    let making_way_for = |events: &[Event]| -> Vec<Option<u32>> {
        events
            .iter()
            .filter_map(|e| match e {
                Event::Decision { record, .. } => record.route.as_ref().map(|r| r.making_way_for),
                _ => None,
            })
            .collect()
    };
    let (mut in_mission, mut in_recover) = (Vec::new(), Vec::new());
    let mut recovered = false;
    while f.t < 200.0 {
        let shown_up = f.holding_since.is_some_and(|h| f.t >= h + 10.0);
        let heard = shown_up.then(|| neighbour(f.t, beside, 300.0, status::STUCK));
        if !recovered && f.holding_since.is_some_and(|h| f.t >= h + 40.0) {
            f.send(Command::Recover);
            recovered = true;
        }
        let (_, events) = f.step(heard);
        match f.uav.mode() {
            UavMode::Mission => in_mission.extend(making_way_for(&events)),
            UavMode::Recover => in_recover.extend(making_way_for(&events)),
            _ => {}
        }
    }
    assert!(recovered, "the UAV arrives at its goal");
    assert!(in_mission.contains(&Some(9)), "it makes way in Mission");
    assert!(
        !in_recover.is_empty(),
        "decisions in Recover carry route state"
    );
    assert!(in_recover.iter().all(Option::is_none), "{in_recover:?}");
}
