//! Fixtures shared by the pure-loop flight tests of the payload core.

use proto::gcs_to_uav::{AvoidanceParams, MissionParams, RouteMode};
use proto::uav_to_uav::{Entry, UavMode};

/// A goto mission for UAV `uav_id` along `route`: 15 m safe distance, 5 m/s, 1 Hz heartbeats,
/// cruise at 20 m, launch point at the origin, a GCS that never counts as silent.
pub fn goto_mission(uav_id: u32, route: Vec<[f64; 2]>) -> MissionParams {
    MissionParams {
        mission_id: 1,
        uav_id,
        launch_point: [0.0, 0.0],
        route,
        route_mode: RouteMode::Goto,
        patrol_cycles: 1,
        priority: 2,
        avoidance: AvoidanceParams {
            safe_distance_m: 15.0,
            margin_m: 3.0,
            max_speed_mps: 5.0,
            max_accel_mps2: 2.0,
            max_range_m: 75.0,
            max_height_diff_m: 10.0,
            obstacle_tau_s: 20.0,
            obstacle_range_m: 100.0,
            variant: 0,
        },
        cruise_altitude_m: 20.0,
        climb_rate_mps: 2.0,
        heartbeat_hz: 1.0,
        sample_hz: 10.0,
        command_hz: 4.0,
        heartbeat_max_age_s: 3.0,
        gcs_silence_s: 1000.0,
        obstacles: vec![],
    }
}

/// A neighbour's own heartbeat entry: UAV `id` in Mission at `position` with `velocity`, as of
/// `gps_time_s`, priority 2, nothing else set (struct-update the fields a test needs).
pub fn entry(id: u32, position: [f64; 3], velocity: [f64; 3], gps_time_s: f64) -> Entry {
    Entry {
        id,
        valency: 0,
        total_known: 1,
        position,
        velocity,
        gps_time_s,
        mode: UavMode::Mission,
        replacement_id: 0,
        target_id: 0,
        want_target_id: 0,
        cost: 0.0,
        status: 0,
        priority: 2,
    }
}
