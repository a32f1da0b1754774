//! The route follower's stuck watch: a UAV that gets nowhere is told so, however often it
//! plans again.

use avoid::{DVec2, ObstacleShape, Obstacles, Params};
use payload_core::{Navigator, PathKind, Replan, Roadmap, STUCK_AFTER_S};

/// A long thin wall along the y axis, the goal straight behind its far end.
fn wall() -> Roadmap {
    let params = Params::default().validated().unwrap();
    let wall = ObstacleShape::Polygon {
        vertices: [[-2.0, -50.0], [2.0, -50.0], [2.0, 150.0], [-2.0, 150.0]]
            .iter()
            .map(|p| DVec2::from(*p))
            .collect(),
    };
    Roadmap::new(&Obstacles::new(&[wall], &params).unwrap(), &[])
}

#[test]
fn flip_flopping_between_routes_without_getting_closer_is_stuck() {
    // The UAV is thrown from one side of the wall to the other every 2.5 s (as the avoidance
    // can push a UAV about a corner it cannot pass): from each side the route planned on the
    // other is out of sight, so it plans again and again, but it never gets closer.
    let mut map = wall();
    let goal = DVec2::new(0.0, 200.0);
    let sides = [DVec2::new(-40.0, 0.0), DVec2::new(40.0, 0.0)];
    let first = map.plan(sides[0], goal, &[]);
    assert_eq!(first.kind, PathKind::AroundObstacles);
    assert!(
        !map.visible(sides[1], first.waypoints[0]),
        "the test needs the route out of sight"
    );

    let mut navigator = Navigator::default();
    let (mut lost_sight, mut stuck_at_s) = (0, None);
    for k in 0..600 {
        let now_s = k as f64 * 0.1;
        let position = sides[(now_s / 2.5) as usize % 2];
        let (steer, planned) = navigator.steer(now_s, position, goal, 5.0, &mut map);
        if planned.is_some_and(|p| p.why == Replan::LostSight) {
            lost_sight += 1;
        }
        if steer.stuck {
            stuck_at_s = Some(now_s);
            break;
        }
    }
    assert!(
        lost_sight >= 5,
        "planned for lost sight only {lost_sight} times"
    );
    let at = stuck_at_s.expect("never told stuck in 60 s without getting closer");
    assert!(
        at <= STUCK_AFTER_S + 0.5,
        "told stuck only at {at} s (after {STUCK_AFTER_S} s without progress)"
    );
}
