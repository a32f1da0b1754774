//! The agents of the decision benches: `avoid`'s and `orca`'s (which includes this file), so
//! that the two methods are timed on the same neighbours and obstacles.

use avoid::{DVec2, Neighbour, ObstacleShape, Obstacles, Params};

/// Neighbours on a spiral around the own UAV (25–73 m away), each flying a different way, so
/// that several cones overlap the desired velocity.
pub fn neighbours(n: usize) -> Vec<Neighbour> {
    // Half the default safe distance each: the paper's 15 m between two UAVs.
    let radius_m = Params::default().safe_distance_m / 2.0;
    (0..n)
        .map(|k| {
            let a = k as f64 * 2.399_963;
            let r = 25.0 + 48.0 * (k as f64 + 0.5) / n.max(1) as f64;
            let pos = DVec2::from_angle(a) * r;
            let vel = DVec2::from_angle(a * 1.7 + 1.0) * 4.0;
            Neighbour {
                id: k as u32 + 2,
                position: pos.extend(60.0),
                velocity: vel.extend(0.0),
                priority: 1 + (k % 3) as u8,
                age_s: 0.3,
                radius_m,
            }
        })
        .collect()
}

pub fn obstacles(with: bool, params: &Params) -> Obstacles {
    if !with {
        return Obstacles::empty();
    }
    let v = |pts: &[(f64, f64)]| pts.iter().map(|&(x, y)| DVec2::new(x, y)).collect();
    Obstacles::new(
        &[
            ObstacleShape::Circle {
                center: DVec2::new(80.0, 10.0),
                radius_m: 30.0,
            },
            ObstacleShape::Polygon {
                vertices: v(&[(-60.0, 50.0), (-20.0, 50.0), (-20.0, 90.0), (-60.0, 90.0)]),
            },
            ObstacleShape::Polygon {
                vertices: v(&[
                    (0.0, -90.0),
                    (80.0, -90.0),
                    (80.0, -65.0),
                    (25.0, -65.0),
                    (25.0, -40.0),
                    (0.0, -40.0),
                ]),
            },
        ],
        params,
    )
    .expect("valid obstacles")
}
