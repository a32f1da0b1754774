//! The MessageBox of §3.2 and the order "latest GPS time wins" that Algorithm 1 applies to it.
//!
//! The paper stores all N heartbeats of N entries (N × N) and searches, for every id, the entry with
//! the latest GPS time. Taking a maximum is associative and commutative, so each entry can be folded
//! into a per-id maximum as it arrives: one look-up per received entry (linear in the entries
//! received), and the result is the same whatever the order or duplication of the heartbeats.

use std::cmp::Ordering;

use proto::uav_to_uav::Entry;

use crate::id_map::{IdMap, IdSet};

/// Total order of two entries for the same id: later GPS time first; for equal GPS times a
/// canonical comparison of the content, so that two different entries with the same time stamp
/// (a duplicated id, or a re-sent own entry with another valency) are fused the same way by every
/// UAV and in every arrival order.
pub fn compare(a: &Entry, b: &Entry) -> Ordering {
    match a.gps_time_s.total_cmp(&b.gps_time_s) {
        // Relayed copies of one entry are the common tie: skip building the keys.
        Ordering::Equal if a == b => Ordering::Equal,
        Ordering::Equal => content_key(a).cmp(&content_key(b)),
        unequal => unequal,
    }
}

/// `true` when `candidate` is strictly later information than `current` under [`compare`].
pub fn is_newer(candidate: &Entry, current: &Entry) -> bool {
    compare(candidate, current) == Ordering::Greater
}

/// All fields but the id and the GPS time, as integers, for the tie-break of [`compare`]; equal
/// keys if and only if the entries are `==` (for finite entries of the same id and time).
fn content_key(e: &Entry) -> [u64; 13] {
    [
        bits(e.position[0]),
        bits(e.position[1]),
        bits(e.position[2]),
        bits(e.velocity[0]),
        bits(e.velocity[1]),
        bits(e.velocity[2]),
        u64::from(e.mode as u8),
        u64::from(e.status),
        u64::from(e.target_id),
        u64::from(e.want_target_id),
        u64::from(e.replacement_id),
        u64::from((e.cost + 0.0).to_bits()),
        (u64::from(e.valency) << 24) | (u64::from(e.total_known) << 8) | u64::from(e.priority),
    ]
}

/// Bits of `x` with -0.0 read as 0.0, so that equal keys mean `==` entries (NaN never gets here).
fn bits(x: f64) -> u64 {
    (x + 0.0).to_bits()
}

/// `true` when every number of the entry is finite (a NaN would break "latest GPS time wins").
pub fn is_finite(e: &Entry) -> bool {
    let [x, y, z] = e.position;
    let [vx, vy, vz] = e.velocity;
    [e.gps_time_s, x, y, z, vx, vy, vz, f64::from(e.cost)]
        .into_iter()
        .all(f64::is_finite)
}

/// What the current interval received: the distinct direct senders (the valency) and the number
/// of entries. The entries themselves are folded into the neighbour table as they arrive (see
/// [`latest_per_id`] for the same fold over a batch), so the box keeps no copy of them.
#[derive(Clone, Debug, Default)]
pub struct MessageBox {
    /// Distinct direct senders heard this interval.
    senders: IdSet,
    /// Entries received this interval, duplicates included.
    entries: usize,
}

impl MessageBox {
    /// An empty box.
    pub fn new() -> Self {
        Self::default()
    }

    /// Records a heartbeat of `entries` entries heard directly from `sender`.
    pub fn heard(&mut self, sender: u32, entries: usize) {
        self.senders.insert(sender);
        self.entries += entries;
    }

    /// Number of distinct direct senders heard this interval.
    pub fn sender_count(&self) -> usize {
        self.senders.len()
    }

    /// Whether `sender` was heard directly this interval.
    pub fn has_heard(&self, sender: u32) -> bool {
        self.senders.contains(&sender)
    }

    /// The distinct senders heard this interval (arbitrary order).
    pub fn senders(&self) -> impl Iterator<Item = u32> + '_ {
        self.senders.iter().copied()
    }

    /// Number of entries received this interval, duplicates included.
    pub fn entries(&self) -> usize {
        self.entries
    }

    /// Whether nothing was heard this interval.
    pub fn is_empty(&self) -> bool {
        self.senders.is_empty()
    }

    /// Empties the box for the next interval (keeps the allocation).
    pub fn clear(&mut self) {
        self.senders.clear();
        self.entries = 0;
    }
}

/// Algorithm 1 over a batch: the latest entry of every id among `entries` (finite ones; sorted by
/// id). One pass with one hash look-up per entry, instead of the paper's search of the N × N box.
pub fn latest_per_id<'a>(entries: impl IntoIterator<Item = &'a Entry>) -> Vec<Entry> {
    let mut latest: IdMap<Entry> = IdMap::default();
    for e in entries.into_iter().filter(|e| is_finite(e)) {
        latest
            .entry(e.id)
            .and_modify(|known| {
                if is_newer(e, known) {
                    *known = *e;
                }
            })
            .or_insert(*e);
    }
    let mut out: Vec<Entry> = latest.into_values().collect();
    out.sort_unstable_by_key(|e| e.id);
    out
}
