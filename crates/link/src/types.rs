//! The two plain-data messages of the plant link, and their conversions to and from proto's.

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

/// The one conversion each way between the link's samples and proto's: the same fields, with
/// the link's `seq` given explicitly on the way in (proto's bodies have none; on the UDP bridge
/// it travels as the envelope's sequence number).
impl StateSample {
    /// The link sample of a wire sample, numbered `seq`.
    pub fn from_wire(seq: u64, s: &proto::plant_to_uav::StateSample) -> Self {
        Self {
            t_s: s.t_s,
            position: s.position,
            velocity: s.velocity,
            seq,
        }
    }

    /// The wire sample of this link sample (its `seq` is not part of it).
    pub fn to_wire(&self) -> proto::plant_to_uav::StateSample {
        proto::plant_to_uav::StateSample {
            t_s: self.t_s,
            position: self.position,
            velocity: self.velocity,
        }
    }
}

impl VelocityCommand {
    /// The link command of a wire command, numbered `seq`.
    pub fn from_wire(seq: u64, c: &proto::uav_to_plant::VelocityCommand) -> Self {
        Self {
            t_s: c.t_s,
            velocity: c.velocity,
            seq,
        }
    }

    /// The wire command of this link command (its `seq` is not part of it).
    pub fn to_wire(&self) -> proto::uav_to_plant::VelocityCommand {
        proto::uav_to_plant::VelocityCommand {
            t_s: self.t_s,
            velocity: self.velocity,
        }
    }
}
