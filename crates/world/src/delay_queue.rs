//! A sim-time delivery queue: items come out by due time, ties in insertion order.

use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;

struct Entry<T> {
    at_s: f64,
    seq: u64,
    item: T,
}

impl<T> Entry<T> {
    fn key(&self) -> (f64, u64) {
        (self.at_s, self.seq)
    }
}

impl<T> PartialEq for Entry<T> {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl<T> Eq for Entry<T> {}

impl<T> PartialOrd for Entry<T> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl<T> Ord for Entry<T> {
    fn cmp(&self, other: &Self) -> Ordering {
        let (a, sa) = self.key();
        let (b, sb) = other.key();
        // total_cmp keeps the heap consistent even if a NaN slips in.
        a.total_cmp(&b).then(sa.cmp(&sb))
    }
}

/// Items held until a sim time, released in (time, insertion) order.
///
/// Deterministic: equal times come out first in, first out. An item pushed with a NaN time
/// is never due (it stays until [`DelayQueue::clear`]).
pub struct DelayQueue<T> {
    heap: BinaryHeap<Reverse<Entry<T>>>,
    next_seq: u64,
}

impl<T> Default for DelayQueue<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T> std::fmt::Debug for DelayQueue<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DelayQueue")
            .field("len", &self.heap.len())
            .field("next_due_s", &self.next_due_s())
            .finish()
    }
}

impl<T> DelayQueue<T> {
    /// An empty queue.
    pub fn new() -> Self {
        Self {
            heap: BinaryHeap::new(),
            next_seq: 0,
        }
    }

    /// Holds `item` until sim time `at_s`.
    pub fn push(&mut self, at_s: f64, item: T) {
        let seq = self.next_seq;
        self.next_seq += 1;
        self.heap.push(Reverse(Entry { at_s, seq, item }));
    }

    /// The earliest item due at or before `now_s`, with its due time; call until `None`.
    pub fn pop_due(&mut self, now_s: f64) -> Option<(f64, T)> {
        // `<=` is false for NaN, so a NaN entry (sorted last by total_cmp) is never released.
        if self.heap.peek().is_some_and(|Reverse(e)| e.at_s <= now_s) {
            self.heap.pop().map(|Reverse(e)| (e.at_s, e.item))
        } else {
            None
        }
    }

    /// Every item due at or before `now_s`, in order.
    pub fn drain_due(&mut self, now_s: f64) -> impl Iterator<Item = (f64, T)> + '_ {
        std::iter::from_fn(move || self.pop_due(now_s))
    }

    /// Due time of the earliest item, so a virtual-time driver can jump to it.
    pub fn next_due_s(&self) -> Option<f64> {
        self.heap.peek().map(|Reverse(e)| e.at_s)
    }

    /// Number of items held.
    pub fn len(&self) -> usize {
        self.heap.len()
    }

    /// Whether no item is held.
    pub fn is_empty(&self) -> bool {
        self.heap.is_empty()
    }

    /// Drops every item.
    pub fn clear(&mut self) {
        self.heap.clear();
    }
}
