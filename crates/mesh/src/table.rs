//! The neighbour table: the latest entry of every other UAV, in Vecs sorted by id.
//!
//! Sorted rather than hashed: the heartbeat selection walks the ids in order (the rotation), look-ups
//! are a binary search, and a new id (rare once the swarm is known) costs one shift. The ids are kept
//! apart from the entries so the search runs over 4-byte keys in a few cache lines rather than
//! touching one 100-byte entry per step (in a 500-UAV test that was 40 % of the time).

use proto::uav_to_uav::Entry;

use crate::message_box::is_newer;

/// What [`Table::offer`] did with an entry.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Offer {
    /// Newer than what was known (or a new id): stored.
    Updated,
    /// Not newer than what is known: ignored.
    NotNewer,
    /// A new id, but the table is full: ignored.
    Full,
}

/// Latest entry per id, sorted by id.
#[derive(Clone, Debug, Default)]
pub struct Table {
    /// `ids[i] == entries[i].id`, ascending.
    ids: Vec<u32>,
    entries: Vec<Entry>,
}

impl Table {
    /// Folds `e` in: the latest GPS time wins (Algorithm 1's comparison). A new id is refused when
    /// `capacity` entries are held.
    pub fn offer(&mut self, e: &Entry, capacity: usize) -> Offer {
        match self.ids.binary_search(&e.id) {
            Ok(i) if is_newer(e, &self.entries[i]) => {
                self.entries[i] = *e;
                Offer::Updated
            }
            Ok(_) => Offer::NotNewer,
            Err(_) if self.entries.len() >= capacity => Offer::Full,
            Err(i) => {
                self.ids.insert(i, e.id);
                self.entries.insert(i, *e);
                Offer::Updated
            }
        }
    }

    /// The entry for `id`.
    pub fn get(&self, id: u32) -> Option<&Entry> {
        self.ids.binary_search(&id).ok().map(|i| &self.entries[i])
    }

    /// All entries, sorted by id.
    pub fn entries(&self) -> &[Entry] {
        &self.entries
    }

    /// Number of ids held.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Removes the entries for which `stale` holds; returns their ids (sorted).
    pub fn drop_where(&mut self, mut stale: impl FnMut(&Entry) -> bool) -> Vec<u32> {
        let mut dropped = Vec::new();
        self.entries.retain(|e| {
            let drop = stale(e);
            if drop {
                dropped.push(e.id);
            }
            !drop
        });
        if !dropped.is_empty() {
            self.ids = self.entries.iter().map(|e| e.id).collect();
        }
        dropped
    }
}
