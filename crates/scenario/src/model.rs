//! The validated scenario: what `hil`, `gcs` and the payloads consume.
//!
//! Coordinates are ENU metres (x east, y north), times are sim-time seconds. The serde attributes
//! on the types shared with the file format ([`Params`], [`Uav`], [`GcsTimeline`],
//! [`PlantOptions`]) hold the defaults, which are the paper's values.

use serde::{Deserialize, Serialize};

use crate::forms;

/// One complete, validated scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Short machine-friendly name (the built-ins use it as their key).
    pub name: String,
    /// One or two sentences for humans.
    pub description: String,
    /// Hard stop of the run, in sim time.
    pub duration_s: f64,
    /// Seed for every random choice of the run (loss, noise).
    pub seed: u64,
    /// Flight and avoidance parameters, sent by the GCS.
    pub params: Params,
    /// The radio link model of the air emulator.
    pub network: Network,
    /// The swarm, in file order (ring, line and tree topologies use this order).
    pub uavs: Vec<Uav>,
    /// Static obstacles.
    pub obstacles: Vec<Obstacle>,
    /// Scheduled faults.
    pub faults: Vec<Fault>,
    /// What the GCS commands, and when.
    pub gcs: GcsTimeline,
    /// Optional plant imperfections (all off by default: the paper's eq. 9–14).
    pub plant: PlantOptions,
}

/// Flight and avoidance parameters. Defaults are the paper's values (§4, §5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Required separation r_A + r_B between two UAVs (and UAV to obstacle), metres.
    pub safe_distance_m: f64,
    /// Planning margin added to the safe distance, metres (absorbs heartbeat staleness).
    pub margin_m: f64,
    /// Maximum horizontal speed V_M, m/s.
    pub max_speed_mps: f64,
    /// Acceleration limit of the commanded velocity, m/s².
    pub max_accel_mps2: f64,
    /// rang1: horizontal range within which other UAVs are considered, metres.
    pub max_range_m: f64,
    /// rang2: height difference within which other UAVs are considered, metres.
    pub max_height_diff_m: f64,
    /// Time horizon τ of the truncated cones of static obstacles, seconds.
    pub obstacle_tau_s: f64,
    /// Obstacles farther than this are ignored, metres.
    pub obstacle_range_m: f64,
    /// Classic or reciprocal velocity obstacles.
    pub variant: Variant,
    /// Altitude of the climb after launch and of the mission, metres.
    pub cruise_altitude_m: f64,
    /// Vertical speed of climb and landing, m/s.
    pub climb_rate_mps: f64,
    /// Heartbeat broadcast rate, Hz.
    pub heartbeat_hz: f64,
    /// State sampling rate of the payload, Hz.
    pub sample_hz: f64,
    /// Velocity command rate to the plant, Hz.
    pub command_hz: f64,
    /// Heartbeat entries older than this are dropped, seconds.
    pub heartbeat_max_age_s: f64,
    /// A payload that hears no GCS for this long reports it and applies
    /// `gcs_silence_policy`, seconds.
    pub gcs_silence_s: f64,
    /// What a payload does when the GCS is silent (board-side: `payload --gcs-silence`).
    pub gcs_silence_policy: GcsSilencePolicy,
    /// A waypoint is reached within this horizontal distance, metres (board-side:
    /// `payload --arrival-radius-m`).
    pub arrival_radius_m: f64,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            safe_distance_m: 15.0,
            margin_m: 3.0,
            max_speed_mps: 5.0,
            max_accel_mps2: 2.0,
            max_range_m: 75.0,
            max_height_diff_m: 10.0,
            obstacle_tau_s: 5.0,
            obstacle_range_m: 100.0,
            variant: Variant::Vo,
            cruise_altitude_m: 60.0,
            climb_rate_mps: 2.0,
            heartbeat_hz: 1.0,
            sample_hz: 10.0,
            command_hz: 4.0,
            heartbeat_max_age_s: 3.0,
            gcs_silence_s: 30.0,
            gcs_silence_policy: GcsSilencePolicy::Continue,
            arrival_radius_m: 5.0,
        }
    }
}

/// What a payload does when the GCS has been silent for `gcs_silence_s` while it flies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GcsSilencePolicy {
    /// Keep flying the mission: it is on board, and a whole swarm stopping at once in a
    /// crossing is a worse place to be than one flying its routes.
    #[default]
    Continue,
    /// Hold position until the GCS is heard again.
    Hold,
    /// Return to the launch point and land.
    Recover,
}

/// Which velocity-obstacle construction the avoidance uses against other UAVs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Variant {
    /// Classic velocity obstacles (the paper).
    #[default]
    Vo,
    /// Reciprocal velocity obstacles: each UAV takes half of the avoidance.
    Rvo,
    /// Not the paper's method: ORCA (optimal reciprocal collision avoidance, the method of the
    /// RVO2 library), flown in its place to compare the two.
    Orca,
}

/// The radio link model of the air emulator.
#[derive(Debug, Clone, PartialEq)]
pub struct Network {
    /// Who can hear whom.
    pub topology: Topology,
    /// Probability that one delivery is dropped, in [0, 1].
    pub loss: f64,
    /// One-way latency of a delivery, milliseconds.
    pub latency_ms: f64,
    /// Uniform jitter added to the latency, milliseconds.
    pub jitter_ms: f64,
}

impl Default for Network {
    fn default() -> Self {
        Self {
            topology: Topology::Full,
            loss: 0.0,
            latency_ms: 5.0,
            jitter_ms: 0.0,
        }
    }
}

/// Link topology: the air model's type (`world::Topology`), so the scenario's network reaches
/// the air as it is. Ring, line and tree are built over the UAVs in file order (Figure 2 of the
/// paper); loading a file checks a range is > 0, a fanout at least 1 and that every explicit
/// link joins two different UAVs of the file.
pub use world::Topology;

/// One UAV of the swarm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Uav {
    /// Arbitrary id (the paper's HIL uses 102 … 25600); unique in the scenario.
    pub id: u32,
    /// Launch point on the ground, [x east, y north] metres.
    #[serde(deserialize_with = "forms::point")]
    pub start: [f64; 2],
    /// Waypoints, [x, y] each.
    #[serde(deserialize_with = "forms::route")]
    pub route: Vec<[f64; 2]>,
    /// How the route is flown.
    #[serde(default)]
    pub mode: RouteMode,
    /// Priority 1 (low) ..= 3 (high); the lower one gives way.
    #[serde(default = "default_priority")]
    pub priority: u8,
    /// Cruise altitude of this UAV, overriding `params.cruise_altitude_m`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub altitude_m: Option<f64>,
}

fn default_priority() -> u8 {
    2
}

/// How a UAV flies its route.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RouteMode {
    /// Fly the points in order and hold at the last one (the paper's static-type target).
    #[default]
    Goto,
    /// Fly the points out and back again, repeatedly (the paper's patrol-type target);
    /// one cycle is first point → last point → first point.
    Patrol,
}

/// A static obstacle in the horizontal plane (it extends over all altitudes): the wire's type,
/// so the GCS sends a scenario's obstacles as they are. Loading a file checks a circle's radius
/// is > 0 and a polygon has at least 3 vertices and no self-intersection.
pub use proto::gcs_to_uav::Obstacle;

/// A scheduled fault: a window active for `from_s <= t < to_s`, or a crash at `at_s`.
#[derive(Debug, Clone, PartialEq)]
pub enum Fault {
    /// The UAV's radio is silent: it sends and receives nothing.
    Outage {
        /// The UAV.
        uav: u32,
        /// Start, sim seconds.
        from_s: f64,
        /// End, sim seconds.
        to_s: f64,
    },
    /// Extra loss probability on every link.
    Loss {
        /// Start, sim seconds.
        from_s: f64,
        /// End, sim seconds.
        to_s: f64,
        /// Drop probability in [0, 1] during the window (replaces `network.loss`).
        loss: f64,
    },
    /// Extra latency on every link.
    Latency {
        /// Start, sim seconds.
        from_s: f64,
        /// End, sim seconds.
        to_s: f64,
        /// Added one-way latency, milliseconds.
        extra_ms: f64,
    },
    /// The UAV's payload process dies for good (`hil run` SIGKILLs it, `hil sim` stops its
    /// core): no more commands, heartbeats or status. The flight controller's offboard-loss
    /// failsafe holds the UAV, then lands it where it is. The judge does not require that UAV
    /// to finish; the others must, and must keep clear of it.
    PayloadCrash {
        /// The UAV.
        uav: u32,
        /// When, sim seconds (`from_s` in the file; a crash has no `to_s`).
        at_s: f64,
    },
}

/// The GCS timeline.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GcsTimeline {
    /// When the GCS sends the parameters and the launch command, sim seconds.
    pub launch_at_s: f64,
    /// When the GCS sends the mission (patrol / goto) command.
    pub start_mission: StartMission,
    /// Recover once every patrol UAV has flown this many cycles (goto UAVs: once arrived).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub recover_after_patrols: Option<u32>,
    /// Recover at this sim time. At most one of the two recover options; none: no recovery.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub recover_at_s: Option<f64>,
    /// When the GCS sends the land command.
    pub land: Land,
    /// A command not acknowledged is sent again after this many seconds.
    pub command_retry_s: f64,
}

impl Default for GcsTimeline {
    fn default() -> Self {
        Self {
            launch_at_s: 0.0,
            start_mission: StartMission::AtAltitude,
            recover_after_patrols: None,
            recover_at_s: None,
            land: Land::AtLaunch,
            command_retry_s: 1.0,
        }
    }
}

/// When the mission command is sent. In TOML: `"at_altitude"` or a time in seconds.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum StartMission {
    /// Once every UAV reports the cruise altitude.
    #[default]
    AtAltitude,
    /// At this sim time, seconds.
    AtS(f64),
}

/// When the land command is sent. In TOML: `"at_launch"` or a time in seconds.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Land {
    /// To each UAV once recovery has brought it back over its launch point.
    #[default]
    AtLaunch,
    /// At this sim time, seconds.
    AtS(f64),
}

/// Optional plant imperfections; the defaults are the ideal model of eq. 9–14.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlantOptions {
    /// Limit on the plant's acceleration, m/s² (none: the command is followed at once).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub accel_limit_mps2: Option<f64>,
    /// First-order lag of the velocity response, seconds.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lag_s: Option<f64>,
    /// Constant wind, [x, y, z] m/s.
    pub wind_mps: [f64; 3],
    /// Gusts: stationary standard deviation of the horizontal wind fluctuation around
    /// `wind_mps`, m/s (0: steady wind).
    pub gust_mps: f64,
    /// Standard deviation of the GPS position noise, metres.
    pub gps_noise_m: f64,
}
