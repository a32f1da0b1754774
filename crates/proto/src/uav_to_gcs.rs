//! UAV → GCS: the status a payload reports, with its counters.

use serde::{Deserialize, Serialize};

use crate::uav_to_uav::UavMode;
use crate::verify::RejectCounters;

/// A payload's status report.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct UavStatus {
    /// Current flight mode.
    pub mode: UavMode,
    /// Mission loaded (0 = none received).
    pub mission_id: u32,
    /// `command_seq` of the last GCS command applied.
    pub last_command_seq: u32,
    /// Patrol cycles completed.
    pub patrol_cycles_done: u32,
    /// Whether the UAV has reached its cruise altitude.
    pub at_altitude: bool,
    /// Message counters since start.
    pub counters: PayloadCounters,
}

/// Counters of a payload since it started.
#[derive(Default, Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PayloadCounters {
    /// Heartbeats sent.
    pub heartbeats_sent: u64,
    /// Heartbeats accepted.
    pub heartbeats_received: u64,
    /// GCS commands accepted.
    pub commands_received: u64,
    /// Plant state samples accepted.
    pub states_received: u64,
    /// Velocity commands sent to the plant.
    pub commands_sent: u64,
    /// Datagrams rejected, by reason.
    pub rejected: RejectCounters,
    /// Times another board was heard sending with this UAV's id.
    pub duplicate_id_events: u64,
}
