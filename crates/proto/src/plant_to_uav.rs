//! Plant → UAV: the state sample sent over the UDP plant bridge to remote boards.

use serde::{Deserialize, Serialize};

/// The plant's state of one UAV.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct StateSample {
    /// Sim time of the sample, seconds.
    pub t_s: f64,
    /// Position x, y, z (ENU metres).
    pub position: [f64; 3],
    /// Velocity vx, vy, vz (m/s).
    pub velocity: [f64; 3],
}
