//! One UAV, no neighbour, past the obstacles a local VO cannot leave by itself (a broad wall,
//! an L, a U pocket, a star) from several approach angles, under `hil sim`: the route layer
//! above the VO takes it round. Each run must complete, never come within R of an obstacle on
//! ground truth, and arrive within a bounded extra time over the straight line.

use recorder::sink::NullSink;
use scenario::{Obstacle, Scenario, Uav};
use sim::{SimOptions, simulate};

/// Start and goal are this far from the obstacle's centre, on opposite sides (m).
const RADIUS_M: f64 = 200.0;
/// Allowed time over the straight-line time: the detour round a 120 m obstacle and the
/// slow-down at the goal.
const EXTRA_FACTOR: f64 = 1.6;

fn polygon(points: &[[f64; 2]]) -> Obstacle {
    Obstacle::Polygon {
        vertices: points.to_vec(),
    }
}

fn shapes() -> Vec<(&'static str, Obstacle)> {
    vec![
        (
            "broad rectangle",
            polygon(&[[-20.0, -60.0], [20.0, -60.0], [20.0, 60.0], [-20.0, 60.0]]),
        ),
        (
            "L",
            polygon(&[
                [-30.0, -50.0],
                [30.0, -50.0],
                [30.0, -30.0],
                [-10.0, -30.0],
                [-10.0, 50.0],
                [-30.0, 50.0],
            ]),
        ),
        (
            "U pocket",
            polygon(&[
                [-40.0, -60.0],
                [40.0, -60.0],
                [40.0, 60.0],
                [-40.0, 60.0],
                [-40.0, 40.0],
                [20.0, 40.0],
                [20.0, -40.0],
                [-40.0, -40.0],
            ]),
        ),
        (
            "star",
            polygon(&[
                [50.0, 0.0],
                [15.0, 11.0],
                [15.5, 47.6],
                [-6.0, 18.0],
                [-40.5, 29.4],
                [-19.0, 0.0],
                [-40.5, -29.4],
                [-6.0, -18.0],
                [15.5, -47.6],
                [15.0, -11.0],
            ]),
        ),
    ]
}

fn one_uav_past(obstacle: Obstacle, angle_deg: f64) -> Scenario {
    let mut s = scenario::builtin("paper-case4").expect("built-in Case 4");
    let (sin, cos) = angle_deg.to_radians().sin_cos();
    let start = [-RADIUS_M * cos, -RADIUS_M * sin];
    let goal = [RADIUS_M * cos, RADIUS_M * sin];
    let mut uav: Uav = s.uavs[0].clone();
    uav.start = start;
    uav.route = vec![goal];
    s.uavs = vec![uav];
    s.obstacles = vec![obstacle];
    s.duration_s = 400.0;
    s
}

#[test]
fn one_uav_goes_round_a_wall_an_l_a_u_and_a_star_from_every_side() {
    for (name, obstacle) in shapes() {
        for angle_deg in [0.0, 45.0, 90.0, 135.0, 180.0, 270.0] {
            let s = one_uav_past(obstacle.clone(), angle_deg);
            let summary = simulate(&s, &SimOptions::default(), &mut NullSink).unwrap();
            let j = &summary.judgement;
            let what = format!("{name} from {angle_deg}°: {}", summary.verdict());
            assert!(summary.passed(), "{what}");
            assert!(j.obstacle_violations.is_empty(), "{what}");
            let clearance = j.min_obstacle_clearance_m.expect("an obstacle");
            assert!(clearance >= s.params.safe_distance_m, "{what}");
            let climb_s = s.params.cruise_altitude_m / s.params.climb_rate_mps;
            let straight_s = climb_s + 2.0 * RADIUS_M / s.params.max_speed_mps;
            let finished = j.uavs[0].finished_at_s.expect("finished");
            assert!(
                finished <= EXTRA_FACTOR * straight_s,
                "{what}: {finished:.0} s against {straight_s:.0} s straight"
            );
        }
    }
}
