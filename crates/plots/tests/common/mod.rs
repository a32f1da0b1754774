//! A synthetic eight-UAV crossing patrol (the layout of DESIGN.md's §5 table) for tests and the
//! example: straight lines at 5 m/s, sampled at 10 Hz, plus three obstacles.

#![allow(dead_code)]

use plots::{Obstacle, SeparationSeries, Track};

/// Sampling period of the synthetic tracks (10 Hz, as in the paper's HIL run).
pub const DT: f64 = 0.1;
const SPEED: f64 = 5.0;

struct Uav {
    id: u32,
    route: Vec<[f64; 2]>,
    delay_s: f64,
}

fn uavs() -> Vec<Uav> {
    let mut out = Vec::new();
    for (k, (id, y)) in [
        (113, -80.0),
        (112, -40.0),
        (110, 0.0),
        (111, 40.0),
        (25600, 80.0),
    ]
    .into_iter()
    .enumerate()
    {
        let (l, a, b) = ([-260.0, y], [-200.0, y], [200.0, y]);
        out.push(Uav {
            id,
            route: vec![l, a, b, a, l],
            delay_s: k as f64 * 3.0,
        });
    }
    for (k, (id, x)) in [(102, -40.0), (103, 0.0), (107, 40.0)]
        .into_iter()
        .enumerate()
    {
        let (l, a, b) = ([x, -260.0], [x, -200.0], [x, 200.0]);
        out.push(Uav {
            id,
            route: vec![l, a, b, a, l],
            delay_s: k as f64 * 5.0,
        });
    }
    out
}

/// Position at time `t` along `route` at constant speed, waiting `delay_s` at the start.
fn position(route: &[[f64; 2]], delay_s: f64, t: f64) -> [f64; 2] {
    let mut left = ((t - delay_s) * SPEED).max(0.0);
    for w in route.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        if left <= len {
            let f = left / len;
            return [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
        }
        left -= len;
    }
    route[route.len() - 1]
}

/// Duration that lets every UAV finish its route.
pub fn duration_s() -> f64 {
    uavs()
        .iter()
        .map(|u| {
            let len: f64 = u
                .route
                .windows(2)
                .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
                .sum();
            u.delay_s + len / SPEED
        })
        .fold(0.0, f64::max)
}

fn samples() -> Vec<f64> {
    let n = (duration_s() / DT).ceil() as usize;
    (0..=n).map(|i| i as f64 * DT).collect()
}

/// The eight tracks.
pub fn tracks() -> Vec<Track> {
    let ts = samples();
    uavs()
        .into_iter()
        .map(|u| Track {
            id: u.id,
            points: ts
                .iter()
                .map(|&t| position(&u.route, u.delay_s, t))
                .collect(),
            launch: u.route[0],
            waypoints: vec![u.route[1], u.route[2]],
        })
        .collect()
}

/// The 28 pair separations of [`tracks`] (same time base).
pub fn separations() -> Vec<SeparationSeries> {
    let ts = samples();
    let tr = tracks();
    let mut out = Vec::new();
    for i in 0..tr.len() {
        for j in i + 1..tr.len() {
            let points = ts
                .iter()
                .zip(tr[i].points.iter().zip(&tr[j].points))
                .map(|(&t, (a, b))| (t, (a[0] - b[0]).hypot(a[1] - b[1])))
                .collect();
            out.push(SeparationSeries {
                pair: (tr[i].id, tr[j].id),
                points,
            });
        }
    }
    out
}

/// A circle, a convex and a non-convex polygon, away from the lanes.
pub fn obstacles() -> Vec<Obstacle> {
    vec![
        Obstacle::Circle {
            center: [120.0, 120.0],
            radius_m: 25.0,
        },
        Obstacle::Polygon {
            vertices: vec![
                [-160.0, 100.0],
                [-110.0, 100.0],
                [-110.0, 130.0],
                [-160.0, 130.0],
            ],
        },
        Obstacle::Polygon {
            vertices: vec![
                [100.0, -160.0],
                [160.0, -160.0],
                [160.0, -140.0],
                [120.0, -140.0],
                [120.0, -100.0],
                [100.0, -100.0],
            ],
        },
    ]
}
