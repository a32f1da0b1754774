//! Guidance: the desired velocity before avoidance, for each phase of the mission.

use glam::{DVec2, DVec3};

/// Gains of the simple position loops. Speeds are capped by the mission's limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    /// Horizontal speed per metre of distance to the waypoint (1/s): slows down near it.
    pub horizontal_per_s: f64,
    /// Vertical speed per metre of altitude error (1/s).
    pub vertical_per_s: f64,
}

impl Default for Gains {
    fn default() -> Self {
        Self {
            horizontal_per_s: 0.5,
            vertical_per_s: 1.0,
        }
    }
}

/// Horizontal velocity towards `target`, at most `max_speed`.
pub fn towards(position: DVec2, target: DVec2, max_speed: f64, gains: Gains) -> DVec2 {
    let offset = target - position;
    let distance = offset.length();
    if distance < 1e-9 {
        return DVec2::ZERO;
    }
    offset / distance * (distance * gains.horizontal_per_s).min(max_speed)
}

/// Horizontal velocity towards `waypoint` on a route with `remaining_m` to go: full speed
/// through intermediate waypoints, slowing down only near the end of the route.
pub fn along(
    position: DVec2,
    waypoint: DVec2,
    remaining_m: f64,
    max_speed: f64,
    gains: Gains,
) -> DVec2 {
    let offset = waypoint - position;
    let distance = offset.length();
    if distance < 1e-9 {
        return DVec2::ZERO;
    }
    offset / distance * (remaining_m.max(distance) * gains.horizontal_per_s).min(max_speed)
}

/// Vertical speed towards `altitude`, at most `climb_rate` up or down.
pub fn vertical(z: f64, altitude: f64, climb_rate: f64, gains: Gains) -> f64 {
    ((altitude - z) * gains.vertical_per_s).clamp(-climb_rate, climb_rate)
}

/// Full 3-D desired velocity: horizontal towards `target`, vertical towards `altitude`.
pub fn fly_to(
    position: DVec3,
    target: DVec2,
    altitude: f64,
    max_speed: f64,
    climb_rate: f64,
    gains: Gains,
) -> DVec3 {
    towards(position.truncate(), target, max_speed, gains)
        .extend(vertical(position.z, altitude, climb_rate, gains))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn far_away_it_flies_at_the_speed_limit() {
        let v = towards(DVec2::ZERO, DVec2::new(100.0, 0.0), 5.0, Gains::default());
        assert!((v - DVec2::new(5.0, 0.0)).length() < 1e-12);
    }

    #[test]
    fn close_to_the_waypoint_it_slows_down() {
        let v = towards(DVec2::ZERO, DVec2::new(0.0, 2.0), 5.0, Gains::default());
        assert!((v - DVec2::new(0.0, 1.0)).length() < 1e-12);
        assert_eq!(
            towards(DVec2::ONE, DVec2::ONE, 5.0, Gains::default()),
            DVec2::ZERO
        );
    }

    #[test]
    fn on_a_route_it_slows_down_only_near_the_end() {
        let g = Gains::default();
        let corner = along(DVec2::ZERO, DVec2::new(0.0, 2.0), 100.0, 5.0, g);
        assert!((corner - DVec2::new(0.0, 5.0)).length() < 1e-12);
        let end = along(DVec2::ZERO, DVec2::new(0.0, 2.0), 2.0, 5.0, g);
        assert!((end - DVec2::new(0.0, 1.0)).length() < 1e-12);
    }

    #[test]
    fn climb_and_descent_are_rate_limited() {
        assert_eq!(vertical(0.0, 60.0, 2.0, Gains::default()), 2.0);
        assert_eq!(vertical(60.0, 0.0, 2.0, Gains::default()), -2.0);
        assert!((vertical(59.5, 60.0, 2.0, Gains::default()) - 0.5).abs() < 1e-12);
    }
}
