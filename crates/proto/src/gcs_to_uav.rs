//! GCS → UAV: mission parameters (one UAV's mission per datagram) and flight commands.

use serde::{Deserialize, Serialize};

/// Which UAVs a [`GcsCommand`] is for.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum Target {
    /// Every UAV that hears the command.
    All,
    /// Only the listed UAV ids (non-empty, no duplicates; checked by decode and encode).
    Ids(Vec<u32>),
}

impl Target {
    /// Whether the UAV with this id is addressed.
    pub fn includes(&self, id: u32) -> bool {
        match self {
            Target::All => true,
            Target::Ids(ids) => ids.contains(&id),
        }
    }
}

/// A command from the ground control station.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct GcsCommand {
    /// Addressed UAVs.
    pub target: Target,
    /// GCS command sequence number; UAVs echo the last one they applied in their status.
    pub command_seq: u32,
    /// What to do.
    pub command: Command,
}

/// What the GCS asks a UAV to do.
// Not boxed: a UAV gets a few commands per mission, and a plain field keeps matching simple.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum Command {
    /// Load this mission (one UAV's parameters).
    Params(MissionParams),
    /// Take off and climb to the cruise altitude.
    Launch,
    /// Start flying the route.
    StartMission,
    /// Return to the launch point at altitude (the paper's "recover").
    Recover,
    /// Descend and land where the UAV is.
    Land,
    /// Hold position.
    Hold,
    /// Resume what was interrupted by `Hold`.
    Resume,
    /// Nothing to do: the GCS is alive. Sent while it waits between phases, so that only a
    /// lost ground link makes a UAV report the GCS silent. Its seq is not a command's.
    KeepAlive,
}

/// How a route is flown.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum RouteMode {
    /// Fly to the last point and hold there.
    #[default]
    Goto,
    /// Fly the points back and forth.
    Patrol,
}

/// A static obstacle in the horizontal plane (ENU metres), extending over all altitudes. The
/// one definition: the scenario's model, the mission on the wire, the plots and the Foxglove
/// scene all use it; the avoidance preprocesses it once into its own geometry
/// (`payload_core::obstacle_from_wire`). A scenario file's obstacle is validated on loading
/// (radius > 0, a simple polygon); one off the wire is checked by [`crate::validate`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum Obstacle {
    /// A disc (`radius_m` ≥ 0).
    Circle {
        /// Centre x, y.
        center: [f64; 2],
        /// Radius in metres.
        radius_m: f64,
    },
    /// A simple polygon, convex or not (at least 3 vertices).
    Polygon {
        /// Vertices x, y in order.
        vertices: Vec<[f64; 2]>,
    },
}

/// Parameters of the collision-avoidance method.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct AvoidanceParams {
    /// r_A + r_B: the distance two UAVs must keep, metres.
    pub safe_distance_m: f64,
    /// Planning margin added to the safe distance, metres.
    pub margin_m: f64,
    /// Maximum horizontal speed, m/s.
    pub max_speed_mps: f64,
    /// Maximum horizontal acceleration, m/s².
    pub max_accel_mps2: f64,
    /// Horizontal range within which neighbours are considered (rang1), metres.
    pub max_range_m: f64,
    /// Height difference within which neighbours are considered (rang2), metres.
    pub max_height_diff_m: f64,
    /// Time horizon for obstacles, seconds.
    pub obstacle_tau_s: f64,
    /// Range within which obstacles are considered, metres.
    pub obstacle_range_m: f64,
    /// Variant of the method, as numbered by the `avoid` crate (e.g. VO or RVO).
    pub variant: u8,
}

/// One UAV's mission. The GCS sends one per UAV so that each datagram stays small.
///
/// Decoding checks only that the numbers are finite and the obstacles well formed; the payload
/// checks the ranges (positive rates, altitudes, …) when it loads the mission.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct MissionParams {
    /// Mission id (non-zero; 0 in a status means "no mission").
    pub mission_id: u32,
    /// The UAV this mission is for.
    pub uav_id: u32,
    /// Launch (and recovery) point x, y.
    pub launch_point: [f64; 2],
    /// Route points x, y.
    pub route: Vec<[f64; 2]>,
    /// How the route is flown.
    pub route_mode: RouteMode,
    /// Patrol cycles before recovering by itself (0 = until recovered by the GCS).
    pub patrol_cycles: u32,
    /// Priority 1 (low) … 3 (high).
    pub priority: u8,
    /// Avoidance parameters.
    pub avoidance: AvoidanceParams,
    /// Cruise altitude, metres.
    pub cruise_altitude_m: f64,
    /// Climb (and descent) rate, m/s.
    pub climb_rate_mps: f64,
    /// Heartbeat rate, Hz.
    pub heartbeat_hz: f64,
    /// Plant state sampling rate, Hz.
    pub sample_hz: f64,
    /// Velocity command rate, Hz.
    pub command_hz: f64,
    /// Heartbeat entries older than this are dropped, seconds.
    pub heartbeat_max_age_s: f64,
    /// GCS silence after which the UAV flags it, seconds.
    pub gcs_silence_s: f64,
    /// Static obstacles.
    pub obstacles: Vec<Obstacle>,
}
