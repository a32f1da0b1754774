//! Signed distance from a point to a scenario obstacle's boundary: the judge's own geometry,
//! independent of the avoidance's (a judge that shared the avoidance's code would share its
//! bugs); the obstacle type is the scenario's, the one definition.

use scenario::Obstacle;

/// Distance from `p` to the obstacle's boundary: positive outside, negative inside.
pub fn signed_distance(obstacle: &Obstacle, p: [f64; 2]) -> f64 {
    match obstacle {
        Obstacle::Circle { center, radius_m } => {
            (p[0] - center[0]).hypot(p[1] - center[1]) - radius_m
        }
        Obstacle::Polygon { vertices } => polygon_signed_distance(vertices, p),
    }
}

fn polygon_signed_distance(vertices: &[[f64; 2]], p: [f64; 2]) -> f64 {
    let n = vertices.len();
    if n == 0 {
        return f64::INFINITY;
    }
    let mut nearest = f64::INFINITY;
    let mut inside = false;
    for i in 0..n {
        let a = vertices[i];
        let b = vertices[(i + 1) % n];
        nearest = nearest.min(segment_distance(a, b, p));
        // Even-odd rule: count edges crossing the horizontal ray to the right of p.
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    if inside { -nearest } else { nearest }
}

fn segment_distance(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let s = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - s * dx).hypot(p[1] - a[1] - s * dy)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circle_and_polygon_distances_are_signed() {
        let c = Obstacle::Circle {
            center: [0.0, 0.0],
            radius_m: 10.0,
        };
        assert_eq!(signed_distance(&c, [20.0, 0.0]), 10.0);
        assert_eq!(signed_distance(&c, [5.0, 0.0]), -5.0);
        // A U: the pocket between the arms is outside.
        let u = Obstacle::Polygon {
            vertices: vec![
                [0.0, 0.0],
                [30.0, 0.0],
                [30.0, 30.0],
                [20.0, 30.0],
                [20.0, 10.0],
                [10.0, 10.0],
                [10.0, 30.0],
                [0.0, 30.0],
            ],
        };
        assert!((signed_distance(&u, [15.0, 20.0]) - 5.0).abs() < 1e-12);
        assert!((signed_distance(&u, [5.0, 20.0]) + 5.0).abs() < 1e-12);
        assert!((signed_distance(&u, [-3.0, 0.0]) - 3.0).abs() < 1e-12);
    }
}
