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

/// What a UAV's flight controller does when its payload's velocity commands stop, like PX4's
/// offboard-loss failsafe (`COM_OF_LOSS_T`, then the loss action *Land*): after
/// [`OffboardLoss::after_s`] without a command it brakes at [`OffboardLoss::brake_mps2`] to a
/// hold, holds
/// [`OffboardLoss::hold_s`], then descends at [`OffboardLoss::descent_mps`] to the ground. A
/// new command takes over again at any point. The plant emulates it, and every payload assumes
/// it of a neighbour that fell silent, so the others can keep clear of a UAV whose payload died.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OffboardLoss {
    /// Seconds without a command before the failsafe starts.
    pub after_s: f64,
    /// Deceleration of the braking to the hold, m/s² (a position controller's braking, not an
    /// instant stop).
    pub brake_mps2: f64,
    /// Seconds of hold before the landing (counted from the start of the braking).
    pub hold_s: f64,
    /// Descent rate of the landing, m/s.
    pub descent_mps: f64,
}

/// The fleet's offboard-loss failsafe (PX4's defaults are 1 s and a 0.7 m/s landing; the hold
/// gives a payload that was only starved of CPU the time to come back before the UAV descends).
/// The braking is ArduPilot's loiter braking order of magnitude (`LOIT_BRK_ACCEL`, 2.5 m/s²)
/// and the built-in missions' `max_accel_mps2`.
pub const OFFBOARD_LOSS: OffboardLoss = OffboardLoss {
    after_s: 1.0,
    brake_mps2: 2.0,
    hold_s: 5.0,
    descent_mps: 1.0,
};
