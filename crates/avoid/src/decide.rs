//! The collision avoidance algorithm of section 3.4, Steps 1–6.

use glam::{DVec2, DVec3};

use crate::candidates::{Cand, Reach, phase1, phase2};
use crate::colregs::{Side, classify};
use crate::cone::{Ctx, Shape};
use crate::decision::{Constraint, Decision, DecisionMode, Fallback, Source};
use crate::gather::{Active, Agent, Neighbour, gather_neighbours, gather_obstacles, phys_time};
use crate::obstacles::Obstacles;
use crate::params::{Params, Resolved};

/// Reusable buffers, so that repeated decisions do not allocate (see [`decide_with`]).
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    active: Vec<Active>,
    cands: Vec<Cand>,
    rays: Vec<(DVec2, DVec2)>,
}

/// One decision (Steps 1–6 of section 3.4). Total: never panics and never returns NaN, whatever
/// the input. Allocates its working buffers; [`decide_with`] reuses them.
pub fn decide(
    params: &Params,
    own: &Agent,
    desired_velocity: DVec3,
    neighbours: &[Neighbour],
    obstacles: &Obstacles,
) -> Decision {
    // Sized once so that the buffers do not grow step by step during the decision.
    let n = neighbours.len() + obstacles.circles.len() + obstacles.pieces.len();
    let mut scratch = Scratch {
        active: Vec::with_capacity(n),
        cands: Vec::with_capacity(4 * n + 8),
        rays: Vec::new(),
    };
    decide_with(
        &mut scratch,
        params,
        own,
        desired_velocity,
        neighbours,
        obstacles,
    )
}

/// [`decide`] with caller-owned buffers.
pub fn decide_with(
    scratch: &mut Scratch,
    params: &Params,
    own: &Agent,
    desired_velocity: DVec3,
    neighbours: &[Neighbour],
    obstacles: &Obstacles,
) -> Decision {
    let rp = params.resolve();
    let mut decision = Decision::free(desired_velocity, rp.variant);
    let desired = decision.desired;
    if !own.is_usable() {
        decision.mode = DecisionMode::NoAdmissibleVelocity;
        decision.fallback = Some(Fallback::InvalidOwnState);
        decision.chosen = DVec3::ZERO;
        decision.cost = desired.truncate().length();
        return decision;
    }
    let p = own.position.truncate();
    let va = if own.velocity.is_finite() {
        own.velocity.truncate()
    } else {
        DVec2::ZERO
    };
    let vd = desired.truncate().clamp_length_max(rp.vmax);
    let reach = Reach {
        vmax: rp.vmax,
        c: va.clamp_length_max(rp.vmax),
        dv: rp.dv,
    };
    let ctx = Ctx {
        own: p,
        tau: rp.tau,
        obstacles,
    };

    let active = &mut scratch.active;
    active.clear();
    gather_neighbours(&rp, own, va, vd, neighbours, active, &mut decision);
    gather_obstacles(&rp, p, obstacles, active, &mut decision);

    let admissible = |v: DVec2, relaxed: bool, act: &[Active]| {
        act.iter().all(|a| !a.shape.forbids(v, &ctx, relaxed))
    };
    let mut tried = 0u32;
    let cands = &mut scratch.cands;
    let rays = &mut scratch.rays;
    // With an acceleration limit the cheapest admissible velocity within one period's reach can
    // be a slow creep inside a truncated cone that never reaches the cone's tangent. So the
    // goal is chosen over the whole speed disc first, and the command then tracks that goal
    // within the reachable set.
    let mut chosen = None;
    let mut beyond_reach = None;
    if reach.dv.is_finite() {
        let speed_disc = Reach {
            dv: f64::INFINITY,
            ..reach
        };
        if let Some(goal) = search(vd, &speed_disc, active, &ctx, cands, rays, &mut tried) {
            chosen = if reach.contains(goal) {
                Some(goal)
            } else {
                search(goal, &reach, active, &ctx, cands, rays, &mut tried)
            };
            if chosen.is_none() {
                // Admissible velocities exist, none within one period's acceleration: safety
                // first, take the admissible velocity nearest to where the UAV can get.
                let near = reach.project(goal);
                beyond_reach =
                    search(near, &speed_disc, active, &ctx, cands, rays, &mut tried).or(Some(goal));
            }
        }
    }
    if let Some(v) = beyond_reach {
        decision.mode = DecisionMode::NoAdmissibleVelocity;
        decision.fallback = Some(Fallback::AccelerationLimitExceeded {
            excess_mps: ((v - reach.c).length() - reach.dv).max(0.0),
        });
        chosen = Some(v);
    }
    if chosen.is_none() {
        chosen = search(vd, &reach, active, &ctx, cands, rays, &mut tried);
    }
    let first = reach.project(vd);
    if beyond_reach.is_some() {
    } else if chosen.is_none() {
        for c in cands.iter_mut() {
            c.cost = c.v.distance_squared(vd);
        }
        // Stopping (as nearly as the acceleration limit allows) is clear of every obstacle the
        // UAV is not already too close to: a candidate for the fallback's safety-first rule.
        let stop = reach.project(DVec2::ZERO);
        cands.extend([first, stop].map(|v| Cand {
            v,
            cost: v.distance_squared(vd),
        }));
        decision.mode = DecisionMode::NoAdmissibleVelocity;
        chosen = fallback(cands, active, &ctx, &reach, &rp, &mut decision, &admissible);
    } else if decision.intruders > 0 {
        decision.mode = DecisionMode::Separating;
    } else if chosen != Some(first) {
        decision.mode = DecisionMode::Avoiding;
    }
    let chosen = chosen.unwrap_or(reach.c);
    decision.candidates_tried = tried;
    decision.chosen = DVec3::new(chosen.x, chosen.y, desired.z);
    decision.cost = chosen.distance(desired.truncate());
    trace(active, vd, chosen, &ctx, &mut decision);
    decision
}

/// Steps 5–6 over one reachable set: the cheapest admissible candidate, or `None`. Leaves the
/// candidates tried in `cands` for the fallback.
fn search(
    vd: DVec2,
    reach: &Reach,
    active: &[Active],
    ctx: &Ctx<'_>,
    cands: &mut Vec<Cand>,
    rays: &mut Vec<(DVec2, DVec2)>,
    tried: &mut u32,
) -> Option<DVec2> {
    // Nearby candidates tend to be forbidden by the same shape, so the last one that forbade
    // is tested first (the order of the tests does not change their conjunction).
    let mut hint = 0;
    let mut admissible = |v: DVec2| {
        if active
            .get(hint)
            .is_some_and(|a| a.shape.forbids(v, ctx, false))
        {
            return false;
        }
        match active.iter().position(|a| a.shape.forbids(v, ctx, false)) {
            None => true,
            Some(i) => {
                hint = i;
                false
            }
        }
    };
    cands.clear();
    let first = reach.project(vd);
    *tried += 1;
    if admissible(first) {
        return Some(first);
    }
    phase1(vd, reach, active.iter().map(|a| &a.shape), cands);
    // Usually one of the cheapest few is admissible: select those one by one (moved to the
    // front), and sort the rest only when none of them is. Either way the candidates are tried
    // (and left for the fallback) in cost order.
    let few = cands.len().min(4);
    for j in 0..few {
        let mut best = j;
        for i in j + 1..cands.len() {
            if cands[i].cost < cands[best].cost {
                best = i;
            }
        }
        cands.swap(j, best);
        *tried += 1;
        if admissible(cands[j].v) {
            return Some(cands[j].v);
        }
    }
    cands[few..].sort_unstable_by(|a, b| a.cost.total_cmp(&b.cost));
    for c in cands[few..].iter() {
        *tried += 1;
        if admissible(c.v) {
            return Some(c.v);
        }
    }
    let start = cands.len();
    phase2(vd, reach, active.iter().map(|a| &a.shape), rays, cands);
    let mut best: Option<Cand> = None;
    for c in &cands[start..] {
        if best.is_none_or(|b| c.cost < b.cost) {
            *tried += 1;
            if admissible(c.v) {
                best = Some(*c);
            }
        }
    }
    best.map(|b| b.v)
}

/// No admissible candidate: relax the side rule, else take the longest time to collision
/// among the velocities safest from the obstacles (see [`ObstacleSafety`]).
fn fallback(
    cands: &[Cand],
    active: &[Active],
    ctx: &Ctx<'_>,
    reach: &Reach,
    rp: &Resolved,
    decision: &mut Decision,
    admissible: &impl Fn(DVec2, bool, &[Active]) -> bool,
) -> Option<DVec2> {
    let mut best: Option<Cand> = None;
    if rp.side_rule {
        for c in cands {
            if best.is_none_or(|b| c.cost < b.cost) && admissible(c.v, true, active) {
                best = Some(*c);
            }
        }
        if let Some(b) = best {
            decision.fallback = Some(Fallback::SideRuleRelaxed);
            return Some(b.v);
        }
    }
    // Safety first: obstacles never make way, so a velocity less safe from them than the best
    // level some candidate reaches does not count at all (time -inf, which also keeps the
    // local search out of it); the times to collision rank the rest.
    let safety = ObstacleSafety::new(active, ctx, rp);
    let level = cands
        .iter()
        .map(|c| safety.level(c.v))
        .min()
        .unwrap_or(Level::Unsafe);
    let time = |v: DVec2| {
        if safety.level(v) > level {
            return f64::NEG_INFINITY;
        }
        active
            .iter()
            .map(|a| fallback_time(a, v, ctx))
            .fold(f64::INFINITY, f64::min)
    };
    let mut best_t = f64::NEG_INFINITY;
    for c in cands {
        let t = time(c.v);
        if t > best_t || (t == best_t && best.is_none_or(|b| c.cost < b.cost)) {
            best_t = t;
            best = Some(*c);
        }
    }
    let mut best_v = best.map(|b| b.v);
    if let Some(v) = best_v
        && best_t.is_finite()
    {
        let (v, t) = longest_time_near(v, best_t, reach, time);
        (best_v, best_t) = (Some(v), t);
    }
    decision.fallback = Some(Fallback::LongestTimeToCollision {
        // Negative: a keep-apart constraint is still short of its opening speed (see
        // `fallback_time`): reported as 0, already too close.
        time_to_collision_s: best_t.is_finite().then_some(best_t.max(0.0)),
    });
    best_v
}

/// The fallback's rank of `v` against one constraint. A neighbour already inside the
/// planning radius (a keep-apart constraint) ranks by how far `v` falls short of the opening
/// speed it asks for, as a negative time, below every velocity that meets it: the pair that is
/// close now comes before cones further off. (Ranked by time alone, opening by 1 cm/s from an
/// intruder counted as "never colliding", and the search spent the fallback on a cone 70 m
/// away while the intruder, whose report was a little off, kept closing.)
fn fallback_time(a: &Active, v: DVec2, ctx: &Ctx<'_>) -> f64 {
    if let Shape::KeepApart { apex, axis, speed } = a.shape {
        let shortfall = (v - apex).dot(axis) + speed;
        if shortfall > 0.0 {
            return -shortfall;
        }
    }
    phys_time(a, v, ctx)
}

/// How safe a velocity is from the static obstacles, best first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Level {
    /// Outside every obstacle's velocity obstacle (`obstacle_tau_s`).
    Clear,
    /// Inside one, but the UAV can still brake before the safe width: the obstacle is further
    /// in time than a stop at the acceleration limit begun one command period from now.
    CanBrake,
    /// Neither.
    Unsafe,
}

/// The fallback's safety-first rule for obstacles.
struct ObstacleSafety<'a> {
    active: &'a [Active],
    ctx: &'a Ctx<'a>,
    period: f64,
    dv: f64,
}

impl<'a> ObstacleSafety<'a> {
    fn new(active: &'a [Active], ctx: &'a Ctx<'a>, rp: &Resolved) -> Self {
        Self {
            active,
            ctx,
            period: rp.period,
            dv: rp.dv,
        }
    }

    fn obstacles(&self) -> impl Iterator<Item = &Active> {
        self.active
            .iter()
            .filter(|a| matches!(a.source, Source::Obstacle { .. }))
    }

    fn level(&self, v: DVec2) -> Level {
        if self
            .obstacles()
            .all(|a| !a.shape.forbids(v, self.ctx, false))
        {
            return Level::Clear;
        }
        let first = self
            .obstacles()
            .map(|a| phys_time(a, v, self.ctx))
            .fold(f64::INFINITY, f64::min);
        // Time to stop at the limit is |v| / a = period * |v| / dv (0 when unlimited).
        let braking_s = self.period * (1.0 + v.length() / self.dv);
        if first > braking_s {
            Level::CanBrake
        } else {
            Level::Unsafe
        }
    }
}

/// The candidates are sparse (cone edges, a ring of 16 directions), so the best of them can fall
/// well short of the longest time to collision (8 % in `tests/fallbacks.rs`): a compass search
/// over the reachable set, started at the best candidate, climbs to a local maximum (steps down
/// to 1 cm/s).
fn longest_time_near(
    mut v: DVec2,
    mut t: f64,
    reach: &Reach,
    time: impl Fn(DVec2) -> f64,
) -> (DVec2, f64) {
    let mut step = 0.25 * reach.vmax.min(reach.dv);
    for _ in 0..200 {
        if step < 1e-2 || !t.is_finite() {
            break;
        }
        let mut moved = false;
        for k in 0..8 {
            let dir = DVec2::from_angle(k as f64 * std::f64::consts::FRAC_PI_4);
            let q = reach.project(v + dir * step);
            let tq = time(q);
            if tq > t {
                (v, t, moved) = (q, tq, true);
            }
        }
        if !moved {
            step *= 0.5;
        }
    }
    (v, t)
}

/// Fills `decision.constraints` with the velocity obstacles that shaped the choice.
fn trace(active: &[Active], vd: DVec2, chosen: DVec2, ctx: &Ctx<'_>, decision: &mut Decision) {
    let towards = (vd - chosen).normalize_or_zero() * 1e-4;
    for a in active {
        let blocked = a.shape.forbids(vd, ctx, false);
        let violated = a.shape.forbids(chosen, ctx, false);
        let binding = towards != DVec2::ZERO && a.shape.forbids(chosen + towards, ctx, false);
        if !(blocked || binding || violated) {
            continue;
        }
        let side = match (a.shape, a.source) {
            (
                Shape::Cone {
                    apex,
                    axis,
                    right,
                    left,
                    ..
                },
                _,
            ) => Some(classify(chosen - apex, axis, right, left)),
            (Shape::KeepApart { .. }, Source::Neighbour { .. }) => Some(Side::Apart),
            _ => None,
        };
        let finite = |t: f64| t.is_finite().then_some(t);
        decision.constraints.push(Constraint {
            source: a.source,
            kind: a.kind,
            distance_m: a.distance(ctx),
            time_to_collision_desired_s: finite(phys_time(a, vd, ctx)),
            time_to_collision_chosen_s: finite(phys_time(a, chosen, ctx)),
            side,
            blocked_desired: blocked,
            binding,
            violated,
        });
    }
    decision
        .constraints
        .sort_by(|a, b| a.distance_m.total_cmp(&b.distance_m));
}
