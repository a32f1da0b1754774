//! The route layer's planner on the shapes that stop a velocity obstacle: routes stay clear of
//! every expanded obstacle and are not much longer than the way round.

use avoid::{DVec2, ObstacleShape, Obstacles, Params};
use payload_core::{PathKind, ROUTE_CLEARANCE_M, Roadmap, path_length};

fn params() -> Params {
    Params::default().validated().unwrap()
}

fn polygon(points: &[[f64; 2]]) -> ObstacleShape {
    ObstacleShape::Polygon {
        vertices: points.iter().map(|p| DVec2::from(*p)).collect(),
    }
}

fn roadmap(shapes: &[ObstacleShape]) -> (Roadmap, Obstacles) {
    let obstacles = Obstacles::new(shapes, &params()).unwrap();
    let circles: Vec<(DVec2, f64)> = shapes
        .iter()
        .filter_map(|s| match s {
            ObstacleShape::Circle { center, radius_m } => Some((*center, *radius_m)),
            ObstacleShape::Polygon { .. } => None,
        })
        .collect();
    (Roadmap::new(&obstacles, &circles), obstacles)
}

/// Least clearance from the original obstacles along the route, sampled every 0.5 m.
fn min_clearance(obstacles: &Obstacles, start: DVec2, waypoints: &[DVec2]) -> f64 {
    let mut at = start;
    let mut least = f64::INFINITY;
    for &w in waypoints {
        let n = (at.distance(w) / 0.5).ceil().max(1.0) as usize;
        for k in 0..=n {
            least = least.min(obstacles.clearance(at.lerp(w, k as f64 / n as f64)));
        }
        at = w;
    }
    least
}

fn u_pocket() -> ObstacleShape {
    // Open to the west, the way a UAV coming from the west flies into it.
    polygon(&[
        [-40.0, -60.0],
        [40.0, -60.0],
        [40.0, 60.0],
        [-40.0, 60.0],
        [-40.0, 40.0],
        [20.0, 40.0],
        [20.0, -40.0],
        [-40.0, -40.0],
    ])
}

#[test]
fn a_clear_line_is_flown_direct() {
    let (mut map, _) = roadmap(&[ObstacleShape::Circle {
        center: DVec2::new(0.0, 100.0),
        radius_m: 30.0,
    }]);
    let p = map.plan(DVec2::new(-200.0, 0.0), DVec2::new(200.0, 0.0), &[]);
    assert_eq!(p.kind, PathKind::Direct);
    assert_eq!(p.waypoints, vec![DVec2::new(200.0, 0.0)]);
}

#[test]
fn routes_round_a_wall_an_l_a_u_and_a_star_keep_the_planning_width() {
    let shapes = [
        polygon(&[[-20.0, -60.0], [20.0, -60.0], [20.0, 60.0], [-20.0, 60.0]]),
        polygon(&[
            [-30.0, -50.0],
            [30.0, -50.0],
            [30.0, -30.0],
            [-10.0, -30.0],
            [-10.0, 50.0],
            [-30.0, 50.0],
        ]),
        u_pocket(),
        polygon(&[
            [40.0, 0.0],
            [12.0, 9.0],
            [12.4, 38.0],
            [-5.0, 14.7],
            [-32.4, 23.5],
            [-15.5, 0.0],
            [-32.4, -23.5],
            [-5.0, -14.7],
            [12.4, -38.0],
            [12.0, -9.0],
        ]),
    ];
    let width = params().safe_distance_m + params().margin_m;
    for shape in shapes {
        let (mut map, obstacles) = roadmap(std::slice::from_ref(&shape));
        for angle_deg in [0.0_f64, 30.0, 90.0, 150.0, 180.0, 250.0] {
            let dir = DVec2::from_angle(angle_deg.to_radians());
            let (start, goal) = (-200.0 * dir, 200.0 * dir);
            let p = map.plan(start, goal, &[]);
            assert_ne!(p.kind, PathKind::Unreachable, "{shape:?} at {angle_deg}°");
            assert_eq!(p.waypoints.last(), Some(&goal));
            let clearance = min_clearance(&obstacles, start, &p.waypoints);
            assert!(
                clearance >= width + 0.9 * ROUTE_CLEARANCE_M,
                "{shape:?} at {angle_deg}°: {clearance} m"
            );
            // Shortest: at most the way round the obstacle's circumscribed circle.
            let length = path_length(start, &p.waypoints);
            let circle =
                2.0 * (200.0_f64.powi(2) - 110.0_f64.powi(2)).sqrt() + 110.0 * std::f64::consts::PI;
            assert!(length <= circle, "{angle_deg}°: {length} m");
        }
    }
}

#[test]
fn a_start_in_the_pocket_gets_out_by_the_opening() {
    let (mut map, obstacles) = roadmap(&[u_pocket()]);
    let start = DVec2::new(-30.0, 0.0);
    let goal = DVec2::new(200.0, 0.0);
    let p = map.plan(start, goal, &[]);
    assert_eq!(p.kind, PathKind::AroundObstacles);
    // Out by the west: the first waypoint is at the mouth (x < -40 m), not across the wall.
    assert!(p.waypoints[0].x < -40.0, "{:?}", p.waypoints);
    assert!(min_clearance(&obstacles, start, &p.waypoints) >= 15.0);
}

#[test]
fn a_goal_inside_an_expanded_obstacle_ends_at_the_nearest_free_point() {
    let wall = polygon(&[[-20.0, -60.0], [20.0, -60.0], [20.0, 60.0], [-20.0, 60.0]]);
    let (mut map, _) = roadmap(&[wall]);
    // 5 m from the wall's east face: well inside the 18 m expansion.
    let goal = DVec2::new(25.0, 0.0);
    let p = map.plan(DVec2::new(-200.0, 0.0), goal, &[]);
    assert_eq!(p.kind, PathKind::ToNearestFreePoint);
    let n = p.waypoints.len();
    assert_eq!(p.waypoints[n - 1], goal);
    let free = p.waypoints[n - 2];
    assert!(!map.inside(free));
    assert!(
        (free.x - (20.0 + 18.0 + ROUTE_CLEARANCE_M)).abs() < 0.5,
        "{free}"
    );
    assert!(free.y.abs() < 0.5, "{free}");
}

#[test]
fn a_banned_corner_sends_the_route_round_the_other_side() {
    let wall = polygon(&[[-20.0, -60.0], [20.0, -60.0], [20.0, 60.0], [-20.0, 60.0]]);
    let (mut map, _) = roadmap(&[wall]);
    let (start, goal) = (DVec2::new(-200.0, 5.0), DVec2::new(200.0, 5.0));
    let first = map.plan(start, goal, &[]);
    assert!(first.waypoints[0].y > 0.0, "the shorter way is north");
    let other = map.plan(start, goal, &first.waypoints[..1]);
    assert!(other.waypoints[0].y < 0.0, "{:?}", other.waypoints);
}
