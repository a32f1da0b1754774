//! Unit tests of the obstacle diagnosis on small synthetic recordings: one UAV flying east along
//! y = 0 at 5 m/s past a 10 m circle centred 20 m north of its track (10 m of clearance at
//! x = 0, t = 10 s; 15 m are required), with whatever decisions each test gives it.

use avoid::{Constraint, ConstraintKind, DVec3, Decision, DecisionMode, Fallback, Source, Variant};
use proto::plant_to_uav::StateSample;

use super::diagnose::{Diagnosis, Options, diagnose};
use super::obstacles::ObstacleEvidence;
use super::tests::msg;

fn scenario(circle_y: f64, plant: &str) -> scenario::Scenario {
    let text = format!(
        r#"
name = "unit-obstacle"
description = "one UAV past a circle"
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
[[obstacle]]
kind = "circle"
center = [0.0, {circle_y:.1}]
radius_m = 10.0
{plant}
"#
    );
    scenario::parse("unit-obstacle", &text).unwrap()
}

/// The decisions of a synthetic run.
#[derive(Clone, Copy)]
struct Decisions {
    /// Decisions from this time on have a constraint from the obstacle.
    constrained_from_s: f64,
    /// That constraint is broken by the chosen velocity (in a fallback).
    broken: bool,
    /// The chosen velocity's offset from the flown one (m/s, north).
    commanded_north_mps: f64,
    /// That offset changes sign from one decision to the next (a manoeuvre, not a drift).
    alternating: bool,
    /// Decisions are recorded at all.
    recorded: bool,
}

const SEEN: Decisions = Decisions {
    constrained_from_s: 0.0,
    broken: false,
    commanded_north_mps: 0.0,
    alternating: false,
    recorded: true,
};

fn decision(t: f64, k: u32, run: &Decisions) -> Decision {
    let sign = if run.alternating && (k / 25) % 2 == 1 {
        -1.0
    } else {
        1.0
    };
    let constraints = (t >= run.constrained_from_s)
        .then_some(Constraint {
            source: Source::Obstacle {
                index: 0,
                piece: None,
            },
            kind: ConstraintKind::Circle,
            distance_m: 12.0,
            time_to_collision_desired_s: Some(2.0),
            time_to_collision_chosen_s: None,
            side: None,
            blocked_desired: true,
            binding: !run.broken,
            violated: run.broken,
        })
        .into_iter()
        .collect();
    Decision {
        mode: if run.broken {
            DecisionMode::NoAdmissibleVelocity
        } else {
            DecisionMode::Avoiding
        },
        desired: DVec3::new(5.0, 0.0, 0.0),
        chosen: DVec3::new(5.0, sign * run.commanded_north_mps, 0.0),
        cost: 0.0,
        candidates_tried: 10,
        constraints,
        fallback: run.broken.then_some(Fallback::LongestTimeToCollision {
            time_to_collision_s: Some(0.5),
        }),
        neighbours_in_range: 0,
        neighbours_ignored: 0,
        intruders: 0,
        obstacles_in_range: u32::from(t >= run.constrained_from_s),
        variant: Variant::Vo,
    }
}

fn diagnosis(circle_y: f64, plant: &str, run: Decisions) -> Diagnosis {
    diagnosis_with(circle_y, plant, run, &Options::default())
}

fn diagnosis_with(circle_y: f64, plant: &str, run: Decisions, options: &Options) -> Diagnosis {
    let mut messages = Vec::new();
    for k in 0..=200 {
        let t = f64::from(k) * 0.1;
        let s = StateSample {
            t_s: t,
            position: [-50.0 + 5.0 * t, 0.0, 10.0],
            velocity: [5.0, 0.0, 0.0],
        };
        messages.push(msg("/plant/1/state", t, &s));
        if k % 10 == 0 {
            messages.push(msg("/uav/1/status", t, &serde_json::json!({})));
        }
        if k % 25 == 0 && run.recorded {
            messages.push(msg("/uav/1/decision", t, &decision(t, k, &run)));
        }
    }
    diagnose(&messages, &scenario(circle_y, plant), None, options)
}

fn kinds(d: &Diagnosis) -> Vec<&'static str> {
    d.obstacle_violations[0]
        .causes
        .iter()
        .map(|c| match c.evidence {
            ObstacleEvidence::NotConsidered { .. } => "not_considered",
            ObstacleEvidence::SeenLate { .. } => "seen_late",
            ObstacleEvidence::NoAdmissibleVelocity { .. } => "no_admissible",
            ObstacleEvidence::ConstraintBroken { .. } => "broken",
            ObstacleEvidence::OffCommand { .. } => "off_command",
            ObstacleEvidence::NoDecisions { .. } => "no_decisions",
            ObstacleEvidence::Unexplained => "unexplained",
        })
        .collect()
}

#[test]
fn a_pass_clear_of_the_obstacle_is_clean() {
    let d = diagnosis(40.0, "", SEEN);
    assert!(
        d.obstacle_violations.is_empty(),
        "{:?}",
        d.obstacle_violations
    );
    assert!(d.clean());
    assert!(!super::print::render(&d).contains("OBSTACLE"));
}

#[test]
fn an_obstacle_violation_is_listed_and_makes_the_run_unclean() {
    let d = diagnosis(20.0, "", SEEN);
    assert_eq!(d.violations, 0, "no pair at all");
    assert!(!d.clean(), "an obstacle violation alone fails the replay");
    let o = &d.obstacle_violations[0];
    assert_eq!((o.encounter.uav, o.encounter.obstacle), (1, 0));
    assert!((o.encounter.t_min_s - 10.0).abs() < 1e-9, "{o:?}");
    assert!((o.encounter.min_clearance_m - 10.0).abs() < 1e-9, "{o:?}");
    // Seen all along, never broken, flown as commanded: nothing explains it.
    assert_eq!(kinds(&d), ["unexplained"]);
    let text = super::print::render(&d);
    assert!(
        text.contains("violations: 0 (separation), 1 (obstacle)"),
        "{text}"
    );
    assert!(
        text.contains("OBSTACLE VIOLATION 1 – obstacle 0:")
            && text.contains("least clearance 10.0 m at 10.0 s"),
        "{text}"
    );
}

#[test]
fn an_obstacle_never_in_the_decisions_is_not_considered() {
    let d = diagnosis(
        20.0,
        "",
        Decisions {
            constrained_from_s: 99.0,
            ..SEEN
        },
    );
    assert_eq!(kinds(&d), ["not_considered"]);
    assert!(
        d.obstacle_violations[0].causes[0]
            .text
            .contains("had a constraint from obstacle 0 (at most 0 obstacles in range)")
    );
}

#[test]
fn an_obstacle_taken_in_only_when_too_close_is_seen_late() {
    // Decisions come every 2.5 s. At 7.5 s the UAV is at x = -12.5: 13.6 m from the circle,
    // and keeping clear needs the 15 m plus 6.25 m of braking from 5 m/s at 2 m/s².
    let d = diagnosis(
        20.0,
        "",
        Decisions {
            constrained_from_s: 7.5,
            ..SEEN
        },
    );
    assert_eq!(kinds(&d), ["seen_late"]);
    let ObstacleEvidence::SeenLate {
        first_s,
        clearance_m,
        needed_m,
        ..
    } = d.obstacle_violations[0].causes[0].evidence
    else {
        unreachable!()
    };
    assert!((first_s - 7.5).abs() < 1e-9);
    assert!((clearance_m - (556.25_f64.sqrt() - 10.0)).abs() < 1e-6);
    assert!((needed_m - 21.25).abs() < 1e-9);
}

#[test]
fn a_fallback_into_the_cone_is_a_broken_constraint() {
    let d = diagnosis(
        20.0,
        "",
        Decisions {
            broken: true,
            ..SEEN
        },
    );
    assert_eq!(kinds(&d), ["no_admissible", "broken"]);
    assert!(
        d.obstacle_violations[0].causes[1]
            .text
            .contains("longest_time_to_collision")
    );
}

#[test]
fn flying_off_the_commands_in_wind_quotes_the_plant() {
    // It commanded 2 m/s away from the circle and flew straight on.
    let d = diagnosis(
        20.0,
        "[plant]\nwind_mps = [0.0, 2.0, 0.0]",
        Decisions {
            commanded_north_mps: -2.0,
            ..SEEN
        },
    );
    assert_eq!(kinds(&d), ["off_command"]);
    let text = &d.obstacle_violations[0].causes[0].text;
    assert!(text.contains("(0.00, 2.00) m/s off"), "{text}");
    assert!(text.contains("wind_mps = [0.00, 2.00, 0.00]"), "{text}");
}

#[test]
fn a_manoeuvre_is_not_flying_off_the_commands() {
    // Commands 2 m/s either side of the flown track in turn: no drift on average.
    let d = diagnosis(
        20.0,
        "",
        Decisions {
            commanded_north_mps: 2.0,
            alternating: true,
            ..SEEN
        },
    );
    assert_eq!(kinds(&d), ["unexplained"]);
}

#[test]
fn without_decisions_in_the_window_nothing_is_claimed_about_them() {
    let d = diagnosis(
        20.0,
        "",
        Decisions {
            recorded: false,
            ..SEEN
        },
    );
    assert_eq!(kinds(&d), ["no_decisions"]);
}

#[test]
fn a_pair_filter_keeps_only_its_uavs_obstacle_violations_but_the_verdict_counts_all() {
    let only = |pair| Options {
        pair: Some(pair),
        ..Options::default()
    };
    let other = diagnosis_with(20.0, "", SEEN, &only((2, 3)));
    assert!(other.obstacle_violations.is_empty());
    assert!(!other.clean(), "the run still has an obstacle violation");
    assert!(super::print::render(&other).contains("1 (obstacle)"));
    let mine = diagnosis_with(20.0, "", SEEN, &only((1, 3)));
    assert_eq!(mine.obstacle_violations.len(), 1);
    assert!(super::print::render(&mine).contains("no pair encounter to explain"));
}
