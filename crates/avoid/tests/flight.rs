//! Kinematic flights of the issue: the paper's Case 4, antipodal circles and polygons.

mod common;

use avoid::{DVec2, ObstacleShape, Obstacles, Params, Variant};
use common::*;

fn check_arrival(o: &Outcome, straight: &[f64], factor: f64) {
    for (k, (a, s)) in o.arrivals_s.iter().zip(straight).enumerate() {
        let a = a.unwrap_or_else(|| panic!("UAV {} did not arrive (deadlock?) {o:?}", k + 1));
        assert!(
            a <= factor * s,
            "UAV {} took {a:.1} s, straight line {s:.1} s",
            k + 1
        );
    }
}

#[test]
fn case4_without_obstacle() {
    let p = params();
    let mut u = case4();
    let straight = straight_s(&u, p.max_speed_mps);
    let o = fly(&p, &Obstacles::empty(), &mut u, 0.1, 600.0);
    report("case4", &o);
    check_arrival(&o, &straight, 3.0);
    assert!(o.min_separation_m >= 15.0, "{o:?}");
}

#[test]
fn case4_with_circle_obstacle() {
    let p = params();
    let obs = Obstacles::new(
        &[ObstacleShape::Circle {
            center: DVec2::ZERO,
            radius_m: 30.0,
        }],
        &p,
    )
    .unwrap();
    let mut u = case4();
    let straight = straight_s(&u, p.max_speed_mps);
    let o = fly(&p, &obs, &mut u, 0.1, 600.0);
    report("case4+circle", &o);
    check_arrival(&o, &straight, 3.0);
    assert!(o.min_separation_m >= 15.0, "{o:?}");
    assert!(
        o.min_clearance_m >= p.safe_distance_m,
        "entered the safety circle: {o:?}"
    );
}

#[test]
fn antipodal_8() {
    let p = params();
    let mut u = antipodal(8, 200.0);
    let straight = straight_s(&u, p.max_speed_mps);
    let o = fly(&p, &Obstacles::empty(), &mut u, 0.1, 600.0);
    report("antipodal-8", &o);
    check_arrival(&o, &straight, 3.0);
    assert!(o.min_separation_m >= 15.0, "{o:?}");
}

#[test]
fn antipodal_32() {
    let p = params();
    let mut u = antipodal(32, 400.0);
    let straight = straight_s(&u, p.max_speed_mps);
    let o = fly(&p, &Obstacles::empty(), &mut u, 0.1, 3.0 * 160.0 + 1.0);
    report("antipodal-32", &o);
    check_arrival(&o, &straight, 3.0);
    assert!(o.min_separation_m >= 15.0, "{o:?}");
}

/// The rectangle-like polygon of Case 2 (Figure 15; the paper gives no coordinates) and an
/// L-shaped non-convex polygon, both across the straight route.
fn polygon_flight(vertices: Vec<DVec2>, start: DVec2, target: DVec2, name: &str) {
    let p = params();
    let obs = Obstacles::new(&[ObstacleShape::Polygon { vertices }], &p).unwrap();
    let mut u = uavs(&[start], &[target]);
    let straight = straight_s(&u, p.max_speed_mps);
    let o = fly(&p, &obs, &mut u, 0.1, 600.0);
    report(name, &o);
    check_arrival(&o, &straight, 3.0);
    assert!(
        o.min_clearance_m >= p.safe_distance_m,
        "entered the expanded polygon: {o:?}"
    );
}

#[test]
fn passes_rectangle_polygon() {
    let rect = vec![
        DVec2::new(-20.0, -60.0),
        DVec2::new(25.0, -55.0),
        DVec2::new(20.0, 60.0),
        DVec2::new(-25.0, 55.0),
    ];
    polygon_flight(
        rect,
        DVec2::new(-200.0, 5.0),
        DVec2::new(200.0, 0.0),
        "rectangle",
    );
}

#[test]
fn passes_l_shaped_polygon() {
    let l = vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(80.0, 0.0),
        DVec2::new(80.0, 25.0),
        DVec2::new(25.0, 25.0),
        DVec2::new(25.0, 90.0),
        DVec2::new(0.0, 90.0),
    ];
    polygon_flight(
        l,
        DVec2::new(-150.0, 40.0),
        DVec2::new(200.0, 50.0),
        "l-shape",
    );
}

/// The sweep of margins and variants behind the crate docs' figures (slow-ish, so ignored:
/// `cargo test -p avoid --test flight -- --ignored --nocapture`). Every setting keeps the
/// planning radius to within 0.1 m and arrives within three times the straight-line time.
#[test]
#[ignore]
fn margins_and_variants() {
    for variant in [Variant::Vo, Variant::Rvo] {
        for margin in [0.0, 1.0, 2.0, 3.0, 5.0] {
            let p = Params {
                variant,
                margin_m: margin,
                ..params()
            };
            for (name, mut u, max) in [
                ("case4", case4(), 600.0),
                ("antipodal-8", antipodal(8, 200.0), 600.0),
                ("antipodal-32", antipodal(32, 400.0), 481.0),
            ] {
                let straight = straight_s(&u, p.max_speed_mps);
                let o = fly(&p, &Obstacles::empty(), &mut u, 0.1, max);
                report(&format!("{variant:?} margin {margin}: {name}"), &o);
                check_arrival(&o, &straight, 3.0);
                assert!(
                    o.min_separation_m >= 15.0 + margin - 0.1,
                    "{variant:?} {margin}: {o:?}"
                );
            }
        }
    }
}

/// 1 Hz heartbeats with linear extrapolation (the HIL's information): the sweep behind the
/// margin advice in the report. Prints the table and checks that the default margin keeps the
/// safe distance (`cargo test -p avoid --test flight -- --ignored --nocapture`).
#[test]
#[ignore]
fn heartbeats_1hz_margins() {
    for variant in [Variant::Vo, Variant::Rvo] {
        for margin in [0.0, 3.0, 5.0] {
            let p = Params {
                variant,
                margin_m: margin,
                ..params()
            };
            for (name, mut u, max) in [
                ("case4", case4(), 600.0),
                ("antipodal-8", antipodal(8, 200.0), 600.0),
                ("antipodal-32", antipodal(32, 400.0), 481.0),
            ] {
                let straight = straight_s(&u, p.max_speed_mps);
                let o = fly_with_heartbeats(&p, &Obstacles::empty(), &mut u, 0.1, max, 1.0);
                report(&format!("1 Hz {variant:?} margin {margin}: {name}"), &o);
                if margin >= 3.0 {
                    check_arrival(&o, &straight, 3.0);
                    assert!(o.min_separation_m >= 15.0, "{variant:?} {margin}: {o:?}");
                }
            }
        }
    }
}
