//! The same datagram can reach the recorder twice (a heartbeat on the uplink group and on its
//! payload's recorder link): it is recorded once.

use std::collections::BTreeMap;

use proto::{Header, Kind};

/// Datagrams remembered per (sender, kind): at 10× a payload seals ~60 a second, so this is
/// over a minute of lag between the two copies.
const WINDOW: usize = 4096;

/// Recently recorded datagrams by (sender, kind), indexed by seq.
#[derive(Default)]
pub struct Seen {
    windows: BTreeMap<(u32, Kind), Vec<(u64, u64)>>,
}

impl Seen {
    /// Whether this verified datagram is new; remembers it.
    ///
    /// The key is (sender, kind, seq) and the timestamp: a restarted sender (seq from 0 again)
    /// or a second board with the same id has other timestamps, so it is not taken for a copy.
    /// A slot overwritten by a later seq forgets: a very late copy is recorded twice rather than
    /// a datagram lost.
    pub fn first_time(&mut self, h: &Header) -> bool {
        let w = self
            .windows
            .entry((h.sender, h.kind))
            .or_insert_with(|| vec![(u64::MAX, u64::MAX); WINDOW]);
        let slot = &mut w[(h.seq % WINDOW as u64) as usize];
        if *slot == (h.seq, h.timestamp_us) {
            return false;
        }
        *slot = (h.seq, h.timestamp_us);
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn h(sender: u32, kind: Kind, seq: u64, timestamp_us: u64) -> Header {
        Header {
            kind,
            sender,
            seq,
            timestamp_us,
            signed: true,
        }
    }

    #[test]
    fn a_copy_is_seen_once_a_restart_is_not_a_copy() {
        let mut s = Seen::default();
        assert!(s.first_time(&h(7, Kind::Heartbeat, 3, 100)));
        assert!(!s.first_time(&h(7, Kind::Heartbeat, 3, 100)));
        // Another kind or sender with the same seq.
        assert!(s.first_time(&h(7, Kind::Status, 3, 100)));
        assert!(s.first_time(&h(8, Kind::Heartbeat, 3, 100)));
        // The sender restarted: seq 3 again, later.
        assert!(s.first_time(&h(7, Kind::Heartbeat, 3, 900)));
    }
}
