//! `hil sim`: the whole swarm in one process, in virtual time.
//!
//! The same payload cores, GCS timeline, plant model and air model as `hil run`, stepped together
//! at the plant's sampling period. Nothing reads a clock, every random draw comes from the
//! scenario's seed, and every map is ordered, so the same scenario and seed give the same run,
//! byte for byte. Every datagram is really sealed and verified, so the recording holds the bytes
//! a real run would send. Deliveries that fall between two sampling instants are handed over at
//! the next instant (the payload acts on samples anyway).

mod node;
mod output;

use std::collections::BTreeMap;

use anyhow::{Context, Result};
use proto::{Key, Message, Signer};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use scenario::Scenario;
use world::DelayQueue;

use crate::GROUND_HEIGHT_M;
use crate::models::{air_config, plant_config};
use crate::separation::SeparationTracker;
use crate::sink::{Recorded, Sink};
use crate::summary::{Summary, TopicCount, UavResult};
use node::{Node, Routed};
pub use output::{
    add_recorded_counts, key_from_seed, kind_of_topic, simulate_to_dir, write_summary,
};

/// Sender id of the GCS on the wire.
pub use gcs::GCS_ID;

/// Options of a simulated run.
#[derive(Clone, Debug, Default)]
pub struct SimOptions {
    /// Overrides the scenario's seed.
    pub seed: Option<u64>,
    /// Swarm key: everything is signed and verified with it (`None`: unsigned, as `--no-key`).
    pub key: Option<Key>,
}

/// A datagram in flight.
enum InFlight {
    /// A heartbeat copy the air delivers to one UAV.
    Radio { to: u32, bytes: Vec<u8> },
    /// A GCS command to one UAV.
    Gcs { to: u32, bytes: Vec<u8> },
    /// A status report to the GCS.
    Status { bytes: Vec<u8> },
}

/// Latency of the GCS link both ways (s); the GCS radio is not part of the mesh model.
const GCS_LATENCY_S: f64 = 0.005;

/// Runs `scenario` to its end and returns the verdict; everything seen goes to `sink`.
pub fn simulate(scenario: &Scenario, options: &SimOptions, sink: &mut dyn Sink) -> Result<Summary> {
    let seed = options.seed.unwrap_or(scenario.seed);
    let ids: Vec<u32> = scenario.uavs.iter().map(|u| u.id).collect();
    let mut plant = world::Plant::new(plant_config(scenario, seed)).context("plant model")?;
    let mut air = world::Air::new(air_config(scenario, seed), &ids).context("air model")?;
    let mut gcs_rng = ChaCha8Rng::seed_from_u64(seed ^ 0x6763_7300);
    let mut nodes: BTreeMap<u32, Node> = BTreeMap::new();
    for u in &scenario.uavs {
        plant
            .add_uav(u.id, [u.start[0], u.start[1], 0.0])
            .with_context(|| format!("UAV {}", u.id))?;
        nodes.insert(u.id, Node::new(u, &scenario.params, options.key.clone())?);
    }
    let mut timeline = gcs::Timeline::new(
        gcs::timeline_config(scenario),
        gcs::missions(scenario, 1),
        0.0,
    );
    let mut gcs_signer = Signer::new(GCS_ID, options.key.clone());
    let mut gcs_verifier = proto::Verifier::new(options.key.clone(), Default::default());
    let mut queue: DelayQueue<InFlight> = DelayQueue::new();
    let p = &scenario.params;
    let mut separation =
        SeparationTracker::new(p.safe_distance_m, p.max_height_diff_m, GROUND_HEIGHT_M);
    let clearance_probe = crate::models::obstacles(scenario)?;
    let mut min_clearance: Option<f64> = None;
    let mut counts: BTreeMap<String, TopicCount> = BTreeMap::new();
    let loss = scenario.network.loss;

    loop {
        let t = plant.t_s();
        let now_us = (t * 1e6).round() as u64 + 1;

        // 1. Datagrams due now.
        while let Some((_, item)) = queue.pop_due(t) {
            match item {
                InFlight::Radio { to, bytes } | InFlight::Gcs { to, bytes } => {
                    if let Some(node) = nodes.get_mut(&to) {
                        node.receive(t, now_us, &bytes, sink, &mut counts);
                    }
                }
                InFlight::Status { bytes } => match gcs_verifier.open(now_us, &bytes) {
                    Ok((header, Message::Status(status))) => {
                        timeline.handle_status(t, header.sender, &status)
                    }
                    Ok(_) => {}
                    Err(reject) => {
                        counts.entry("status".into()).or_default().rejected += 1;
                        sink.record(
                            t,
                            Recorded::Rejected {
                                receiver: None,
                                reason: reject.to_string(),
                                bytes: &bytes,
                            },
                        );
                    }
                },
            }
        }

        // 2. The plant publishes, the payloads react.
        let mut positions = Vec::with_capacity(nodes.len());
        for (&id, node) in nodes.iter_mut() {
            let Some(state) = plant.reported_state(id) else {
                continue;
            };
            let sample = proto::plant_to_uav::StateSample {
                t_s: t,
                position: state.position,
                velocity: state.velocity,
            };
            sink.record(
                t,
                Recorded::State {
                    id,
                    sample: &sample,
                },
            );
            counts.entry("state".into()).or_default().sent += 1;
            let routed = node.step(t, now_us, sample, sink, &mut counts);
            for r in routed {
                match r {
                    Routed::Command(v) => {
                        plant.set_command(id, v).ok();
                    }
                    Routed::Heartbeat(bytes) => {
                        let fates = air.route(t, id, &|j| plant.true_state(j).map(|s| s.position));
                        let reports = fates.len() as u64;
                        let c = counts.entry("heartbeat".into()).or_default();
                        for (to, fate) in fates {
                            let report = node::air_report(t, id, to, &bytes, &fate);
                            match fate {
                                world::Fate::Deliver { latency_s } => {
                                    c.delivered += 1;
                                    queue.push(
                                        t + latency_s,
                                        InFlight::Radio {
                                            to,
                                            bytes: bytes.clone(),
                                        },
                                    );
                                }
                                world::Fate::Drop(_) => c.dropped += 1,
                            }
                            sink.record(t, Recorded::Air(&report));
                        }
                        counts.entry("air_delivery".into()).or_default().sent += reports;
                    }
                    Routed::Status(bytes) => {
                        counts.entry("status".into()).or_default().delivered += 1;
                        queue.push(t + GCS_LATENCY_S, InFlight::Status { bytes });
                    }
                }
            }
            if let Some(s) = plant.true_state(id) {
                positions.push((id, s.position));
                if s.position[2] > 0.2 {
                    let c =
                        clearance_probe.clearance(glam::DVec2::new(s.position[0], s.position[1]));
                    if c.is_finite() {
                        min_clearance = Some(min_clearance.map_or(c, |m: f64| m.min(c)));
                    }
                }
            }
        }
        separation.observe(t, &positions);

        // 3. The GCS.
        timeline.handle_timeout(t);
        while let Some(command) = timeline.poll_transmit() {
            let bytes = gcs_signer
                .seal(now_us, &Message::Gcs(command.clone()))
                .context("sealing a GCS command")?;
            sink.record(
                t,
                Recorded::Gcs {
                    command: &command,
                    bytes: &bytes,
                },
            );
            let c = counts.entry("gcs_command".into()).or_default();
            c.sent += 1;
            for &to in nodes.keys() {
                if loss > 0.0 && gcs_rng.random::<f64>() < loss {
                    c.dropped += 1;
                    continue;
                }
                c.delivered += 1;
                queue.push(
                    t + GCS_LATENCY_S,
                    InFlight::Gcs {
                        to,
                        bytes: bytes.clone(),
                    },
                );
            }
        }
        while let Some(event) = timeline.poll_event() {
            tracing::info!(t_s = t, ?event, "gcs");
        }

        let done = timeline.phase() == gcs::Phase::Done
            || (!gcs::recovers(scenario) && nodes.values().all(Node::mission_done));
        if done || t >= scenario.duration_s {
            return Ok(summarize(
                scenario,
                seed,
                t,
                &nodes,
                &plant,
                &timeline,
                &separation,
                min_clearance,
                counts,
            ));
        }
        plant.step();
    }
}

#[allow(clippy::too_many_arguments)]
fn summarize(
    scenario: &Scenario,
    seed: u64,
    t: f64,
    nodes: &BTreeMap<u32, Node>,
    plant: &world::Plant,
    timeline: &gcs::Timeline,
    separation: &SeparationTracker,
    min_obstacle_clearance_m: Option<f64>,
    messages: BTreeMap<String, TopicCount>,
) -> Summary {
    let recovers = gcs::recovers(scenario);
    let uavs: Vec<UavResult> = scenario
        .uavs
        .iter()
        .map(|u| {
            let node = &nodes[&u.id];
            let position = plant.true_state(u.id).map_or([0.0; 3], |s| s.position);
            let mode = Some(node.payload.mode());
            // The plant's true state: no GPS noise to allow for.
            let flown = (node.cycles_done(), node.path_length_m);
            UavResult::new(u, mode, position, GROUND_HEIGHT_M, flown)
        })
        .collect();
    let all_completed = if recovers {
        uavs.iter().all(|u| u.landed)
    } else {
        nodes.values().all(Node::mission_done)
    };
    Summary {
        scenario: scenario.name.clone(),
        kind: "sim".into(),
        seed,
        duration_s: t,
        all_completed,
        uavs,
        min_separation_m: separation.min().cloned(),
        safe_distance_m: scenario.params.safe_distance_m,
        violations: separation.violations(),
        min_obstacle_clearance_m,
        messages,
        topics: BTreeMap::new(),
        gcs_phase: format!("{:?}", timeline.phase()),
        notes: Vec::new(),
    }
}
