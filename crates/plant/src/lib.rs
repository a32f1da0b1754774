//! `hil plant`: the plant process. It owns sim time, moves every UAV with the motion model,
//! publishes state samples over iceoryx2 (or the UDP bridge for a board), applies the velocity
//! commands, runs the air emulator, and copies everything to the recorder.

mod air;
mod pacing;
mod power_cuts;
mod real_links;
mod recorder_pacing;

use std::collections::BTreeMap;
use std::sync::atomic::Ordering;
use std::thread;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use link::PlantEndpoint;
use proto::{Message, Signer};

use pacing::Pacer;
use power_cuts::PowerCuts;
use real_links::RealLinks;
use recorder_pacing::RecorderPacer;

pub use air::{AirCounters, AirEmulator};

/// Sender id of the air emulator's reports on the wire.
pub const AIR_ID: u32 = 0xFFFF_FF01;

/// What the plant counted, for the summary.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct PlantCounters {
    /// Steps taken.
    pub steps: u64,
    /// State samples published (all UAVs).
    pub states_published: u64,
    /// Velocity commands applied (all UAVs).
    pub commands_received: u64,
    /// Copies sent to the recorder.
    pub tapped: u64,
    /// The air's counters.
    pub air: AirCounters,
    /// Steps that started late (the machine could not keep up with `--speed`).
    pub late_steps: u64,
    /// Times a UAV was made to hold because its payload fell silent.
    pub command_losses: u64,
    /// Times such a UAV, still silent after the hold, was made to land.
    pub offboard_landings: u64,
    /// Commands that reached the plant after the step they were meant for (a late payload).
    pub late_commands: u64,
    /// Commands of a payload after its scripted crash (sent before the supervisor's kill
    /// landed): dropped, as a board without power sends nothing.
    pub commands_after_crash: u64,
    /// Datagrams dropped at the air socket because the plant's queue was full (a flood).
    pub air_queue_dropped: u64,
    /// Datagrams dropped at the air socket because their source sent more than a payload may
    /// (`launch::payload_source_limit`): a flood from one socket.
    pub air_rate_limited: u64,
    /// Per board on the UDP bridge, how far its clock is from this host's.
    pub bridge_clocks: BTreeMap<u32, proto::ClockOffset>,
    /// Per UAV on the UDP bridge (a board), its plant-link address as last heard ("" if never).
    pub bridge_peers: BTreeMap<u32, String>,
    /// Per UAV, its radio address as the air learnt it from its heartbeats.
    pub radio_addresses: BTreeMap<u32, String>,
    /// Changes made to real links (see [`real_links`]).
    pub real_links: real_links::RealLinkCounters,
    /// How long the plant waited for late payloads (see [`pacing`]).
    pub pacing: pacing::PacingCounters,
    /// How long the plant waited for the recorder (see [`recorder_pacing`]).
    pub recorder_pacing: recorder_pacing::RecorderPacingCounters,
}

/// Runs the plant until SIGINT/SIGTERM or the scenario's duration.
pub fn run(args: launch::PlantArgs) -> Result<()> {
    net::check_speed(args.speed).map_err(anyhow::Error::msg)?;
    let scenario = launch::load_scenario(&args.scenario)?;
    let key = args.swarm_key.load()?;
    let stop = launch::stop_flag()?;
    let seed = args.seed.unwrap_or(scenario.seed);
    // No sweep of dead nodes here: the payloads are starting at this moment, and a node being
    // created can look dead. `hil run` sweeps the namespaces of ended runs before it starts.
    let ns = link::Namespace::new(&args.namespace).context("--namespace")?;
    let ids: Vec<u32> = scenario.uavs.iter().map(|u| u.id).collect();
    let mut world = models::world::<Vec<u8>>(&scenario, seed)?;
    let mut endpoints: BTreeMap<u32, Box<dyn PlantEndpoint>> = BTreeMap::new();
    let bridge = match args.bridge {
        Some(addr) => Some(link::udp::UdpBridge::bind(addr, key.clone())?),
        None => None,
    };
    for u in &scenario.uavs {
        let endpoint: Box<dyn PlantEndpoint> = if args.bridge_uavs.contains(&u.id) {
            let b = bridge.as_ref().context("--bridge-uav needs --bridge")?;
            Box::new(b.endpoint(u.id)?)
        } else {
            Box::new(
                link::shm::ShmPlantEndpoint::create(&ns, u.id)
                    .with_context(|| format!("shared memory for UAV {}", u.id))?,
            )
        };
        endpoints.insert(u.id, endpoint);
    }
    let mut air = AirEmulator::new(key.clone());
    let air_socket = net::unicast(args.air).with_context(|| format!("air socket {}", args.air))?;
    let (air_tx, air_inbox) = net::receive_queue();
    // A payload sends the air one heartbeat a period: a flood from one socket is cut to a few
    // times that before anything is verified.
    let air_limit = launch::payload_source_limit(&scenario, args.speed, 1.0);
    let air_receiver = net::spawn_receiver(
        "air",
        air_socket.try_clone()?,
        air_tx,
        |bytes, src| (bytes, src),
        Some(air_limit),
    )?;
    let mut tap = Tap {
        link: args.recorder.map(net::RecorderLink::connect).transpose()?,
        signers: ids
            .iter()
            .map(|&id| (id, Signer::new(id, key.clone())))
            .collect(),
        air_signer: Signer::new(AIR_ID, key.clone()),
        sent: 0,
    };
    // Last of the set-up that can fail: a plant that cannot start leaves no link changed.
    let real_ids: Vec<u32> = args.real_links.iter().map(|l| l.uav).collect();
    world.air_mut().hand_to_real_links(&real_ids);
    let mut real_links = RealLinks::start(args.real_links.clone(), world.air(), args.air.port())?;
    let mut counters = PlantCounters::default();
    let wall_period = Duration::from_secs_f64(world.sample_period_s() / args.speed);
    // Moves later by every wait for a late payload or the recorder: sim time slips instead of
    // catching up.
    let mut schedule_origin = Instant::now();
    let command_period_s =
        (1.0 / scenario.params.command_hz).max(1.0 / payload_core::DEFAULT_RATES.command_hz);
    let mut pacer = Pacer::new(command_period_s, world.sample_period_s());
    let mut recorder_pacer = RecorderPacer::new(world.sample_period_s());
    tracing::info!(uavs = ids.len(), speed = args.speed, "plant up");
    let mut payloads = Payloads {
        endpoints,
        seqs: BTreeMap::new(),
        last_command_s: BTreeMap::new(),
        cuts: PowerCuts::new(models::payload_crashes(&scenario)),
    };
    // One sampling instant after another, in the order of `world::World`: the states of t go
    // out; while the plant waits for its next step the payloads answer (commands decided on t,
    // heartbeats sent at t); then the step, and the copies due at the new instant.
    publish_states(&world, &mut payloads, &mut tap, &mut counters);
    while !stop.load(Ordering::Relaxed) && world.t_s() < scenario.duration_s {
        let deadline = schedule_origin + wall_period * (world.step_index() as u32 + 1);
        let now = Instant::now();
        if deadline > now {
            thread::sleep(deadline - now);
        } else if now - deadline > wall_period {
            counters.late_steps += 1;
        }
        drain_commands(
            &mut payloads,
            &mut world,
            &mut tap,
            &mut counters,
            &mut pacer,
        );
        schedule_origin += wait_for_late_payloads(
            &mut pacer,
            &mut payloads,
            &mut world,
            &mut tap,
            &mut counters,
        );
        if let Some(link) = &tap.link {
            schedule_origin += recorder_pacer.wait(|| link.backlog());
        }
        while let Ok((bytes, src)) = air_inbox.try_recv() {
            for r in air.receive(bytes, src, &mut world, &payloads.cuts) {
                tap.send(&Message::Air(r), None);
            }
        }
        world.step();
        counters.steps += 1;
        real_links.at(world.t_s(), world.air());
        air.deliver_due(&mut world, &air_socket, &payloads.cuts);
        publish_states(&world, &mut payloads, &mut tap, &mut counters);
        recorder_pacer.stepped(tap.sent);
    }
    // The payloads stop first: what they sent last is still recorded.
    drain_commands(
        &mut payloads,
        &mut world,
        &mut tap,
        &mut counters,
        &mut pacer,
    );
    counters.late_commands = world.late_commands();
    counters.tapped = tap.sent;
    counters.pacing = pacer.counters.clone();
    counters.recorder_pacing = recorder_pacer.counters.clone();
    counters.air_queue_dropped = air_receiver.queue_full();
    counters.air_rate_limited = air_receiver.rate_limited();
    counters.air = air.counters;
    counters.real_links = real_links.finish();
    counters.radio_addresses = (air.addresses().iter())
        .map(|(&id, a)| (id, a.to_string()))
        .collect();
    if let Some(b) = &bridge {
        let peers = b.peers();
        counters.bridge_peers = (args.bridge_uavs.iter())
            .map(|id| {
                (
                    *id,
                    peers.get(id).map(|a| a.to_string()).unwrap_or_default(),
                )
            })
            .collect();
        counters.bridge_clocks = b.clock_offsets();
        let window_us = proto::VerifyConfig::default().window_us;
        for (&id, c) in counters.bridge_clocks.iter().filter(|(_, c)| c.stale > 0) {
            let note = net::clock_note(id, c.last_us, window_us);
            tracing::warn!("plant bridge: {note}; {} datagram(s) refused", c.stale);
        }
    }
    // Everything tapped reaches the recorder before the counters say it was sent.
    let link = tap.link.as_mut().map(|l| l.close(net::CLOSE_WITHIN));
    tracing::info!(?counters, ?link, "plant stopping");
    if let Some(path) = &args.counters_out {
        let mut json = serde_json::to_value(&counters)?;
        json["recorder_link"] = serde_json::to_value(link)?;
        std::fs::write(path, serde_json::to_vec_pretty(&json)?)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}

/// What the plant keeps per payload: its link, the seq of its last state sample, when its
/// last command came (sim time and wall instant, for the failsafe), and the scripted crashes.
struct Payloads {
    endpoints: BTreeMap<u32, Box<dyn PlantEndpoint>>,
    seqs: BTreeMap<u32, u64>,
    last_command_s: BTreeMap<u32, (f64, Instant)>,
    cuts: PowerCuts,
}

/// The states of this instant to every payload, and the states and ground truth to the recorder.
fn publish_states(
    world: &world::World<Vec<u8>>,
    payloads: &mut Payloads,
    tap: &mut Tap,
    counters: &mut PlantCounters,
) {
    let Payloads {
        endpoints,
        seqs,
        cuts,
        ..
    } = payloads;
    for (&id, endpoint) in endpoints.iter_mut() {
        let (Some(sample), Some(truth)) = (world.state_sample(id), world.truth_sample(id)) else {
            continue;
        };
        // A dead payload's board has no power to take them in; the recorder still does.
        if !cuts.dead(id, world.t_s()) {
            let seq = seqs.entry(id).or_insert(0);
            *seq += 1;
            match endpoint.publish_state(&link::StateSample::from_wire(*seq, &sample)) {
                Ok(()) => counters.states_published += 1,
                Err(e) => tracing::warn!(id, error = %e, "state link"),
            }
        }
        tap.send(&Message::State(sample), Some(id));
        tap.send(&Message::Truth(truth), Some(id));
    }
}

/// A payload counts as silent only after [`proto::uav_to_plant::OFFBOARD_LOSS`]'s `after_s` of
/// sim time *and* this much wall time, so a payload briefly starved of CPU at a high `--speed` is
/// not taken for dead.
pub const COMMAND_LOSS_WALL: Duration = Duration::from_millis(500);

/// Hands the payloads' new commands to the world (they fly from the next step). A UAV whose
/// payload fell silent gets the flight controller's offboard-loss failsafe instead
/// ([`proto::uav_to_plant::OFFBOARD_LOSS`]): hold, then land. A payload dead by a scripted
/// crash (see [`power_cuts`]) commands nothing from its crash on, and its failsafe follows sim
/// time alone.
fn drain_commands(
    payloads: &mut Payloads,
    world: &mut world::World<Vec<u8>>,
    tap: &mut Tap,
    counters: &mut PlantCounters,
    pacer: &mut Pacer,
) {
    let Payloads {
        endpoints,
        last_command_s,
        cuts,
        ..
    } = payloads;
    let t = world.t_s();
    for (&id, endpoint) in endpoints.iter_mut() {
        let dead = cuts.dead(id, t);
        if dead {
            pacer.forget(id);
        }
        if let Some((last, at)) = last_command_s.get(&id).copied()
            && (dead || at.elapsed() > COMMAND_LOSS_WALL)
        {
            apply_offboard_loss(world, counters, id, t - last);
        }
        loop {
            match endpoint.try_recv_command() {
                // Once dead, nothing is taken, not even a command decided before the crash that
                // arrives late: it would end the failsafe's braking that has begun.
                Ok(Some(_)) if dead => counters.commands_after_crash += 1,
                Ok(Some(c)) if cuts.dead(id, c.t_s) => counters.commands_after_crash += 1,
                Ok(Some(c)) => {
                    counters.commands_received += 1;
                    pacer.commanded(id, c.t_s, t);
                    // A rejected command (non-finite) is no sign of life for the failsafe.
                    if world.submit_command(id, c.velocity, c.t_s).is_ok() {
                        last_command_s.insert(id, (t, Instant::now()));
                        tap.send(&Message::VelocityCommand(c.to_wire()), Some(id));
                    }
                }
                Ok(None) => break,
                Err(e) => {
                    tracing::warn!(id, error = %e, "command link");
                    break;
                }
            }
        }
    }
}

/// The failsafe of a UAV whose last command is `silent_s` old (the world's, as in `hil sim`).
fn apply_offboard_loss(
    world: &mut world::World<Vec<u8>>,
    counters: &mut PlantCounters,
    id: u32,
    silent_s: f64,
) {
    let Some(stage) = world.offboard_loss(id, silent_s) else {
        return;
    };
    tracing::warn!(
        id,
        t_s = world.t_s(),
        silent_s,
        ?stage,
        "no velocity command: failsafe"
    );
    match stage {
        world::Failsafe::Hold => counters.command_losses += 1,
        world::Failsafe::Land => counters.offboard_landings += 1,
    }
}

/// Waits (at most [`pacing::PATIENCE`]) until no paced payload is behind the plant's time, and
/// returns how long it waited.
fn wait_for_late_payloads(
    pacer: &mut Pacer,
    payloads: &mut Payloads,
    world: &mut world::World<Vec<u8>>,
    tap: &mut Tap,
    counters: &mut PlantCounters,
) -> Duration {
    let t = world.t_s();
    if pacer.behind(t).is_empty() {
        return Duration::ZERO;
    }
    let started = Instant::now();
    let late = loop {
        thread::sleep(pacing::POLL);
        drain_commands(payloads, world, tap, counters, pacer);
        let behind = pacer.behind(t);
        if behind.is_empty() || started.elapsed() >= pacing::PATIENCE {
            break behind;
        }
    };
    let waited = started.elapsed();
    pacer.waited(waited, &late);
    waited
}

/// Copies to the recorder over its lossless link, signed as the UAV they concern (states,
/// commands) or as the air.
struct Tap {
    link: Option<net::RecorderLink>,
    signers: BTreeMap<u32, Signer>,
    air_signer: Signer,
    sent: u64,
}

impl Tap {
    fn send(&mut self, msg: &Message, uav: Option<u32>) {
        let Some(link) = &self.link else { return };
        let signer = match uav.and_then(|id| self.signers.get_mut(&id)) {
            Some(s) => s,
            None => &mut self.air_signer,
        };
        match signer.seal(net::wall_us(), msg) {
            Ok(bytes) => {
                self.sent += 1;
                link.send(&bytes);
            }
            Err(e) => tracing::warn!(error = %e, "tap: could not seal"),
        }
    }
}
