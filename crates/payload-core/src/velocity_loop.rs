//! The velocity loop: turns the ground velocity that guidance and avoidance chose into the
//! air-relative command the autopilot flies, by estimating and cancelling the wind.
//!
//! The plant adds the wind to whatever it is commanded, and the state sample reports the ground
//! velocity. Without this loop the avoidance took the measured ground velocity (which contains
//! the wind) as the centre of its acceleration limit, so a headwind was added again at every
//! command and the UAV flew away from its goal at full speed. Here:
//!
//! * the commanded (air) velocity `u` is followed by a first-order model `m` of the autopilot's
//!   response (time constant [`RESPONSE_TIME_CONSTANT_S`]: the plant's one-step delay and a lag);
//! * each airborne sample, the wind estimate `w` moves towards `measured − m` with time
//!   constant [`WIND_TIME_CONSTANT_S`] (slow against the response, fast against the gusts'
//!   correlation time), and is bounded by the speed limit;
//! * the command for a chosen ground velocity `g` is `u = g − w`, and the avoidance's
//!   acceleration limit is centred on the ground velocity it asked for last, `u + w`, not on
//!   the measurement: the limit applies to the command, and a lagging plant does not pin the
//!   next command to where the UAV still is.
//!
//! Only the horizontal wind is estimated: the altitude loop absorbs a vertical one, and near
//! the ground (touchdown, the plant's ground clamp) a vertical estimate would be biased.

use glam::{DVec2, DVec3};

/// Time constant of the wind estimate (s).
pub const WIND_TIME_CONSTANT_S: f64 = 2.0;
/// Time constant of the modelled response of the plant to a command (s).
pub const RESPONSE_TIME_CONSTANT_S: f64 = 0.25;
/// Longest gap between two samples that still updates the estimate (s): after a longer one
/// (a stalled plant) the model restarts from the measurement.
const MAX_GAP_S: f64 = 1.0;

/// Wind estimate and command history of one UAV.
#[derive(Clone, Debug, Default)]
pub struct VelocityLoop {
    wind: DVec2,
    /// The last command sent (air-relative).
    command: DVec3,
    /// Modelled air velocity the plant is following.
    response: DVec2,
    last_sample_s: Option<f64>,
}

impl VelocityLoop {
    /// The horizontal wind estimate (m/s, ENU).
    pub fn wind(&self) -> DVec2 {
        self.wind
    }

    /// A state sample at `t_s` with the measured ground velocity. `airborne`: the wind moves
    /// the UAV (a landed one is held by the ground). `max_wind_mps` bounds the estimate.
    pub fn observe(&mut self, t_s: f64, measured: DVec3, airborne: bool, max_wind_mps: f64) {
        let measured = measured.truncate();
        if !measured.is_finite() || !t_s.is_finite() {
            return;
        }
        let dt = self.last_sample_s.map(|last| t_s - last);
        self.last_sample_s = Some(t_s);
        let Some(dt) = dt.filter(|dt| *dt > 0.0 && *dt <= MAX_GAP_S) else {
            // First sample or a gap: nothing to compare with yet.
            self.response = self.command.truncate();
            return;
        };
        let follow = 1.0 - (-dt / RESPONSE_TIME_CONSTANT_S).exp();
        self.response += (self.command.truncate() - self.response) * follow;
        if !airborne {
            return;
        }
        let gain = 1.0 - (-dt / WIND_TIME_CONSTANT_S).exp();
        let innovation = measured - (self.response + self.wind);
        self.wind = (self.wind + innovation * gain).clamp_length_max(max_wind_mps.max(0.0));
    }

    /// The ground velocity the last command asked for: the centre of the avoidance's
    /// acceleration limit (vertical: `measured_z`, the altitude loop's business).
    pub fn intended_ground(&self, measured_z: f64) -> DVec3 {
        (self.command.truncate() + self.wind).extend(measured_z)
    }

    /// The air-relative command that flies `ground` over the ground; remembered as the command
    /// in force.
    pub fn command_for(&mut self, ground: DVec3) -> DVec3 {
        let air = (ground.truncate() - self.wind).extend(ground.z);
        self.command = air;
        air
    }

    /// A command sent as it is, without wind correction (on the ground, in failsafe).
    pub fn sent_raw(&mut self, air: DVec3) {
        self.command = air;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: f64 = 0.1;

    /// A plant with wind `w` and a first-order lag `tau` following the loop's commands; the
    /// loop commands ground velocity `ground(t)` at 4 Hz. Returns the loop after `secs`.
    fn fly(w: DVec2, tau: f64, secs: f64, ground: impl Fn(f64) -> DVec2) -> (VelocityLoop, f64) {
        let mut vl = VelocityLoop::default();
        let mut applied = DVec2::ZERO;
        let mut command = DVec2::ZERO;
        let mut worst_tracking = 0.0f64;
        let mut last_tick = -1;
        let steps = (secs / T) as usize;
        for k in 0..steps {
            let t = k as f64 * T;
            // The sample reports the velocity over the last step.
            vl.observe(t, (applied + w).extend(0.0), true, 5.0);
            let tick = (t * 4.0 + 1e-9).floor() as i64;
            if tick != last_tick {
                last_tick = tick;
                command = vl.command_for(ground(t).extend(0.0)).truncate();
            }
            applied += (command - applied) * (1.0 - (-T / tau).exp());
            if t > 20.0 {
                worst_tracking = worst_tracking.max((applied + w - ground(t)).length());
            }
        }
        (vl, worst_tracking)
    }

    #[test]
    fn a_steady_wind_is_found_and_cancelled() {
        let w = DVec2::new(-3.0, 1.0);
        let (vl, tracking) = fly(w, 0.3, 60.0, |_| DVec2::new(5.0, 0.0));
        assert!((vl.wind() - w).length() < 0.01, "{:?}", vl.wind());
        assert!(tracking < 0.05, "ground velocity off by {tracking} m/s");
    }

    #[test]
    fn with_a_lag_and_no_wind_turning_builds_only_a_small_false_wind() {
        // Round a circle at 5 m/s, a full turn every 60 s, with a 0.5 s lag.
        let (vl, _) = fly(DVec2::ZERO, 0.5, 120.0, |t| {
            let a = t * std::f64::consts::TAU / 60.0;
            DVec2::new(a.cos(), a.sin()) * 5.0
        });
        assert!(vl.wind().length() < 0.25, "{:?}", vl.wind());
    }

    #[test]
    fn the_estimate_is_bounded_and_the_ground_holds_it() {
        let mut vl = VelocityLoop::default();
        for k in 0..200 {
            vl.observe(k as f64 * T, DVec3::new(40.0, 0.0, 0.0), true, 5.0);
        }
        assert!((vl.wind().length() - 5.0).abs() < 1e-9);
        let before = vl.wind();
        for k in 200..400 {
            vl.observe(k as f64 * T, DVec3::ZERO, false, 5.0);
        }
        assert_eq!(vl.wind(), before);
        vl.observe(f64::NAN, DVec3::ZERO, true, 5.0);
        vl.observe(41.0, DVec3::splat(f64::NAN), true, 5.0);
        assert_eq!(vl.wind(), before);
    }

    #[test]
    fn the_command_is_the_ground_velocity_less_the_wind() {
        let mut vl = VelocityLoop {
            wind: DVec2::new(2.0, -1.0),
            ..Default::default()
        };
        let air = vl.command_for(DVec3::new(5.0, 0.0, 1.5));
        assert_eq!(air, DVec3::new(3.0, 1.0, 1.5));
        assert_eq!(vl.intended_ground(0.7), DVec3::new(5.0, 0.0, 0.7));
    }
}
