//! Unit and property tests of the decision and of the obstacle preprocessing.

use avoid::{
    Agent, ConstraintKind, DVec2, DVec3, DecisionMode, Neighbour, ObstacleError, ObstacleShape,
    Obstacles, Params, ParamsError, Source, Variant, braking_safe_distance, centroid,
    convex_decomposition, decide, is_convex, remark3_safe_distance, signed_area,
};
use geo::{Area, BooleanOps, Centroid, LineString, MultiPolygon, Polygon};
use proptest::prelude::*;

/// Half the default safe distance: two UAVs keep the paper's 15 m.
const RADIUS_M: f64 = 7.5;

fn agent(id: u32, x: f64, y: f64, vx: f64, vy: f64) -> Agent {
    Agent {
        id,
        position: DVec3::new(x, y, 50.0),
        velocity: DVec3::new(vx, vy, 0.0),
        priority: 1,
        radius_m: RADIUS_M,
    }
}

fn nb(id: u32, x: f64, y: f64, vx: f64, vy: f64) -> Neighbour {
    Neighbour {
        id,
        position: DVec3::new(x, y, 50.0),
        velocity: DVec3::new(vx, vy, 0.0),
        priority: 1,
        age_s: 0.0,
        radius_m: RADIUS_M,
    }
}

/// Time until the ray `w t` from the origin comes within `r` of `d` (independent of the crate).
fn hits(d: DVec2, w: DVec2, r: f64) -> bool {
    let a = w.length_squared();
    let b = w.dot(d);
    let c = d.length_squared() - r * r;
    b > 0.0 && a > 0.0 && b * b - a * c > 0.0
}

#[test]
fn head_on_both_turn_right() {
    // Unlimited acceleration: with 2 m/s² the turn needed at 60 m is beyond one period's reach
    // (that case is `head_on_with_acceleration_limit`).
    let p = Params {
        max_accel_mps2: f64::INFINITY,
        ..Params::default()
    };
    let a = agent(1, 0.0, 0.0, 5.0, 0.0);
    let b = agent(2, 60.0, 0.0, -5.0, 0.0);
    let nb_of = |x: &Agent| Neighbour {
        id: x.id,
        position: x.position,
        velocity: x.velocity,
        priority: 1,
        age_s: 0.0,
        radius_m: x.radius_m,
    };
    let da = decide(
        &p,
        &a,
        DVec3::new(5.0, 0.0, 0.0),
        &[nb_of(&b)],
        &Obstacles::empty(),
    );
    let db = decide(
        &p,
        &b,
        DVec3::new(-5.0, 0.0, 0.0),
        &[nb_of(&a)],
        &Obstacles::empty(),
    );
    assert_eq!(da.mode, DecisionMode::Avoiding);
    assert_eq!(db.mode, DecisionMode::Avoiding);
    assert!(da.chosen.y < 0.0, "A flies east, right is south: {da:?}");
    assert!(db.chosen.y > 0.0, "B flies west, right is north: {db:?}");
    assert_eq!(da.constraints[0].kind, ConstraintKind::ConeRightOnly);
    assert_eq!(da.constraints[0].side, Some(avoid::Side::Right));
}

#[test]
fn head_on_with_acceleration_limit() {
    let p = Params::default();
    let a = agent(1, 0.0, 0.0, 5.0, 0.0);
    let d = decide(
        &p,
        &a,
        DVec3::new(5.0, 0.0, 0.0),
        &[nb(2, 60.0, 0.0, -5.0, 0.0)],
        &Obstacles::empty(),
    );
    assert_eq!(d.mode, DecisionMode::NoAdmissibleVelocity);
    assert!(matches!(
        d.fallback,
        Some(avoid::Fallback::AccelerationLimitExceeded { .. })
    ));
    assert!(d.chosen.y < 0.0, "still turns right: {d:?}");
    // Far enough away the turn fits in one period's reach.
    let d = decide(
        &p,
        &a,
        DVec3::new(5.0, 0.0, 0.0),
        &[nb(2, 74.0, 0.5, -5.0, 0.0)],
        &Obstacles::empty(),
    );
    assert!(d.chosen.y < 0.0, "{d:?}");
}

#[test]
fn vertical_command_is_decoupled_and_height_gate_applies() {
    let p = Params::default();
    let a = agent(1, 0.0, 0.0, 5.0, 0.0);
    let mut b = nb(2, 40.0, 0.0, -5.0, 0.0);
    let d = decide(&p, &a, DVec3::new(5.0, 0.0, 1.5), &[b], &Obstacles::empty());
    assert_eq!(d.chosen.z, 1.5);
    assert_eq!(d.neighbours_in_range, 1);
    // Above rang2 but within its planning margin: still considered.
    b.position.z += 12.5;
    let d = decide(&p, &a, DVec3::new(5.0, 0.0, 1.5), &[b], &Obstacles::empty());
    assert_eq!(d.neighbours_in_range, 1);
    b.position.z += 1.0;
    let d = decide(&p, &a, DVec3::new(5.0, 0.0, 1.5), &[b], &Obstacles::empty());
    assert_eq!(d.mode, DecisionMode::Free);
    assert_eq!(d.neighbours_in_range, 0);
}

#[test]
fn a_descending_neighbour_is_not_gated_out_by_its_extrapolated_height() {
    let p = Params::default();
    let a = agent(1, 0.0, 0.0, 5.0, 0.0);
    // Reported 9 m below, 2 s ago, descending at 2 m/s: extrapolated 13 m below, but the judge
    // counts the pair on its true height, which may well still be within rang2.
    let b = Neighbour {
        age_s: 2.0,
        position: DVec3::new(40.0, 0.0, 41.0),
        velocity: DVec3::new(-5.0, 0.0, -2.0),
        ..nb(2, 0.0, 0.0, 0.0, 0.0)
    };
    let d = decide(&p, &a, DVec3::new(5.0, 0.0, 0.0), &[b], &Obstacles::empty());
    assert_eq!(d.neighbours_in_range, 1);
    // Reported 14 m above and climbing: out, wherever in between it is.
    let up = Neighbour {
        position: DVec3::new(40.0, 0.0, 64.0),
        velocity: DVec3::new(-5.0, 0.0, 1.0),
        ..b
    };
    let d = decide(
        &p,
        &a,
        DVec3::new(5.0, 0.0, 0.0),
        &[up],
        &Obstacles::empty(),
    );
    assert_eq!(d.neighbours_in_range, 0);
}

#[test]
fn extrapolates_by_age() {
    let p = Params::default();
    let a = agent(1, 0.0, 0.0, 0.0, 0.0);
    // Reported 100 m away 10 s ago, flying towards us at 5 m/s: now 50 m away, in range.
    let b = Neighbour {
        age_s: 10.0,
        ..nb(2, 100.0, 0.0, -5.0, 0.0)
    };
    let d = decide(&p, &a, DVec3::ZERO, &[b], &Obstacles::empty());
    assert_eq!(d.neighbours_in_range, 1);
    let close = Neighbour { age_s: 0.0, ..b };
    assert_eq!(
        decide(&p, &a, DVec3::ZERO, &[close], &Obstacles::empty()).neighbours_in_range,
        0
    );
}

#[test]
fn intruder_makes_uav_move_apart() {
    let p = Params {
        max_accel_mps2: f64::INFINITY,
        ..Params::default()
    };
    let a = agent(1, 0.0, 0.0, 0.0, 0.0);
    let b = nb(2, 10.0, 0.0, 0.0, 0.0);
    let d = decide(&p, &a, DVec3::new(5.0, 0.0, 0.0), &[b], &Obstacles::empty());
    assert_eq!(d.mode, DecisionMode::Separating);
    assert_eq!(d.intruders, 1);
    assert!(d.chosen.x <= -p.separation_speed_mps + 1e-6, "{d:?}");
}

#[test]
fn priority_decides_the_share_of_avoidance() {
    let p = Params {
        variant: Variant::Vo,
        ..Params::default()
    };
    let mut a = agent(1, 0.0, 0.0, 5.0, 0.0);
    a.priority = 2;
    let hi = Neighbour {
        priority: 3,
        ..nb(2, 60.0, 0.0, -5.0, 0.0)
    };
    let lo = Neighbour {
        priority: 1,
        ..nb(3, 0.0, 60.0, 0.0, -5.0)
    };
    let d = decide(
        &p,
        &a,
        DVec3::new(5.0, 0.0, 0.0),
        &[hi, lo],
        &Obstacles::empty(),
    );
    let effort = |id: u32| {
        d.constraints.iter().find_map(|c| match c.source {
            Source::Neighbour { id: i, effort, .. } if i == id => Some(effort),
            _ => None,
        })
    };
    assert_eq!(effort(2), Some(1.0));
    // The low-priority neighbour does not constrain the desired velocity here, so check the
    // rule on a head-on with it instead.
    let d = decide(
        &p,
        &a,
        DVec3::new(5.0, 0.0, 0.0),
        &[Neighbour { priority: 1, ..hi }],
        &Obstacles::empty(),
    );
    assert!(matches!(d.constraints[0].source, Source::Neighbour { effort, .. } if effort == 0.5));
}

#[test]
fn static_circle_truncated_cone() {
    // A 20 s horizon: the obstacle 90 m ahead is inside it at full speed.
    let p = Params {
        obstacle_tau_s: 20.0,
        ..Params::default()
    };
    let obs = Obstacles::new(
        &[ObstacleShape::Circle {
            center: DVec2::new(120.0, 0.0),
            radius_m: 30.0,
        }],
        &p,
    )
    .unwrap();
    let a = agent(1, 0.0, 0.0, 1.0, 0.0);
    // Slowly towards it: contact with the 48 m planning circle in 72 s > τ = 20 s: allowed.
    let d = decide(&p, &a, DVec3::new(1.0, 0.0, 0.0), &[], &obs);
    assert_eq!(d.mode, DecisionMode::Free);
    // At 5 m/s contact comes in 14.4 s: the UAV turns onto the cone's tangent.
    let a = agent(1, 0.0, 0.0, 5.0, 0.0);
    let d = decide(
        &Params {
            max_accel_mps2: f64::INFINITY,
            ..p.clone()
        },
        &a,
        DVec3::new(5.0, 0.0, 0.0),
        &[],
        &obs,
    );
    assert_eq!(d.mode, DecisionMode::Avoiding);
    let v = d.chosen.truncate();
    let t = DVec2::new(120.0, 0.0);
    assert!(
        !hits(t, v, 48.0 - 1e-6) || {
            let tc = v.dot(t) / v.length_squared();
            tc > 20.0 && (v * 20.0 - t).length() > 48.0
        }
    );
    assert!(
        (v.length() - 5.0 * (1.0 - (48.0f64 / 120.0).powi(2)).sqrt()).abs() < 1e-6,
        "projection onto the tangent: {v}"
    );
}

#[test]
fn polygon_cone_is_avoided() {
    let p = Params {
        max_accel_mps2: f64::INFINITY,
        obstacle_tau_s: 20.0,
        ..Params::default()
    };
    let square = vec![
        DVec2::new(60.0, -20.0),
        DVec2::new(100.0, -20.0),
        DVec2::new(100.0, 20.0),
        DVec2::new(60.0, 20.0),
    ];
    let obs = Obstacles::new(&[ObstacleShape::Polygon { vertices: square }], &p).unwrap();
    let a = agent(1, 0.0, 0.0, 5.0, 0.0);
    let d = decide(&p, &a, DVec3::new(5.0, 0.0, 0.0), &[], &obs);
    assert_eq!(d.mode, DecisionMode::Avoiding);
    let v = d.chosen.truncate();
    for k in 0..=200 {
        let q = v * (k as f64 * 0.1);
        assert!(
            obs.clearance(q) > p.safe_distance_m + p.margin_m - 1e-3,
            "enters at {q}"
        );
    }
    assert!(obs.clearance(DVec2::new(40.0, 0.0)) - 20.0 < 1e-9);
    assert!(obs.clearance(DVec2::new(80.0, 0.0)) < 0.0);
}

#[test]
fn obstacle_errors_are_typed() {
    let p = Params::default();
    let err = |s: ObstacleShape| Obstacles::new(&[s], &p).unwrap_err();
    let v = |pts: &[(f64, f64)]| {
        pts.iter()
            .map(|&(x, y)| DVec2::new(x, y))
            .collect::<Vec<_>>()
    };
    assert_eq!(
        err(ObstacleShape::Circle {
            center: DVec2::ZERO,
            radius_m: -1.0
        }),
        ObstacleError::NegativeRadius {
            index: 0,
            radius_m: -1.0
        }
    );
    assert_eq!(
        err(ObstacleShape::Circle {
            center: DVec2::new(f64::NAN, 0.0),
            radius_m: 1.0
        }),
        ObstacleError::NotFinite { index: 0 }
    );
    assert_eq!(
        err(ObstacleShape::Polygon {
            vertices: v(&[(0.0, 0.0), (1.0, 0.0)])
        }),
        ObstacleError::TooFewVertices { index: 0, count: 2 }
    );
    assert!(matches!(
        err(ObstacleShape::Polygon {
            vertices: v(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)])
        }),
        ObstacleError::ZeroArea { .. }
    ));
    assert!(matches!(
        err(ObstacleShape::Polygon {
            vertices: v(&[(0.0, 0.0), (1.0, 0.0), (0.0, 0.0)])
        }),
        ObstacleError::TooFewVertices { count: 2, .. }
    ));
    assert!(matches!(
        err(ObstacleShape::Polygon {
            vertices: v(&[(0.0, 0.0), (2.0, 2.0), (2.0, 0.0), (0.0, 2.0)])
        }),
        ObstacleError::SelfIntersecting { .. }
    ));
    assert!(matches!(
        err(ObstacleShape::Polygon {
            vertices: v(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1e-8)])
        }),
        ObstacleError::ZeroArea { .. }
    ));
    let bad = Params {
        margin_m: -1.0,
        ..Params::default()
    };
    assert!(matches!(
        Obstacles::new(&[], &bad),
        Err(ObstacleError::Params(ParamsError::Negative {
            field: "margin_m",
            ..
        }))
    ));
}

#[test]
fn params_validation() {
    assert!(Params::default().validated().is_ok());
    assert!(
        Params {
            max_accel_mps2: f64::INFINITY,
            ..Params::default()
        }
        .validated()
        .is_ok()
    );
    assert!(matches!(
        Params {
            command_period_s: 0.0,
            ..Params::default()
        }
        .validated(),
        Err(ParamsError::NotPositive {
            field: "command_period_s",
            ..
        })
    ));
    assert!(matches!(
        Params {
            max_speed_mps: f64::NAN,
            ..Params::default()
        }
        .validated(),
        Err(ParamsError::NotFinite { .. })
    ));
    assert!(matches!(
        Params {
            safe_distance_m: f64::INFINITY,
            ..Params::default()
        }
        .validated(),
        Err(ParamsError::NotFinite { .. })
    ));
    assert!(matches!(
        Params {
            separation_speed_mps: 9.0,
            ..Params::default()
        }
        .validated(),
        Err(ParamsError::SeparationAboveMaxSpeed { .. })
    ));
}

#[test]
fn safe_distance_helpers() {
    assert_eq!(braking_safe_distance(5.0, 2.0), 18.75);
    assert_eq!(remark3_safe_distance(5.0), 15.0);
    assert_eq!(braking_safe_distance(5.0, 0.0), f64::INFINITY);
    assert_eq!(braking_safe_distance(f64::NAN, 1.0), f64::INFINITY);
}

#[test]
fn centroid_matches_equations_6_to_8() {
    let rect = [
        DVec2::new(0.0, 0.0),
        DVec2::new(4.0, 0.0),
        DVec2::new(4.0, 2.0),
        DVec2::new(0.0, 2.0),
    ];
    assert_eq!(signed_area(&rect), 8.0);
    assert_eq!(centroid(&rect), Some(DVec2::new(2.0, 1.0)));
    let cw: Vec<DVec2> = rect.iter().rev().copied().collect();
    assert_eq!(signed_area(&cw), -8.0);
    assert_eq!(centroid(&cw), Some(DVec2::new(2.0, 1.0)));
}

fn geo_polygon(v: &[DVec2]) -> Polygon<f64> {
    let mut ring: Vec<(f64, f64)> = v.iter().map(|p| (p.x, p.y)).collect();
    ring.push(ring[0]);
    Polygon::new(LineString::from(ring), vec![])
}

/// Random simple (star-shaped) polygons: sorted angles, no angular gap above 0.45 turn (so
/// every edge is seen from the centre), random radii.
fn star() -> impl Strategy<Value = Vec<DVec2>> {
    (5usize..14).prop_flat_map(|n| {
        (
            prop::collection::vec(0.3f64..1.0, n),
            prop::collection::vec(5.0f64..100.0, n),
        )
            .prop_map(move |(gaps, radii)| {
                let total: f64 = gaps.iter().sum();
                let mut a = 0.0;
                gaps.iter()
                    .zip(&radii)
                    .map(|(g, r)| {
                        a += g / total * std::f64::consts::TAU * 0.999;
                        DVec2::from_angle(a) * *r + DVec2::new(50.0, -20.0)
                    })
                    .collect()
            })
    })
}

fn pos(r: f64) -> impl Strategy<Value = DVec2> {
    (-r..r, -r..r).prop_map(|(x, y)| DVec2::new(x, y))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn centroid_agrees_with_geo(v in star()) {
        let ours = centroid(&v).unwrap();
        let theirs = geo_polygon(&v).centroid().unwrap();
        prop_assert!((ours.x - theirs.x()).abs() < 1e-6 && (ours.y - theirs.y()).abs() < 1e-6);
        prop_assert!((signed_area(&v) - geo_polygon(&v).signed_area()).abs() < 1e-6);
    }

    #[test]
    fn convex_pieces_tile_the_polygon(v in star()) {
        let pieces = convex_decomposition(&v);
        prop_assert!(!pieces.is_empty());
        let area = signed_area(&v).abs();
        let sum: f64 = pieces.iter().map(|p| signed_area(p)).sum();
        for p in &pieces {
            prop_assert!(is_convex(p), "piece not convex: {p:?}");
            prop_assert!(signed_area(p) > 0.0);
        }
        prop_assert!((sum - area).abs() < 1e-6 * area.max(1.0), "sum {sum} vs {area}");
        // Equal sums and a union of the same area: the pieces cover it without overlap.
        let union = pieces.iter().fold(MultiPolygon::new(vec![]), |u, p| u.union(&geo_polygon(p)));
        prop_assert!((union.unsigned_area() - area).abs() < 1e-6 * area.max(1.0));
        let outside = union.difference(&geo_polygon(&v)).unsigned_area();
        prop_assert!(outside < 1e-6 * area.max(1.0));
    }

    #[test]
    fn nothing_in_range_gives_the_clamped_desired(desired in (-20.0f64..20.0, -20.0f64..20.0), far in pos(1000.0)) {
        let p = Params { max_accel_mps2: f64::INFINITY, ..Params::default() };
        let own = agent(1, 0.0, 0.0, 0.0, 0.0);
        let far = if far.length() < 80.0 { DVec2::new(500.0, 0.0) } else { far };
        let desired = DVec2::new(desired.0, desired.1);
        let d = decide(&p, &own, desired.extend(2.0), &[nb(2, far.x, far.y, 1.0, 0.0)], &Obstacles::empty());
        prop_assert_eq!(d.mode, DecisionMode::Free);
        prop_assert!((d.chosen.truncate() - desired.clamp_length_max(5.0)).length() < 1e-12);
        prop_assert_eq!(d.chosen.z, 2.0);
        prop_assert!(d.constraints.is_empty());
    }

    #[test]
    fn decide_is_total(
        vals in prop::collection::vec(prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(-f64::INFINITY), -1e6f64..1e6, -50.0f64..50.0], 16),
        prio in 0u8..5,
    ) {
        let p = Params { safe_distance_m: vals[12], max_speed_mps: vals[13], ..Params::default() };
        let own = Agent { id: 1, position: DVec3::new(vals[0], vals[1], 0.0), velocity: DVec3::new(vals[2], vals[3], 0.0), priority: prio, radius_m: vals[14] };
        let n = Neighbour { id: 2, position: DVec3::new(vals[4], vals[5], 0.0), velocity: DVec3::new(vals[6], vals[7], 0.0), priority: 1, age_s: vals[8], radius_m: vals[15] };
        let d = decide(&p, &own, DVec3::new(vals[9], vals[10], vals[11]), &[n, n], &Obstacles::empty());
        prop_assert!(d.chosen.is_finite() && d.cost.is_finite() && d.desired.is_finite());
        let json = serde_json::to_string(&d).unwrap();
        prop_assert!(serde_json::from_str::<avoid::Decision>(&json).is_ok());
    }
}

#[test]
fn l_shape_decomposition() {
    let l: Vec<DVec2> = [
        (0.0, 0.0),
        (80.0, 0.0),
        (80.0, 25.0),
        (25.0, 25.0),
        (25.0, 90.0),
        (0.0, 90.0),
    ]
    .iter()
    .map(|&(x, y)| DVec2::new(x, y))
    .collect();
    let pieces = convex_decomposition(&l);
    let sum: f64 = pieces.iter().map(|p| signed_area(p)).sum();
    assert_eq!(pieces.len(), 2, "{pieces:?}");
    assert!((sum - signed_area(&l)).abs() < 1e-9);
}

/// True when `chosen` turns clockwise (to the right) from `desired`.
fn turns_right(desired: DVec2, chosen: DVec3) -> bool {
    desired.perp_dot(chosen.truncate()) < 0.0
}

#[test]
fn crossing_both_turn_right() {
    let p = Params {
        max_accel_mps2: f64::INFINITY,
        ..Params::default()
    };
    // A flies north, B flies west; both would reach (0, 50) at t = 10 s.
    let (va, vb) = (DVec2::new(0.0, 5.0), DVec2::new(-5.0, 0.0));
    let a = agent(1, 0.0, 0.0, va.x, va.y);
    let b = agent(2, 50.0, 50.0, vb.x, vb.y);
    let da = decide(
        &p,
        &a,
        va.extend(0.0),
        &[nb(2, 50.0, 50.0, vb.x, vb.y)],
        &Obstacles::empty(),
    );
    let db = decide(
        &p,
        &b,
        vb.extend(0.0),
        &[nb(1, 0.0, 0.0, va.x, va.y)],
        &Obstacles::empty(),
    );
    assert!(
        turns_right(va, da.chosen),
        "A (B on its right) turns right: {da:?}"
    );
    assert!(turns_right(vb, db.chosen), "B turns right too: {db:?}");
    assert_eq!(da.constraints[0].side, Some(avoid::Side::Right));
    assert_eq!(db.constraints[0].side, Some(avoid::Side::Right));
}

#[test]
fn overtaking_passes_on_the_right() {
    let p = Params {
        max_accel_mps2: f64::INFINITY,
        ..Params::default()
    };
    let a = agent(1, 0.0, 0.0, 5.0, 0.0);
    let d = decide(
        &p,
        &a,
        DVec3::new(5.0, 0.0, 0.0),
        &[nb(2, 40.0, 0.0, 2.0, 0.0)],
        &Obstacles::empty(),
    );
    assert_eq!(d.mode, DecisionMode::Avoiding);
    assert!(
        d.chosen.y < 0.0,
        "passes the slower UAV on its right (south): {d:?}"
    );
}

#[test]
fn without_the_rule_the_cheaper_side_is_taken() {
    let p = Params {
        max_accel_mps2: f64::INFINITY,
        pass_on_right: false,
        ..Params::default()
    };
    let a = agent(1, 0.0, 0.0, 5.0, 0.0);
    // The neighbour sits slightly right of the course: the cheaper way round is to the left.
    let d = decide(
        &p,
        &a,
        DVec3::new(5.0, 0.0, 0.0),
        &[nb(2, 60.0, -3.0, -5.0, 0.0)],
        &Obstacles::empty(),
    );
    assert!(d.chosen.y > 0.0, "{d:?}");
    let p = Params {
        pass_on_right: true,
        ..p
    };
    let d = decide(
        &p,
        &a,
        DVec3::new(5.0, 0.0, 0.0),
        &[nb(2, 60.0, -3.0, -5.0, 0.0)],
        &Obstacles::empty(),
    );
    assert!(d.chosen.y < 0.0, "{d:?}");
}
