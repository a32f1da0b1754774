//! When a straight flight first comes within a safe distance of a disc or a polygon: what the
//! decision record reports for each constraint (ORCA's linear program does not say it).

use avoid::DVec2;

/// The first `t ≥ 0` at which `q + v·t` lies within `r` of the origin; `Some(0)` if it already
/// does, `None` if never.
pub(crate) fn to_disc(q: DVec2, v: DVec2, r: f64) -> Option<f64> {
    let c = q.length_squared() - r * r;
    if c <= 0.0 {
        return Some(0.0);
    }
    let a = v.length_squared();
    let b = q.dot(v);
    if a == 0.0 || b >= 0.0 {
        return None;
    }
    let disc = b * b - a * c;
    (disc >= 0.0).then(|| (-b - disc.sqrt()) / a)
}

/// The first `t ≥ 0` at which `p + v·t` comes within `width` of the polygon (inside counts as
/// within); `Some(0)` if it already is, `None` if never. `vertices` counter-clockwise.
pub(crate) fn to_polygon(vertices: &[DVec2], p: DVec2, v: DVec2, width: f64) -> Option<f64> {
    if polygon_clearance(vertices, p) <= width {
        return Some(0.0);
    }
    let n = vertices.len();
    let mut first: Option<f64> = None;
    let mut keep = |t: Option<f64>| {
        if let Some(t) = t {
            first = Some(first.map_or(t, |f| f.min(t)));
        }
    };
    for i in 0..n {
        let a = vertices[i];
        let b = vertices[(i + 1) % n];
        keep(to_disc(p - a, v, width));
        // Outside and not yet within `width`, the first contact with an edge's interior is on
        // its outer side: the line `width` out along its outward normal.
        let edge = b - a;
        let len = edge.length();
        if len == 0.0 {
            continue;
        }
        let along = edge / len;
        let normal = DVec2::new(along.y, -along.x);
        let closing = v.dot(normal);
        if closing >= 0.0 {
            continue;
        }
        let t = (width - (p - a).dot(normal)) / closing;
        let s = (p + v * t - a).dot(along);
        if t >= 0.0 && (0.0..=len).contains(&s) {
            keep(Some(t));
        }
    }
    first
}

/// Distance from `p` to the polygon's boundary, negative inside (even-odd rule).
pub(crate) fn polygon_clearance(vertices: &[DVec2], p: DVec2) -> f64 {
    let n = vertices.len();
    let mut nearest = f64::INFINITY;
    let mut inside = false;
    for i in 0..n {
        let a = vertices[i];
        let b = vertices[(i + 1) % n];
        let edge = b - a;
        let s = if edge.length_squared() > 0.0 {
            ((p - a).dot(edge) / edge.length_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        nearest = nearest.min(p.distance(a + edge * s));
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
            inside = !inside;
        }
    }
    if inside { -nearest } else { nearest }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Vec<DVec2> {
        [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)]
            .iter()
            .map(|&(x, y)| DVec2::new(x, y))
            .collect()
    }

    #[test]
    fn a_disc_is_met_where_the_ray_enters_it() {
        let t = to_disc(DVec2::new(-20.0, 0.0), DVec2::new(2.0, 0.0), 5.0);
        assert!((t.unwrap() - 7.5).abs() < 1e-12);
        assert_eq!(
            to_disc(DVec2::new(-20.0, 0.0), DVec2::new(-2.0, 0.0), 5.0),
            None
        );
        assert_eq!(
            to_disc(DVec2::new(-20.0, 9.0), DVec2::new(2.0, 0.0), 5.0),
            None
        );
        assert_eq!(to_disc(DVec2::new(1.0, 0.0), DVec2::ZERO, 5.0), Some(0.0));
    }

    #[test]
    fn a_polygon_is_met_on_an_edge_or_at_a_corner() {
        let sq = square();
        // Head-on to the west edge, 3 m of width: contact 3 m before it.
        let t = to_polygon(&sq, DVec2::new(-20.0, 5.0), DVec2::new(1.0, 0.0), 3.0);
        assert!((t.unwrap() - 17.0).abs() < 1e-12);
        // Past the south-west corner diagonally: the corner's disc.
        let t = to_polygon(&sq, DVec2::new(-10.0, -10.0), DVec2::new(1.0, 1.0), 3.0);
        let expected = (200f64.sqrt() - 3.0) / 2f64.sqrt();
        assert!((t.unwrap() - expected).abs() < 1e-9);
        // Flying by 4 m south of it: never within 3 m.
        assert_eq!(
            to_polygon(&sq, DVec2::new(-20.0, -4.0), DVec2::new(1.0, 0.0), 3.0),
            None
        );
    }

    #[test]
    fn clearance_is_negative_inside() {
        let sq = square();
        assert!((polygon_clearance(&sq, DVec2::new(5.0, 2.0)) + 2.0).abs() < 1e-12);
        assert!((polygon_clearance(&sq, DVec2::new(13.0, 14.0)) - 5.0).abs() < 1e-12);
    }
}
