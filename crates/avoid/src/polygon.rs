//! Polygon geometry of section 3.3.3: area and centroid (equations 6–8), validation, convex
//! decomposition (Figure 10) and expansion by the safe width (Figure 11).

use geo::{ConvexHull, LineString, MultiPoint, Point, Polygon, TriangulateEarcut};
use glam::DVec2;

/// Signed area of a closed polygon, equation 8 (positive when the vertices run
/// counter-clockwise). The closing edge from the last vertex to the first is implied.
pub fn signed_area(vertices: &[DVec2]) -> f64 {
    let n = vertices.len();
    let mut twice = 0.0;
    for i in 0..n {
        let a = vertices[i];
        let b = vertices[(i + 1) % n];
        twice += a.x * b.y - b.x * a.y;
    }
    0.5 * twice
}

/// Centroid `(C_x, C_y)` of a closed polygon, equations 6 and 7. `None` when the area is
/// (numerically) zero.
pub fn centroid(vertices: &[DVec2]) -> Option<DVec2> {
    let n = vertices.len();
    let area = signed_area(vertices);
    if n < 3 || !area.is_finite() || area.abs() < 1e-12 {
        return None;
    }
    let mut c = DVec2::ZERO;
    for i in 0..n {
        let a = vertices[i];
        let b = vertices[(i + 1) % n];
        let k = a.x * b.y - b.x * a.y;
        c.x += (a.x + b.x) * k;
        c.y += (a.y + b.y) * k;
    }
    Some(c / (6.0 * area))
}

/// True when every turn of the closed polygon bends the same way (collinear turns allowed).
pub fn is_convex(vertices: &[DVec2]) -> bool {
    let n = vertices.len();
    if n < 3 {
        return false;
    }
    let sign = signed_area(vertices).signum();
    (0..n).all(|i| {
        let a = vertices[i];
        let b = vertices[(i + 1) % n];
        let c = vertices[(i + 2) % n];
        let (e1, e2) = (b - a, c - b);
        sign * e1.perp_dot(e2) >= -1e-9 * e1.length() * e2.length()
    })
}

/// Drops a repeated closing vertex, consecutive duplicates and straight-through collinear
/// vertices. Returns `Err(vertex)` for a spike (an edge that doubles back on its predecessor),
/// which makes the boundary overlap itself.
pub(crate) fn clean(vertices: &[DVec2]) -> Result<Vec<DVec2>, usize> {
    let mut v: Vec<DVec2> = Vec::with_capacity(vertices.len());
    for &p in vertices {
        if v.last()
            .is_none_or(|&q: &DVec2| q.distance_squared(p) > 1e-18)
        {
            v.push(p);
        }
    }
    while v.len() > 1 && v[0].distance_squared(v[v.len() - 1]) <= 1e-18 {
        v.pop();
    }
    // Remove straight-through vertices until none is left (removing one can expose another).
    loop {
        let n = v.len();
        if n < 3 {
            return Ok(v);
        }
        let mut removed = false;
        for i in 0..n {
            let a = v[(i + n - 1) % n];
            let b = v[i];
            let c = v[(i + 1) % n];
            let (e1, e2) = (b - a, c - b);
            if e1.perp_dot(e2).abs() <= 1e-12 * e1.length() * e2.length() {
                if e1.dot(e2) < 0.0 {
                    return Err(i);
                }
                v.remove(i);
                removed = true;
                break;
            }
        }
        if !removed {
            return Ok(v);
        }
    }
}

fn segments_touch(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    let o = |p: DVec2, q: DVec2, r: DVec2| (q - p).perp_dot(r - p);
    let on = |p: DVec2, q: DVec2, r: DVec2| {
        r.x >= p.x.min(q.x) - 1e-12
            && r.x <= p.x.max(q.x) + 1e-12
            && r.y >= p.y.min(q.y) - 1e-12
            && r.y <= p.y.max(q.y) + 1e-12
    };
    let (d1, d2, d3, d4) = (o(c, d, a), o(c, d, b), o(a, b, c), o(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on(c, d, a))
        || (d2 == 0.0 && on(c, d, b))
        || (d3 == 0.0 && on(a, b, c))
        || (d4 == 0.0 && on(a, b, d))
}

/// The first pair of non-adjacent edges `(i, j)` that touch or cross; edge `i` runs from vertex
/// `i` to vertex `i + 1`.
pub(crate) fn self_intersection(v: &[DVec2]) -> Option<(usize, usize)> {
    let n = v.len();
    for i in 0..n {
        for j in i + 1..n {
            if j == i + 1 || (i == 0 && j == n - 1) {
                continue;
            }
            if segments_touch(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]) {
                return Some((i, j));
            }
        }
    }
    None
}

/// Splits a simple polygon into convex pieces (Figure 10): geo's ear-cut triangulation, then
/// Hertel–Mehlhorn — remove every diagonal whose removal keeps both neighbouring pieces convex.
/// At most four times the optimal number of pieces; the pieces tile the polygon exactly. Each
/// piece is counter-clockwise. The input must be simple (see [`crate::Obstacles::new`]).
pub fn convex_decomposition(vertices: &[DVec2]) -> Vec<Vec<DVec2>> {
    let mut v = vertices.to_vec();
    if signed_area(&v) < 0.0 {
        v.reverse();
    }
    if v.len() < 3 {
        return Vec::new();
    }
    if is_convex(&v) {
        return vec![v];
    }
    let mut ring: Vec<(f64, f64)> = v.iter().map(|p| (p.x, p.y)).collect();
    ring.push(ring[0]);
    let raw = Polygon::new(LineString::from(ring), vec![]).earcut_triangles_raw();
    let pts: Vec<DVec2> = raw
        .vertices
        .iter()
        .map(|p| DVec2::new(p[0], p[1]))
        .collect();
    let mut pieces: Vec<Vec<usize>> = raw
        .triangle_indices
        .chunks_exact(3)
        .map(|t| {
            let tri = vec![t[0], t[1], t[2]];
            let area = signed_area(&[pts[t[0]], pts[t[1]], pts[t[2]]]);
            if area < 0.0 {
                vec![t[0], t[2], t[1]]
            } else {
                tri
            }
        })
        .filter(|t| signed_area(&[pts[t[0]], pts[t[1]], pts[t[2]]]).abs() > 1e-12)
        .collect();
    loop {
        let mut merged = None;
        'search: for i in 0..pieces.len() {
            for j in i + 1..pieces.len() {
                if let Some(m) = merge_convex(&pieces[i], &pieces[j], &pts) {
                    merged = Some((i, j, m));
                    break 'search;
                }
            }
        }
        match merged {
            Some((i, j, m)) => {
                pieces[i] = m;
                pieces.remove(j);
            }
            None => break,
        }
    }
    pieces
        .into_iter()
        .map(|p| p.into_iter().map(|k| pts[k]).collect())
        .collect()
}

/// Merges two counter-clockwise pieces sharing an edge when the union is convex.
fn merge_convex(a: &[usize], b: &[usize], pts: &[DVec2]) -> Option<Vec<usize>> {
    let (na, nb) = (a.len(), b.len());
    for k in 0..na {
        let (p, q) = (a[k], a[(k + 1) % na]);
        let Some(m) = (0..nb).find(|&m| b[m] == q && b[(m + 1) % nb] == p) else {
            continue;
        };
        let mut out = Vec::with_capacity(na + nb - 2);
        for s in 0..na {
            out.push(a[(k + 1 + s) % na]);
        }
        for s in 0..nb - 2 {
            out.push(b[(m + 2 + s) % nb]);
        }
        let poly: Vec<DVec2> = out.iter().map(|&i| pts[i]).collect();
        return is_convex(&poly).then_some(out);
    }
    None
}

/// Largest angle between two consecutive tangent directions of a rounded corner. A corner
/// turning by `θ` gets `ceil(θ / step)` vertices at `width / cos(θ / (2 k))` from the original
/// vertex, i.e. at most `1 / cos(step / 2) - 1` (3.5 %) beyond the exact expansion, and only at
/// those vertices: the offset edges are exact. A right-angled corner has 3 vertices.
const JOIN_STEP_RAD: f64 = std::f64::consts::FRAC_PI_6;

/// Expands a convex piece by `width` (Figure 11) and returns it counter-clockwise. The result
/// is the intersection of the half-planes `u·x <= h(u) + width` (`h` the piece's support
/// function) for every edge normal `u` and for directions at most [`JOIN_STEP_RAD`] apart
/// around each corner: a finite subset of the half-planes whose intersection is the exact
/// Minkowski sum with the disc, so the expanded piece always contains "within `width` of the
/// piece" while keeping few vertices (each of them costs in every decision). Expanding the
/// pieces one by one gives the expansion of the whole polygon, because a Minkowski sum
/// distributes over a union.
pub(crate) fn expand_convex(piece: &[DVec2], width: f64) -> Vec<DVec2> {
    let mut v = piece.to_vec();
    if signed_area(&v) < 0.0 {
        v.reverse();
    }
    let n = v.len();
    // Outward unit normal of edge i (from vertex i to i + 1), counter-clockwise winding.
    let normal = |i: usize| {
        let e = v[(i + 1) % n] - v[i];
        DVec2::new(e.y, -e.x).normalize_or_zero()
    };
    let mut points: Vec<Point<f64>> = Vec::new();
    if width > 0.0 && n >= 3 {
        for (i, &corner) in v.iter().enumerate() {
            let (n0, n1) = (normal((i + n - 1) % n), normal(i));
            if n0 == DVec2::ZERO || n1 == DVec2::ZERO {
                continue;
            }
            // Turn of the outward normal at vertex i: in [0, π) for a convex piece.
            let turn = n0.perp_dot(n1).atan2(n0.dot(n1)).max(0.0);
            let k = ((turn / JOIN_STEP_RAD).ceil() as usize).max(1);
            let step = turn / k as f64;
            let r = width / (0.5 * step).cos();
            for j in 0..k {
                let u = n0.rotate(DVec2::from_angle((j as f64 + 0.5) * step));
                let p = corner + u * r;
                points.push(Point::new(p.x, p.y));
            }
        }
    } else {
        points = v.iter().map(|p| Point::new(p.x, p.y)).collect();
    }
    if points.len() < 3 {
        // Degenerate piece: circumscribe a 16-gon of the same width around every vertex
        // instead (also a superset of the exact expansion).
        points = piece
            .iter()
            .flat_map(|v| {
                (0..16).map(move |k| {
                    let a = k as f64 * std::f64::consts::TAU / 16.0;
                    let r = width / (std::f64::consts::PI / 16.0).cos();
                    Point::new(v.x + r * a.cos(), v.y + r * a.sin())
                })
            })
            .collect();
    }
    // The hull drops duplicate and collinear points (e.g. at straight-through vertices).
    let hull = MultiPoint::new(points).convex_hull();
    let mut out: Vec<DVec2> = hull
        .exterior()
        .points()
        .map(|p| DVec2::new(p.x(), p.y()))
        .collect();
    if out.len() > 1 && out[0].distance_squared(out[out.len() - 1]) < 1e-18 {
        out.pop();
    }
    if signed_area(&out) < 0.0 {
        out.reverse();
    }
    out
}

/// Distance from `p` to the closest point of segment `ab`.
pub(crate) fn segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + ab * t)
}

/// Even-odd point-in-polygon test.
pub(crate) fn contains(vertices: &[DVec2], p: DVec2) -> bool {
    let n = vertices.len();
    let mut inside = false;
    let mut j = n.wrapping_sub(1);
    for i in 0..n {
        let (a, b) = (vertices[i], vertices[j]);
        if (a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x {
            inside = !inside;
        }
        j = i;
    }
    inside
}

/// Distance from `p` to the polygon's boundary, negative inside.
pub(crate) fn signed_distance(vertices: &[DVec2], p: DVec2) -> f64 {
    let n = vertices.len();
    let d = (0..n)
        .map(|i| segment_distance(p, vertices[i], vertices[(i + 1) % n]))
        .fold(f64::INFINITY, f64::min);
    if contains(vertices, p) { -d } else { d }
}
