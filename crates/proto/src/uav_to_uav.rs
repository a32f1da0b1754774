//! UAV → UAV: the heartbeat of the paper's Table 2, broadcast at 1 Hz over the mesh.

use serde::{Deserialize, Serialize};

/// Flight mode of a UAV as carried in its heartbeat ("UAV mode" of Table 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[repr(u8)]
pub enum UavMode {
    /// On the ground, motors idle, waiting for launch.
    #[default]
    Ground = 0,
    /// Climbing vertically to the cruise altitude.
    Launch = 1,
    /// Flying the mission (goto or patrol).
    Mission = 2,
    /// Returning to the launch point at altitude.
    Recover = 3,
    /// Descending over the launch point.
    Land = 4,
    /// On the ground after a landing.
    Landed = 5,
    /// Holding position (commanded, or waiting for the mission).
    Hold = 6,
    /// Failsafe: no plant state, commanding zero velocity.
    Failsafe = 7,
}

/// Status bits of an entry ("UAV status" of Table 2).
pub mod status {
    /// The payload has no fresh plant state and commands zero velocity.
    pub const PLANT_STALE: u32 = 1 << 0;
    /// Another board sends heartbeats with this UAV's id.
    pub const DUPLICATE_ID: u32 = 1 << 1;
    /// The last avoidance decision found no admissible velocity.
    pub const NO_ADMISSIBLE_VELOCITY: u32 = 1 << 2;
    /// The GCS has been silent longer than the configured limit.
    pub const GCS_SILENT: u32 = 1 << 3;
    /// The UAV is separating from a neighbour closer than the safe distance.
    pub const SEPARATING: u32 = 1 << 4;
    /// The UAV has flown its `goto` route and holds at its goal (it makes way for neighbours
    /// that still need to get near it, and no arrived UAV makes way for it).
    pub const ARRIVED: u32 = 1 << 5;
    /// The UAV, flying its mission, has not got closer to its goal for a while (about 20 s) and
    /// not since: arrived UAVs near it make way (a line of them can be a wall).
    pub const STUCK: u32 = 1 << 6;
}

/// One UAV's state in a heartbeat: every field of the paper's Table 2, plus priority.
///
/// Positions are ENU metres (x east, y north, z up), velocities m/s, `gps_time_s` is sim time.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Entry {
    /// UAV id (arbitrary; the paper's HIL uses 102 … 25600).
    pub id: u32,
    /// Direct neighbours heard in the last heartbeat interval.
    pub valency: u16,
    /// UAVs known in the network (including itself).
    pub total_known: u16,
    /// Position x, y, z in metres.
    pub position: [f64; 3],
    /// Velocity vx, vy, vz in m/s.
    pub velocity: [f64; 3],
    /// Time the state was measured (GPS time; sim time here), seconds.
    pub gps_time_s: f64,
    /// Flight mode.
    pub mode: UavMode,
    /// The UAV that replaces this one on its task (0 = none).
    pub replacement_id: u32,
    /// Target the UAV is assigned to (0 = none).
    pub target_id: u32,
    /// Target the UAV would like to take (0 = none).
    pub want_target_id: u32,
    /// Cost of the current assignment (e.g. distance to target, m).
    pub cost: f32,
    /// Bit set of [`status`] flags.
    pub status: u32,
    /// Priority 1 (low) … 3 (high).
    pub priority: u8,
}

/// A heartbeat: the sender's fused view of the swarm.
///
/// `entries[0]` is the sender's own entry (its id must equal the envelope sender) and no id
/// appears twice; decode and encode both check this.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Heartbeat {
    /// Sender's own entry first, then the entries it knows.
    pub entries: Vec<Entry>,
}

/// Bytes of one [`Entry`] on the wire (bincode fixed-int encoding, independent of the values):
/// id 4, valency 2, total known 2, position 24, velocity 24, GPS time 8, mode 4 (enum tag as u32),
/// replacement 4, target 4, want target 4, cost 4, status 4, priority 1.
pub const ENTRY_WIRE_LEN: usize = 89;

/// Bytes of a heartbeat body besides its entries: the u64 length of the entry list.
pub const HEARTBEAT_BODY_OVERHEAD: usize = 8;
