//! The two plain-data messages of the plant link.

use iceoryx2::prelude::ZeroCopySend;

/// One state sample of one UAV, published by the plant at the sample rate (10 Hz of sim time).
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend)]
#[type_name("swarm_hil_link_StateSample_v1")]
#[repr(C)]
pub struct StateSample {
    /// Sim time of the sample in seconds (the paper's GPS time).
    pub t_s: f64,
    /// Position, ENU metres.
    pub position: [f64; 3],
    /// Velocity, ENU m/s.
    pub velocity: [f64; 3],
    /// Sequence number set by the plant, increasing by one per sample of this UAV.
    pub seq: u64,
}

/// One velocity command of one UAV, sent by its payload at the command rate (4 Hz of sim time).
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend)]
#[type_name("swarm_hil_link_VelocityCommand_v1")]
#[repr(C)]
pub struct VelocityCommand {
    /// Sim time at which the payload decided the command, seconds.
    pub t_s: f64,
    /// Commanded velocity, ENU m/s.
    pub velocity: [f64; 3],
    /// Sequence number set by the payload, increasing by one per command.
    pub seq: u64,
}
