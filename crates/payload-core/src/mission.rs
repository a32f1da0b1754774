//! A mission as the payload holds it: the GCS's parameters, checked and preprocessed once.

use glam::DVec2;
use proto::gcs_to_uav::MissionParams;
use thiserror::Error;

use crate::roadmap::Roadmap;
use crate::route::RouteFollower;

/// Why a mission from the GCS was refused (the UAV keeps its previous mission).
#[derive(Debug, Error)]
pub enum MissionError {
    /// The avoidance parameters are out of range.
    #[error("avoidance parameters: {0}")]
    Params(#[from] avoid::ParamsError),
    /// An obstacle is degenerate.
    #[error("obstacles: {0}")]
    Obstacles(#[from] avoid::ObstacleError),
    /// A rate, altitude or point is not a positive finite number.
    #[error("{0}")]
    Invalid(&'static str),
    /// The avoidance variant number is none this payload knows (a newer GCS?): flying another
    /// algorithm than the one asked for would be worse than refusing the mission.
    #[error("avoidance variant {0} is unknown (0 = VO, 1 = RVO)")]
    UnknownVariant(u8),
}

/// Rates of the payload's loops in sim time (the paper's HIL: 10, 4 and 1 Hz).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rates {
    /// Velocity commands per second.
    pub command_hz: f64,
    /// Heartbeats per second.
    pub heartbeat_hz: f64,
}

/// The mission in force: parameters, avoidance settings and the route being flown.
#[derive(Clone, Debug)]
pub struct Mission {
    /// As received from the GCS.
    pub params: MissionParams,
    /// Checked avoidance parameters.
    pub avoid: avoid::Params,
    /// The obstacles as given, for the record of each decision's inputs.
    pub shapes: Vec<avoid::ObstacleShape>,
    /// Preprocessed obstacles (expanded, decomposed into convex pieces).
    pub obstacles: avoid::Obstacles,
    /// The obstacles as the route layer plans around them.
    pub roadmap: Roadmap,
    /// Where the UAV is in its route.
    pub route: RouteFollower,
    /// Where to recover to and land.
    pub launch_point: DVec2,
}

impl Mission {
    /// Checks and preprocesses a mission; nothing is kept when it is invalid.
    pub fn new(params: MissionParams) -> Result<Self, MissionError> {
        let a = &params.avoidance;
        let avoid = avoid::Params {
            safe_distance_m: a.safe_distance_m,
            margin_m: a.margin_m,
            max_speed_mps: a.max_speed_mps,
            max_accel_mps2: a.max_accel_mps2,
            command_period_s: 1.0 / params.command_hz,
            max_range_m: a.max_range_m,
            max_height_diff_m: a.max_height_diff_m,
            obstacle_tau_s: a.obstacle_tau_s,
            obstacle_range_m: a.obstacle_range_m,
            variant: variant_from_wire(a.variant)?,
            ..avoid::Params::default()
        }
        .validated()?;
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if !positive(params.cruise_altitude_m) || !positive(params.climb_rate_mps) {
            return Err(MissionError::Invalid(
                "cruise altitude and climb rate must be positive",
            ));
        }
        if !positive(params.heartbeat_hz)
            || !positive(params.command_hz)
            || !positive(params.heartbeat_max_age_s)
            || !positive(params.gcs_silence_s)
        {
            return Err(MissionError::Invalid("rates and timeouts must be positive"));
        }
        let finite = |p: &[f64; 2]| p.iter().all(|v| v.is_finite());
        if !params.route.iter().all(finite) || !finite(&params.launch_point) {
            return Err(MissionError::Invalid("route points must be finite"));
        }
        let shapes: Vec<avoid::ObstacleShape> =
            params.obstacles.iter().map(obstacle_from_wire).collect();
        let obstacles = avoid::Obstacles::new(&shapes, &avoid)?;
        let circles: Vec<(DVec2, f64)> = shapes
            .iter()
            .filter_map(|s| match s {
                avoid::ObstacleShape::Circle { center, radius_m } => Some((*center, *radius_m)),
                avoid::ObstacleShape::Polygon { .. } => None,
            })
            .collect();
        let roadmap = Roadmap::new(&obstacles, &circles);
        let launch_point = DVec2::from(params.launch_point);
        let route = RouteFollower::new(&params.route, params.route_mode, launch_point);
        Ok(Self {
            params,
            avoid,
            shapes,
            obstacles,
            roadmap,
            route,
            launch_point,
        })
    }

    /// The loop rates of this mission.
    pub fn rates(&self) -> Rates {
        Rates {
            command_hz: self.params.command_hz,
            heartbeat_hz: self.params.heartbeat_hz,
        }
    }
}

/// The wire's variant number: 0 = VO (the paper), 1 = RVO, 2 = ORCA (the GCS's
/// `variant_to_wire` is the other way); any other number is refused, not flown as VO.
pub fn variant_from_wire(v: u8) -> Result<avoid::Variant, MissionError> {
    match v {
        0 => Ok(avoid::Variant::Vo),
        1 => Ok(avoid::Variant::Rvo),
        2 => Ok(avoid::Variant::Orca),
        other => Err(MissionError::UnknownVariant(other)),
    }
}

/// An obstacle of the wire as the avoidance takes it.
pub fn obstacle_from_wire(o: &proto::gcs_to_uav::Obstacle) -> avoid::ObstacleShape {
    match o {
        proto::gcs_to_uav::Obstacle::Circle { center, radius_m } => avoid::ObstacleShape::Circle {
            center: DVec2::from(*center),
            radius_m: *radius_m,
        },
        proto::gcs_to_uav::Obstacle::Polygon { vertices } => avoid::ObstacleShape::Polygon {
            vertices: vertices.iter().map(|v| DVec2::from(*v)).collect(),
        },
    }
}
