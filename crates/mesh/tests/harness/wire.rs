//! The heartbeats of a harness swarm on the real wire: each is sealed (signed) by its sender's
//! [`Signer`] within a datagram budget and opened by a [`Verifier`] that refuses anything larger,
//! so what the fusion receives is exactly what fits in the datagram.

use proto::uav_to_uav::{Entry, Heartbeat};
use proto::{Key, Message, Signer, Verifier, VerifyConfig};

/// Signers of every UAV and one verifier: a broadcast is the same bytes at every receiver, so it is
/// opened once and the decoded entries are delivered to all neighbours.
pub struct Wire {
    budget: usize,
    signers: Vec<Signer>,
    verifier: Verifier,
    /// Longest datagram sealed so far, bytes.
    pub largest: usize,
    /// Most entries in one datagram so far.
    pub most_entries: usize,
}

impl Wire {
    /// A wire for the UAVs `ids` (by index) with datagrams of at most `budget` bytes.
    pub fn new(ids: &[u32], budget: usize) -> Self {
        let key = Key::from_bytes([0x5a; 32]);
        let config = VerifyConfig {
            max_datagram: budget,
            ..VerifyConfig::default()
        };
        Self {
            budget,
            signers: ids
                .iter()
                .map(|&id| Signer::new(id, Some(key.clone())))
                .collect(),
            verifier: Verifier::new(Some(key), config),
            largest: 0,
            most_entries: 0,
        }
    }

    /// Seals the heartbeat of UAV `from` at sim time `t_s` and returns the entries as decoded.
    pub fn carry(&mut self, from: usize, t_s: f64, entries: Vec<Entry>) -> Vec<Entry> {
        let now_us = (t_s * 1e6) as u64;
        let n = entries.len();
        let bytes = self.signers[from]
            .seal_heartbeat(now_us, &Heartbeat { entries }, self.budget)
            .unwrap_or_else(|e| panic!("UAV {from}: heartbeat of {n} entries not sealed: {e}"));
        assert!(bytes.len() <= self.budget, "{} bytes", bytes.len());
        self.largest = self.largest.max(bytes.len());
        self.most_entries = self.most_entries.max(n);
        let (header, message) = self
            .verifier
            .open(now_us, &bytes)
            .unwrap_or_else(|r| panic!("UAV {from}: own heartbeat rejected: {r:?}"));
        assert_eq!(header.sender, self.signers[from].sender());
        match message {
            Message::Heartbeat(hb) => hb.entries,
            other => panic!("UAV {from}: a heartbeat decoded as {other:?}"),
        }
    }
}
