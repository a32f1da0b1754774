//! Heartbeat fusion over a weakly connected mesh: §3.2 of the paper (Algorithm 1, eqs. 1–5,
//! Theorem 1) as a pure library — no sockets, threads or clocks; sim time comes in as an argument.
//!
//! Every UAV broadcasts a heartbeat once per interval: its own entry from its own sensors, then the
//! entries it knows of the others. A [`Fusion`] receives heartbeats from direct neighbours into its
//! [`MessageBox`], keeps for every id the entry with the latest GPS time (Algorithm 1), counts the
//! distinct senders of the interval (the valency), drops entries older than a configured age and
//! builds the next heartbeat. On any connected graph, every UAV learns every other UAV's entry
//! within diameter-many intervals (Theorem 1; see `tests/consensus.rs`).
//!
//! Choices beyond the paper:
//! - **Fused on arrival.** The paper fuses once per interval. Here [`Fusion::receive`] folds every
//!   entry into the table at once, so the avoidance extrapolates from the freshest state it has
//!   (up to one interval earlier than the paper's). The interval still governs the valency, the
//!   age-based drop and what is broadcast; since the fold is a maximum, the table is the same
//!   either way at the end of the interval. The MessageBox keeps the interval's senders (the
//!   valency), not copies of the entries. Algorithm 1 so costs one look-up per received entry
//!   (a binary search in the id-sorted table), not a search over the paper's N × N box.
//! - **Never older.** For one id, later GPS time wins; equal times are ordered by content, so the
//!   table is independent of the order, duplication or loss of datagrams. Time never goes back
//!   (`now_s` is kept monotonic), entries older than `max_age_s` are refused on arrival as they
//!   are dropped at the end of an interval, so a dropped id can only come back with newer
//!   information. Entries stamped more than one interval in the future are refused: accepted, they
//!   would freeze their id until real time caught up.
//! - **Own id.** Entries for the own id never enter the table. Copies of the own entries relayed
//!   back by neighbours are recognised; any other entry for the own id, or a datagram from the own
//!   id that is not the own broadcast looped back, is a [`DuplicateId`] conflict, and the own
//!   heartbeat carries `status::DUPLICATE_ID` for `max_age_s` after it.
//! - **Large swarms.** [`Fusion::heartbeat`] takes a maximum number of entries. When the others
//!   do not all fit, half of the slots rotate through all ids (each goes out within
//!   `ceil(others / rotating slots)` heartbeats, so fusion still converges with bounded
//!   staleness), the other half carry the freshest entries nearest to the own position. Entries
//!   are at least h − 1 intervals old h hops away, so they travel at most
//!   `max_age_s / interval_s + 1` hops: with the payload's 3 s at 1 Hz a large range-limited
//!   swarm keeps a neighbourhood of a few hops, not everyone (`tests/large_swarm.rs` shows it).
//!
//! ```
//! use mesh::{Fusion, FusionConfig};
//! use proto::uav_to_uav::{Entry, UavMode};
//!
//! let entry = |id: u32, t: f64| Entry {
//!     id, valency: 0, total_known: 0, position: [f64::from(id), 0.0, 60.0],
//!     velocity: [1.0, 0.0, 0.0], gps_time_s: t, mode: UavMode::Mission,
//!     replacement_id: 0, target_id: 0, want_target_id: 0, cost: 0.0, status: 0, priority: 1,
//! };
//! let config = FusionConfig { max_age_s: 5.0, interval_s: 1.0 };
//! let mut a = Fusion::new(102, config)?;
//! let mut b = Fusion::new(103, config)?;
//! a.update_own(entry(102, 10.0));
//! b.update_own(entry(103, 10.0));
//! b.receive(10.1, 102, &a.heartbeat(20));
//! b.end_interval(11.0);
//! assert_eq!(b.valency(), 1);
//! assert_eq!(b.total_known(), 2);
//! let (neighbour, age) = b.neighbours(11.0).next().unwrap();
//! assert_eq!((neighbour.id, age), (102, 1.0));
//! // b's next heartbeat: its own entry first, then what it knows.
//! let hb = b.heartbeat(20);
//! assert_eq!((hb[0].id, hb[0].valency, hb[0].total_known, hb[1].id), (103, 1, 2, 102));
//! # Ok::<(), mesh::ConfigError>(())
//! ```

mod error;
mod fusion;
mod id_map;
pub mod message_box;
mod report;
pub mod select;
mod table;

pub use error::ConfigError;
pub use fusion::{Fusion, FusionConfig, MAX_OTHERS};
pub use message_box::MessageBox;
pub use report::{DuplicateId, IntervalReport, ReceiveReport};
