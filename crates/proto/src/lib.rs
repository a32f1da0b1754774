//! swarm-hil wire messages (being written).
pub mod uav_to_uav;
