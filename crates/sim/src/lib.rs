//! `hil sim`: the whole swarm in one process, in virtual time.
//!
//! The same payload cores, GCS timeline, plant model and air model as `hil run`, stepped together
//! at the plant's sampling period. Nothing reads a clock, every random draw comes from the
//! scenario's seed, and every map is ordered, so the same scenario and seed give the same run,
//! byte for byte. Every datagram is really sealed and verified, so the recording holds the bytes
//! a real run would send. Deliveries that fall between two sampling instants are handed over at
//! the next instant (the payload acts on samples anyway). The plant, the air and the commands'
//! one-period latency are the `hil plant` process's, step for step: [`world::World`].

mod node;
mod output;

use std::collections::{BTreeMap, HashMap};
use std::rc::Rc;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, Result, bail};
use proto::{Header, Key, Kind, Message, Reject, Signer};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use scenario::Scenario;
use world::{DelayQueue, World};

use node::{Node, Routed};
pub use output::{key_from_seed, simulate_to_dir, simulate_verdict_to_dir};
use recorder::sink::{Recorded, Sink};
use verdict::judging::JudgeSink;
use verdict::summary::{Summary, TopicCount};

/// Sender id of the GCS on the wire.
pub use gcs_core::GCS_ID;

/// Options of a simulated run.
#[derive(Clone, Debug, Default)]
pub struct SimOptions {
    /// Overrides the scenario's seed.
    pub seed: Option<u64>,
    /// Swarm key: everything is signed and verified with it (`None`: unsigned, as `--no-key`).
    pub key: Option<Key>,
    /// Once set, the simulation stops at its next step with an error (a campaign's Ctrl-C).
    pub cancel: Option<Arc<AtomicBool>>,
}

/// A datagram on the GCS link (not part of the mesh model).
enum GcsLink {
    /// A GCS command to one UAV.
    Command { to: u32, bytes: Vec<u8> },
    /// A status report to the GCS.
    Status { bytes: Vec<u8> },
}

/// Latency of the GCS link both ways (s); the GCS radio is not part of the mesh model.
const GCS_LATENCY_S: f64 = 0.005;

/// Runs `scenario` to its end and returns the verdict; everything seen goes to `sink`.
pub fn simulate(scenario: &Scenario, options: &SimOptions, sink: &mut dyn Sink) -> Result<Summary> {
    let seed = options.seed.unwrap_or(scenario.seed);
    // One allocation per datagram, shared by its copies (a 1,000-UAV swarm has ~78 per heartbeat).
    let mut world: World<Rc<[u8]>> = models::world(scenario, seed)?;
    let mut gcs_rng = ChaCha8Rng::seed_from_u64(seed ^ 0x6763_7300);
    let mut nodes: BTreeMap<u32, Node> = BTreeMap::new();
    for u in &scenario.uavs {
        nodes.insert(u.id, Node::new(u, &scenario.params, options.key.clone())?);
    }
    let mut timeline = gcs_core::Timeline::new(
        gcs_core::timeline_config(scenario),
        gcs_core::missions(scenario, 1),
        0.0,
    );
    let mut gcs_signer = Signer::new(GCS_ID, options.key.clone());
    let mut gcs_verifier = proto::Verifier::new(options.key.clone(), Default::default());
    // The nodes' key and configuration: what `authenticate` finds holds for every receiver.
    let authenticator = proto::Verifier::new(options.key.clone(), Default::default());
    let mut gcs_link: DelayQueue<GcsLink> = DelayQueue::new();
    let judge = judge::Judge::new(models::judge_config(scenario));
    let mut sink = JudgeSink::new(judge, sink);
    let mut counts: BTreeMap<String, TopicCount> = BTreeMap::new();
    let loss = scenario.network.loss;
    let crashes = models::payload_crashes(scenario);
    let crashed = |id: u32, t: f64| crashes.get(&id).is_some_and(|&at| t >= at);
    let mut last_command_s: BTreeMap<u32, f64> = BTreeMap::new();

    loop {
        let t = world.t_s();
        let now_us = (t * 1e6).round() as u64 + 1;
        if options
            .cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed))
        {
            bail!("cancelled at t = {t:.1} s");
        }

        // 1. Datagrams due now: the air's copies, then the GCS link. Every copy of a heartbeat
        // carries the same bytes and every node has the same key, so each distinct datagram is
        // authenticated and decoded once per instant; each receiver still admits it (order,
        // freshness, its own counters) exactly as `Verifier::open` would.
        let due = world.take_due();
        // Keyed by the shared allocation, not by hashing the bytes of every copy.
        let mut checked: HashMap<*const u8, Result<(Header, Message), Reject>> = HashMap::new();
        for (to, bytes) in &due {
            if crashed(*to, t) {
                continue;
            }
            if let Some(node) = nodes.get_mut(to) {
                let opened = checked
                    .entry(bytes.as_ptr())
                    .or_insert_with(|| authenticator.authenticate(bytes));
                node.receive_checked(t, now_us, bytes, opened, &mut sink, &mut counts);
            }
        }
        while let Some((_, item)) = gcs_link.pop_due(t) {
            match item {
                GcsLink::Command { to, bytes } => {
                    if crashed(to, t) {
                        continue;
                    }
                    if let Some(node) = nodes.get_mut(&to) {
                        node.receive(t, now_us, &bytes, &mut sink, &mut counts);
                    }
                }
                GcsLink::Status { bytes } => match gcs_verifier.open(now_us, &bytes) {
                    Ok((header, Message::Status(status))) => {
                        timeline.handle_status(t, header.sender, &status)
                    }
                    Ok(_) => {}
                    Err(reject) => {
                        counts
                            .entry(Kind::Status.name().into())
                            .or_default()
                            .rejected += 1;
                        sink.record(
                            t,
                            Recorded::Rejected {
                                receiver: None,
                                reason: reject.to_string(),
                                bytes: &bytes,
                                count: 1,
                            },
                        );
                    }
                },
            }
        }

        // 2. The plant publishes, the payloads react.
        for (&id, node) in nodes.iter_mut() {
            let (Some(sample), Some(truth)) = (world.state_sample(id), world.truth_sample(id))
            else {
                continue;
            };
            sink.record(
                t,
                Recorded::State {
                    id,
                    sample: &sample,
                },
            );
            sink.record(t, Recorded::Truth { id, sample: &truth });
            counts.entry(Kind::State.name().into()).or_default().sent += 1;
            if crashed(id, t) {
                // A dead payload: the flight controller's failsafe flies the UAV, as in the
                // plant process.
                let silent_s = t - last_command_s.get(&id).copied().unwrap_or(0.0);
                if let Some(stage) = world.offboard_loss(id, silent_s) {
                    tracing::info!(id, t_s = t, ?stage, "payload crashed: failsafe");
                }
                continue;
            }
            let routed = node.step(t, now_us, sample, &mut sink, &mut counts);
            for r in routed {
                match r {
                    Routed::Command(v) => {
                        // A rejected command (non-finite) is no sign of life for the failsafe.
                        if world.submit_command(id, v, t).is_ok() {
                            last_command_s.insert(id, t);
                        }
                    }
                    Routed::Heartbeat(bytes) => {
                        let bytes: Rc<[u8]> = bytes.into();
                        let fates = world.route(id, &bytes, &|_| true);
                        let reports = fates.len() as u64;
                        let c = counts.entry(Kind::Heartbeat.name().into()).or_default();
                        for (to, fate) in fates {
                            if fate.is_sent() {
                                c.delivered += 1;
                            } else {
                                c.dropped += 1;
                            }
                            let report = node::air_report(t, id, to, &bytes, &fate);
                            sink.record(t, Recorded::Air(&report));
                        }
                        counts.entry(Kind::Air.name().into()).or_default().sent += reports;
                    }
                    Routed::Status(bytes) => {
                        counts
                            .entry(Kind::Status.name().into())
                            .or_default()
                            .delivered += 1;
                        gcs_link.push(t + GCS_LATENCY_S, GcsLink::Status { bytes });
                    }
                }
            }
        }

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
            let c = counts.entry(Kind::Gcs.name().into()).or_default();
            c.sent += 1;
            for &to in nodes.keys() {
                if loss > 0.0 && gcs_rng.random::<f64>() < loss {
                    c.dropped += 1;
                    continue;
                }
                c.delivered += 1;
                gcs_link.push(
                    t + GCS_LATENCY_S,
                    GcsLink::Command {
                        to,
                        bytes: bytes.clone(),
                    },
                );
            }
        }
        while let Some(event) = timeline.poll_event() {
            tracing::info!(t_s = t, ?event, "gcs");
        }

        let done = timeline.phase() == gcs_core::Phase::Done
            || (!gcs_core::recovers(scenario)
                && nodes
                    .iter()
                    .all(|(&id, n)| crashed(id, t) || n.mission_done()));
        if done || t >= scenario.duration_s {
            // Each payload's state as it is at the end, in the recording too.
            for (_, node) in nodes.iter_mut().filter(|(id, _)| !crashed(**id, t)) {
                node.report_status(t, now_us, &mut sink);
                counts.entry(Kind::Status.name().into()).or_default().sent += 1;
            }
            let judge = sink.into_judge();
            return Ok(Summary {
                scenario: scenario.name.clone(),
                kind: "sim".into(),
                seed,
                duration_s: t,
                judgement: judge.finish(t),
                messages: counts,
                topics: BTreeMap::new(),
                gcs_phase: format!("{:?}", timeline.phase()),
                notes: Vec::new(),
                boards: Vec::new(),
            });
        }
        world.step();
    }
}
