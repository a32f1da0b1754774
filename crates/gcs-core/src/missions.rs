//! The per-UAV mission parameters the GCS sends, built from a scenario.

use proto::gcs_to_uav::{AvoidanceParams, MissionParams, Obstacle, RouteMode};
use scenario::Scenario;

use crate::timeline::TimelineConfig;

/// One [`MissionParams`] per UAV of the scenario, all with `mission_id`.
pub fn missions(scenario: &Scenario, mission_id: u32) -> Vec<MissionParams> {
    let p = &scenario.params;
    let avoidance = AvoidanceParams {
        safe_distance_m: p.safe_distance_m,
        margin_m: p.margin_m,
        max_speed_mps: p.max_speed_mps,
        max_accel_mps2: p.max_accel_mps2,
        max_range_m: p.max_range_m,
        max_height_diff_m: p.max_height_diff_m,
        obstacle_tau_s: p.obstacle_tau_s,
        obstacle_range_m: p.obstacle_range_m,
        variant: variant_to_wire(&p.variant),
    };
    let obstacles: Vec<Obstacle> = scenario.obstacles.iter().map(obstacle_to_wire).collect();
    scenario
        .uavs
        .iter()
        .map(|u| MissionParams {
            mission_id,
            uav_id: u.id,
            launch_point: u.start,
            route: u.route.clone(),
            route_mode: match u.mode {
                scenario::RouteMode::Goto => RouteMode::Goto,
                scenario::RouteMode::Patrol => RouteMode::Patrol,
            },
            patrol_cycles: scenario.gcs.recover_after_patrols.unwrap_or(0),
            priority: u.priority,
            avoidance,
            cruise_altitude_m: u.altitude_m.unwrap_or(p.cruise_altitude_m),
            climb_rate_mps: p.climb_rate_mps,
            heartbeat_hz: p.heartbeat_hz,
            sample_hz: p.sample_hz,
            command_hz: p.command_hz,
            heartbeat_max_age_s: p.heartbeat_max_age_s,
            gcs_silence_s: p.gcs_silence_s,
            obstacles: obstacles.clone(),
        })
        .collect()
}

fn variant_to_wire(v: &scenario::Variant) -> u8 {
    match v {
        scenario::Variant::Vo => 0,
        scenario::Variant::Rvo => 1,
    }
}

fn obstacle_to_wire(o: &scenario::Obstacle) -> Obstacle {
    match o {
        scenario::Obstacle::Circle { center, radius_m } => Obstacle::Circle {
            center: *center,
            radius_m: *radius_m,
        },
        scenario::Obstacle::Polygon { vertices } => Obstacle::Polygon {
            vertices: vertices.clone(),
        },
    }
}

/// The GCS timeline of a scenario.
pub fn timeline_config(scenario: &Scenario) -> TimelineConfig {
    let g = &scenario.gcs;
    TimelineConfig {
        launch_at_s: g.launch_at_s,
        start_mission_at_s: match g.start_mission {
            scenario::StartMission::AtAltitude => None,
            scenario::StartMission::AtS(t) => Some(t),
        },
        recover_after_cycles: g.recover_after_patrols,
        recover_at_s: g.recover_at_s,
        land_at_s: match g.land {
            scenario::Land::AtLaunch => None,
            scenario::Land::AtS(t) => Some(t),
        },
        retry_s: g.command_retry_s,
        lost_after_s: LOST_AFTER_S,
        ack_timeout_s: ACK_TIMEOUT_S,
    }
}

/// A UAV not heard for this long (sim s) is lost: the timeline goes on without it.
pub const LOST_AFTER_S: f64 = 10.0;

/// A heard UAV that has not followed a repeated command for this long (sim s) is reported.
pub const ACK_TIMEOUT_S: f64 = 30.0;

/// True when the scenario's timeline brings the UAVs back (recover and land).
pub fn recovers(scenario: &Scenario) -> bool {
    scenario.gcs.recover_after_patrols.is_some() || scenario.gcs.recover_at_s.is_some()
}
