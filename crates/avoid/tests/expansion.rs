//! The expansion of polygon pieces (Figure 11): it must contain the exact Minkowski sum with
//! the planning width, overshoot it only a little, and keep few vertices.

use avoid::{DVec2, ObstacleShape, Obstacles, Params};
use proptest::prelude::*;

fn segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
    p.distance(a + ab * t)
}

/// Distance from `p` to a convex counter-clockwise polygon (0 inside).
fn convex_distance(poly: &[DVec2], p: DVec2) -> f64 {
    let n = poly.len();
    let inside = (0..n).all(|i| (poly[(i + 1) % n] - poly[i]).perp_dot(p - poly[i]) >= 0.0);
    if inside {
        return 0.0;
    }
    (0..n)
        .map(|i| segment_distance(p, poly[i], poly[(i + 1) % n]))
        .fold(f64::INFINITY, f64::min)
}

fn check_pieces(obs: &Obstacles, width: f64) {
    for piece in obs.convex_pieces() {
        let (orig, exp) = (piece.original, piece.expanded);
        // Every point at exactly `width` from the original piece lies in the expanded one:
        // around each vertex, and along each edge.
        let n = orig.len();
        for (i, &v) in orig.iter().enumerate() {
            for k in 0..720 {
                let q = v + DVec2::from_angle(k as f64 * std::f64::consts::TAU / 720.0) * width;
                assert!(
                    convex_distance(exp, q) <= 1e-6,
                    "{q} within the planning width is outside {exp:?}"
                );
            }
            let (a, b) = (v, orig[(i + 1) % n]);
            let out = (b - a).perp().normalize() * -width;
            for s in 0..=20 {
                let q = a + (b - a) * (s as f64 / 20.0) + out;
                assert!(convex_distance(exp, q) <= 1e-6, "{q} outside {exp:?}");
            }
        }
        // It overshoots by at most 1 / cos(15°) of the width, at its vertices.
        for &e in exp {
            let d = convex_distance(orig, e);
            assert!(
                d <= width / 15f64.to_radians().cos() + 1e-6,
                "vertex {e} is {d} m from the piece"
            );
        }
    }
}

#[test]
fn rectangle_expansion_has_three_vertices_per_corner() {
    let p = Params::default();
    let rect = [(0.0, 0.0), (40.0, 0.0), (40.0, 20.0), (0.0, 20.0)]
        .map(|(x, y)| DVec2::new(x, y))
        .to_vec();
    let obs = Obstacles::new(&[ObstacleShape::Polygon { vertices: rect }], &p).unwrap();
    let piece = obs.convex_pieces().next().unwrap();
    assert_eq!(piece.expanded.len(), 12);
    check_pieces(&obs, obs.planning_width_m());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Star-shaped (often non-convex) polygons with any planning width.
    #[test]
    fn expanded_pieces_contain_the_exact_expansion(
        radii in prop::collection::vec(5.0..60.0f64, 3..9),
        width in 0.5..30.0f64,
    ) {
        let n = radii.len();
        let vertices: Vec<DVec2> = radii
            .iter()
            .enumerate()
            .map(|(k, &r)| DVec2::from_angle(k as f64 * std::f64::consts::TAU / n as f64) * r)
            .collect();
        let p = Params { safe_distance_m: width, margin_m: 0.0, ..Params::default() };
        let obs = Obstacles::new(&[ObstacleShape::Polygon { vertices }], &p).unwrap();
        check_pieces(&obs, width);
    }
}
