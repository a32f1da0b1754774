//! What [`Fusion::receive`](crate::Fusion::receive) and
//! [`Fusion::end_interval`](crate::Fusion::end_interval) did, for logs, status bits and replay
//! (serializable, so a driver can record them).

use serde::Serialize;

/// Another board uses this UAV's id (sets [`status::DUPLICATE_ID`](proto::uav_to_uav::status)).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum DuplicateId {
    /// A datagram claims to come from this UAV's id but is not this UAV's own broadcast.
    SenderIsOwnId,
    /// An entry for this UAV's id with a GPS time or state this UAV never produced.
    ForeignOwnEntry {
        /// GPS time of the foreign entry, s.
        gps_time_s: f64,
    },
}

/// Outcome of one received heartbeat datagram, entry by entry.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ReceiveReport {
    /// Entries that became the latest known information for their id.
    pub updated: usize,
    /// Entries not newer than what is known (duplicates, reordered or relayed older copies).
    pub not_newer: usize,
    /// Entries older than the configured maximum age.
    pub stale: usize,
    /// Entries stamped later than now plus one heartbeat interval (a clock error; accepting them
    /// would block every true update of that id until real time caught up).
    pub future: usize,
    /// Entries with a non-finite number.
    pub invalid: usize,
    /// Entries for the own id that this UAV produced itself (relayed back by neighbours), or too old
    /// to judge; the own entry always comes from the own sensors, so these are ignored.
    pub own_relayed: usize,
    /// New ids refused because the table holds the most UAVs a heartbeat can count (`u16`).
    pub over_capacity: usize,
    /// The datagram was this UAV's own broadcast looped back; it was ignored as a whole.
    pub own_echo: bool,
    /// A duplicate-id conflict seen in this datagram.
    pub conflict: Option<DuplicateId>,
}

/// Outcome of one heartbeat interval.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct IntervalReport {
    /// Distinct direct senders heard during the interval.
    pub valency: u16,
    /// UAVs known after the interval, including this one.
    pub total_known: u16,
    /// Entries received during the interval (all datagrams, duplicates included).
    pub entries_received: usize,
    /// Table updates during the interval (entries that brought newer information).
    pub updates: usize,
    /// Ids dropped because their latest entry is older than the maximum age (sorted).
    pub dropped: Vec<u32>,
}
