//! Configuration of a payload: what is fixed on the board, and what the GCS sends per mission.

use crate::guidance::Gains;

/// What a UAV does when the GCS has been silent longer than the mission's `gcs_silence_s`.
///
/// The default is to go on: the mission is on board, and a lost ground link must not turn a
/// patrolling swarm into a hovering one (hovering UAVs still avoid each other, but a whole swarm
/// stopping at once in a crossing is a worse place to be than one flying its routes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum GcsSilencePolicy {
    /// Keep flying the mission (and report `GCS_SILENT` in the status bits).
    #[default]
    Continue,
    /// Hold position until the GCS is heard again.
    Hold,
    /// Return to the launch point and land.
    Recover,
}

/// At most this high the UAV counts as on the ground (m): the default of
/// [`PayloadConfig::ground_height_m`], and the height the harness's judge uses too.
pub const GROUND_HEIGHT_M: f64 = 0.2;

/// Board-side settings of one payload (not sent by the GCS).
#[derive(Clone, Debug, PartialEq)]
pub struct PayloadConfig {
    /// This UAV's id.
    pub id: u32,
    /// Priority used until the GCS sends one (1 low … 3 high).
    pub priority: u8,
    /// How many heartbeat entries fit in one datagram (see `proto::heartbeat_entries_for_budget`).
    pub heartbeat_max_entries: usize,
    /// No plant state for this long (sim seconds) → failsafe: command zero velocity.
    pub plant_stale_s: f64,
    /// A waypoint is reached within this horizontal distance (m).
    pub arrival_radius_m: f64,
    /// Below this height the UAV counts as on the ground (m).
    pub ground_height_m: f64,
    /// Within this of the cruise altitude the UAV counts as at altitude (m).
    pub altitude_tolerance_m: f64,
    /// What to do when the GCS goes silent.
    pub gcs_silence: GcsSilencePolicy,
    /// Position-loop gains of the guidance.
    pub gains: Gains,
}

impl PayloadConfig {
    /// Defaults for UAV `id`, as in the paper's HIL.
    pub fn new(id: u32) -> Self {
        Self {
            id,
            priority: 2,
            heartbeat_max_entries: proto::heartbeat_entries_for_budget(
                proto::DEFAULT_HEARTBEAT_BUDGET,
            ),
            plant_stale_s: 1.0,
            arrival_radius_m: 5.0,
            ground_height_m: GROUND_HEIGHT_M,
            altitude_tolerance_m: 1.0,
            gcs_silence: GcsSilencePolicy::default(),
            gains: Gains::default(),
        }
    }
}
