//! Crowds under `hil sim` with the default 1 Hz heartbeats: antipodal circles of 8 to 256 UAVs
//! (every UAV flies to the opposite point, so all meet in the middle) and a column of eight UAVs
//! that must all get round the same wall. Every run must complete with no pair closer than the
//! safe distance and no UAV within R of the wall on ground truth, within a bounded extra time.

use recorder::sink::NullSink;
use scenario::{Obstacle, RouteMode, Scenario, Uav};
use sim::{SimOptions, simulate};
use verdict::summary::Summary;

/// A scenario of `uavs` from Case 4's parameters (15 m, 5 m/s, 75 m range, 1 Hz, full radio).
fn crowd(name: &str, uavs: Vec<Uav>, obstacles: Vec<Obstacle>, duration_s: f64) -> Scenario {
    let mut s = scenario::builtin("paper-case4").expect("built-in Case 4");
    s.name = name.to_string();
    s.uavs = uavs;
    s.obstacles = obstacles;
    s.duration_s = duration_s;
    s
}

fn goto(id: u32, start: [f64; 2], goal: [f64; 2]) -> Uav {
    Uav {
        id,
        start,
        route: vec![goal],
        mode: RouteMode::Goto,
        priority: 2,
        altitude_m: None,
    }
}

/// `n` UAVs on a circle of radius `r`, each to the opposite point.
fn antipodal(n: u32, r: f64) -> Scenario {
    let uavs = (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * f64::from(i) / f64::from(n);
            let (sin, cos) = a.sin_cos();
            goto(i + 1, [r * cos, r * sin], [-r * cos, -r * sin])
        })
        .collect();
    crowd(
        &format!("antipodal-{n}"),
        uavs,
        Vec::new(),
        3.0 * 2.0 * r / 5.0 + 60.0,
    )
}

/// The straight-line time of the longest flight (climb included).
fn straight_s(s: &Scenario) -> f64 {
    let longest = s
        .uavs
        .iter()
        .map(|u| {
            let goal = u.route[u.route.len() - 1];
            (goal[0] - u.start[0]).hypot(goal[1] - u.start[1])
        })
        .fold(0.0, f64::max);
    s.params.cruise_altitude_m / s.params.climb_rate_mps + longest / s.params.max_speed_mps
}

/// Flies `s` and checks completion, separation and clearance; returns the summary.
fn assert_flies_apart(s: &Scenario, extra_factor: f64) -> Summary {
    let summary = simulate(s, &SimOptions::default(), &mut NullSink).unwrap();
    let j = &summary.judgement;
    let what = format!("{}: {}", s.name, summary.verdict());
    assert!(summary.passed(), "{what}");
    assert!(j.violations.is_empty(), "{what}");
    assert!(j.obstacle_violations.is_empty(), "{what}");
    let min = j.min_separation_m.as_ref().expect("pairs").horizontal;
    assert!(min >= s.params.safe_distance_m, "{what}: {min:.2} m");
    if let Some(clearance) = j.min_obstacle_clearance_m {
        assert!(
            clearance >= s.params.safe_distance_m,
            "{what}: {clearance:.2} m"
        );
    }
    let last = j
        .uavs
        .iter()
        .map(|u| u.finished_at_s.expect("every UAV finished"))
        .fold(0.0, f64::max);
    let straight = straight_s(s);
    assert!(
        last <= extra_factor * straight,
        "{what}: last arrival {last:.0} s against {straight:.0} s straight"
    );
    summary
}

#[test]
fn antipodal_circles_of_8_and_32_all_arrive_apart() {
    // Everyone meets in the middle: the crowd's detours, not the distance, set the time.
    assert_flies_apart(&antipodal(8, 200.0), 2.0);
    assert_flies_apart(&antipodal(32, 400.0), 2.0);
}

/// Slow in a debug build (N = 256 is 1,236 s of flight for 256 UAVs: minutes even in release),
/// so run on demand: `cargo test --release -p hil --test flight_crowds -- --ignored`.
#[test]
#[ignore = "minutes of simulation: cargo test --release -p hil --test flight_crowds -- --ignored"]
fn antipodal_circles_of_128_and_256_all_arrive_apart() {
    let runs: Vec<_> = [(128, 1200.0), (256, 2400.0)]
        .into_iter()
        .map(|(n, r)| std::thread::spawn(move || assert_flies_apart(&antipodal(n, r), 2.0)))
        .collect();
    for run in runs {
        run.join().expect("an antipodal circle flies apart");
    }
}

#[test]
fn a_column_of_eight_gets_round_one_wall() {
    // A 20 x 200 m wall between a column of eight (20 m apart, x = -150) and their goals
    // (x = +150, the column reversed, so the UAVs also cross each other behind the wall).
    let wall = Obstacle::Polygon {
        vertices: vec![
            [-10.0, -100.0],
            [10.0, -100.0],
            [10.0, 100.0],
            [-10.0, 100.0],
        ],
    };
    let uavs = (0..8u32)
        .map(|i| {
            let y = -70.0 + 20.0 * f64::from(i);
            goto(i + 1, [-150.0, y], [150.0, -y])
        })
        .collect();
    let s = crowd("column-at-a-wall", uavs, vec![wall], 600.0);
    assert_flies_apart(&s, 2.5);
}
