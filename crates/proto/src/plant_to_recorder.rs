//! Plant → recorder: the ground truth of one UAV, beside the (possibly noisy) state the UAV was
//! given. The judge of a run measures separation and obstacle clearance on this, never on what
//! the UAVs were told.

use serde::{Deserialize, Serialize};

/// The true state of one UAV at one plant step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct TruthSample {
    /// Sim time of the sample, seconds.
    pub t_s: f64,
    /// True position x, y, z (ENU metres).
    pub position: [f64; 3],
    /// True velocity vx, vy, vz (m/s).
    pub velocity: [f64; 3],
}
