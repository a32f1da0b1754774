//! Topic names of a run.

use std::fmt::Display;

/// Every datagram, exact bytes ([`crate::RAW_ENCODING`]).
pub const NET_RAW: &str = "/net/raw";
/// Datagrams rejected by a receiver (bad tag, bad length ...), exact bytes.
pub const NET_REJECTED: &str = "/net/rejected";
/// Commands from the ground station.
pub const GCS_COMMAND: &str = "/gcs/command";
/// What the air emulator delivered and dropped.
pub const AIR_DELIVERY: &str = "/air/delivery";
/// Foxglove frame transforms.
pub const TF: &str = crate::foxglove::TF_TOPIC;
/// Foxglove scene updates.
pub const SCENE: &str = crate::foxglove::SCENE_TOPIC;

/// `/plant/<id>/state`: the state the plant gave a UAV (GPS noise included, when the scenario
/// has it): what the UAV believed.
pub fn plant_state(id: impl Display) -> String {
    format!("/plant/{id}/state")
}

/// `/plant/<id>/truth`: the plant's true state of a UAV, what the judge measures.
pub fn plant_truth(id: impl Display) -> String {
    format!("/plant/{id}/truth")
}

/// `/uav/<id>/cmd`: the velocity command a payload sent to the plant.
pub fn uav_cmd(id: impl Display) -> String {
    format!("/uav/{id}/cmd")
}

/// `/uav/<id>/heartbeat`: a UAV's heartbeat (Table 2 entries).
pub fn uav_heartbeat(id: impl Display) -> String {
    format!("/uav/{id}/heartbeat")
}

/// `/uav/<id>/decision`: an avoidance decision and why.
pub fn uav_decision(id: impl Display) -> String {
    format!("/uav/{id}/decision")
}

/// `/uav/<id>/status`: a payload's status report.
pub fn uav_status(id: impl Display) -> String {
    format!("/uav/{id}/status")
}
