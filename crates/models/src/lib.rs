//! A scenario's settings as each model takes them: the plant and the air (world), the judge and
//! the payloads' faults, for `hil sim`, `hil plant` and the verdict alike.

use std::collections::BTreeMap;

use anyhow::{Context, Result};
use scenario::Scenario;

/// A UAV counts as landed at its launch point within this horizontal distance (m).
pub const LANDING_TOLERANCE_M: f64 = 10.0;
/// A UAV at most this high is on the ground (m): the payload's own default `ground_height_m`.
pub use payload_core::GROUND_HEIGHT_M;

/// The plant model of a scenario.
pub fn plant_config(scenario: &Scenario, seed: u64) -> world::PlantConfig {
    let o = &scenario.plant;
    world::PlantConfig {
        sample_period_s: 1.0 / scenario.params.sample_hz,
        accel_limit_mps2: o.accel_limit_mps2,
        // A lag of 0 s is no lag (the plant model wants a positive time constant or none).
        lag_time_constant_s: o.lag_s.filter(|&tau| tau > 0.0),
        wind_mps: o.wind_mps,
        gust_sigma_mps: o.gust_mps,
        gps_noise_sigma_m: o.gps_noise_m,
        seed,
        ..world::PlantConfig::default()
    }
}

/// The air (radio link) model of a scenario: its network and its faults.
pub fn air_config(scenario: &Scenario, seed: u64) -> world::AirConfig {
    let n = &scenario.network;
    let topology = n.topology.clone();
    let mut outages = Vec::new();
    let mut faults = Vec::new();
    for f in &scenario.faults {
        match f {
            scenario::Fault::Outage { uav, from_s, to_s } => outages.push(world::Outage {
                uav: *uav,
                from_s: *from_s,
                to_s: *to_s,
            }),
            scenario::Fault::Loss { from_s, to_s, loss } => faults.push(world::LinkFault {
                from_s: *from_s,
                to_s: *to_s,
                loss: *loss,
                extra_latency_ms: 0.0,
            }),
            scenario::Fault::Latency {
                from_s,
                to_s,
                extra_ms,
            } => faults.push(world::LinkFault {
                from_s: *from_s,
                to_s: *to_s,
                loss: 0.0,
                extra_latency_ms: *extra_ms,
            }),
            // Not the air's: the drivers stop the payload (see `payload_crashes`).
            scenario::Fault::PayloadCrash { .. } => {}
        }
    }
    world::AirConfig {
        topology,
        loss: n.loss,
        latency_ms: n.latency_ms,
        jitter_ms: n.jitter_ms,
        outages,
        faults,
        seed,
    }
}

/// The world (plant, air, command latency) of a scenario, shared by `hil plant` and `hil sim`;
/// `B` is what a copy of a datagram carries (`hil sim` shares one allocation among the copies).
pub fn world<B: Clone>(scenario: &Scenario, seed: u64) -> Result<world::World<B>> {
    let uavs: Vec<(u32, [f64; 2])> = scenario.uavs.iter().map(|u| (u.id, u.start)).collect();
    world::World::new(
        plant_config(scenario, seed),
        air_config(scenario, seed),
        &uavs,
    )
    .context("the scenario's world")
}

/// The judge of a run of `scenario`: its limits, obstacles, UAVs, missions and scripted faults.
pub fn judge_config(scenario: &Scenario) -> judge::JudgeConfig {
    let p = &scenario.params;
    let mut c = judge::JudgeConfig::new(
        p.safe_distance_m,
        p.max_height_diff_m,
        crate::GROUND_HEIGHT_M,
    );
    c.landing_tolerance_m = crate::LANDING_TOLERANCE_M;
    c.recovers = gcs_core::recovers(scenario);
    c.obstacles = scenario.obstacles.clone();
    c.uavs = scenario
        .uavs
        .iter()
        .map(|u| judge::UavPlan {
            id: u.id,
            launch: u.start,
            reach_m: u
                .route
                .iter()
                .map(|w| (w[0] - u.start[0]).hypot(w[1] - u.start[1]))
                .fold(0.0, f64::max),
        })
        .collect();
    c.scripted = scenario
        .faults
        .iter()
        .map(|f| match f {
            scenario::Fault::Outage { uav, from_s, to_s } => judge::ScriptedFault {
                uav: Some(*uav),
                from_s: *from_s,
                to_s: *to_s,
                what: format!("[[fault]] outage of UAV {uav}, {from_s}–{to_s} s"),
            },
            scenario::Fault::Loss { from_s, to_s, loss } => judge::ScriptedFault {
                uav: None,
                from_s: *from_s,
                to_s: *to_s,
                what: format!("[[fault]] loss {loss} on every link, {from_s}–{to_s} s"),
            },
            scenario::Fault::Latency {
                from_s,
                to_s,
                extra_ms,
            } => judge::ScriptedFault {
                uav: None,
                from_s: *from_s,
                to_s: *to_s,
                what: format!("[[fault]] {extra_ms} ms extra latency, {from_s}–{to_s} s"),
            },
            // Everything the UAV does not do after its payload died is the crash's doing.
            scenario::Fault::PayloadCrash { uav, at_s } => judge::ScriptedFault {
                uav: Some(*uav),
                from_s: *at_s,
                to_s: f64::INFINITY,
                what: format!("[[fault]] payload crash of UAV {uav} at {at_s} s"),
            },
        })
        .collect();
    c.payload_crashes = payload_crashes(scenario).into_iter().collect();
    c
}

/// The air's fate of one copy as the wire reports it.
pub fn air_outcome(fate: world::Fate) -> proto::air_to_recorder::Outcome {
    use proto::air_to_recorder::Outcome;
    match fate {
        world::Fate::Deliver { latency_s } => Outcome::Delivered {
            latency_ms: (latency_s * 1e3) as f32,
        },
        world::Fate::Drop(reason) => Outcome::Dropped(drop_reason(reason)),
        world::Fate::Link { latency_s, cut } => Outcome::ToLink {
            latency_ms: (latency_s * 1e3) as f32,
            cut,
        },
    }
}

/// The air's drop reason as the wire reports it.
pub fn drop_reason(r: world::DropReason) -> proto::air_to_recorder::DropReason {
    use proto::air_to_recorder::DropReason as W;
    match r {
        world::DropReason::OutOfRange => W::OutOfRange,
        world::DropReason::NoLink => W::NoLink,
        world::DropReason::Loss => W::Loss,
        world::DropReason::SenderOutage => W::SenderOutage,
        world::DropReason::ReceiverOutage => W::ReceiverOutage,
    }
}

/// The payload's policy for a silent GCS, as the scenario names it.
pub fn gcs_silence(p: scenario::GcsSilencePolicy) -> payload_core::GcsSilencePolicy {
    match p {
        scenario::GcsSilencePolicy::Continue => payload_core::GcsSilencePolicy::Continue,
        scenario::GcsSilencePolicy::Hold => payload_core::GcsSilencePolicy::Hold,
        scenario::GcsSilencePolicy::Recover => payload_core::GcsSilencePolicy::Recover,
    }
}

/// The scenario's scripted payload crashes: UAV id → sim time of the crash.
pub fn payload_crashes(scenario: &Scenario) -> BTreeMap<u32, f64> {
    let mut out = BTreeMap::new();
    for f in &scenario.faults {
        if let scenario::Fault::PayloadCrash { uav, at_s } = f {
            let first = out.entry(*uav).or_insert(*at_s);
            *first = first.min(*at_s);
        }
    }
    out
}
