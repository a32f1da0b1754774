//! Reachable avoidance velocities (RAV) and the candidate velocities of Steps 5–6.
//!
//! The reachable set is the speed disc `|v| <= V_M` intersected with the acceleration disc
//! `|v - v_A| <= a_max T` (centred on the current velocity clamped to `V_M`). Candidates are
//! the points where the cheapest admissible velocity can lie: the desired velocity projected
//! onto each boundary ray of each velocity obstacle (clipped to the reachable set), and — only
//! when none of those is admissible — the intersections of boundary rays with each other and
//! with the reachable set's edge, plus a polar ring on that edge and an escape direction.

use std::sync::LazyLock;

use glam::DVec2;

use crate::cone::Shape;

/// The reachable set of one decision.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Reach {
    pub vmax: f64,
    /// Centre of the acceleration disc.
    pub c: DVec2,
    /// Radius of the acceleration disc (may be infinite).
    pub dv: f64,
}

const TOL: f64 = 1e-9;

/// Relative slack of [`Reach::ray_may_meet`], far above rounding errors and `TOL`.
const SLACK: f64 = 1e-6;

/// Parameter interval of `o + t d` (unit `d`) inside the disc `(center, r)`.
fn disc_interval(o: DVec2, d: DVec2, center: DVec2, r: f64) -> Option<(f64, f64)> {
    let f = o - center;
    let b = f.dot(d);
    let disc = b * b - (f.length_squared() - r * r);
    if disc < 0.0 {
        return None;
    }
    let s = disc.sqrt();
    Some((-b - s, -b + s))
}

impl Reach {
    fn limited(&self) -> bool {
        self.dv.is_finite()
    }

    pub(crate) fn contains(&self, v: DVec2) -> bool {
        v.length_squared() <= (self.vmax + TOL) * (self.vmax + TOL)
            && (!self.limited()
                || (v - self.c).length_squared() <= (self.dv + TOL) * (self.dv + TOL))
    }

    /// The closest reachable velocity to `q` (exact projection onto the two-disc lens).
    pub(crate) fn project(&self, q: DVec2) -> DVec2 {
        if self.contains(q) {
            return q;
        }
        let a = q.clamp_length_max(self.vmax);
        if !self.limited() {
            return a;
        }
        if (a - self.c).length() <= self.dv + TOL {
            return a;
        }
        let b = self.c + (q - self.c).clamp_length_max(self.dv);
        if b.length() <= self.vmax + TOL {
            return b;
        }
        // Otherwise the projection is a corner of the lens: a circle-circle intersection.
        let dist = self.c.length();
        if dist < 1e-12 {
            return b.clamp_length_max(self.vmax);
        }
        let x = (self.vmax * self.vmax - self.dv * self.dv + dist * dist) / (2.0 * dist);
        let h = (self.vmax * self.vmax - x * x).max(0.0).sqrt();
        let u = self.c / dist;
        let base = u * x;
        let (p1, p2) = (base + u.perp() * h, base - u.perp() * h);
        if p1.distance_squared(q) <= p2.distance_squared(q) {
            p1
        } else {
            p2
        }
    }

    /// False only when no point of the ray `o + t d` (`t >= -TOL`) comes within `TOL` of the
    /// set: each disc is widened by a slack far above rounding errors.
    fn ray_may_meet(&self, o: DVec2, d: DVec2) -> bool {
        let widened = |center: DVec2, r: f64| {
            let slack = SLACK * (1.0 + r + (o - center).length());
            disc_interval(o, d, center, r + slack).map(|(lo, hi)| (lo.max(-slack), hi))
        };
        let Some((mut lo, mut hi)) = widened(DVec2::ZERO, self.vmax) else {
            return false;
        };
        if self.limited() {
            let Some((l2, h2)) = widened(self.c, self.dv) else {
                return false;
            };
            lo = lo.max(l2);
            hi = hi.min(h2);
        }
        // Written so that NaN keeps the ray.
        let apart = lo > hi;
        !apart
    }

    /// Parameter interval `[lo, hi]` (with `lo >= 0`) of the ray `o + t d` inside the set.
    pub(crate) fn ray_interval(&self, o: DVec2, d: DVec2) -> Option<(f64, f64)> {
        let (mut lo, mut hi) = disc_interval(o, d, DVec2::ZERO, self.vmax)?;
        if self.limited() {
            let (l2, h2) = disc_interval(o, d, self.c, self.dv)?;
            lo = lo.max(l2);
            hi = hi.min(h2);
        }
        lo = lo.max(0.0);
        (lo <= hi).then_some((lo, hi))
    }
}

/// The 16 unit directions of the ring of `phase2`, computed once.
static RING: LazyLock<[DVec2; 16]> = LazyLock::new(|| {
    std::array::from_fn(|k| DVec2::from_angle(k as f64 * std::f64::consts::TAU / 16.0))
});

/// A candidate velocity and its cost `|v - v_desired|²`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Cand {
    pub v: DVec2,
    pub cost: f64,
}

fn push(out: &mut Vec<Cand>, vd: DVec2, v: DVec2) {
    if v.is_finite() {
        out.push(Cand {
            v,
            cost: v.distance_squared(vd),
        });
    }
}

/// Phase 1: the cheapest reachable point of every boundary ray. (Slowing down straight towards
/// a static obstacle, which the truncation at τ permits, is deliberately not offered here: it
/// is cheaper than turning in front of a wide obstacle, and the UAV would creep up to it and
/// stop. The truncation still admits the desired velocity when it is slow, e.g. near a target
/// close to an obstacle.)
pub(crate) fn phase1<'a>(
    vd: DVec2,
    reach: &Reach,
    shapes: impl Iterator<Item = &'a Shape>,
    out: &mut Vec<Cand>,
) {
    for s in shapes {
        s.rays(false, |o, d| {
            if let Some((lo, hi)) = reach.ray_interval(o, d) {
                let t = (vd - o).dot(d).clamp(lo, hi);
                push(out, vd, o + d * t);
            }
        });
    }
}

/// Phase 2: vertices of the admissible region's boundary (ray-ray and ray-edge intersections),
/// a ring of 16 directions on the reachable set's edge, the current velocity, hover, and the
/// escape direction away from every intruder.
pub(crate) fn phase2<'a>(
    vd: DVec2,
    reach: &Reach,
    shapes: impl Iterator<Item = &'a Shape>,
    rays: &mut Vec<(DVec2, DVec2)>,
    out: &mut Vec<Cand>,
) {
    rays.clear();
    // At most three rays a shape: one allocation rather than growing step by step.
    rays.reserve(3 * shapes.size_hint().0);
    let mut escape = DVec2::ZERO;
    for s in shapes {
        s.rays(true, |o, d| rays.push((o, d)));
        if let Shape::KeepApart { axis, speed, .. } = *s
            && speed > 0.0
        {
            escape -= axis;
        }
    }
    // A ray that misses the reachable set gives neither endpoints nor reachable
    // intersections: dropping it saves most of the pairs below.
    rays.retain(|&(o, d)| reach.ray_may_meet(o, d));
    for &(o, d) in rays.iter() {
        if let Some((lo, hi)) = reach.ray_interval(o, d) {
            push(out, vd, o + d * lo);
            push(out, vd, o + d * hi);
        }
    }
    for i in 0..rays.len() {
        let (o1, d1) = rays[i];
        for &(o2, d2) in &rays[i + 1..] {
            let den = d1.perp_dot(d2);
            if den.abs() < 1e-12 {
                continue;
            }
            let r = o2 - o1;
            let t1 = r.perp_dot(d2) / den;
            let t2 = r.perp_dot(d1) / den;
            if t1 >= -TOL && t2 >= -TOL {
                let p = o1 + d1 * t1;
                if reach.contains(p) {
                    push(out, vd, p);
                }
            }
        }
    }
    for &u in RING.iter() {
        push(out, vd, reach.project(u * reach.vmax));
        if reach.dv.is_finite() {
            push(out, vd, reach.project(reach.c + u * reach.dv));
        } else {
            push(out, vd, u * (0.5 * reach.vmax));
        }
    }
    push(out, vd, reach.c);
    push(out, vd, reach.project(DVec2::ZERO));
    if escape != DVec2::ZERO {
        push(
            out,
            vd,
            reach.project(escape.normalize_or_zero() * reach.vmax),
        );
    }
}
