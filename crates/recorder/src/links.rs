//! The recorder's view of each link connection: what it carried and how it ended, for the
//! counters file (and from there the verdict's notes).

use std::collections::{BTreeMap, BTreeSet};
use std::net::SocketAddr;

use proto::{Verifier, VerifyConfig};

/// A link's frames may have waited in its queue (a recorder that was slow or not up yet), so
/// their timestamps are judged against a wide window; copies and replays are caught by the
/// signature and the deduplication instead.
const LINK_WINDOW_US: u64 = 600_000_000;

/// One connection.
pub struct Conn {
    pub peer: SocketAddr,
    /// Its own verifier: each link is one ordered stream per (sender, kind).
    pub verifier: Verifier,
    pub senders: BTreeSet<u32>,
    pub frames: u64,
    pub recorded: u64,
    /// Verified, but already recorded from the air (or an earlier connection).
    pub duplicates: u64,
    pub rejected: u64,
    pub closed: Option<net::ConnReport>,
}

/// Every connection so far, by number.
#[derive(Default)]
pub struct Links {
    pub conns: BTreeMap<u64, Conn>,
    pub refused: u64,
}

impl Links {
    pub fn opened(&mut self, conn: u64, peer: SocketAddr, key: Option<proto::Key>) {
        let config = VerifyConfig {
            window_us: LINK_WINDOW_US,
            ..VerifyConfig::default()
        };
        self.conns.insert(
            conn,
            Conn {
                peer,
                verifier: Verifier::new(key, config),
                senders: BTreeSet::new(),
                frames: 0,
                recorded: 0,
                duplicates: 0,
                rejected: 0,
                closed: None,
            },
        );
    }

    /// Connections that have not ended yet.
    pub fn open(&self) -> usize {
        self.conns.values().filter(|c| c.closed.is_none()).count()
    }

    pub fn report(&self) -> serde_json::Value {
        let conns: Vec<serde_json::Value> = self
            .conns
            .iter()
            .map(|(n, c)| {
                let ended = match &c.closed {
                    None => "still open when the recorder stopped".to_string(),
                    Some(r) if r.end.is_some() => "end frame".into(),
                    Some(r) => match &r.error {
                        Some(e) => format!("closed without end frame: {e}"),
                        None => "closed without end frame".into(),
                    },
                };
                let end = c.closed.as_ref().and_then(|r| r.end);
                serde_json::json!({
                    "conn": n,
                    "peer": c.peer.to_string(),
                    "senders": c.senders,
                    "frames": c.frames,
                    "recorded": c.recorded,
                    "duplicates": c.duplicates,
                    "rejected": c.rejected,
                    "oversize": c.closed.as_ref().map_or(0, |r| r.oversize),
                    "end": end,
                    "ended": ended,
                })
            })
            .collect();
        serde_json::json!({ "connections": conns, "refused": self.refused })
    }
}
