//! Steps 1–4: the neighbours and obstacles that count, turned into velocity obstacles.

use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

use crate::colregs::{Side, classify};
use crate::cone::{Ctx, Lock, Shape, disc_time, piece_time, tangents};
use crate::decision::{ConstraintKind, Decision, Source};
use crate::obstacles::Obstacles;
use crate::params::{Resolved, Variant};
use crate::polygon;

/// The own UAV, as measured now.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Agent {
    /// UAV id.
    pub id: u32,
    /// Position (ENU, m).
    pub position: DVec3,
    /// Velocity (m/s).
    pub velocity: DVec3,
    /// Priority 1 (low) … 3 (high).
    pub priority: u8,
    /// `r_A` (m): with a neighbour's `r_B`, the safe distance `r_A + r_B` of the pair (3.3.1).
    /// Must be finite and not negative, else the decision is the `InvalidOwnState` hold.
    pub radius_m: f64,
}

/// A neighbour as last reported in a heartbeat.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Neighbour {
    /// UAV id.
    pub id: u32,
    /// Position at its GPS time (ENU, m).
    pub position: DVec3,
    /// Velocity at its GPS time (m/s).
    pub velocity: DVec3,
    /// Priority 1 (low) … 3 (high).
    pub priority: u8,
    /// `now - GPS time` of the report (s); the position is extrapolated by `velocity * age_s`.
    pub age_s: f64,
    /// `r_B` (m), see [`Agent::radius_m`]. A non-finite or negative radius makes the
    /// neighbour ignored (counted in `Decision::neighbours_ignored`).
    pub radius_m: f64,
}

impl Agent {
    /// Usable for a decision: a finite position and a finite, non-negative radius (else the
    /// decision is the `InvalidOwnState` hold).
    pub fn is_usable(&self) -> bool {
        self.position.is_finite() && valid_radius(self.radius_m)
    }
}

impl Neighbour {
    /// Usable by the decision of UAV `own_id`: another UAV, with finite data and a finite,
    /// non-negative radius (else it is counted in `Decision::neighbours_ignored`).
    pub fn is_usable_by(&self, own_id: u32) -> bool {
        self.id != own_id
            && self.position.is_finite()
            && self.velocity.is_finite()
            && self.age_s.is_finite()
            && valid_radius(self.radius_m)
    }

    /// Where its report, extrapolated by `velocity · age`, puts it now.
    pub fn extrapolated_position(&self) -> DVec3 {
        self.position + self.velocity * self.age_s.max(0.0)
    }
}

/// One velocity obstacle with what the trace needs about it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Active {
    pub shape: Shape,
    pub source: Source,
    pub kind: ConstraintKind,
    /// `None`: computed on demand by [`Active::distance`] (polygon pieces outside).
    distance: Option<f64>,
    phys: Phys,
}

/// What "losing the safe distance" means for a constraint.
#[derive(Clone, Copy, Debug)]
enum Phys {
    /// Neighbour at relative position `d`, moving at `vb`; safe distance `r`.
    Moving { d: DVec2, vb: DVec2, r: f64 },
    /// Static disc at relative centre `c`, safety radius `r`.
    Disc { c: DVec2, r: f64 },
    /// Expanded convex piece.
    Piece(u32),
}

/// A radius `decide` can use: finite and not negative.
pub(crate) fn valid_radius(r: f64) -> bool {
    r.is_finite() && r >= 0.0
}

/// Share of the avoidance the own UAV takes towards a neighbour (section "Priorities" of the
/// crate docs): all of it towards a higher priority, half towards a lower one, and the
/// variant's share between equals. The two shares of a pair always add up to at least 1.
fn effort(own: u8, other: u8, variant: Variant) -> f64 {
    match other.cmp(&own) {
        std::cmp::Ordering::Greater => 1.0,
        std::cmp::Ordering::Less => 0.5,
        std::cmp::Ordering::Equal => match variant {
            Variant::Vo => 1.0,
            Variant::Rvo | Variant::Orca => 0.5,
        },
    }
}

/// How far a neighbour may be from where its report, extrapolated, puts it (m): since its
/// GPS time it may have changed its velocity by up to the acceleration limit, so the error
/// grows as `a·age²/2`, and at most as `V_M·age`. It widens the margin of that neighbour only
/// (a fresh report costs nothing; a 2 s outage at 2 m/s² adds 4 m). Without an acceleration
/// limit nothing bounds the change, and the margin alone is kept.
fn staleness_growth(rp: &Resolved, age_s: f64) -> f64 {
    staleness_growth_m(rp.dv / rp.period, rp.vmax, age_s)
}

/// [`staleness_growth`] from the acceleration limit and `V_M` themselves, for other methods
/// (ORCA) that widen a stale neighbour the same way.
pub fn staleness_growth_m(accel_mps2: f64, max_speed_mps: f64, age_s: f64) -> f64 {
    let age = age_s.max(0.0);
    if !accel_mps2.is_finite() {
        return 0.0;
    }
    (0.5 * accel_mps2 * age * age).min(max_speed_mps * age)
}

/// Opening speed asked of a pair inside the margin band, at distance `dist` between the safe
/// distance and the planning radius: 0 at the band's outer edge, rising linearly to the
/// separation speed at the safe distance, where the move-apart constraint takes over with the
/// same speed. A flat "do not close in" let gusts, tracking errors and stale positions carry a
/// pair through the whole band with nothing pushing back; the ramp is a restoring force that
/// grows with the intrusion.
fn band_opening_speed(separation: f64, dist: f64, safe: f64, r_plan: f64) -> f64 {
    let width = r_plan - safe;
    if width <= 0.0 {
        return separation;
    }
    separation * ((r_plan - dist) / width).clamp(0.0, 1.0)
}

/// Step 1–3: neighbours inside the 3-D gate become cones (or keep-apart half-planes when
/// closer than the planning radius).
pub(crate) fn gather_neighbours(
    rp: &Resolved,
    own: &Agent,
    va: DVec2,
    vd: DVec2,
    neighbours: &[Neighbour],
    active: &mut Vec<Active>,
    decision: &mut Decision,
) {
    for nb in neighbours {
        if !nb.is_usable_by(own.id) {
            decision.neighbours_ignored += 1;
            continue;
        }
        let pos = nb.extrapolated_position();
        if !within_height_gate(nb.position.z, pos.z, own.position.z, rp.height) {
            continue;
        }
        let d = pos.truncate() - own.position.truncate();
        let dist2 = d.length_squared();
        if dist2 > rp.range_sq || !dist2.is_finite() {
            continue;
        }
        decision.neighbours_in_range += 1;
        let vb = nb.velocity.truncate();
        let e = effort(own.priority, nb.priority, rp.variant);
        let apex = va * (1.0 - e) + vb * e;
        let dist = dist2.sqrt();
        // Coincident UAVs: any axis will do as long as the two agree on opposite ones.
        let axis = if dist > 1e-9 {
            d / dist
        } else if own.id < nb.id {
            DVec2::X
        } else {
            DVec2::NEG_X
        };
        let source = Source::Neighbour {
            id: nb.id,
            priority: nb.priority,
            effort: e,
        };
        // Section 3.3.1: the pair's safe distance r_A + r_B.
        let safe = own.radius_m + nb.radius_m;
        let r_plan = safe + rp.margin + staleness_growth(rp, nb.age_s);
        let phys = Phys::Moving { d, vb, r: safe };
        let (shape, kind) = if dist < safe {
            decision.intruders += 1;
            (
                Shape::KeepApart {
                    apex,
                    axis,
                    speed: rp.separation,
                },
                ConstraintKind::MoveApart,
            )
        } else if dist <= r_plan {
            (
                Shape::KeepApart {
                    apex,
                    axis,
                    speed: band_opening_speed(rp.separation, dist, safe, r_plan),
                },
                ConstraintKind::NoCloser,
            )
        } else {
            let (right, left) = tangents(axis, dist, r_plan);
            let w = vd - apex;
            let conflict = right.perp_dot(w) > 0.0 && w.perp_dot(left) > 0.0;
            // The side already being passed is kept (both UAVs see the same relative velocity,
            // so they agree); an undecided pass goes to the right.
            let lock = if !rp.side_rule || !conflict {
                Lock::None
            } else if classify(va - apex, axis, right, left) == Side::Left {
                Lock::Left
            } else {
                Lock::Right
            };
            let kind = match lock {
                Lock::None => ConstraintKind::Cone,
                Lock::Right => ConstraintKind::ConeRightOnly,
                Lock::Left => ConstraintKind::ConeLeftKept,
            };
            (
                Shape::Cone {
                    apex,
                    axis,
                    right,
                    left,
                    lock,
                },
                kind,
            )
        };
        active.push(Active {
            shape,
            source,
            kind,
            distance: Some(dist),
            phys,
        });
    }
}

/// Step 4: static circles and polygon pieces within `obstacle_range_m`.
pub(crate) fn gather_obstacles(
    rp: &Resolved,
    p: DVec2,
    obstacles: &Obstacles,
    active: &mut Vec<Active>,
    decision: &mut Decision,
) {
    let (safe_w, plan_w) = (
        obstacles.safe_width,
        obstacles.safe_width + obstacles.margin,
    );
    for c in &obstacles.circles {
        let rel = c.center - p;
        let dist = rel.length();
        let plan = c.radius + plan_w;
        if dist - plan > rp.obstacle_range {
            continue;
        }
        decision.obstacles_in_range += 1;
        let axis = if dist > 1e-9 { rel / dist } else { DVec2::X };
        let source = Source::Obstacle {
            index: c.index as u32,
            piece: None,
        };
        let phys = Phys::Disc {
            c: rel,
            r: c.radius + safe_w,
        };
        let (shape, kind) = if dist < c.radius + safe_w {
            decision.intruders += 1;
            let s = Shape::KeepApart {
                apex: DVec2::ZERO,
                axis,
                speed: rp.separation,
            };
            (s, ConstraintKind::MoveApart)
        } else if dist <= plan {
            (
                Shape::KeepApart {
                    apex: DVec2::ZERO,
                    axis,
                    speed: 0.0,
                },
                ConstraintKind::NoCloser,
            )
        } else {
            let (right, left) = tangents(axis, dist, plan);
            (
                Shape::Circle {
                    center: rel,
                    radius: plan,
                    right,
                    left,
                },
                ConstraintKind::Circle,
            )
        };
        active.push(Active {
            shape,
            source,
            kind,
            distance: Some(dist - c.radius),
            phys,
        });
    }
    for (k, piece) in obstacles.pieces.iter().enumerate() {
        let ray = piece.centroid - p;
        if ray.length() - piece.bound_radius > rp.obstacle_range {
            continue;
        }
        decision.obstacles_in_range += 1;
        let source = Source::Obstacle {
            index: piece.obstacle as u32,
            piece: Some(k as u32),
        };
        // One pass over the vertices and edges: the edge the own position is least inside of
        // (the quickest way out when inside), the edges the own position violates (all that
        // `Shape::forbids` needs to test), and the cone of Figure 12: the ray to the centroid
        // splits the vertices into two half-spaces, the vertex with the largest angle on each
        // side gives an edge. Angles are compared with cross products (a vertex replaces the
        // edge when it lies beyond it), valid because the own position is outside the convex
        // piece, so every vertex lies within less than 180° of the ray.
        let (mut n_out, mut depth) = (DVec2::X, f64::NEG_INFINITY);
        let mut outside = 0u64;
        let (mut right, mut left) = (ray, ray);
        for (i, (&v, &(n, d))) in piece.expanded.iter().zip(&piece.edges).enumerate() {
            let off = n.dot(p) - d;
            if off > depth {
                (n_out, depth) = (n, off);
            }
            if off > 0.0 && i < 64 {
                outside |= 1 << i;
            }
            let rel = v - p;
            if right.perp_dot(rel) < 0.0 {
                right = rel;
            }
            if left.perp_dot(rel) > 0.0 {
                left = rel;
            }
        }
        let phys = Phys::Piece(k as u32);
        let (shape, kind, distance) = if depth <= 0.0 {
            let clearance = polygon::signed_distance(&piece.original, p);
            let (speed, kind) = if clearance < safe_w {
                decision.intruders += 1;
                (rp.separation, ConstraintKind::MoveApart)
            } else {
                (0.0, ConstraintKind::NoCloser)
            };
            let s = Shape::KeepApart {
                apex: DVec2::ZERO,
                axis: -n_out,
                speed,
            };
            (s, kind, Some(clearance))
        } else {
            let s = Shape::Piece {
                piece: k as u32,
                right: right.normalize_or_zero(),
                left: left.normalize_or_zero(),
                outside,
            };
            // The clearance is only needed if the piece ends up in the trace.
            (s, ConstraintKind::Polygon, None)
        };
        active.push(Active {
            shape,
            source,
            kind,
            distance,
            phys,
        });
    }
}

impl Active {
    /// Horizontal distance of [`crate::Constraint::distance_m`].
    pub(crate) fn distance(&self, ctx: &Ctx<'_>) -> f64 {
        match (self.distance, self.phys) {
            (Some(d), _) => d,
            (None, Phys::Piece(k)) => {
                polygon::signed_distance(&ctx.obstacles.pieces[k as usize].original, ctx.own)
            }
            (None, _) => f64::INFINITY,
        }
    }
}

/// When the safe distance to this constraint is first lost at velocity `v`.
pub(crate) fn phys_time(a: &Active, v: DVec2, ctx: &Ctx<'_>) -> f64 {
    match a.phys {
        Phys::Moving { d, vb, r } => disc_time(d, v - vb, r),
        Phys::Disc { c, r } => disc_time(c, v, r),
        Phys::Piece(k) => piece_time(&ctx.obstacles.pieces[k as usize], ctx.own, v),
    }
}

/// Step 1's vertical gate: the neighbour counts when its height, anywhere between the reported
/// and the extrapolated one, is within `gate_m` of the own height. A UAV descending or climbing
/// beside us is not dropped because its last vertical rate, extrapolated, carries it out.
pub fn within_height_gate(reported_z: f64, extrapolated_z: f64, own_z: f64, gate_m: f64) -> bool {
    let (lo, hi) = if reported_z <= extrapolated_z {
        (reported_z, extrapolated_z)
    } else {
        (extrapolated_z, reported_z)
    };
    let dz = if own_z < lo {
        lo - own_z
    } else if own_z > hi {
        own_z - hi
    } else {
        0.0
    };
    dz <= gate_m
}
