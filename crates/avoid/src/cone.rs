//! The velocity obstacles of one decision: collision cones of moving neighbours (3.3.1),
//! truncated cones of static circles (3.3.2) and of convex polygon pieces (3.3.3), and the
//! keep-apart half-planes of the separation step (Step 2).

use glam::DVec2;

use crate::obstacles::{Obstacles, Piece};

/// Geometry of one velocity obstacle, in the horizontal velocity space of the own UAV.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Shape {
    /// Moving neighbour outside the planning radius: for `w = v - apex`, the cone lies between
    /// the unit tangent directions `right` and `left` around `axis` (towards the neighbour).
    /// With a side lock the forbidden set also covers the region of the other side (see
    /// `colregs`).
    Cone {
        apex: DVec2,
        axis: DVec2,
        right: DVec2,
        left: DVec2,
        lock: Lock,
    },
    /// Closer than the planning radius: `(v - apex)·axis` must not exceed `-speed` (inside
    /// the safe distance the separation speed; in the margin band from 0 at its outer edge up
    /// to the separation speed).
    KeepApart {
        apex: DVec2,
        axis: DVec2,
        speed: f64,
    },
    /// Static circle (relative centre, planning radius) seen from outside: the cone between
    /// `right` and `left` from the own position, truncated at `tau`.
    Circle {
        center: DVec2,
        radius: f64,
        right: DVec2,
        left: DVec2,
    },
    /// Static convex piece `piece` seen from outside, cone from the centroid ray (Figure 12).
    /// Bit `i` of `outside` is set when the own position violates edge `i` (`n·own > d`);
    /// pieces with more than 64 edges test their further edges in full.
    Piece {
        piece: u32,
        right: DVec2,
        left: DVec2,
        outside: u64,
    },
}

/// Which side of a neighbour's cone the candidates must stay on (see `colregs`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Lock {
    /// No restriction: only the cone is forbidden.
    None,
    /// S2 or S3 only (pass on the right).
    Right,
    /// S1 or S3 only (keep passing on the left, which both UAVs already do).
    Left,
}

/// What a decision needs to test velocities against a [`Shape`].
pub(crate) struct Ctx<'a> {
    pub own: DVec2,
    pub tau: f64,
    pub obstacles: &'a Obstacles,
}

/// Tolerance that lets points computed exactly on a boundary count as outside.
pub(crate) const EPS: f64 = 1e-9;

#[inline]
fn in_cone(w: DVec2, right: DVec2, left: DVec2) -> bool {
    right.perp_dot(w) > EPS && w.perp_dot(left) > EPS
}

impl Shape {
    /// True when `v` is forbidden. `relaxed` drops the pass-on-the-right restriction. Always
    /// inlined: it runs for every candidate and shape, and a call costs as much as the test.
    #[inline(always)]
    pub(crate) fn forbids(&self, v: DVec2, ctx: &Ctx<'_>, relaxed: bool) -> bool {
        match *self {
            Shape::Cone {
                apex,
                axis,
                right,
                left,
                lock,
            } => {
                let w = v - apex;
                match lock {
                    _ if relaxed => in_cone(w, right, left),
                    Lock::None => in_cone(w, right, left),
                    Lock::Right => w.dot(axis) > EPS && right.perp_dot(w) > EPS,
                    Lock::Left => w.dot(axis) > EPS && w.perp_dot(left) > EPS,
                }
            }
            Shape::KeepApart { apex, axis, speed } => (v - apex).dot(axis) > -speed + EPS,
            Shape::Circle {
                center,
                radius,
                right,
                left,
            } => {
                if !in_cone(v, right, left) {
                    return false;
                }
                let tau = ctx.tau;
                if tau == f64::INFINITY {
                    return true;
                }
                // The segment from here to v·τ reaches the disc: either the closest approach
                // comes before τ, or the point at τ is already inside.
                v.dot(center) <= tau * v.length_squared()
                    || (v * tau - center).length_squared() <= radius * radius
            }
            Shape::Piece {
                piece,
                right,
                left,
                outside,
            } => {
                if !in_cone(v, right, left) {
                    return false;
                }
                if ctx.tau == f64::INFINITY {
                    return true;
                }
                let Some(p) = ctx.obstacles.pieces.get(piece as usize) else {
                    return false;
                };
                // Inside the cone the ray meets the convex piece; it does so before τ when the
                // point at τ satisfies every edge that the own position violates.
                let end = ctx.own + v * ctx.tau;
                let mut bits = outside;
                while bits != 0 {
                    let i = bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    if let Some(&(n, d)) = p.edges.get(i)
                        && n.dot(end) > d
                    {
                        return false;
                    }
                }
                p.edges
                    .iter()
                    .skip(64)
                    .all(|&(n, d)| n.dot(ctx.own) <= d || n.dot(end) <= d)
            }
        }
    }

    /// Calls `f(origin, unit direction)` for each boundary ray. `all` adds the rays that only
    /// matter when the side rule is relaxed.
    pub(crate) fn rays(&self, all: bool, mut f: impl FnMut(DVec2, DVec2)) {
        match *self {
            Shape::Cone {
                apex,
                axis,
                right,
                left,
                lock,
            } => match lock {
                Lock::None => {
                    f(apex, right);
                    f(apex, left);
                }
                Lock::Right => {
                    f(apex, right);
                    f(apex, axis.perp());
                    if all {
                        f(apex, left);
                    }
                }
                Lock::Left => {
                    f(apex, left);
                    f(apex, -axis.perp());
                    if all {
                        f(apex, right);
                    }
                }
            },
            Shape::KeepApart { apex, axis, speed } => {
                let foot = apex - axis * speed;
                f(foot, axis.perp());
                f(foot, -axis.perp());
            }
            Shape::Circle { right, left, .. } | Shape::Piece { right, left, .. } => {
                f(DVec2::ZERO, right);
                f(DVec2::ZERO, left);
            }
        }
    }
}

/// Unit tangent directions `(right, left)` of the cone from the origin to a disc at `d`
/// (distance `dist > r`) of radius `r`, computed without trigonometry.
pub(crate) fn tangents(axis: DVec2, dist: f64, r: f64) -> (DVec2, DVec2) {
    let s = (r / dist).clamp(0.0, 1.0);
    let c = (1.0 - s * s).max(0.0).sqrt();
    let right = DVec2::new(axis.x * c + axis.y * s, -axis.x * s + axis.y * c);
    let left = DVec2::new(axis.x * c - axis.y * s, axis.x * s + axis.y * c);
    (right, left)
}

/// Time at which a point starting at the origin with velocity `w` first comes within `r` of
/// `d`. Inside already: `0` when closing in, `∞` otherwise. `∞` when it never does.
pub(crate) fn disc_time(d: DVec2, w: DVec2, r: f64) -> f64 {
    let c = d.length_squared() - r * r;
    let b = w.dot(d);
    if c <= 0.0 {
        return if b > 0.0 { 0.0 } else { f64::INFINITY };
    }
    let a = w.length_squared();
    let disc = b * b - a * c;
    if b <= 0.0 || disc < 0.0 || a == 0.0 {
        return f64::INFINITY;
    }
    ((b - disc.sqrt()) / a).max(0.0)
}

/// Time at which `own + v t` enters the expanded convex piece (Cyrus–Beck clipping); `0`
/// inside, `∞` when it never does.
pub(crate) fn piece_time(piece: &Piece, own: DVec2, v: DVec2) -> f64 {
    let (mut enter, mut exit) = (0.0_f64, f64::INFINITY);
    for &(n, d) in &piece.edges {
        let num = d - n.dot(own);
        let den = n.dot(v);
        if den.abs() < 1e-15 {
            if num < 0.0 {
                return f64::INFINITY;
            }
            continue;
        }
        let t = num / den;
        if den > 0.0 {
            exit = exit.min(t);
        } else {
            enter = enter.max(t);
        }
        if enter > exit {
            return f64::INFINITY;
        }
    }
    enter
}
