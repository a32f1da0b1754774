//! Obstacle placement: random shapes that keep clear (by R = safe distance + margin) of every
//! start and route point, and leave room for a UAV between any two obstacles.

use std::f64::consts::PI;

use rand::Rng;
use scenario::Obstacle;

use super::layout::round;
use super::model::{ObstacleShape, ObstacleSpec, Range};

/// Placement attempts per obstacle before it is left out.
const ATTEMPTS: usize = 200;

/// A placed obstacle and its circumscribed circle.
struct Placed {
    center: [f64; 2],
    radius: f64,
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Up to `count` obstacles in the square of side `a` (fewer when the points leave no room).
pub(crate) fn place(
    spec: &ObstacleSpec,
    count: usize,
    a: f64,
    points: &[[f64; 2]],
    clearance: f64,
    rng: &mut impl Rng,
) -> Vec<Obstacle> {
    let mut placed: Vec<Placed> = Vec::new();
    let mut out = Vec::new();
    for _ in 0..count {
        let shape = spec.kinds[rng.random_range(0..spec.kinds.len())];
        let radius = spec.size_m.draw(rng) / 2.0;
        let inner = 0.4 * a - radius;
        for _ in 0..ATTEMPTS {
            let c = if inner > 0.0 {
                [
                    round(rng.random_range(-inner..=inner)),
                    round(rng.random_range(-inner..=inner)),
                ]
            } else {
                [0.0, 0.0]
            };
            // The shape lies inside its circle, so clearing the circle clears the shape.
            let clear_points = points.iter().all(|p| dist(*p, c) >= radius + clearance);
            let clear_others = placed
                .iter()
                .all(|o| dist(o.center, c) >= o.radius + radius + 2.0 * clearance);
            if clear_points && clear_others {
                out.push(shape_at(shape, c, radius, rng));
                placed.push(Placed { center: c, radius });
                break;
            }
        }
    }
    out
}

fn shape_at(shape: ObstacleShape, c: [f64; 2], r: f64, rng: &mut impl Rng) -> Obstacle {
    // Vertices rounded inwards (towards the centre) stay inside the circle of radius r.
    let at = |t: f64, rr: f64| {
        let (s, co) = t.sin_cos();
        let rr = rr - 0.1;
        [round(c[0] + rr * co), round(c[1] + rr * s)]
    };
    let phase = rng.random_range(0.0..2.0 * PI);
    match shape {
        ObstacleShape::Circle => Obstacle::Circle {
            center: c,
            radius_m: ((r * 10.0).floor() / 10.0).max(0.1),
        },
        ObstacleShape::Convex => {
            // Vertices on the circle, in angle order: always convex and simple.
            let m = rng.random_range(3..=7);
            let step = 2.0 * PI / m as f64;
            let vertices = (0..m)
                .map(|i| {
                    at(
                        phase + step * (i as f64 + rng.random_range(-0.25..=0.25)),
                        r,
                    )
                })
                .collect();
            Obstacle::Polygon { vertices }
        }
        ObstacleShape::Nonconvex => {
            // A star: outer and inner vertices alternate; star-shaped about c, hence simple.
            let m = rng.random_range(3..=5);
            let step = PI / m as f64;
            let inner = Range {
                lo: 0.35 * r,
                hi: 0.6 * r,
            }
            .draw(rng);
            let vertices = (0..2 * m)
                .map(|i| at(phase + step * i as f64, if i % 2 == 0 { r } else { inner }))
                .collect();
            Obstacle::Polygon { vertices }
        }
    }
}
