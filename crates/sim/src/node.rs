//! One simulated UAV: its payload core with the signer and verifier a real board has.

use std::collections::BTreeMap;

use anyhow::{Context, Result};
use payload_core::{Event, Payload, PayloadConfig, Transmit};
use proto::air_to_recorder::AirReport;
use proto::plant_to_uav::StateSample;
use proto::{Header, Key, Kind, Message, Reject, Signer, Verifier};

use recorder::sink::{Recorded, Sink};
use verdict::summary::TopicCount;

/// Where a payload's output goes in the simulated world.
pub enum Routed {
    /// A velocity command for the plant.
    Command([f64; 3]),
    /// A sealed heartbeat for the air.
    Heartbeat(Vec<u8>),
    /// A sealed status report for the GCS.
    Status(Vec<u8>),
}

/// A UAV of the simulation.
pub struct Node {
    /// The payload core.
    pub payload: Payload,
    signer: Signer,
    verifier: Verifier,
}

impl Node {
    /// A node for scenario UAV `u`.
    pub fn new(u: &scenario::Uav, params: &scenario::Params, key: Option<Key>) -> Result<Self> {
        let mut config = PayloadConfig::new(u.id);
        config.priority = u.priority;
        config.arrival_radius_m = params.arrival_radius_m;
        config.gcs_silence = models::gcs_silence(params.gcs_silence_policy);
        Ok(Self {
            payload: Payload::new(config).with_context(|| format!("payload of UAV {}", u.id))?,
            signer: Signer::new(u.id, key.clone()),
            verifier: Verifier::new(key, Default::default()),
        })
    }

    /// Mission cycles done (patrol cycles; 1 for a goto that arrived).
    pub fn cycles_done(&self) -> u32 {
        self.payload.status().patrol_cycles_done
    }

    /// The mission is flown (used when the scenario never recovers).
    pub fn mission_done(&self) -> bool {
        self.cycles_done() >= 1
    }

    /// A datagram arrived over the radio or from the GCS.
    pub fn receive(
        &mut self,
        t: f64,
        now_us: u64,
        bytes: &[u8],
        sink: &mut dyn Sink,
        counts: &mut BTreeMap<String, TopicCount>,
    ) {
        let checked = self.verifier.authenticate(bytes);
        self.receive_checked(t, now_us, bytes, &checked, sink, counts);
    }

    /// A datagram arrived whose bytes were already authenticated (`Verifier::authenticate`
    /// with this node's key: the simulator checks each distinct datagram once per instant,
    /// however many receivers it reaches); this node's verifier admits it or not, as `open`
    /// would have.
    pub fn receive_checked(
        &mut self,
        t: f64,
        now_us: u64,
        bytes: &[u8],
        checked: &Result<(Header, Message), Reject>,
        sink: &mut dyn Sink,
        counts: &mut BTreeMap<String, TopicCount>,
    ) {
        let admitted = self
            .verifier
            .admit(now_us, checked.as_ref().map(|(header, _)| header));
        match (admitted, checked) {
            (Ok(()), Ok((header, Message::Heartbeat(hb)))) => {
                self.payload.handle_heartbeat(t, header.sender, hb)
            }
            (Ok(()), Ok((_, Message::Gcs(command)))) => self.payload.handle_gcs(t, command),
            // A payload hears nothing else on the air; whatever else verifies is not its business.
            (
                Ok(()),
                Ok((
                    _,
                    Message::Status(_)
                    | Message::State(_)
                    | Message::VelocityCommand(_)
                    | Message::BridgeHello(_)
                    | Message::Air(_)
                    | Message::Decision(_)
                    | Message::Truth(_),
                )),
            ) => {}
            (Ok(()), Err(_)) => {}
            (Err(reject), _) => {
                // Counted as what it claims to be: a GCS command, or else on the air's row.
                let kind = match proto::decode(bytes) {
                    Ok((_, Message::Gcs(_))) => Kind::Gcs,
                    _ => Kind::Heartbeat,
                };
                counts.entry(kind.name().into()).or_default().rejected += 1;
                sink.record(
                    t,
                    Recorded::Rejected {
                        receiver: Some(self.payload.id()),
                        reason: reject.to_string(),
                        bytes,
                        count: 1,
                    },
                );
            }
        }
        self.payload.set_rejections(*self.verifier.counters());
    }

    /// A state sample: step the payload and collect what it sends.
    pub fn step(
        &mut self,
        t: f64,
        now_us: u64,
        sample: StateSample,
        sink: &mut dyn Sink,
        counts: &mut BTreeMap<String, TopicCount>,
    ) -> Vec<Routed> {
        let id = self.payload.id();
        self.payload.handle_state(t, sample);
        self.payload.handle_timeout(t);
        let mut out = Vec::new();
        while let Some(tx) = self.payload.poll_transmit() {
            match tx {
                Transmit::VelocityCommand(command) => {
                    sink.record(
                        t,
                        Recorded::Command {
                            id,
                            command: &command,
                        },
                    );
                    counts
                        .entry(Kind::VelocityCommand.name().into())
                        .or_default()
                        .sent += 1;
                    out.push(Routed::Command(command.velocity));
                }
                Transmit::Heartbeat(heartbeat) => {
                    match self
                        .signer
                        .seal(now_us, &Message::Heartbeat(heartbeat.clone()))
                    {
                        Ok(bytes) => {
                            sink.record(
                                t,
                                Recorded::Heartbeat {
                                    id,
                                    heartbeat: &heartbeat,
                                    bytes: &bytes,
                                },
                            );
                            counts
                                .entry(Kind::Heartbeat.name().into())
                                .or_default()
                                .sent += 1;
                            out.push(Routed::Heartbeat(bytes));
                        }
                        Err(e) => tracing::error!(id, error = %e, "heartbeat not sent"),
                    }
                }
                Transmit::Status(status) => {
                    match self.signer.seal(now_us, &Message::Status(status)) {
                        Ok(bytes) => {
                            sink.record(
                                t,
                                Recorded::Status {
                                    id,
                                    status: &status,
                                    bytes: &bytes,
                                },
                            );
                            counts.entry(Kind::Status.name().into()).or_default().sent += 1;
                            out.push(Routed::Status(bytes));
                        }
                        Err(e) => tracing::error!(id, error = %e, "status not sent"),
                    }
                }
            }
        }
        while let Some(event) = self.payload.poll_event() {
            match event {
                Event::Decision { record, .. } => {
                    sink.record(
                        t,
                        Recorded::Decision {
                            id,
                            record: &record,
                        },
                    );
                    counts.entry(Kind::Decision.name().into()).or_default().sent += 1;
                }
                other => tracing::debug!(id, t_s = t, event = ?other, "payload"),
            }
        }
        out
    }
}

impl Node {
    /// A status report now, recorded (the run's last word from this UAV: what the judge and a
    /// replay of the recording see as its final state).
    pub fn report_status(&mut self, t: f64, now_us: u64, sink: &mut dyn Sink) {
        let id = self.payload.id();
        let status = self.payload.status();
        match self.signer.seal(now_us, &Message::Status(status)) {
            Ok(bytes) => sink.record(
                t,
                Recorded::Status {
                    id,
                    status: &status,
                    bytes: &bytes,
                },
            ),
            Err(e) => tracing::error!(id, error = %e, "status not sealed"),
        }
    }
}

/// The air's report of one heartbeat copy, for the recorder.
pub fn air_report(t_s: f64, from: u32, to: u32, bytes: &[u8], fate: &world::Fate) -> AirReport {
    // The header alone: decoding every copy's body was 40 % of a 1,000-UAV sim.
    let seq = proto::decode_header(bytes).map_or(0, |h| h.seq);
    let outcome = models::air_outcome(*fate);
    AirReport {
        t_s,
        from,
        to,
        seq,
        outcome,
    }
}
