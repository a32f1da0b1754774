//! An independent statement of which velocities `decide` may command, for checking it from
//! outside. It follows the definitions of the crate docs (Steps 1–4, "Pass on the right",
//! "Priorities"), but computes them differently: cone edges from angles (`asin`), truncated
//! obstacle cones as "the segment from here to `v τ` meets the expanded obstacle", and distances
//! to each forbidden region, so that a velocity can be called admissible *by a margin*.

#![allow(dead_code)]

use avoid::{Agent, DVec2, Neighbour, ObstacleShape, Obstacles, Params, Variant};

/// A forbidden region of the horizontal velocity plane (open set).
#[derive(Clone, Debug)]
enum Region {
    /// Convex wedge at `apex`, from unit direction `cw` counter-clockwise to `ccw` (< 180°).
    Wedge { apex: DVec2, cw: DVec2, ccw: DVec2 },
    /// `(v - apex)·axis > -speed`: closing in (or not moving apart fast enough).
    HalfPlane {
        apex: DVec2,
        axis: DVec2,
        speed: f64,
    },
    /// Velocities `v` whose segment `[0, v]` meets `blob` (which excludes the origin). Its
    /// boundary is the near side of `blob` and two rays along `cw` / `ccw` from their feet.
    Shadow {
        blob: Blob,
        cw: (DVec2, DVec2),
        ccw: (DVec2, DVec2),
    },
}

#[derive(Clone, Debug)]
enum Blob {
    Disc {
        c: DVec2,
        r: f64,
    },
    /// Convex, counter-clockwise.
    Poly(Vec<DVec2>),
}

/// One velocity obstacle: the region the side rule forbids, and the plain one it relaxes to.
#[derive(Clone, Debug)]
pub struct Entry {
    pub what: String,
    locked: Region,
    plain: Region,
}

/// All velocity obstacles of one decision.
#[derive(Clone, Debug)]
pub struct Oracle {
    pub entries: Vec<Entry>,
}

fn rotate(v: DVec2, angle: f64) -> DVec2 {
    DVec2::from_angle(angle).rotate(v)
}

/// Signed angle from `a` to `b` (counter-clockwise positive).
fn angle(a: DVec2, b: DVec2) -> f64 {
    a.perp_dot(b).atan2(a.dot(b))
}

fn ray_distance(q: DVec2, o: DVec2, d: DVec2) -> f64 {
    let t = (q - o).dot(d).max(0.0);
    q.distance(o + d * t)
}

fn segment_distance(q: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let t = if ab.length_squared() > 0.0 {
        ((q - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    q.distance(a + ab * t)
}

/// Outward normals and offsets of a counter-clockwise convex polygon: inside iff `n·x <= d`.
fn edges(poly: &[DVec2]) -> impl Iterator<Item = (DVec2, f64)> + '_ {
    (0..poly.len()).map(|i| {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        let n = DVec2::new((b - a).y, -(b - a).x).normalize();
        (n, n.dot(a))
    })
}

/// Does the segment `[0, v]` meet the convex polygon shrunk by `shrink`?
fn segment_meets(poly: &[DVec2], v: DVec2, shrink: f64) -> bool {
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    for (n, d) in edges(poly) {
        let (num, den) = (d - shrink, n.dot(v));
        if den.abs() < 1e-300 {
            if num < 0.0 {
                return false;
            }
        } else if den > 0.0 {
            hi = hi.min(num / den);
        } else {
            lo = lo.max(num / den);
        }
    }
    lo < hi
}

impl Region {
    /// Is `v` inside the region shrunk by `shrink` (0: the open region itself)?
    fn inside(&self, v: DVec2, shrink: f64) -> bool {
        match self {
            Region::Wedge { apex, cw, ccw } => {
                let w = v - *apex;
                cw.perp_dot(w) > shrink && w.perp_dot(*ccw) > shrink
            }
            Region::HalfPlane { apex, axis, speed } => (v - *apex).dot(*axis) > -speed + shrink,
            Region::Shadow { blob, .. } => match blob {
                Blob::Disc { c, r } => segment_distance(*c, DVec2::ZERO, v) < r - shrink,
                Blob::Poly(poly) => segment_meets(poly, v, shrink),
            },
        }
    }

    /// Distance from `v` to the region (0 inside).
    fn distance(&self, v: DVec2) -> f64 {
        if self.inside(v, 0.0) {
            return 0.0;
        }
        match self {
            Region::Wedge { apex, cw, ccw } => {
                ray_distance(v, *apex, *cw).min(ray_distance(v, *apex, *ccw))
            }
            Region::HalfPlane { apex, axis, speed } => (-speed - (v - *apex).dot(*axis)).max(0.0),
            Region::Shadow { blob, cw, ccw } => {
                let near = match blob {
                    Blob::Disc { c, r } => (v.distance(*c) - r).max(0.0),
                    Blob::Poly(poly) => (0..poly.len())
                        .map(|i| segment_distance(v, poly[i], poly[(i + 1) % poly.len()]))
                        .fold(f64::INFINITY, f64::min),
                };
                near.min(ray_distance(v, cw.0, cw.1))
                    .min(ray_distance(v, ccw.0, ccw.1))
            }
        }
    }
}

impl Oracle {
    /// The velocity obstacles `decide(p, own, desired, nbs, obs)` must respect, `obs` having
    /// been built from `shapes` with the same `p` (the parameters must be valid).
    pub fn new(
        p: &Params,
        own: &Agent,
        desired: DVec2,
        nbs: &[Neighbour],
        shapes: &[ObstacleShape],
        obs: &Obstacles,
    ) -> Self {
        let mut entries = Vec::new();
        let here = own.position.truncate();
        let va = own.velocity.truncate();
        let vd = desired.clamp_length_max(p.max_speed_mps);
        let separation = p.separation_speed_mps.min(p.max_speed_mps);
        let keep_apart = |apex, axis, speed| Region::HalfPlane { apex, axis, speed };
        let mut push = |what: String, locked: Region, plain: Region| {
            entries.push(Entry {
                what,
                locked,
                plain,
            })
        };
        for nb in nbs {
            let valid = nb.position.is_finite()
                && nb.velocity.is_finite()
                && nb.age_s.is_finite()
                && nb.radius_m.is_finite()
                && nb.radius_m >= 0.0;
            if nb.id == own.id || !valid {
                continue;
            }
            let at = nb.position + nb.velocity * nb.age_s.max(0.0);
            let d = at.truncate() - here;
            let gated =
                (at.z - own.position.z).abs() > p.max_height_diff_m || d.length() > p.max_range_m;
            if gated {
                continue;
            }
            // Priorities: all of the avoidance towards a higher one, half towards a lower one.
            let share = match nb.priority.cmp(&own.priority) {
                std::cmp::Ordering::Greater => 1.0,
                std::cmp::Ordering::Less => 0.5,
                std::cmp::Ordering::Equal if p.variant == Variant::Vo => 1.0,
                std::cmp::Ordering::Equal => 0.5,
            };
            let vb = nb.velocity.truncate();
            let apex = va + (vb - va) * share;
            let dist = d.length();
            let axis = if dist > 1e-9 {
                d / dist
            } else if own.id < nb.id {
                DVec2::X
            } else {
                DVec2::NEG_X
            };
            let safe = own.radius_m + nb.radius_m;
            // The margin widens with the report's age: the neighbour may have accelerated at
            // the limit since (a·t²/2, at most V_M·t; nothing without a limit).
            let age = nb.age_s.max(0.0);
            let stale = if p.max_accel_mps2.is_finite() {
                (0.5 * p.max_accel_mps2 * age * age).min(p.max_speed_mps * age)
            } else {
                0.0
            };
            let plan = safe + p.margin_m + stale;
            let what = format!("neighbour {}", nb.id);
            if dist < safe {
                let r = keep_apart(apex, axis, separation);
                push(what, r.clone(), r);
                continue;
            }
            if dist <= plan {
                // In the band: open at a speed rising from 0 (outer edge) to the separation
                // speed (safe distance).
                let depth = if plan > safe {
                    (plan - dist) / (plan - safe)
                } else {
                    1.0
                };
                let r = keep_apart(apex, axis, separation * depth);
                push(what, r.clone(), r);
                continue;
            }
            let half = (plan / dist).asin();
            let (cw, ccw) = (rotate(axis, -half), rotate(axis, half));
            let plain = Region::Wedge { apex, cw, ccw };
            let in_cone = |w: DVec2| w != DVec2::ZERO && angle(axis, w).abs() < half;
            let locked = if !p.pass_on_right || !in_cone(vd - apex) {
                plain.clone()
            } else {
                // Already passing on the left (S1) keeps that side, else pass on the right.
                let w = va - apex;
                if w.dot(axis) > 0.0 && angle(axis, w) >= half {
                    Region::Wedge {
                        apex,
                        cw: -axis.perp(),
                        ccw,
                    }
                } else {
                    Region::Wedge {
                        apex,
                        cw,
                        ccw: axis.perp(),
                    }
                }
            };
            push(what, locked, plain);
        }
        let tau = p.obstacle_tau_s;
        let (safe_w, plan_w) = (p.safe_distance_m, p.safe_distance_m + p.margin_m);
        for (i, s) in shapes.iter().enumerate() {
            let ObstacleShape::Circle { center, radius_m } = s else {
                continue;
            };
            let c = *center - here;
            let (dist, plan) = (c.length(), radius_m + plan_w);
            if dist - plan > p.obstacle_range_m {
                continue;
            }
            let axis = if dist > 1e-9 { c / dist } else { DVec2::X };
            let what = format!("circle {i}");
            let r = if dist < radius_m + safe_w {
                keep_apart(DVec2::ZERO, axis, separation)
            } else if dist <= plan {
                keep_apart(DVec2::ZERO, axis, 0.0)
            } else {
                let half = (plan / dist).asin();
                let (cw, ccw) = (rotate(axis, -half), rotate(axis, half));
                if tau.is_infinite() {
                    Region::Wedge {
                        apex: DVec2::ZERO,
                        cw,
                        ccw,
                    }
                } else {
                    // In velocity space the obstacle reached within τ is the disc scaled by 1/τ.
                    let foot = (dist * dist - plan * plan).sqrt() / tau;
                    Region::Shadow {
                        blob: Blob::Disc {
                            c: c / tau,
                            r: plan / tau,
                        },
                        cw: (cw * foot, cw),
                        ccw: (ccw * foot, ccw),
                    }
                }
            };
            push(what, r.clone(), r);
        }
        for (k, piece) in obs.convex_pieces().enumerate() {
            let rel: Vec<DVec2> = piece.expanded.iter().map(|&v| v - here).collect();
            let ray = piece.centroid - here;
            let bound = piece
                .expanded
                .iter()
                .map(|v| v.distance(piece.centroid))
                .fold(0.0, f64::max);
            if ray.length() - bound > p.obstacle_range_m {
                continue;
            }
            let what = format!("piece {k}");
            // Inside the expanded piece: move out through its nearest edge.
            let (n_out, depth) =
                edges(&rel)
                    .map(|(n, d)| (n, -d))
                    .fold(
                        (DVec2::X, f64::NEG_INFINITY),
                        |a, b| if b.1 > a.1 { b } else { a },
                    );
            let r = if depth <= 0.0 {
                let inside_original = edges(piece.original).all(|(n, d)| n.dot(here) <= d);
                let o = piece.original;
                let gap = (0..o.len())
                    .map(|i| segment_distance(here, o[i], o[(i + 1) % o.len()]))
                    .fold(f64::INFINITY, f64::min);
                let clearance = if inside_original { -gap } else { gap };
                let speed = if clearance < safe_w { separation } else { 0.0 };
                keep_apart(DVec2::ZERO, -n_out, speed)
            } else {
                // The extreme vertices as seen from here, measured from the ray to the centroid.
                let by_angle = |a: &&DVec2, b: &&DVec2| angle(ray, **a).total_cmp(&angle(ray, **b));
                let cw_v = *rel.iter().min_by(by_angle).unwrap();
                let ccw_v = *rel.iter().max_by(by_angle).unwrap();
                let (cw, ccw) = (cw_v.normalize(), ccw_v.normalize());
                if tau.is_infinite() {
                    Region::Wedge {
                        apex: DVec2::ZERO,
                        cw,
                        ccw,
                    }
                } else {
                    Region::Shadow {
                        blob: Blob::Poly(rel.iter().map(|&v| v / tau).collect()),
                        cw: (cw_v / tau, cw),
                        ccw: (ccw_v / tau, ccw),
                    }
                }
            };
            push(what, r.clone(), r);
        }
        Oracle { entries }
    }

    /// The first entry that `v` lies inside by more than `tol`; `relaxed` ignores the side rule.
    pub fn violated(&self, v: DVec2, relaxed: bool, tol: f64) -> Option<&Entry> {
        self.entries.iter().find(|e| {
            let r = if relaxed { &e.plain } else { &e.locked };
            r.inside(v, tol)
        })
    }

    /// Is `v` farther than `margin` from every forbidden region?
    pub fn clearly_admissible(&self, v: DVec2, relaxed: bool, margin: f64) -> bool {
        self.entries.iter().all(|e| {
            let r = if relaxed { &e.plain } else { &e.locked };
            r.distance(v) > margin
        })
    }
}

/// An `n × n` grid over the reachable set: the speed disc `|v| <= vmax` intersected with the
/// disc of radius `dv` (possibly infinite) around `c`.
pub fn reachable_grid(vmax: f64, c: DVec2, dv: f64, n: usize) -> Vec<DVec2> {
    let (lo, hi) = if dv.is_finite() {
        (
            (c - DVec2::splat(dv)).max(DVec2::splat(-vmax)),
            (c + DVec2::splat(dv)).min(DVec2::splat(vmax)),
        )
    } else {
        (DVec2::splat(-vmax), DVec2::splat(vmax))
    };
    let step = (hi - lo) / (n - 1) as f64;
    let mut out = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            let v = lo + step * DVec2::new(i as f64, j as f64);
            if v.length() <= vmax && (!dv.is_finite() || v.distance(c) <= dv) {
                out.push(v);
            }
        }
    }
    out
}
