//! What the payload core hands back to its driver: datagrams to send and events to record.

use proto::uav_to_uav::UavMode;

use crate::navigator::Replan;
use crate::roadmap::PathKind;

/// Something for the driver to send.
#[derive(Clone, Debug, PartialEq)]
pub enum Transmit {
    /// Velocity command for the plant (over the plant link).
    VelocityCommand(proto::uav_to_plant::VelocityCommand),
    /// Fused heartbeat for the mesh (over the radio).
    Heartbeat(proto::uav_to_uav::Heartbeat),
    /// Status for the GCS and the recorder.
    Status(proto::uav_to_gcs::UavStatus),
}

/// Something that happened, for logs and the recorder.
#[derive(Clone, Debug, PartialEq)]
pub enum Event {
    /// One avoidance decision (made at every command tick while airborne).
    Decision {
        /// Sim time of the decision.
        t_s: f64,
        /// The decision as it is recorded: the trace, what it was made from (always there:
        /// replay makes it again from these) and the route layer's waypoint and progress behind
        /// the desired velocity (in Mission and Recover; `None` in the other modes).
        record: Box<avoid::DecisionRecord>,
    },
    /// The route layer planned a route to the goal.
    Route {
        /// Sim time.
        t_s: f64,
        /// Why it planned.
        why: Replan,
        /// What kind of route it found.
        kind: PathKind,
        /// The waypoints after the UAV's position, the last one the goal `[x, y]`.
        waypoints: Vec<[f64; 2]>,
    },
    /// No progress towards the goal for a while: the UAV is stuck (the `Route` event that
    /// follows says what it does about it).
    Stuck {
        /// Sim time.
        t_s: f64,
        /// Where it is `[x, y]`.
        at: [f64; 2],
        /// The goal it makes no progress towards `[x, y]`.
        goal: [f64; 2],
        /// Seconds without progress.
        stalled_s: f64,
        /// Times stuck on this goal so far.
        times: u32,
    },
    /// Holding at its goal, the UAV steps aside for a neighbour that needs to get near it
    /// (see `make_way`).
    MakingWay {
        /// Sim time.
        t_s: f64,
        /// The neighbour it makes way for.
        for_id: u32,
        /// Where it holds meanwhile `[x, y]`.
        hold: [f64; 2],
    },
    /// The flight mode changed.
    ModeChanged {
        /// Sim time.
        t_s: f64,
        /// Mode before.
        from: UavMode,
        /// Mode after.
        to: UavMode,
    },
    /// A mission from the GCS was accepted.
    MissionAccepted {
        /// Its id.
        mission_id: u32,
    },
    /// A mission from the GCS was refused; the previous one stays.
    MissionRejected {
        /// Its id.
        mission_id: u32,
        /// Why.
        reason: String,
    },
    /// A GCS command could not be applied in the current mode.
    CommandIgnored {
        /// The command's sequence number.
        command_seq: u32,
        /// Why.
        reason: &'static str,
    },
    /// Another board sends heartbeats with this UAV's id: two boards share an id.
    DuplicateId {
        /// Sim time.
        t_s: f64,
        /// The header sender of the offending heartbeat.
        sender: u32,
    },
    /// No plant state for too long: commanding zero velocity.
    PlantStale {
        /// Sim time.
        t_s: f64,
    },
    /// The GCS has been silent longer than the mission allows.
    GcsSilent {
        /// Sim time.
        t_s: f64,
    },
    /// A patrol cycle was completed.
    PatrolCycle {
        /// Sim time.
        t_s: f64,
        /// Cycles completed so far.
        done: u32,
    },
}
