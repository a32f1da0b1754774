//! The per-UAV mission parameters the GCS sends, built from a scenario.

use proto::gcs_to_uav::{AvoidanceParams, MissionParams, RouteMode};
use scenario::Scenario;

use crate::timeline::TimelineConfig;

/// One [`MissionParams`] per UAV of the scenario, all with `mission_id`.
pub fn missions(scenario: &Scenario, mission_id: u32) -> Vec<MissionParams> {
    let p = &scenario.params;
    let avoidance = avoidance_to_wire(p);
    // The scenario's obstacle is the wire's type: sent as it is.
    let obstacles = scenario.obstacles.clone();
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

/// The scenario's avoidance parameters as the wire carries them (the payload's
/// `Mission::new` is the other way).
fn avoidance_to_wire(p: &scenario::Params) -> AvoidanceParams {
    AvoidanceParams {
        safe_distance_m: p.safe_distance_m,
        margin_m: p.margin_m,
        max_speed_mps: p.max_speed_mps,
        max_accel_mps2: p.max_accel_mps2,
        max_range_m: p.max_range_m,
        max_height_diff_m: p.max_height_diff_m,
        obstacle_tau_s: p.obstacle_tau_s,
        obstacle_range_m: p.obstacle_range_m,
        variant: variant_to_wire(&p.variant),
    }
}

/// The wire's variant number (the payload's `variant_from_wire` is the other way).
fn variant_to_wire(v: &scenario::Variant) -> u8 {
    match v {
        scenario::Variant::Vo => 0,
        scenario::Variant::Rvo => 1,
        scenario::Variant::Orca => 2,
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn avoidance_keeps_every_field() {
        let p = scenario::Params {
            safe_distance_m: 11.0,
            margin_m: 2.5,
            max_speed_mps: 6.0,
            max_accel_mps2: 1.5,
            max_range_m: 80.0,
            max_height_diff_m: 9.0,
            obstacle_tau_s: 7.0,
            obstacle_range_m: 120.0,
            variant: scenario::Variant::Rvo,
            ..scenario::Params::default()
        };
        assert_eq!(
            avoidance_to_wire(&p),
            AvoidanceParams {
                safe_distance_m: 11.0,
                margin_m: 2.5,
                max_speed_mps: 6.0,
                max_accel_mps2: 1.5,
                max_range_m: 80.0,
                max_height_diff_m: 9.0,
                obstacle_tau_s: 7.0,
                obstacle_range_m: 120.0,
                variant: 1,
            }
        );
        // The payload's `variant_from_wire` reads these numbers back (its tests check 0, 1, 2).
        for (variant, wire) in [(scenario::Variant::Vo, 0), (scenario::Variant::Orca, 2)] {
            let q = scenario::Params {
                variant,
                ..p.clone()
            };
            assert_eq!(avoidance_to_wire(&q).variant, wire);
        }
    }
}
