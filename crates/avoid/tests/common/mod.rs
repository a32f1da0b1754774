//! A lean kinematic loop: perfect information, every UAV decides from the same snapshot, then
//! all move by `chosen * dt` (the motion model of equations 9–14 without lag).

#![allow(dead_code)]

use avoid::{
    Agent, DVec2, DecisionMode, Fallback, Neighbour, Obstacles, Params, Scratch, decide_with,
};

/// One simulated UAV.
#[derive(Clone, Debug)]
pub struct Uav {
    pub id: u32,
    pub pos: DVec2,
    pub vel: DVec2,
    pub target: DVec2,
    pub priority: u8,
    pub arrived_s: Option<f64>,
}

/// What a run shows.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub min_separation_m: f64,
    pub min_pair: (u32, u32),
    pub min_t_s: f64,
    pub arrivals_s: Vec<Option<f64>>,
    pub min_clearance_m: f64,
    /// Per UAV: the largest distance from the straight line start–target, and the distance
    /// flown until arrival.
    pub max_lateral_m: Vec<f64>,
    pub path_m: Vec<f64>,
    pub decisions: u64,
    pub no_admissible: u64,
    pub relaxed: u64,
    pub end_s: f64,
}

/// Starts at `starts` flying to `targets` (x east, y north).
pub fn uavs(starts: &[DVec2], targets: &[DVec2]) -> Vec<Uav> {
    starts
        .iter()
        .zip(targets)
        .enumerate()
        .map(|(i, (&s, &t))| Uav {
            id: i as u32 + 1,
            pos: s,
            vel: DVec2::ZERO,
            target: t,
            priority: 1,
            arrived_s: None,
        })
        .collect()
}

/// `n` UAVs on a circle of `radius`, each flying to the antipodal point.
pub fn antipodal(n: usize, radius: f64) -> Vec<Uav> {
    let starts: Vec<DVec2> = (0..n)
        .map(|k| DVec2::from_angle(k as f64 * std::f64::consts::TAU / n as f64) * radius)
        .collect();
    let targets: Vec<DVec2> = starts.iter().map(|&s| -s).collect();
    uavs(&starts, &targets)
}

/// The paper's Table 6 (rows are (N, E): x = E, y = N).
pub fn case4() -> Vec<Uav> {
    let rows: [((f64, f64), (f64, f64)); 7] = [
        ((0.0, 200.0), (0.0, -200.0)),
        ((62.0, 190.0), (-62.0, -190.0)),
        ((117.0, 162.0), (-117.0, -162.0)),
        ((162.0, 117.0), (-162.0, -117.0)),
        ((192.0, 62.0), (-192.0, -62.0)),
        ((200.0, 0.0), (-200.0, 0.0)),
        ((190.0, -62.0), (-190.0, 62.0)),
    ];
    let starts: Vec<DVec2> = rows.iter().map(|((n, e), _)| DVec2::new(*e, *n)).collect();
    let targets: Vec<DVec2> = rows.iter().map(|(_, (n, e))| DVec2::new(*e, *n)).collect();
    uavs(&starts, &targets)
}

/// Desired velocity: straight at the target at `V_M`, slowing down over the last metres.
pub fn desired(u: &Uav, vmax: f64) -> DVec2 {
    let to = u.target - u.pos;
    to.clamp_length_max(vmax.min(to.length() * 0.5))
}

/// Flies until every UAV has arrived (within 1 m) or `max_s` passes.
pub fn fly(
    params: &Params,
    obstacles: &Obstacles,
    uavs: &mut [Uav],
    dt: f64,
    max_s: f64,
) -> Outcome {
    fly_with_heartbeats(params, obstacles, uavs, dt, max_s, 0.0)
}

/// As [`fly`], but each UAV's state reaches the others only every `heartbeat_s` (staggered
/// phases), and the others extrapolate it by its age; `0` means perfect information.
pub fn fly_with_heartbeats(
    params: &Params,
    obstacles: &Obstacles,
    uavs: &mut [Uav],
    dt: f64,
    max_s: f64,
    heartbeat_s: f64,
) -> Outcome {
    let mut out = Outcome {
        min_separation_m: f64::INFINITY,
        min_pair: (0, 0),
        min_t_s: 0.0,
        arrivals_s: vec![None; uavs.len()],
        min_clearance_m: f64::INFINITY,
        max_lateral_m: vec![0.0; uavs.len()],
        path_m: vec![0.0; uavs.len()],
        decisions: 0,
        no_admissible: 0,
        relaxed: 0,
        end_s: 0.0,
    };
    let mut scratch = Scratch::default();
    let mut neighbours: Vec<Neighbour> = Vec::with_capacity(uavs.len());
    let mut commands = vec![DVec2::ZERO; uavs.len()];
    let steps = (max_s / dt).ceil() as usize;
    let n = uavs.len();
    // Last report of each UAV: position, velocity, time.
    let mut reports: Vec<(DVec2, DVec2, f64)> = uavs.iter().map(|u| (u.pos, u.vel, 0.0)).collect();
    let routes: Vec<(DVec2, DVec2)> = uavs
        .iter()
        .map(|u| (u.pos, (u.target - u.pos).normalize_or_zero()))
        .collect();
    for step in 0..=steps {
        let t = step as f64 * dt;
        for (k, (u, r)) in uavs.iter().zip(reports.iter_mut()).enumerate() {
            let phase = heartbeat_s * k as f64 / n as f64;
            let due = heartbeat_s <= 0.0
                || ((t + phase) / heartbeat_s).floor() != ((t + phase - dt) / heartbeat_s).floor();
            if due {
                *r = (u.pos, u.vel, t);
            }
        }
        measure(&mut out, obstacles, uavs, t);
        if uavs.iter().all(|u| u.arrived_s.is_some()) {
            out.end_s = t;
            break;
        }
        for (i, u) in uavs.iter().enumerate() {
            neighbours.clear();
            neighbours.extend(uavs.iter().zip(&reports).filter(|(o, _)| o.id != u.id).map(
                |(o, &(pos, vel, at))| Neighbour {
                    id: o.id,
                    position: pos.extend(0.0),
                    velocity: vel.extend(0.0),
                    priority: o.priority,
                    age_s: t - at,
                    radius_m: params.safe_distance_m / 2.0,
                },
            ));
            let own = Agent {
                id: u.id,
                position: u.pos.extend(0.0),
                velocity: u.vel.extend(0.0),
                priority: u.priority,
                radius_m: params.safe_distance_m / 2.0,
            };
            let d = decide_with(
                &mut scratch,
                params,
                &own,
                desired(u, params.max_speed_mps).extend(0.0),
                &neighbours,
                obstacles,
            );
            assert!(d.chosen.is_finite(), "non-finite command {d:?}");
            assert!(
                d.chosen.truncate().length() <= params.max_speed_mps + 1e-6,
                "speed limit: {d:?}"
            );
            out.decisions += 1;
            if d.mode == DecisionMode::NoAdmissibleVelocity {
                out.no_admissible += 1;
            }
            if d.fallback == Some(Fallback::SideRuleRelaxed) {
                out.relaxed += 1;
            }
            commands[i] = d.chosen.truncate();
        }
        for (k, (u, c)) in uavs.iter_mut().zip(&commands).enumerate() {
            u.vel = *c;
            u.pos += *c * dt;
            if u.arrived_s.is_none() {
                let (start, dir) = routes[k];
                out.path_m[k] += c.length() * dt;
                out.max_lateral_m[k] = out.max_lateral_m[k].max(dir.perp_dot(u.pos - start).abs());
            }
        }
        out.end_s = t;
    }
    for (a, u) in out.arrivals_s.iter_mut().zip(uavs.iter()) {
        *a = u.arrived_s;
    }
    out
}

fn measure(out: &mut Outcome, obstacles: &Obstacles, uavs: &mut [Uav], t: f64) {
    for i in 0..uavs.len() {
        for j in i + 1..uavs.len() {
            let d = uavs[i].pos.distance(uavs[j].pos);
            if d < out.min_separation_m {
                out.min_separation_m = d;
                out.min_pair = (uavs[i].id, uavs[j].id);
                out.min_t_s = t;
            }
        }
        out.min_clearance_m = out.min_clearance_m.min(obstacles.clearance(uavs[i].pos));
        if uavs[i].arrived_s.is_none() && uavs[i].pos.distance(uavs[i].target) < 1.0 {
            uavs[i].arrived_s = Some(t);
        }
    }
}

/// Straight-line time of each UAV at `vmax`.
pub fn straight_s(uavs: &[Uav], vmax: f64) -> Vec<f64> {
    uavs.iter()
        .map(|u| u.pos.distance(u.target) / vmax)
        .collect()
}

/// Test parameters of the issue: V_M = 5 m/s, safe distance 15 m, range 75 m, dt = 0.1 s.
pub fn params() -> Params {
    Params {
        command_period_s: 0.1,
        // These tests were written for a 20 s obstacle horizon (the scenarios fly 5 s).
        obstacle_tau_s: 20.0,
        ..Params::default()
    }
}

pub fn report(name: &str, o: &Outcome) {
    let last = o
        .arrivals_s
        .iter()
        .flatten()
        .fold(0.0_f64, |a, &b| a.max(b));
    println!(
        "{name}: min separation {:.2} m (pair {:?} at {:.1} s), min obstacle clearance {:.2} m, last arrival {:.1} s, arrived {}/{}, no-admissible {}/{} decisions ({} side rule relaxed)",
        o.min_separation_m,
        o.min_pair,
        o.min_t_s,
        o.min_clearance_m,
        last,
        o.arrivals_s.iter().filter(|a| a.is_some()).count(),
        o.arrivals_s.len(),
        o.no_admissible,
        o.decisions,
        o.relaxed
    );
}
