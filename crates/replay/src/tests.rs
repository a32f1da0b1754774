//! Unit tests of the diagnosis on small synthetic recordings: two UAVs meeting head-on at
//! t = 10 s, with whatever knowledge, links and decisions each test gives them.

use avoid::{
    Constraint, ConstraintKind, DVec3, Decision, DecisionMode, Fallback, Side, Source, Variant,
};
use proto::air_to_recorder::{AirReport, DropReason, Outcome};
use proto::plant_to_uav::StateSample;
use proto::uav_to_uav::{Entry, Heartbeat, UavMode};
use record::RecordedMessage;
use serde::Serialize;

use super::diagnose::{Diagnosis, EncounterKind, Options, diagnose};
use super::evidence::{Evidence, Unconsidered};

const SCENARIO: &str = r#"
name = "unit"
description = "two UAVs"
duration_s = 30.0
[params]
safe_distance_m = 15.0
heartbeat_hz = 1.0
[gcs]
launch_at_s = 0.0
start_mission = "at_altitude"
[[uav]]
id = 1
start = [-50.0, 0.0]
route = [[50.0, 0.0]]
mode = "goto"
[[uav]]
id = 2
start = [50.0, 3.0]
route = [[-50.0, 3.0]]
mode = "goto"
"#;

/// What the synthetic run contains.
#[derive(Clone, Copy)]
struct Run {
    /// B's y offset: positive passes port to port (on the right), negative on the left.
    b_y: f64,
    /// Heartbeats are delivered (otherwise dropped for B's outage).
    link: bool,
    /// Side of the decisions' constraint from the other; `None`: no constraint.
    side: Option<Side>,
    /// Kind of that constraint.
    kind: ConstraintKind,
    /// Decisions have no admissible velocity.
    stuck: bool,
    /// UAV 1 stops sending at this time.
    silent_from: f64,
}

const GOOD: Run = Run {
    b_y: 3.0,
    link: true,
    side: Some(Side::Right),
    kind: ConstraintKind::ConeRightOnly,
    stuck: false,
    silent_from: 99.0,
};

/// A recorded JSON message on `topic` at sim time `t`.
pub(super) fn msg<T: Serialize>(topic: &str, t: f64, v: &T) -> RecordedMessage {
    RecordedMessage {
        topic: topic.into(),
        log_time_ns: (t * 1e9).round() as u64,
        encoding: "json".into(),
        schema_name: None,
        sequence: 0,
        data: serde_json::to_vec(v).unwrap(),
    }
}

fn state(id: u32, t: f64, run: &Run) -> StateSample {
    let (x, vx, y) = if id == 1 {
        (-50.0 + 5.0 * t, 5.0, 0.0)
    } else {
        (50.0 - 5.0 * t, -5.0, run.b_y)
    };
    StateSample {
        t_s: t,
        position: [x, y, 10.0],
        velocity: [vx, 0.0, 0.0],
    }
}

fn entry(s: &StateSample, id: u32) -> Entry {
    Entry {
        id,
        valency: 1,
        total_known: 2,
        position: s.position,
        velocity: s.velocity,
        gps_time_s: s.t_s,
        mode: UavMode::Mission,
        replacement_id: 0,
        target_id: 0,
        want_target_id: 0,
        cost: 0.0,
        status: 0,
        priority: 2,
    }
}

fn decision(other: u32, run: &Run) -> Decision {
    let constraints = run
        .side
        .map(|side| Constraint {
            source: Source::Neighbour {
                id: other,
                priority: 2,
                effort: 1.0,
            },
            kind: run.kind,
            distance_m: 20.0,
            time_to_collision_desired_s: Some(1.0),
            time_to_collision_chosen_s: None,
            side: Some(side),
            blocked_desired: true,
            binding: true,
            violated: false,
        })
        .into_iter()
        .collect();
    Decision {
        mode: if run.stuck {
            DecisionMode::NoAdmissibleVelocity
        } else {
            DecisionMode::Avoiding
        },
        desired: DVec3::new(5.0, 0.0, 0.0),
        chosen: DVec3::new(5.0, 0.0, 0.0),
        cost: 0.0,
        candidates_tried: 10,
        constraints,
        fallback: run.stuck.then_some(Fallback::LongestTimeToCollision {
            time_to_collision_s: Some(0.5),
        }),
        neighbours_in_range: u32::from(run.link),
        neighbours_ignored: 0,
        intruders: 0,
        obstacles_in_range: 0,
        variant: Variant::Vo,
    }
}

fn recording(run: Run) -> Vec<RecordedMessage> {
    let mut out = Vec::new();
    for k in 0..=200 {
        let t = f64::from(k) * 0.1;
        let (s1, s2) = (state(1, t, &run), state(2, t, &run));
        out.push(msg("/plant/1/state", t, &s1));
        out.push(msg("/plant/2/state", t, &s2));
        if k % 10 == 0 {
            let seq = k as u64 / 10;
            for (me, other, sm, so) in [(1, 2, &s1, &s2), (2, 1, &s2, &s1)] {
                if me == 1 && t >= run.silent_from {
                    continue;
                }
                let mut entries = vec![entry(sm, me)];
                if run.link {
                    entries.push(entry(so, other));
                }
                out.push(msg(
                    &format!("/uav/{me}/heartbeat"),
                    t,
                    &Heartbeat { entries },
                ));
                out.push(msg(&format!("/uav/{me}/status"), t, &serde_json::json!({})));
                let outcome = if run.link {
                    Outcome::Delivered { latency_ms: 10.0 }
                } else {
                    Outcome::Dropped(if me == 2 {
                        DropReason::SenderOutage
                    } else {
                        DropReason::ReceiverOutage
                    })
                };
                out.push(msg(
                    "/air/delivery",
                    t,
                    &AirReport {
                        t_s: t,
                        from: me,
                        to: other,
                        seq,
                        outcome,
                    },
                ));
            }
        }
        if k % 25 == 0 {
            out.push(msg("/uav/1/decision", t, &decision(2, &run)));
            out.push(msg("/uav/2/decision", t, &decision(1, &run)));
        }
    }
    out
}

fn run_diagnosis(run: Run) -> Diagnosis {
    let scenario = scenario::parse("unit", SCENARIO).unwrap();
    diagnose(&recording(run), &scenario, None, &Options::default())
}

fn kinds(d: &Diagnosis, uav: u32) -> Vec<&'static str> {
    d.encounters[0]
        .causes
        .iter()
        .filter(|c| c.uav == uav)
        .map(|c| match c.evidence {
            Evidence::StaleHeartbeat { .. } => "stale",
            Evidence::NeverHeard { .. } => "never_heard",
            Evidence::DroppedLink { .. } => "dropped",
            Evidence::NotConsidered { .. } => "not_considered",
            Evidence::NoAdmissibleVelocity { .. } => "no_admissible",
            Evidence::WrongSide { .. } => "wrong_side",
            Evidence::WentSilent { .. } => "silent",
            Evidence::Unexplained => "unexplained",
            Evidence::Nominal => "nominal",
        })
        .collect()
}

#[test]
fn a_violation_with_fresh_knowledge_and_a_right_pass_is_unexplained() {
    let d = run_diagnosis(GOOD);
    assert_eq!(d.violations, 1);
    let e = &d.encounters[0];
    assert_eq!(e.kind, EncounterKind::Violation);
    assert_eq!(e.pair, (1, 2));
    assert!((e.t_min_s - 10.0).abs() < 1e-9 && (e.min_distance_m - 3.0).abs() < 1e-9);
    assert_eq!(kinds(&d, 1), ["unexplained"]);
    assert!(
        e.causes[0]
            .text
            .starts_with("nothing in the recording explains it")
    );
}

#[test]
fn a_pass_on_the_left_is_a_wrong_side_pass() {
    let d = run_diagnosis(Run {
        b_y: -3.0,
        side: Some(Side::Left),
        ..GOOD
    });
    assert_eq!(kinds(&d, 1), ["wrong_side"]);
    let Evidence::WrongSide {
        cross,
        left_decisions,
        ..
    } = &d.encounters[0].causes[0].evidence
    else {
        panic!("not a wrong side: {:?}", d.encounters[0].causes)
    };
    assert!(cross.unwrap() < 0.0);
    assert!(*left_decisions > 0);
    assert!(!d.encounters[0].causes[0].text.contains("exception"));
}

#[test]
fn a_left_pass_kept_by_the_rules_exception_says_so() {
    let d = run_diagnosis(Run {
        b_y: -3.0,
        side: Some(Side::Left),
        kind: ConstraintKind::ConeLeftKept,
        ..GOOD
    });
    assert_eq!(kinds(&d, 1), ["wrong_side"]);
    let cause = &d.encounters[0].causes[0];
    let Evidence::WrongSide { left_kept, .. } = &cause.evidence else {
        panic!("not a wrong side: {:?}", d.encounters[0].causes)
    };
    assert!(*left_kept > 0);
    assert!(
        cause.text.contains("the rule's exception"),
        "{}",
        cause.text
    );
}

#[test]
fn a_cut_link_shows_drops_stale_knowledge_and_an_unseen_neighbour() {
    let d = run_diagnosis(Run {
        link: false,
        side: None,
        ..GOOD
    });
    assert_eq!(kinds(&d, 1), ["dropped", "never_heard", "not_considered"]);
    let c = &d.encounters[0].causes;
    let Evidence::DroppedLink {
        dropped, delivered, ..
    } = &c[0].evidence
    else {
        panic!("{c:?}")
    };
    assert_eq!(*delivered, 0);
    // The violation starts at 8.6 s: the copies of 0 s … 8 s.
    assert_eq!(dropped.get("SenderOutage"), Some(&9));
    assert!(matches!(
        c[2].evidence,
        Evidence::NotConsidered {
            why: Unconsidered::Unknown,
            ..
        }
    ));
    assert!(kinds(&d, 2).contains(&"dropped"));
}

#[test]
fn fallbacks_and_silence_are_reported_with_their_times() {
    let d = run_diagnosis(Run {
        stuck: true,
        silent_from: 5.0,
        ..GOOD
    });
    let k = kinds(&d, 1);
    assert!(
        k.contains(&"silent") && k.contains(&"no_admissible"),
        "{k:?}"
    );
    let c = &d.encounters[0].causes;
    let silent = c
        .iter()
        .find(|c| matches!(c.evidence, Evidence::WentSilent { .. }))
        .unwrap();
    assert_eq!(
        silent.evidence,
        Evidence::WentSilent {
            last_heard_s: 4.0,
            end_s: 20.0
        }
    );
    let stuck = c
        .iter()
        .find(|c| c.uav == 1 && matches!(c.evidence, Evidence::NoAdmissibleVelocity { .. }))
        .unwrap();
    let Evidence::NoAdmissibleVelocity {
        since_s, fallbacks, ..
    } = &stuck.evidence
    else {
        unreachable!()
    };
    assert!(*since_s < d.encounters[0].t_start_s);
    assert!(fallbacks.contains_key("longest_time_to_collision"));
}

#[test]
fn without_a_violation_the_closest_approaches_are_listed() {
    // 40 m sideways: never closer than the safe distance.
    let d = run_diagnosis(Run { b_y: 40.0, ..GOOD });
    assert_eq!(d.violations, 0);
    assert_eq!(d.encounters.len(), 1, "one pair, one approach");
    let e = &d.encounters[0];
    assert_eq!(e.kind, EncounterKind::ClosestApproach);
    assert!((e.min_distance_m - 40.0).abs() < 1e-9 && (e.t_min_s - 10.0).abs() < 1e-9);
    assert_eq!(kinds(&d, 1), ["nominal"]);
}

#[test]
fn a_stuck_uav_is_named_with_where_and_what_held_it_when_missions_do_not_finish() {
    let mut messages = recording(GOOD);
    // UAV 1 says stuck from 5 s to 15 s; UAV 2 holds at its goal.
    for m in messages.iter_mut() {
        let t = m.log_time_ns as f64 * 1e-9;
        if m.topic == "/uav/1/decision" {
            let mut d: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
            d["route"] = serde_json::json!({
                "waypoint": [50.0, 0.0], "remaining_m": 40.0, "stalled_s": 0.0,
                "stuck": (5.0..15.0).contains(&t),
            });
            m.data = serde_json::to_vec(&d).unwrap();
        }
        if m.topic == "/uav/2/heartbeat" {
            let mut h: Heartbeat = serde_json::from_slice(&m.data).unwrap();
            h.entries[0].status = proto::uav_to_uav::status::ARRIVED;
            m.data = serde_json::to_vec(&h).unwrap();
        }
    }
    let scenario = scenario::parse("unit", SCENARIO).unwrap();
    let d = diagnose(&messages, &scenario, None, &Options::default());
    let u = d.unfinished.as_ref().expect("the missions did not finish");
    assert_eq!(u.uavs.len(), 2, "{u:?}");
    assert!(u.routes_recorded);
    assert_eq!(u.stuck.len(), 1, "{u:?}");
    let spell = &u.stuck[0];
    assert_eq!(spell.uav, 1);
    assert!((spell.from_s - 5.0).abs() < 1e-6 && (spell.to_s - 15.0).abs() < 1e-6);
    assert!(!spell.open_at_end);
    assert_eq!(spell.at, Some([-25.0, 0.0]));
    let held = &spell.held_by[0];
    assert_eq!(
        (held.by, held.decisions),
        (
            super::unfinished::HeldBy::Neighbour {
                id: 2,
                holding: true
            },
            5
        )
    );
    let text = super::print::render(&d);
    assert!(
        text.contains("stuck: 1 made no progress to its goal from 5.0 s until 15.0 s")
            && text.contains("UAV 2 (holding at its goal) in 5 decisions"),
        "{text}"
    );

    // A recording without the route layer's state says it cannot tell.
    let d = run_diagnosis(GOOD);
    let u = d.unfinished.as_ref().expect("the missions did not finish");
    assert!(!u.routes_recorded && u.stuck.is_empty());
    assert!(super::print::render(&d).contains("who was stuck cannot be told"));
}
