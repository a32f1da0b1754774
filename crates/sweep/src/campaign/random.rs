//! Run k of a random campaign: draws everything from a ChaCha8 stream seeded by run k's seed
//! alone, builds the scenario, and has the scenario crate validate it.

use std::collections::BTreeMap;

use rand::seq::index::sample;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use scenario::{
    Fault, GcsTimeline, Land, Network, RouteMode, Scenario, StartMission, Topology, Uav,
};
use serde_json::{Value, json};

use super::layout::{self, round};
use super::model::{Duration, RandomSpec};
use super::obstacles;
use super::seed;

/// The params of a random run, in the order of [`super::Campaign::axes`].
pub(crate) const AXES: &[&str] = &[
    "layout",
    "uavs",
    "area_m",
    "patrol_uavs",
    "variant",
    "cruise_altitude_m",
    "obstacles",
    "heartbeat_hz",
    "network.loss",
    "network.latency_ms",
    "network.jitter_ms",
    "network.topology",
    "outages",
    "realism",
    "accel_limit_mps2",
    "lag_s",
    "gps_noise_m",
    "wind",
    "wind_mps",
    "gust_mps",
];

/// Seconds added to every computed duration (GCS handshakes, avoidance detours at the ends).
const SLACK_S: f64 = 60.0;

fn pick<'a, T>(items: &'a [T], rng: &mut impl Rng) -> &'a T {
    &items[rng.random_range(0..items.len())]
}

/// Run `k`'s scenario (not yet validated) and params.
pub(crate) fn generate(
    spec: &RandomSpec,
    campaign: &str,
    campaign_seed: u64,
    k: u64,
) -> (Scenario, BTreeMap<String, Value>) {
    let run_seed = seed::run_seed(campaign_seed, k);
    let mut rng = ChaCha8Rng::seed_from_u64(seed::generator_seed(run_seed));
    let rng = &mut rng;
    let u = &spec.uavs;
    let mut params = spec.params.clone();

    // Who flies where.
    let n = u.count.draw(rng) as usize;
    let layout = *pick(&u.layout, rng);
    let needed = layout::needed_area(layout, n, u.min_spacing_m);
    // Whole metres: the square's edges (±area/2) are then exact in 0.1 m coordinates.
    let area = super::model::Range {
        lo: u.area_m.lo.max(needed).min(u.area_m.hi),
        hi: u.area_m.hi,
    }
    .draw(rng)
    .round()
    .clamp(u.area_m.lo, u.area_m.hi);
    let pairs = layout::place(layout, n, area, u.min_spacing_m, rng);
    let patrols = (u.patrol_share * n as f64).round() as usize;
    let patrol: Vec<bool> = {
        let mut v = vec![false; n];
        for i in sample(rng, n, patrols.min(n)) {
            v[i] = true;
        }
        v
    };
    let uavs: Vec<Uav> = pairs
        .iter()
        .zip(&patrol)
        .enumerate()
        .map(|(i, (&(start, goal), &is_patrol))| Uav {
            id: i as u32 + 1,
            start,
            route: if is_patrol {
                vec![start, goal]
            } else {
                vec![goal]
            },
            mode: if is_patrol {
                RouteMode::Patrol
            } else {
                RouteMode::Goto
            },
            priority: u.priorities.draw(rng) as u8,
            altitude_m: None,
        })
        .collect();
    params.variant = *pick(&u.variant, rng);
    params.cruise_altitude_m = round(u.cruise_altitude_m.draw(rng));

    // Obstacles, clear of every start and route point.
    let points: Vec<[f64; 2]> = uavs
        .iter()
        .flat_map(|u| std::iter::once(u.start).chain(u.route.iter().copied()))
        .collect();
    let wanted = spec.obstacles.count.draw(rng) as usize;
    let clearance = params.safe_distance_m + params.margin_m;
    let obstacles = obstacles::place(&spec.obstacles, wanted, area, &points, clearance, rng);

    // The radio.
    let nw = &spec.network;
    let heartbeat_hz = round2(nw.heartbeat_hz.draw(rng));
    params.heartbeat_hz = heartbeat_hz;
    if params.heartbeat_max_age_s * heartbeat_hz < 3.0 {
        // Keep three heartbeat periods of history, as the defaults do at 1 Hz.
        params.heartbeat_max_age_s = round2(3.0 / heartbeat_hz);
    }
    let topology_name = pick(&nw.topology, rng).clone();
    let topology = match topology_name.as_str() {
        "range" => Topology::Range {
            range_m: round(nw.range_m.draw(rng)),
        },
        _ => Topology::Full,
    };
    let network = Network {
        topology,
        loss: round3(nw.loss.draw(rng)),
        latency_ms: round2(nw.latency_ms.draw(rng)),
        jitter_ms: round2(nw.jitter_ms.draw(rng)),
    };

    // How long: climb, the longest flight (there and back) at V_M, landing.
    let climb_s = params.cruise_altitude_m / params.climb_rate_mps;
    let longest_m = uavs
        .iter()
        .map(|x| {
            let d = (x.route.last().unwrap_or(&x.start)[0] - x.start[0])
                .hypot(x.route.last().unwrap_or(&x.start)[1] - x.start[1]);
            match x.mode {
                RouteMode::Goto => 2.0 * d,
                RouteMode::Patrol => 2.0 * d * u.patrol_cycles as f64,
            }
        })
        .fold(0.0, f64::max);
    let flight_s = longest_m / params.max_speed_mps;
    let duration_s = match spec.duration {
        Duration::Fixed(d) => d,
        Duration::Factor { factor, max_s } => (factor * flight_s + 2.0 * climb_s + SLACK_S)
            .min(max_s)
            .ceil(),
    };

    // Outages while the swarm flies.
    let outages = nw.outage_count.draw(rng) as usize;
    let mut faults = Vec::with_capacity(outages);
    for _ in 0..outages {
        let uav = uavs[rng.random_range(0..n)].id;
        let length = round2(nw.outage_length_s.draw(rng)).max(0.01);
        let latest = (climb_s + flight_s / 2.0).min(duration_s - length - 1.0);
        let from_s = if latest > climb_s {
            round2(rng.random_range(climb_s..=latest))
        } else {
            round2((climb_s.min(duration_s / 2.0)).max(0.0))
        };
        faults.push(Fault::Outage {
            uav,
            from_s,
            to_s: round2(from_s + length),
        });
    }

    // The plant.
    let pl = &spec.plant;
    let mut plant = scenario::PlantOptions::default();
    let realism = rng.random_bool(pl.realism_share);
    if realism {
        plant.accel_limit_mps2 = Some(round2(pl.accel_limit_mps2.draw(rng)));
        plant.lag_s = Some(round2(pl.lag_s.draw(rng)));
        plant.gps_noise_m = round2(pl.gps_noise_m.draw(rng));
    }
    let wind = rng.random_bool(pl.wind_share);
    let mut wind_speed = 0.0;
    if wind {
        wind_speed = round2(pl.wind_mps.draw(rng));
        let dir = rng.random_range(0.0..std::f64::consts::TAU);
        plant.wind_mps = [
            round2(wind_speed * dir.cos()),
            round2(wind_speed * dir.sin()),
            0.0,
        ];
        plant.gust_mps = round2(pl.gust_mps.draw(rng));
    }

    let name = format!("{campaign}-{k}");
    let values: Vec<Value> = vec![
        json!(layout.name()),
        json!(n),
        json!(area),
        json!(patrols),
        json!(match params.variant {
            scenario::Variant::Vo => "vo",
            scenario::Variant::Rvo => "rvo",
            scenario::Variant::Orca => "orca",
        }),
        json!(params.cruise_altitude_m),
        json!(obstacles.len()),
        json!(heartbeat_hz),
        json!(network.loss),
        json!(network.latency_ms),
        json!(network.jitter_ms),
        json!(topology_name),
        json!(outages),
        json!(realism),
        json!(plant.accel_limit_mps2),
        json!(plant.lag_s),
        json!(plant.gps_noise_m),
        json!(wind),
        json!(wind_speed),
        json!(plant.gust_mps),
    ];
    let run_params = AXES.iter().map(|a| a.to_string()).zip(values).collect();
    let description = format!(
        "Run {k} of campaign {campaign}: {n} UAVs ({patrols} patrolling), {} layout in a {area} m square, {} obstacles, loss {}, {} outages{}{}.",
        layout.name(),
        obstacles.len(),
        network.loss,
        outages,
        if realism { ", realistic plant" } else { "" },
        if wind {
            format!(", wind {wind_speed} m/s")
        } else {
            String::new()
        },
    );
    let scenario = Scenario {
        name,
        description,
        duration_s,
        seed: run_seed,
        params,
        network,
        uavs,
        obstacles,
        faults,
        gcs: GcsTimeline {
            launch_at_s: 0.0,
            start_mission: StartMission::AtAltitude,
            recover_after_patrols: Some(u.patrol_cycles.max(1)),
            recover_at_s: None,
            land: Land::AtLaunch,
            command_retry_s: 1.0,
        },
        plant,
    };
    (scenario, run_params)
}

fn round2(x: f64) -> f64 {
    (x * 100.0).round() / 100.0
}

fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}
