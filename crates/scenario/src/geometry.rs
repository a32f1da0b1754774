//! Small planar tests used by validation. Deliberately independent of the `avoid` crate: a
//! scenario check must not change when the avoidance geometry does.

/// Horizontal distance between two points.
pub fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// `p` strictly inside the disc (a point on the rim is outside).
pub fn in_circle(p: [f64; 2], center: [f64; 2], radius: f64) -> bool {
    distance(p, center) < radius
}

/// `p` inside the polygon by the even-odd rule (convex or not, either winding).
/// Points on the boundary may fall either way; validation does not depend on that.
pub fn in_polygon(p: [f64; 2], vertices: &[[f64; 2]]) -> bool {
    let mut inside = false;
    let n = vertices.len();
    for i in 0..n {
        let a = vertices[i];
        let b = vertices[(i + 1) % n];
        // Does the edge cross the horizontal ray going right from p?
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

fn on_segment(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> bool {
    p[0] >= a[0].min(b[0])
        && p[0] <= a[0].max(b[0])
        && p[1] >= a[1].min(b[1])
        && p[1] <= a[1].max(b[1])
}

/// Closed segments `ab` and `cd` share at least one point.
pub fn segments_intersect(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let d1 = cross(c, d, a);
    let d2 = cross(c, d, b);
    let d3 = cross(a, b, c);
    let d4 = cross(a, b, d);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on_segment(c, d, a))
        || (d2 == 0.0 && on_segment(c, d, b))
        || (d3 == 0.0 && on_segment(a, b, c))
        || (d4 == 0.0 && on_segment(a, b, d))
}

/// Why a polygon is not simple, with the edges involved (edge i runs from vertex i to i+1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PolygonDefect {
    /// Vertex `i` and the next one coincide.
    RepeatedVertex(usize),
    /// Edges `i` and `j` cross or touch (`j` is not a neighbour of `i`), or two neighbours fold
    /// back onto each other.
    Crossing(usize, usize),
    /// All vertices on one line.
    ZeroArea,
}

/// The first defect that makes the polygon not simple, if any. O(n²), fine for obstacle outlines.
pub fn polygon_defect(v: &[[f64; 2]]) -> Option<PolygonDefect> {
    let n = v.len();
    let edge = |i: usize| (v[i], v[(i + 1) % n]);
    for i in 0..n {
        let (a, b) = edge(i);
        if a == b {
            return Some(PolygonDefect::RepeatedVertex(i));
        }
    }
    for i in 0..n {
        let (a, b) = edge(i);
        // Neighbour j = i+1 shares vertex b: it is a defect only if it folds back along ab.
        let (_, c) = edge((i + 1) % n);
        if cross(a, b, c) == 0.0
            && (c[0] - b[0]) * (a[0] - b[0]) + (c[1] - b[1]) * (a[1] - b[1]) > 0.0
        {
            return Some(PolygonDefect::Crossing(i, (i + 1) % n));
        }
        for j in (i + 2)..n {
            if i == 0 && j == n - 1 {
                continue; // neighbours through vertex 0
            }
            let (c, d) = edge(j);
            if segments_intersect(a, b, c, d) {
                return Some(PolygonDefect::Crossing(i, j));
            }
        }
    }
    let area2: f64 = (0..n)
        .map(|i| cross([0.0, 0.0], v[i], v[(i + 1) % n]))
        .sum();
    if area2 == 0.0 {
        return Some(PolygonDefect::ZeroArea);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    const SQUARE: [[f64; 2]; 4] = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
    // A "C" shape opening to the east: (7, 5) is in the notch, outside.
    const C_SHAPE: [[f64; 2]; 8] = [
        [0.0, 0.0],
        [10.0, 0.0],
        [10.0, 3.0],
        [3.0, 3.0],
        [3.0, 7.0],
        [10.0, 7.0],
        [10.0, 10.0],
        [0.0, 10.0],
    ];

    #[test]
    fn point_in_convex_and_concave_polygons() {
        assert!(in_polygon([5.0, 5.0], &SQUARE));
        assert!(!in_polygon([15.0, 5.0], &SQUARE));
        assert!(!in_polygon([-1.0, 5.0], &SQUARE));
        assert!(in_polygon([1.0, 5.0], &C_SHAPE));
        assert!(!in_polygon([7.0, 5.0], &C_SHAPE));
        assert!(in_polygon([7.0, 1.0], &C_SHAPE));
    }

    #[test]
    fn point_in_circle_is_strict() {
        assert!(in_circle([1.0, 1.0], [0.0, 0.0], 2.0));
        assert!(!in_circle([2.0, 0.0], [0.0, 0.0], 2.0));
    }

    #[test]
    fn simple_polygons_have_no_defect() {
        assert_eq!(polygon_defect(&SQUARE), None);
        assert_eq!(polygon_defect(&C_SHAPE), None);
        assert_eq!(polygon_defect(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), None);
    }

    #[test]
    fn defects_are_found() {
        let bowtie = [[0.0, 0.0], [10.0, 10.0], [10.0, 0.0], [0.0, 10.0]];
        assert_eq!(polygon_defect(&bowtie), Some(PolygonDefect::Crossing(0, 2)));
        let repeated = [[0.0, 0.0], [0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        assert_eq!(
            polygon_defect(&repeated),
            Some(PolygonDefect::RepeatedVertex(0))
        );
        let spike = [[0.0, 0.0], [10.0, 0.0], [5.0, 0.0], [0.0, 5.0]];
        assert!(matches!(
            polygon_defect(&spike),
            Some(PolygonDefect::Crossing(_, _))
        ));
        let line = [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]];
        assert!(polygon_defect(&line).is_some());
        // Touching at a vertex (figure eight) is not simple either.
        let eight = [
            [0.0, 0.0],
            [2.0, 0.0],
            [1.0, 1.0],
            [2.0, 2.0],
            [0.0, 2.0],
            [1.0, 1.0],
        ];
        assert!(polygon_defect(&eight).is_some());
    }
}
