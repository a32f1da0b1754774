//! The air emulator of the plant process: heartbeats come in from the payloads' radio sockets,
//! and a copy goes out to each receiver the link model lets it reach, after its latency.

use std::collections::BTreeMap;
use std::net::{SocketAddr, UdpSocket};

use proto::air_to_recorder::{AirReport, DropReason, Outcome};
use proto::{Message, Verifier};

use crate::models::drop_reason;

/// What the air has done so far.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct AirCounters {
    /// Heartbeat datagrams received from senders.
    pub received: u64,
    /// Copies delivered.
    pub delivered: u64,
    /// Copies not delivered, whatever the reason (the link model, or an unknown receiver).
    pub dropped: u64,
    /// Of the dropped copies: those for a receiver whose radio address was not known yet.
    pub receiver_unknown: u64,
    /// Datagrams that did not decode (not forwarded).
    pub unparseable: u64,
    /// Reports sent to the recorder: one per copy decided, one per unparseable datagram.
    pub reports: u64,
}

/// The emulator's state: the link model and the copies in flight are the world's.
pub struct AirEmulator {
    /// Learnt from each UAV's own verified datagrams (a forgery cannot redirect a UAV's traffic).
    addresses: BTreeMap<u32, SocketAddr>,
    verifier: Verifier,
    /// Counters for the summary.
    pub counters: AirCounters,
}

impl AirEmulator {
    /// An emulator verifying with this key.
    pub fn new(key: Option<proto::Key>) -> Self {
        Self {
            addresses: BTreeMap::new(),
            verifier: Verifier::new(key, Default::default()),
            counters: AirCounters::default(),
        }
    }

    /// A datagram from `src`, sent at the world's current instant: decide each receiver's copy;
    /// returns the reports.
    pub fn receive(
        &mut self,
        bytes: Vec<u8>,
        src: SocketAddr,
        world: &mut world::World<Vec<u8>>,
    ) -> Vec<AirReport> {
        let t = world.t_s();
        self.counters.received += 1;
        let Ok((header, Message::Heartbeat(_))) = proto::decode(&bytes) else {
            self.counters.unparseable += 1;
            self.counters.reports += 1;
            return vec![AirReport {
                t_s: t,
                from: 0,
                to: 0,
                seq: 0,
                outcome: Outcome::Dropped(DropReason::Unparseable),
            }];
        };
        if self.verifier.open(net::wall_us(), &bytes).is_ok() {
            self.addresses.insert(header.sender, src);
        }
        let mut reports = Vec::new();
        let known = |to: u32| self.addresses.contains_key(&to);
        for (to, fate) in world.route(header.sender, &bytes, &known) {
            // The fate goes to the recorder now, so a copy the air cannot address is a drop
            // now, not a "delivered" that never leaves.
            let outcome = match fate {
                world::Fate::Deliver { .. } if !self.addresses.contains_key(&to) => {
                    self.counters.dropped += 1;
                    self.counters.receiver_unknown += 1;
                    Outcome::Dropped(DropReason::ReceiverUnknown)
                }
                world::Fate::Deliver { latency_s } => Outcome::Delivered {
                    latency_ms: (latency_s * 1e3) as f32,
                },
                world::Fate::Drop(reason) => {
                    self.counters.dropped += 1;
                    Outcome::Dropped(drop_reason(reason))
                }
            };
            self.counters.reports += 1;
            reports.push(AirReport {
                t_s: t,
                from: header.sender,
                to,
                seq: header.seq,
                outcome,
            });
        }
        reports
    }

    /// Sends every copy due at the world's current instant.
    pub fn deliver_due(&mut self, world: &mut world::World<Vec<u8>>, socket: &UdpSocket) {
        for (to, bytes) in world.take_due() {
            // A copy for an unknown address was already reported dropped.
            if let Some(addr) = self.addresses.get(&to) {
                self.counters.delivered += 1;
                if let Err(e) = socket.send_to(&bytes, addr) {
                    tracing::warn!(to, error = %e, "air: send failed");
                }
            }
        }
    }
}
