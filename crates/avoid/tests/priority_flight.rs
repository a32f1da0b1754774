//! Priorities shown by behaviour (crate docs, "Priorities"): in a kinematic head-on flight the
//! higher-priority UAV deviates less from its straight route than the lower-priority one, and
//! two equal UAVs share the avoidance.

mod common;

use avoid::{DVec2, Obstacles};
use common::*;

/// Two UAVs 300 m apart flying head-on, A east along y = 0, B west from `tilt_m` north to
/// `tilt_m` south (a tilt breaks the pair's point symmetry), with priorities.
/// Returns the run and each UAV's extra path over its straight route.
fn head_on(priority_a: u8, priority_b: u8, tilt_m: f64) -> (Outcome, Vec<f64>) {
    let p = params();
    let mut u = uavs(
        &[DVec2::new(-150.0, 0.0), DVec2::new(150.0, tilt_m)],
        &[DVec2::new(150.0, 0.0), DVec2::new(-150.0, -tilt_m)],
    );
    u[0].priority = priority_a;
    u[1].priority = priority_b;
    let straight = straight_s(&u, p.max_speed_mps);
    let o = fly(&p, &Obstacles::empty(), &mut u, 0.1, 600.0);
    report(&format!("head-on {priority_a} vs {priority_b}"), &o);
    for (a, s) in o.arrivals_s.iter().zip(&straight) {
        assert!(a.is_some_and(|a| a <= 3.0 * s), "{o:?}");
    }
    assert!(o.min_separation_m >= p.safe_distance_m, "{o:?}");
    let extra = (o.path_m.iter().zip(&straight))
        .map(|(path, s)| path - s * p.max_speed_mps)
        .collect();
    (o, extra)
}

#[test]
fn higher_priority_deviates_less() {
    for tilt in [0.0, 10.0] {
        for (hi, lo) in [(0, 1), (1, 0)] {
            let mut prio = [1, 1];
            prio[hi] = 3;
            let (o, extra) = head_on(prio[0], prio[1], tilt);
            let lat = &o.max_lateral_m;
            // "Measurably": at most two thirds of the other's deviation, and 2 m less.
            assert!(
                lat[hi] <= 2.0 / 3.0 * lat[lo] && lat[lo] - lat[hi] >= 2.0,
                "{o:?}"
            );
            assert!(extra[hi] < extra[lo], "extra path {extra:?}: {o:?}");
        }
    }
}

#[test]
fn equal_priorities_share_the_avoidance() {
    for prio in [1, 3] {
        for tilt in [0.0, 10.0] {
            let (o, _) = head_on(prio, prio, tilt);
            let lat = &o.max_lateral_m;
            assert!(lat[0].min(lat[1]) > 1.0, "both deviate: {o:?}");
            assert!((lat[0] - lat[1]).abs() <= 0.1 * lat[0].max(lat[1]), "{o:?}");
        }
    }
}
