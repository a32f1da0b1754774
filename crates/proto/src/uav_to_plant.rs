//! UAV → plant: the velocity command, and the hello of a remote board over the UDP bridge.

use serde::{Deserialize, Serialize};

/// The velocity a payload commands.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct VelocityCommand {
    /// Sim time of the state the command was computed from, seconds.
    pub t_s: f64,
    /// Commanded velocity vx, vy, vz (ENU m/s).
    pub velocity: [f64; 3],
}

/// A remote board announcing its address to the plant bridge (the sender id says which UAV).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct BridgeHello {}
