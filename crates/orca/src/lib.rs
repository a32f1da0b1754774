//! ORCA — optimal reciprocal collision avoidance (van den Berg, Guy, Lin and Manocha,
//! "Reciprocal n-body collision avoidance", 2011; the method of the RVO2 library) — with the
//! same inputs and the same decision record as the paper's method in `avoid`, so that the
//! payload core can fly either and users compare them on the same radio, plant and judge.
//!
//! The linear program is the `dodgy_2d` crate's (a Rust port of RVO2's agent step). Around it
//! this crate does what `avoid::decide` does around its cones, so that the comparison is of the
//! two methods and not of their inputs:
//!
//! - **the 3-D gate of Step 1**: neighbours within `max_range_m` horizontally and within
//!   [`Params::height_gate_m`] vertically; neighbours extrapolated by `velocity · age`, their
//!   radius widened by how far a stale one may have strayed (`a·age²/2`, at most `V_M·age`);
//! - **the margin**: half of `margin_m` on each radius, so a pair plans for `r_A + r_B + margin`;
//!   obstacles expanded by `safe_distance_m + margin_m`, within `obstacle_range_m`;
//! - **priorities**: the own share of the avoidance towards a neighbour is all of it towards a
//!   higher priority and half towards an equal or lower one (ORCA's reciprocal half);
//! - **the acceleration limit**: the LP's velocity is moved towards at most `max_accel_mps2 ·
//!   command_period_s` from the current one, as the flight controller would.
//!
//! Perfectly symmetric encounters deadlock ORCA. RVO2's examples perturb the preferred velocity
//! at random by at most 0.1 mm/s; that left the antipodal circle of eight jammed in a ring for
//! good. Here, while any neighbour is in range, it is perturbed by up to 2 % of its own speed in
//! a direction and by a size fixed by the UAV's id (not at random, so that a run repeats); alone,
//! or holding (a preferred velocity of 0), a UAV flies its preferred velocity exactly.
//!
//! ORCA has no pass-on-the-right rule and no truncated cones: its time horizon for neighbours
//! is the time two UAVs at `V_M` head-on need to close the range (`max_range_m / (2 V_M)`, 7.5 s
//! with the defaults), for obstacles `obstacle_tau_s` (at most 60 s). Circles become circumscribed
//! regular 16-gons (ORCA's obstacles are polygons); polygons, convex or not, are passed whole.
//! The record's `candidates_tried` is 0 (ORCA solves a linear program, it tests no candidates),
//! `side` is `None`, `obstacles_in_range` counts circles and whole polygons (`avoid` counts
//! convex pieces), and no fallback is reported: the LP's own fallback (the least-violating
//! velocity) is not visible from outside `dodgy_2d`; a chosen velocity that still conflicts is
//! marked `violated` on its constraints instead.

use std::borrow::Cow;

use avoid::{
    Agent, Constraint, ConstraintKind, DVec2, DVec3, Decision, DecisionMode, Fallback, Neighbour,
    Obstacles, Params, Source, Variant, staleness_growth_m, within_height_gate,
};
use dodgy_2d::{AvoidanceOptions, Obstacle, Vec2};

mod time_to_collision;

use time_to_collision::{to_disc, to_polygon};

/// Sides of the regular polygon that stands for a circle.
const CIRCLE_SIDES: usize = 16;
/// Longest obstacle time horizon handed to the LP (s): `obstacle_tau_s` may be infinite.
const MAX_OBSTACLE_HORIZON_S: f64 = 60.0;
/// The perturbation of the preferred velocity among neighbours, at most, as a share of its
/// speed. RVO2's examples perturb by at most 0.1 mm/s; on the antipodal circle of eight that
/// ring jammed for good (turning at 0.4 mm/s), with 2 % (0.1 m/s at 5 m/s) all arrive. In
/// proportion to the speed, so that a UAV holding among neighbours does not creep.
const BREAKER_SHARE: f64 = 0.02;
/// Circles smaller than this (m) are taken at this radius.
const MIN_CIRCLE_M: f64 = 1e-3;
/// Below this (m/s) ORCA's velocity is the one asked for: the decision is Free.
const SAME_VELOCITY_MPS: f64 = 1e-6;

/// One decision by ORCA. Total: never panics and never returns NaN, whatever the input
/// (unusable parameters are replaced by the defaults as a whole; an unusable own state holds).
pub fn decide(
    params: &Params,
    own: &Agent,
    desired_velocity: DVec3,
    neighbours: &[Neighbour],
    obstacles: &Obstacles,
) -> Decision {
    let p = params.clone().validated().unwrap_or_default();
    let mut decision = Decision::free(desired_velocity, Variant::Orca);
    let desired = decision.desired;
    if !own.is_usable() {
        decision.mode = DecisionMode::NoAdmissibleVelocity;
        decision.chosen = DVec3::ZERO;
        decision.cost = desired.truncate().length();
        decision.fallback = Some(Fallback::InvalidOwnState);
        return decision;
    }
    let here = own.position.truncate();
    let current = finite_vec(own.velocity.truncate());
    let preferred = desired.truncate().clamp_length_max(p.max_speed_mps);
    let horizon_s = p.max_range_m / (2.0 * p.max_speed_mps);
    let half_margin = p.margin_m / 2.0;

    let mut agents = Vec::new();
    let mut pairs = Vec::new();
    for nb in neighbours {
        if !nb.is_usable_by(own.id) {
            decision.neighbours_ignored += 1;
            continue;
        }
        let age = nb.age_s.max(0.0);
        let position = nb.extrapolated_position();
        let offset = position.truncate() - here;
        let dist2 = offset.length_squared();
        if !within_height_gate(nb.position.z, position.z, own.position.z, p.height_gate_m())
            || dist2 > p.max_range_m * p.max_range_m
            || !dist2.is_finite()
        {
            continue;
        }
        decision.neighbours_in_range += 1;
        let safe = own.radius_m + nb.radius_m;
        let velocity = nb.velocity.truncate();
        let share = if nb.priority > own.priority { 1.0 } else { 0.5 };
        agents.push(dodgy_2d::Agent {
            position: to_f32(offset),
            velocity: to_f32(velocity),
            radius: (nb.radius_m
                + half_margin
                + staleness_growth_m(p.max_accel_mps2, p.max_speed_mps, age))
                as f32,
            // The own responsibility is 1, so the own share is 1 / (1 + this).
            avoidance_responsibility: ((1.0 - share) / share) as f32,
        });
        pairs.push(Pair {
            source: Source::Neighbour {
                id: nb.id,
                priority: nb.priority,
                effort: share,
            },
            offset,
            velocity,
            safe,
        });
    }

    let width = obstacles.planning_width_m();
    let mut polygons = Vec::new();
    let mut walls = Vec::new();
    for (index, center, radius) in obstacles.circles() {
        let clearance = here.distance(center) - radius;
        if clearance - width > p.obstacle_range_m {
            continue;
        }
        // A zero radius would give a 16-gon of one point, whose edges dodgy_2d cannot normalise.
        let corner = radius.max(MIN_CIRCLE_M) / (std::f64::consts::PI / CIRCLE_SIDES as f64).cos();
        let ring: Vec<DVec2> = (0..CIRCLE_SIDES)
            .map(|k| {
                center
                    + DVec2::from_angle(std::f64::consts::TAU * k as f64 / CIRCLE_SIDES as f64)
                        * corner
            })
            .collect();
        polygons.push(Obstacle::Closed {
            vertices: ring.iter().map(|v| to_f32(*v - here)).collect(),
        });
        walls.push(Wall {
            index,
            kind: ConstraintKind::Circle,
            clearance,
            shape: Shape::Disc { center, radius },
        });
    }
    for (index, vertices) in obstacles.polygons() {
        let clearance = time_to_collision::polygon_clearance(vertices, here);
        if clearance - width > p.obstacle_range_m {
            continue;
        }
        polygons.push(Obstacle::Closed {
            vertices: vertices.iter().map(|v| to_f32(*v - here)).collect(),
        });
        walls.push(Wall {
            index,
            kind: ConstraintKind::Polygon,
            clearance,
            shape: Shape::Polygon(vertices),
        });
    }
    decision.obstacles_in_range = walls.len() as u32;

    let mut me = dodgy_2d::Agent {
        position: Vec2::ZERO,
        velocity: to_f32(current),
        radius: (own.radius_m + half_margin) as f32,
        avoidance_responsibility: 1.0,
    };
    // dodgy_2d asserts a positive time step: a period too small for f32 must not become 0.
    let step = (p.command_period_s as f32).max(f32::MIN_POSITIVE);
    steer_clear_of_degenerate_overlap(&mut me, &agents, step);
    let neighbour_refs: Vec<Cow<'_, dodgy_2d::Agent>> = agents.iter().map(Cow::Borrowed).collect();
    let obstacle_refs: Vec<Cow<'_, Obstacle>> = polygons.iter().map(Cow::Borrowed).collect();
    let options = AvoidanceOptions {
        obstacle_margin: width as f32,
        time_horizon: horizon_s as f32,
        obstacle_time_horizon: p.obstacle_tau_s.min(MAX_OBSTACLE_HORIZON_S) as f32,
    };
    let solve = |asked: DVec2| {
        let v = me.compute_avoiding_velocity(
            &neighbour_refs,
            &obstacle_refs,
            to_f32(asked),
            p.max_speed_mps as f32,
            step,
            &options,
        );
        finite_vec(DVec2::new(f64::from(v.x), f64::from(v.y)))
    };
    // Only among neighbours: alone, a UAV flies its preferred velocity exactly.
    let breaker = if agents.is_empty() {
        DVec2::ZERO
    } else {
        symmetry_breaker(own.id) * BREAKER_SHARE * preferred.length()
    };
    let asked = preferred + breaker;
    let solved = solve(asked);
    let dv = p.max_accel_mps2 * p.command_period_s;
    // Within the acceleration limit of one period, and never above V_M (a gust may have
    // pushed the current velocity past it).
    let reachable = |v: DVec2| {
        let v = if dv.is_finite() {
            current + (v - current).clamp_length_max(dv)
        } else {
            v
        };
        v.clamp_length_max(p.max_speed_mps)
    };
    let chosen = reachable(solved);
    // Avoiding is ORCA moving off the velocity asked for; the acceleration limit alone is not
    // (as `avoid` measures against the reachable projection of the desired velocity).
    let deviated = solved.distance(asked) > SAME_VELOCITY_MPS;
    decision.chosen = chosen.extend(desired.z);
    decision.cost = chosen.distance(desired.truncate());

    for pair in &pairs {
        let distance = pair.offset.length();
        let at = |v: DVec2| to_disc(-pair.offset, v - pair.velocity, pair.safe);
        let intruder = distance < pair.safe;
        decision.intruders += u32::from(intruder);
        let ttc_desired = at(preferred);
        let ttc_chosen = at(chosen);
        let blocked = ttc_desired.is_some_and(|t| t <= horizon_s);
        if !(blocked || intruder) {
            continue;
        }
        decision.constraints.push(Constraint {
            source: pair.source,
            kind: if intruder {
                ConstraintKind::MoveApart
            } else {
                ConstraintKind::Cone
            },
            distance_m: distance,
            time_to_collision_desired_s: ttc_desired,
            time_to_collision_chosen_s: ttc_chosen,
            side: None,
            blocked_desired: blocked,
            binding: blocked && deviated,
            violated: ttc_chosen.is_some_and(|t| t <= horizon_s),
        });
    }
    let tau = p.obstacle_tau_s;
    for wall in &walls {
        let intruder = wall.clearance < p.safe_distance_m;
        decision.intruders += u32::from(intruder);
        let at = |v: DVec2| match wall.shape {
            Shape::Disc { center, radius } => to_disc(here - center, v, radius + p.safe_distance_m),
            Shape::Polygon(vertices) => to_polygon(vertices, here, v, p.safe_distance_m),
        };
        let ttc_desired = at(preferred);
        let ttc_chosen = at(chosen);
        let blocked = ttc_desired.is_some_and(|t| t <= tau);
        if !(blocked || intruder) {
            continue;
        }
        decision.constraints.push(Constraint {
            source: Source::Obstacle {
                index: wall.index as u32,
                piece: None,
            },
            kind: if intruder {
                ConstraintKind::MoveApart
            } else {
                wall.kind
            },
            distance_m: wall.clearance,
            time_to_collision_desired_s: ttc_desired,
            time_to_collision_chosen_s: ttc_chosen,
            side: None,
            blocked_desired: blocked,
            binding: blocked && deviated,
            violated: ttc_chosen.is_some_and(|t| t <= tau),
        });
    }
    decision
        .constraints
        .sort_by(|a, b| a.distance_m.total_cmp(&b.distance_m));
    decision.mode = if decision.intruders > 0 {
        DecisionMode::Separating
    } else if deviated {
        DecisionMode::Avoiding
    } else {
        DecisionMode::Free
    };
    decision
}

/// A neighbour in range, for the trace.
struct Pair {
    source: Source,
    /// Its extrapolated position relative to the own UAV (m).
    offset: DVec2,
    velocity: DVec2,
    /// `r_A + r_B` (m).
    safe: f64,
}

/// An obstacle in range, for the trace.
struct Wall<'a> {
    index: usize,
    kind: ConstraintKind,
    /// From the own position to the obstacle's boundary (m; negative inside).
    clearance: f64,
    shape: Shape<'a>,
}

enum Shape<'a> {
    Disc { center: DVec2, radius: f64 },
    Polygon(&'a [DVec2]),
}

/// `dodgy_2d` picks a *random* direction when two agents overlap and the own relative velocity
/// is exactly the one that would meet the neighbour's centre in one time step: the only
/// randomness in it, and it would make a run depend on more than its seed. Nudging the own
/// velocity by a millimetre per second there keeps every decision a function of its inputs.
fn steer_clear_of_degenerate_overlap(
    me: &mut dodgy_2d::Agent,
    others: &[dodgy_2d::Agent],
    step: f32,
) {
    for other in others {
        // The same expressions, in the same f32 arithmetic, as dodgy_2d's collision branch.
        let offset = other.position - me.position;
        let sum = me.radius + other.radius;
        if offset.length_squared() > sum * sum {
            continue;
        }
        let recip = (me.velocity - other.velocity - offset / step).length_recip();
        if !(recip.is_finite() && recip > 0.0) {
            me.velocity.x += 1e-3;
        }
    }
}

/// A direction and a size in (0, 1], fixed per UAV, for perturbing the preferred velocity:
/// perfectly symmetric encounters (an antipodal circle) deadlock ORCA, and RVO2's own examples
/// perturb the preferred velocity for this (at random there; here from the id, so runs repeat).
fn symmetry_breaker(id: u32) -> DVec2 {
    // Fibonacci hashing spreads consecutive ids over the circle and the sizes.
    let h = id.wrapping_mul(0x9E37_79B9);
    let angle = f64::from(h >> 16) / f64::from(u16::MAX) * std::f64::consts::TAU;
    let size = (1.0 + f64::from(h & 0xFFFF)) / 65_536.0;
    DVec2::from_angle(angle) * size
}

fn finite_vec(v: DVec2) -> DVec2 {
    if v.is_finite() { v } else { DVec2::ZERO }
}

fn to_f32(v: DVec2) -> Vec2 {
    Vec2::new(v.x as f32, v.y as f32)
}

#[cfg(test)]
mod tests;
