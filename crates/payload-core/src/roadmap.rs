//! The route layer's map: the mission's obstacles expanded by the planning width, as convex
//! regions, and shortest paths between them on a visibility graph of their corners.
//!
//! The velocity obstacle is a local method: in front of a broad wall or inside a U-shaped
//! pocket the cheapest admissible velocity is to stop, and it never finds the way out. The
//! roadmap gives guidance the intermediate waypoint to head for instead, so that the desired
//! velocity already passes the obstacles and the VO only has to deal with what it is good at
//! (neighbours, and the last metres along a wall).

use glam::DVec2;

/// How far outside the avoidance's expanded obstacles (R plus margin) the route runs (m). A
/// route on the expanded boundary leaves no room there: two UAVs meeting head-on on it must
/// both turn right, and the one on the obstacle's side cannot (in the random campaign such
/// routes round a central circle brought pairs to 11 m). Half the planning width is the
/// share of a head-on pass each UAV takes.
pub const ROUTE_CLEARANCE_M: f64 = 10.0;
/// Sides of the polygon that stands for a circle (circumscribed, so it contains the circle).
const CIRCLE_SIDES: usize = 16;
/// How far into a region a leg may reach (m), or deeper than its end inside one: see
/// `Region::blocks`. Far less than [`ROUTE_CLEARANCE_M`], so legs stay outside the VO's
/// expanded obstacles.
const DEPTH_TOLERANCE_M: f64 = 1.0;
/// Geometric tolerance (m).
const EPS: f64 = 1e-6;

/// One convex region a route must not cross: `n·x <= d` for every plane `(n, d)`.
#[derive(Clone, Debug)]
struct Region {
    vertices: Vec<DVec2>,
    planes: Vec<(DVec2, f64)>,
    center: DVec2,
    radius: f64,
}

impl Region {
    /// A region from counter-clockwise convex `vertices`, pushed out by `extra` metres.
    fn new(vertices: &[DVec2], extra: f64) -> Option<Self> {
        let n = vertices.len();
        if n < 3 {
            return None;
        }
        let ccw = signed_area(vertices) > 0.0;
        let v: Vec<DVec2> = if ccw {
            vertices.to_vec()
        } else {
            vertices.iter().rev().copied().collect()
        };
        let mut planes = Vec::with_capacity(n);
        for i in 0..n {
            let e = v[(i + 1) % n] - v[i];
            let normal = DVec2::new(e.y, -e.x).normalize_or_zero();
            if normal != DVec2::ZERO {
                planes.push((normal, normal.dot(v[i]) + extra));
            }
        }
        if planes.len() < 3 {
            return None;
        }
        // The corners of the pushed-out polygon: consecutive planes intersected.
        let m = planes.len();
        let mut corners = Vec::with_capacity(m);
        for i in 0..m {
            let (n0, d0) = planes[(i + m - 1) % m];
            let (n1, d1) = planes[i];
            let det = n0.perp_dot(n1);
            if det.abs() < 1e-12 {
                continue;
            }
            corners.push(DVec2::new(d0 * n1.y - d1 * n0.y, n0.x * d1 - n1.x * d0) / det);
        }
        let center = corners.iter().copied().sum::<DVec2>() / corners.len().max(1) as f64;
        let radius = corners
            .iter()
            .map(|c| c.distance(center))
            .fold(0.0, f64::max);
        Some(Self {
            vertices: corners,
            planes,
            center,
            radius,
        })
    }

    /// Depth of `p` inside (positive) or distance outside (negative), by the planes.
    fn depth(&self, p: DVec2) -> f64 {
        self.planes
            .iter()
            .map(|&(n, d)| d - n.dot(p))
            .fold(f64::INFINITY, f64::min)
    }

    /// Rate of change of the depth at `p` (inside) when moving along `dir`.
    fn depth_slope(&self, p: DVec2, dir: DVec2) -> f64 {
        let depth = self.depth(p);
        self.planes
            .iter()
            .filter(|&&(n, d)| d - n.dot(p) <= depth + EPS)
            .map(|&(n, _)| -n.dot(dir))
            .fold(f64::INFINITY, f64::min)
    }

    /// True when the segment `a → b` goes through the region's interior. A segment with an
    /// end inside is allowed as long as it never gets deeper than that end: it leaves (or
    /// reaches) the region by the way out.
    fn blocks(&self, a: DVec2, b: DVec2) -> bool {
        if segment_distance(self.center, a, b) >= self.radius {
            return false;
        }
        let (da, db) = (self.depth(a), self.depth(b));
        if da <= DEPTH_TOLERANCE_M && db <= DEPTH_TOLERANCE_M {
            return self.crosses_interior(a, b);
        }
        // The depth along a segment is concave, so it stays below its value at an end plus
        // the slope there (per whole segment): a leg that leaves along the boundary (slope
        // about 0, either sign from one command to the next) must not flicker in and out.
        let dir = b - a;
        let falls_from_a = da > DEPTH_TOLERANCE_M && self.depth_slope(a, dir) <= DEPTH_TOLERANCE_M;
        let falls_from_b = db > DEPTH_TOLERANCE_M && self.depth_slope(b, -dir) <= DEPTH_TOLERANCE_M;
        !(falls_from_a || falls_from_b)
    }

    /// Cyrus–Beck clipping against the planes shrunk by [`DEPTH_TOLERANCE_M`]: a positive
    /// length left inside means the segment crosses the interior. Touching an edge or corner
    /// does not, nor does cutting a corner by less than the tolerance: a UAV a little off a
    /// leg that wraps round a corner still sees the corner's waypoint.
    fn crosses_interior(&self, a: DVec2, b: DVec2) -> bool {
        let dir = b - a;
        let len = dir.length();
        if len < EPS {
            return self.depth(a) > DEPTH_TOLERANCE_M;
        }
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        for &(n, d) in &self.planes {
            let denom = n.dot(dir);
            let num = d - DEPTH_TOLERANCE_M - n.dot(a);
            if denom.abs() < 1e-15 {
                if num < 0.0 {
                    return false;
                }
                continue;
            }
            let t = num / denom;
            if denom > 0.0 {
                t1 = t1.min(t);
            } else {
                t0 = t0.max(t);
            }
            if t0 >= t1 {
                return false;
            }
        }
        (t1 - t0) * len > EPS
    }
}

/// What a planned path is, for the trace.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathKind {
    /// Nothing in the way: straight to the goal.
    Direct,
    /// Round the obstacles by their corners.
    AroundObstacles,
    /// The start was inside an expanded obstacle: first out to the nearest free point.
    FromNearestFreePoint,
    /// The goal is inside an expanded obstacle: to the nearest free point, then towards the
    /// goal as far as the avoidance allows.
    ToNearestFreePoint,
    /// No way round was found: straight at the goal, the VO alone keeps the UAV safe.
    Unreachable,
    /// Stuck on a straight leg: a side-step first, then the route (see `navigator`).
    SideStep,
}

/// A planned path: the waypoints after the start, the last one the goal.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    /// Waypoints, ending at the goal.
    pub waypoints: Vec<DVec2>,
    /// How it was found.
    pub kind: PathKind,
}

/// The obstacles of a mission as a route planner sees them (see the module docs).
#[derive(Clone, Debug, Default)]
pub struct Roadmap {
    regions: Vec<Region>,
    /// Corners of the regions that lie outside every region: the graph's nodes.
    nodes: Vec<DVec2>,
    /// Visibility between nodes, built on the first plan that needs it.
    adjacency: Option<Vec<Vec<(usize, f64)>>>,
}

impl Roadmap {
    /// The roadmap of `obstacles` (preprocessed by the avoidance: its expanded convex pieces)
    /// and of the `circles` `(centre, radius)` of the mission, all expanded by the planning
    /// width and [`ROUTE_CLEARANCE_M`].
    pub fn new(obstacles: &avoid::Obstacles, circles: &[(DVec2, f64)]) -> Self {
        let width = obstacles.planning_width_m();
        let mut regions: Vec<Region> = obstacles
            .convex_pieces()
            .filter_map(|p| Region::new(p.expanded, ROUTE_CLEARANCE_M))
            .collect();
        let half = std::f64::consts::PI / CIRCLE_SIDES as f64;
        for &(c, r) in circles {
            let outer = (r + width + ROUTE_CLEARANCE_M) / half.cos();
            let v: Vec<DVec2> = (0..CIRCLE_SIDES)
                .map(|k| c + outer * DVec2::from_angle(2.0 * half * k as f64))
                .collect();
            regions.extend(Region::new(&v, 0.0));
        }
        let mut nodes = Vec::new();
        for (i, region) in regions.iter().enumerate() {
            for &v in &region.vertices {
                // A corner nudged outwards, so that it is not on its own region's boundary.
                let p = v + (v - region.center).normalize_or_zero() * 0.01;
                let free = regions
                    .iter()
                    .enumerate()
                    .all(|(j, r)| j == i || r.depth(p) <= EPS);
                if free && region.depth(p) <= EPS {
                    nodes.push(p);
                }
            }
        }
        Self {
            regions,
            nodes,
            adjacency: None,
        }
    }

    /// True when there is no obstacle to plan around.
    pub fn is_empty(&self) -> bool {
        self.regions.is_empty()
    }

    /// True when the straight leg `a → b` crosses no region (ends inside one may leave it).
    pub fn visible(&self, a: DVec2, b: DVec2) -> bool {
        self.regions.iter().all(|r| !r.blocks(a, b))
    }

    /// How deep `p` lies in the regions (m; 0 when outside all of them).
    fn depth(&self, p: DVec2) -> f64 {
        self.regions.iter().map(|r| r.depth(p)).fold(0.0, f64::max)
    }

    /// True when `p` lies inside some region.
    pub fn inside(&self, p: DVec2) -> bool {
        self.regions.iter().any(|r| r.depth(p) > EPS)
    }

    /// The free point nearest to `p` (outside every region); `p` itself when it is free, or
    /// when no free point is found on the regions' boundaries.
    pub fn nearest_free_point(&self, p: DVec2) -> DVec2 {
        if !self.inside(p) {
            return p;
        }
        let mut best: Option<(f64, DVec2)> = None;
        for region in &self.regions {
            let n = region.vertices.len();
            for i in 0..n {
                let (a, b) = (region.vertices[i], region.vertices[(i + 1) % n]);
                let q = closest_on_segment(p, a, b);
                let out = (q - region.center).normalize_or_zero();
                let normal = (b - a).perp().normalize_or_zero() * -1.0;
                for c in [q + normal * 0.05, q + out * 0.05] {
                    let d = c.distance(p);
                    if best.is_none_or(|(bd, _)| d < bd) && !self.inside(c) {
                        best = Some((d, c));
                    }
                }
            }
        }
        best.map_or(p, |(_, c)| c)
    }

    /// The shortest path from `start` to `goal` that crosses no region, avoiding the nodes
    /// listed in `banned` (e.g. the corner at which the UAV got stuck) when it can.
    pub fn plan(&mut self, start: DVec2, goal: DVec2, banned: &[DVec2]) -> Path {
        // A goal within the route's clearance band is reachable (the VO allows it); a deeper
        // one is not: the route ends at its nearest free point (then heads for the goal).
        let reachable_goal = self.depth(goal) <= ROUTE_CLEARANCE_M;
        if reachable_goal && self.visible(start, goal) {
            return Path {
                waypoints: vec![goal],
                kind: PathKind::Direct,
            };
        }
        if reachable_goal && let Some(w) = self.shortest(start, goal, banned) {
            return Path {
                waypoints: w,
                kind: PathKind::AroundObstacles,
            };
        }
        let free_start = self.nearest_free_point(start);
        if reachable_goal
            && free_start != start
            && let Some(w) = self.shortest(free_start, goal, banned)
        {
            let mut waypoints = vec![free_start];
            waypoints.extend(w);
            return Path {
                waypoints,
                kind: PathKind::FromNearestFreePoint,
            };
        }
        let free_goal = self.nearest_free_point(goal);
        if free_goal != goal {
            let from = if self.inside(start) {
                free_start
            } else {
                start
            };
            let mut waypoints = if from != start { vec![from] } else { vec![] };
            if self.visible(from, free_goal) {
                waypoints.push(free_goal);
            } else if let Some(w) = self.shortest(from, free_goal, banned) {
                waypoints.extend(w);
            }
            if waypoints.last() == Some(&free_goal) {
                waypoints.push(goal);
                return Path {
                    waypoints,
                    kind: PathKind::ToNearestFreePoint,
                };
            }
        }
        Path {
            waypoints: vec![goal],
            kind: PathKind::Unreachable,
        }
    }

    /// Dijkstra on the visibility graph with `start` and `goal` joined to the nodes they see.
    fn shortest(&mut self, start: DVec2, goal: DVec2, banned: &[DVec2]) -> Option<Vec<DVec2>> {
        self.build_adjacency();
        let n = self.nodes.len();
        let adjacency = self.adjacency.as_ref()?;
        let usable: Vec<bool> = (0..n)
            .map(|i| banned.iter().all(|b| b.distance(self.nodes[i]) > 0.5))
            .collect();
        let sees_goal: Vec<bool> = (0..n)
            .map(|i| usable[i] && self.visible(self.nodes[i], goal))
            .collect();
        // dist over nodes; n is the goal.
        let mut dist = vec![f64::INFINITY; n + 1];
        let mut prev = vec![usize::MAX; n + 1];
        let mut done = vec![false; n + 1];
        for i in 0..n {
            if usable[i] && self.visible(start, self.nodes[i]) {
                dist[i] = start.distance(self.nodes[i]);
            }
        }
        loop {
            let u = (0..=n)
                .filter(|&i| !done[i] && dist[i].is_finite())
                .min_by(|&a, &b| dist[a].total_cmp(&dist[b]))?;
            if u == n {
                break;
            }
            done[u] = true;
            if sees_goal[u] {
                let d = dist[u] + self.nodes[u].distance(goal);
                if d < dist[n] {
                    dist[n] = d;
                    prev[n] = u;
                }
            }
            for &(v, w) in &adjacency[u] {
                if usable[v] && dist[u] + w < dist[v] {
                    dist[v] = dist[u] + w;
                    prev[v] = u;
                }
            }
        }
        let mut waypoints = vec![goal];
        let mut at = prev[n];
        while at != usize::MAX {
            waypoints.push(self.nodes[at]);
            at = prev[at];
        }
        waypoints.reverse();
        Some(waypoints)
    }

    /// The node-to-node visibility, computed once.
    fn build_adjacency(&mut self) {
        if self.adjacency.is_some() {
            return;
        }
        let n = self.nodes.len();
        let mut adjacency = vec![Vec::new(); n];
        for i in 0..n {
            for j in i + 1..n {
                let (a, b) = (self.nodes[i], self.nodes[j]);
                if self.visible(a, b) {
                    let w = a.distance(b);
                    adjacency[i].push((j, w));
                    adjacency[j].push((i, w));
                }
            }
        }
        self.adjacency = Some(adjacency);
    }
}

/// Length of the path from `position` through `waypoints` (m).
pub fn path_length(position: DVec2, waypoints: &[DVec2]) -> f64 {
    let mut at = position;
    let mut total = 0.0;
    for &w in waypoints {
        total += at.distance(w);
        at = w;
    }
    total
}

fn signed_area(v: &[DVec2]) -> f64 {
    let n = v.len();
    0.5 * (0..n).map(|i| v[i].perp_dot(v[(i + 1) % n])).sum::<f64>()
}

fn closest_on_segment(p: DVec2, a: DVec2, b: DVec2) -> DVec2 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    a + ab * t
}

fn segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    p.distance(closest_on_segment(p, a, b))
}
