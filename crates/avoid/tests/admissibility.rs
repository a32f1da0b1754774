//! The headline property of the issue, checked against the independent `oracle`: the command is
//! finite and within the limits; without a fallback it lies outside every active velocity
//! obstacle; with one, a dense grid over the reachable set agrees that nothing was admissible.

mod oracle;

use std::cell::RefCell;

use avoid::{
    Agent, DVec2, DVec3, DecisionMode, Fallback, Neighbour, ObstacleShape, Obstacles, Params,
    Variant, decide,
};
use oracle::{Oracle, reachable_grid};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};

/// Grid points a reported fallback must not leave clearly admissible (m/s from every region).
const CLEAR: f64 = 1e-3;
/// How far the command may sit inside a region it must respect (boundary points, rounding).
const TOL: f64 = 1e-6;
/// Grid resolution per axis over the reachable set's bounding box.
const GRID: usize = 161;
const CASES: u32 = 256;

#[derive(Clone, Debug)]
struct Case {
    own_v: DVec2,
    own_priority: u8,
    own_radius: f64,
    desired: DVec2,
    /// Position, velocity, priority, radius, age of the report (s).
    others: Vec<(DVec2, DVec2, u8, f64, f64)>,
    variant: Variant,
    accel: f64,
    pass_on_right: bool,
    shapes: Vec<ObstacleShape>,
}

fn vel() -> impl Strategy<Value = DVec2> {
    (-6.0f64..6.0, -6.0f64..6.0).prop_map(|(x, y)| DVec2::new(x, y))
}

fn pos(r: f64) -> impl Strategy<Value = DVec2> {
    (-r..r, -r..r).prop_map(|(x, y)| DVec2::new(x, y))
}

fn circle() -> impl Strategy<Value = ObstacleShape> {
    (pos(90.0), 2.0f64..30.0)
        .prop_map(|(center, radius_m)| ObstacleShape::Circle { center, radius_m })
}

/// A simple star-shaped polygon (often non-convex) somewhere around the UAV.
fn polygon() -> impl Strategy<Value = ObstacleShape> {
    (
        pos(80.0),
        prop::collection::vec((0.3f64..1.0, 4.0f64..25.0), 4..9),
    )
        .prop_map(|(at, rays)| {
            let total: f64 = rays.iter().map(|r| r.0).sum();
            let mut a = 0.0;
            let vertices = rays
                .iter()
                .map(|&(gap, r)| {
                    a += gap / total * std::f64::consts::TAU * 0.999;
                    at + DVec2::from_angle(a) * r
                })
                .collect();
            ObstacleShape::Polygon { vertices }
        })
}

fn case() -> impl Strategy<Value = Case> {
    (
        (vel(), 1u8..=3, 3.0f64..12.0, vel()),
        prop::collection::vec(
            (
                pos(90.0),
                vel(),
                1u8..=3,
                3.0f64..12.0,
                prop_oneof![Just(0.0), 0.0f64..3.0],
            ),
            0..10,
        ),
        prop_oneof![Just(Variant::Vo), Just(Variant::Rvo)],
        prop_oneof![Just(2.0), Just(f64::INFINITY)],
        prop::bool::weighted(0.8),
        prop::collection::vec(circle(), 0..=2),
        prop::option::weighted(0.3, polygon()),
    )
        .prop_map(
            |(
                (own_v, own_priority, own_radius, desired),
                others,
                variant,
                accel,
                pass_on_right,
                c,
                poly,
            )| {
                Case {
                    own_v,
                    own_priority,
                    own_radius,
                    desired,
                    others,
                    variant,
                    accel,
                    pass_on_right,
                    shapes: c.into_iter().chain(poly).collect(),
                }
            },
        )
        .prop_filter("valid obstacles", |c| {
            Obstacles::new(&c.shapes, &Params::default()).is_ok()
        })
}

#[derive(Debug, Default)]
struct Stats {
    cases: u32,
    constrained: u32,
    fallbacks: u32,
    with_obstacles: u32,
}

fn check(c: &Case, stats: &RefCell<Stats>) -> Result<(), TestCaseError> {
    let p = Params {
        variant: c.variant,
        max_accel_mps2: c.accel,
        pass_on_right: c.pass_on_right,
        ..Params::default()
    };
    let obs = Obstacles::new(&c.shapes, &p).expect("filtered");
    let own = Agent {
        id: 1,
        position: DVec3::new(0.0, 0.0, 50.0),
        velocity: c.own_v.extend(0.0),
        priority: c.own_priority,
        radius_m: c.own_radius,
    };
    let nbs: Vec<Neighbour> = (c.others.iter().enumerate())
        .map(|(i, &(q, w, priority, radius_m, age_s))| Neighbour {
            id: i as u32 + 2,
            position: q.extend(50.0),
            velocity: w.extend(0.0),
            priority,
            age_s,
            radius_m,
        })
        .collect();
    let d = decide(&p, &own, c.desired.extend(0.0), &nbs, &obs);
    let v = d.chosen.truncate();
    prop_assert!(d.chosen.is_finite() && d.cost.is_finite());
    prop_assert!(v.length() <= p.max_speed_mps + 1e-9);

    let oracle = Oracle::new(&p, &own, c.desired, &nbs, &c.shapes, &obs);
    let centre = c.own_v.clamp_length_max(p.max_speed_mps);
    let dv = p.max_accel_mps2 * p.command_period_s;
    let nothing_clear = |relaxed: bool| -> Result<(), TestCaseError> {
        for g in reachable_grid(p.max_speed_mps, centre, dv, GRID) {
            prop_assert!(
                !oracle.clearly_admissible(g, relaxed, CLEAR),
                "{:?} reported, but {g} is admissible: {d:?}",
                d.fallback
            );
        }
        Ok(())
    };
    let respects = |relaxed: bool| -> Result<(), TestCaseError> {
        if let Some(e) = oracle.violated(v, relaxed, TOL) {
            return Err(TestCaseError::fail(format!(
                "{v} violates {}: {d:?}",
                e.what
            )));
        }
        Ok(())
    };
    {
        let mut s = stats.borrow_mut();
        s.cases += 1;
        s.with_obstacles += u32::from(!c.shapes.is_empty());
        s.constrained += u32::from(d.mode != DecisionMode::Free && d.fallback.is_none());
        s.fallbacks += u32::from(d.fallback.is_some());
    }
    match d.fallback {
        None => {
            if dv.is_finite() {
                prop_assert!(v.distance(centre) <= dv + 1e-9);
            }
            respects(false)?;
        }
        Some(Fallback::AccelerationLimitExceeded { excess_mps }) => {
            // Admissible, only out of reach; and nothing within reach was admissible.
            respects(false)?;
            prop_assert!((v.distance(centre) - dv - excess_mps).abs() < 1e-9);
            nothing_clear(false)?;
        }
        Some(Fallback::SideRuleRelaxed) => {
            respects(true)?;
            nothing_clear(false)?;
        }
        Some(Fallback::LongestTimeToCollision { .. }) => nothing_clear(true)?,
        Some(Fallback::InvalidOwnState) => prop_assert!(false, "valid own state: {d:?}"),
    }
    // Self-explanatory JSON that reads back (floats compared through their text).
    let json = serde_json::to_string(&d).unwrap();
    let back: avoid::Decision = serde_json::from_str(&json).unwrap();
    prop_assert_eq!(back.mode, d.mode);
    prop_assert_eq!(back.constraints.len(), d.constraints.len());
    prop_assert!((back.chosen - d.chosen).length() < 1e-9);
    Ok(())
}

#[test]
fn chosen_is_admissible_and_within_limits() {
    let mut runner = TestRunner::new(Config {
        cases: CASES,
        source_file: Some(file!()),
        ..Config::default()
    });
    let stats = RefCell::new(Stats::default());
    runner.run(&case(), |c| check(&c, &stats)).unwrap();
    let s = stats.into_inner();
    eprintln!("{s:?}");
    // The main check (no fallback) must be the common case, and must often bite.
    assert!(2 * s.fallbacks < s.cases, "{s:?}");
    assert!(4 * s.constrained > s.cases, "{s:?}");
    assert!(2 * s.with_obstacles > s.cases, "{s:?}");
}
