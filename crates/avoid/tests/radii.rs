//! The pair's safe distance is `r_A + r_B` from the two radii (3.3.1), and unusable radii are
//! handled without a panic: an invalid neighbour is ignored and counted, an invalid own radius
//! gives the hold of `Fallback::InvalidOwnState`.

use avoid::{Agent, ConstraintKind, DVec3, DecisionMode, Fallback, Neighbour, Obstacles, Params};

fn own(radius_m: f64) -> Agent {
    Agent {
        id: 1,
        position: DVec3::new(0.0, 0.0, 50.0),
        velocity: DVec3::ZERO,
        priority: 1,
        radius_m,
    }
}

/// A hovering neighbour `x` m east.
fn nb(x: f64, radius_m: f64) -> Neighbour {
    Neighbour {
        id: 2,
        position: DVec3::new(x, 0.0, 50.0),
        velocity: DVec3::ZERO,
        priority: 1,
        age_s: 0.0,
        radius_m,
    }
}

fn kinds(a: &Agent, n: Neighbour) -> (u32, Vec<ConstraintKind>) {
    let d = decide_east(a, n);
    (d.intruders, d.constraints.iter().map(|c| c.kind).collect())
}

fn decide_east(a: &Agent, n: Neighbour) -> avoid::Decision {
    let p = Params {
        max_accel_mps2: f64::INFINITY,
        ..Params::default()
    };
    avoid::decide(&p, a, DVec3::new(5.0, 0.0, 0.0), &[n], &Obstacles::empty())
}

#[test]
fn safe_distance_is_the_sum_of_the_radii() {
    // 17 m apart: outside 7.5 + 7.5 = 15 m (only the 3 m planning band), inside 7.5 + 12.
    assert_eq!(
        kinds(&own(7.5), nb(17.0, 7.5)),
        (0, vec![ConstraintKind::NoCloser])
    );
    assert_eq!(
        kinds(&own(7.5), nb(17.0, 12.0)),
        (1, vec![ConstraintKind::MoveApart])
    );
    assert_eq!(
        kinds(&own(12.0), nb(17.0, 7.5)),
        (1, vec![ConstraintKind::MoveApart])
    );
    // 30 m apart: small UAVs see a cone; radii of 14 m each put it inside the planning band.
    assert_eq!(
        kinds(&own(7.5), nb(30.0, 7.5)).1,
        vec![ConstraintKind::ConeRightOnly]
    );
    assert_eq!(
        kinds(&own(14.0), nb(30.0, 14.0)).1,
        vec![ConstraintKind::NoCloser]
    );
    // Zero radii are points: 17 m is far outside the 3 m margin.
    let d = decide_east(&own(0.0), nb(17.0, 0.0));
    assert_eq!(d.mode, DecisionMode::Avoiding, "{d:?}");
}

#[test]
fn invalid_neighbour_radius_is_ignored_and_counted() {
    for bad in [-1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let d = decide_east(&own(7.5), nb(17.0, bad));
        assert_eq!(d.mode, DecisionMode::Free, "{d:?}");
        assert_eq!(
            (d.neighbours_ignored, d.neighbours_in_range),
            (1, 0),
            "{d:?}"
        );
        assert!(d.chosen.is_finite());
    }
}

#[test]
fn invalid_own_radius_holds() {
    for bad in [-0.5, f64::NAN, f64::INFINITY] {
        let d = decide_east(&own(bad), nb(30.0, 7.5));
        assert_eq!(d.mode, DecisionMode::NoAdmissibleVelocity, "{d:?}");
        assert_eq!(d.fallback, Some(Fallback::InvalidOwnState), "{d:?}");
        assert_eq!(d.chosen, DVec3::ZERO, "{d:?}");
    }
}
