//! The swarm-hil ground control station's logic, without IO.
//!
//! Like the paper's GCS it does not steer UAVs, it commands them: it sends each UAV its mission,
//! then launch, start mission, recover and (if the scenario says so) land, each at a time or on a
//! condition read from the UAVs' status reports, repeating a command until every addressed UAV
//! shows it took effect. [`Timeline`] is that logic without IO (no socket, clock or thread can be
//! reached from this package); the `gcs` binary drives it over UDP and `hil sim` in process.

mod manual;
mod missions;
mod timeline;
mod view;

pub use crate::missions::{ACK_TIMEOUT_S, LOST_AFTER_S, missions, recovers, timeline_config};

/// Sender id of the GCS on the wire (UAV ids are the scenario's; this one is reserved).
pub const GCS_ID: u32 = 0xFFFF_FF00;
pub use crate::manual::parse as parse_manual;
pub use crate::timeline::{GcsEvent, LANDED_SETTLE_S, Phase, Timeline, TimelineConfig};
pub use crate::view::SwarmView;
