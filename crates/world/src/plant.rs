//! The plant: the paper's discrete motion model (eq. 9–14) for every UAV, stepped in sim time.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::error::{AddUavError, CommandError, PlantConfigError};
use crate::realism::{Actuator, Gauss, GustModel};

/// Settings of the plant. [`Default`] is the paper's model: T = 0.1 s and every realism option off.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlantConfig {
    /// Sampling time T of eq. 9–14 (s).
    pub sample_period_s: f64,
    /// Largest change of the applied velocity, as a vector norm (m/s²). `None`: unlimited.
    pub accel_limit_mps2: Option<f64>,
    /// Time constant of a first-order lag between command and applied velocity (s). `None`: no lag.
    pub lag_time_constant_s: Option<f64>,
    /// Constant wind added to the applied velocity of airborne UAVs (m/s, ENU).
    pub wind_mps: [f64; 3],
    /// Stationary standard deviation of horizontal gusts, per axis (m/s). 0: no gusts.
    pub gust_sigma_mps: f64,
    /// Correlation time of the gusts (s); 0 makes each step's gust independent.
    pub gust_time_constant_s: f64,
    /// Standard deviation of Gaussian noise on the reported position, per axis (m). 0: exact.
    pub gps_noise_sigma_m: f64,
    /// Seed of every random stream of the plant.
    pub seed: u64,
}

impl Default for PlantConfig {
    fn default() -> Self {
        Self {
            sample_period_s: 0.1,
            accel_limit_mps2: None,
            lag_time_constant_s: None,
            wind_mps: [0.0; 3],
            gust_sigma_mps: 0.0,
            gust_time_constant_s: 3.0,
            gps_noise_sigma_m: 0.0,
            seed: 0,
        }
    }
}

impl PlantConfig {
    /// Checks every field; [`Plant::new`] calls this.
    pub fn validate(&self) -> Result<(), PlantConfigError> {
        let t = self.sample_period_s;
        if !(t.is_finite() && t > 0.0) {
            return Err(PlantConfigError::SamplePeriod(t));
        }
        if let Some(a) = self.accel_limit_mps2
            && !(a.is_finite() && a > 0.0)
        {
            return Err(PlantConfigError::AccelLimit(a));
        }
        if let Some(tau) = self.lag_time_constant_s
            && !(tau.is_finite() && tau > 0.0)
        {
            return Err(PlantConfigError::LagTimeConstant(tau));
        }
        if !self.wind_mps.iter().all(|w| w.is_finite()) {
            return Err(PlantConfigError::Wind(self.wind_mps));
        }
        let non_negative = |x: f64| x.is_finite() && x >= 0.0;
        if !non_negative(self.gust_sigma_mps) {
            return Err(PlantConfigError::GustSigma(self.gust_sigma_mps));
        }
        if !non_negative(self.gust_time_constant_s) {
            return Err(PlantConfigError::GustTimeConstant(
                self.gust_time_constant_s,
            ));
        }
        if !non_negative(self.gps_noise_sigma_m) {
            return Err(PlantConfigError::GpsNoiseSigma(self.gps_noise_sigma_m));
        }
        Ok(())
    }
}

/// Position and velocity of one UAV (ENU, m and m/s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct UavState {
    /// x east, y north, z up (m); z is never below 0.
    pub position: [f64; 3],
    /// Velocity by eq. 12–14: the displacement of the previous step over T (m/s).
    pub velocity: [f64; 3],
}

#[derive(Debug, Clone)]
struct Uav {
    /// x(k).
    pos: [f64; 3],
    /// x(k-1).
    prev_pos: [f64; 3],
    /// v(k).
    vel: [f64; 3],
    /// The latest accepted command u, held until the next one.
    command: [f64; 3],
    /// Velocity applied over the last step (equals the command when realism is off).
    applied: [f64; 3],
    gust: [f64; 2],
    gust_rng: Gauss,
    gps_rng: Gauss,
    /// GPS error of the current step's fix.
    gps_err: [f64; 3],
}

/// Every UAV's motion, stepped by one sample period at a time.
///
/// UAVs are kept by id in ascending order, so stepping and iteration are deterministic.
#[derive(Debug, Clone)]
pub struct Plant {
    config: PlantConfig,
    actuator: Actuator,
    gusts: GustModel,
    uavs: BTreeMap<u32, Uav>,
    step: u64,
}

impl Plant {
    /// A plant with no UAVs at t = 0.
    pub fn new(config: PlantConfig) -> Result<Self, PlantConfigError> {
        config.validate()?;
        let t = config.sample_period_s;
        Ok(Self {
            actuator: Actuator::new(t, config.lag_time_constant_s, config.accel_limit_mps2),
            gusts: GustModel::new(t, config.gust_sigma_mps, config.gust_time_constant_s),
            config,
            uavs: BTreeMap::new(),
            step: 0,
        })
    }

    /// The configuration the plant runs with.
    pub fn config(&self) -> &PlantConfig {
        &self.config
    }

    /// Adds a UAV at rest at `position` (z below 0 is clamped to the ground), with a zero command.
    pub fn add_uav(&mut self, id: u32, position: [f64; 3]) -> Result<(), AddUavError> {
        if self.uavs.contains_key(&id) {
            return Err(AddUavError::DuplicateId(id));
        }
        if !position.iter().all(|p| p.is_finite()) {
            return Err(AddUavError::NonFinitePosition { id, position });
        }
        let pos = [position[0], position[1], position[2].max(0.0)];
        let mut gust_rng = Gauss::gust(self.config.seed, id);
        let mut gps_rng = Gauss::gps(self.config.seed, id);
        let gust = self.gusts.initial(&mut gust_rng);
        let gps_err = self.gps_fix(&mut gps_rng);
        self.uavs.insert(
            id,
            Uav {
                pos,
                prev_pos: pos,
                vel: [0.0; 3],
                command: [0.0; 3],
                applied: [0.0; 3],
                gust,
                gust_rng,
                gps_rng,
                gps_err,
            },
        );
        Ok(())
    }

    /// Removes a UAV; unknown ids are ignored.
    pub fn remove_uav(&mut self, id: u32) {
        self.uavs.remove(&id);
    }

    /// Sets the velocity command u that the UAV holds from the next step on.
    ///
    /// A non-finite command is refused and the previous command stays in force.
    pub fn set_command(&mut self, id: u32, velocity: [f64; 3]) -> Result<(), CommandError> {
        let uav = self.uavs.get_mut(&id).ok_or(CommandError::UnknownUav(id))?;
        if !velocity.iter().all(|v| v.is_finite()) {
            return Err(CommandError::NonFiniteCommand { id, velocity });
        }
        uav.command = velocity;
        Ok(())
    }

    /// The command a UAV holds, if it is in the plant.
    pub fn command(&self, id: u32) -> Option<[f64; 3]> {
        self.uavs.get(&id).map(|u| u.command)
    }

    /// Advances every UAV by one sample period (eq. 9–14) and sim time by T.
    pub fn step(&mut self) {
        let t = self.config.sample_period_s;
        let wind = self.config.wind_mps;
        let disturbed = wind.iter().any(|w| *w != 0.0) || self.gusts.enabled();
        let gps_sigma = self.config.gps_noise_sigma_m;
        for uav in self.uavs.values_mut() {
            let mut applied = self.actuator.next(uav.applied, uav.command);
            // Wind moves a UAV only in the air: a landed one stays on its launch point.
            let airborne = uav.pos[2] > 0.0 || applied[2] > 0.0;
            let mut drift = [0.0; 3];
            if disturbed && airborne {
                drift = [wind[0] + uav.gust[0], wind[1] + uav.gust[1], wind[2]];
            }
            let mut next = [0.0; 3];
            let mut vel = [0.0; 3];
            for i in 0..3 {
                // Eq. 9–11; drift is exactly 0.0 when off, so the paper's sum is unchanged.
                next[i] = uav.pos[i] + t * (applied[i] + drift[i]);
                // Eq. 12–14: the velocity lags the position by one step.
                vel[i] = (uav.pos[i] - uav.prev_pos[i]) / t;
            }
            if next[2] <= 0.0 {
                next[2] = 0.0;
                vel[2] = vel[2].max(0.0);
                // Pressing into the ground builds no downward velocity to unwind at take-off.
                applied[2] = applied[2].max(0.0);
            }
            uav.prev_pos = uav.pos;
            uav.pos = next;
            uav.vel = vel;
            uav.applied = applied;
            uav.gust = self.gusts.next(uav.gust, &mut uav.gust_rng);
            if gps_sigma > 0.0 {
                uav.gps_err = uav.gps_rng.vec3(gps_sigma);
            }
        }
        self.step += 1;
    }

    /// Sim time k·T (s), computed from the step count so it never drifts.
    pub fn t_s(&self) -> f64 {
        self.step as f64 * self.config.sample_period_s
    }

    /// Number of steps taken, k.
    pub fn step_index(&self) -> u64 {
        self.step
    }

    /// The exact state of a UAV.
    pub fn true_state(&self, id: u32) -> Option<UavState> {
        self.uavs.get(&id).map(|u| UavState {
            position: u.pos,
            velocity: u.vel,
        })
    }

    /// The state as the UAV's GPS reports it: position plus this step's noise, exact velocity.
    ///
    /// The noise is drawn once per step, so repeated calls within a step agree and the
    /// sequence does not depend on how often a driver asks. The reported z is not clamped:
    /// a GPS can read below ground.
    pub fn reported_state(&self, id: u32) -> Option<UavState> {
        self.uavs.get(&id).map(|u| UavState {
            position: [
                u.pos[0] + u.gps_err[0],
                u.pos[1] + u.gps_err[1],
                u.pos[2] + u.gps_err[2],
            ],
            velocity: u.vel,
        })
    }

    /// Ids of the UAVs in the plant, ascending.
    pub fn ids(&self) -> impl Iterator<Item = u32> + '_ {
        self.uavs.keys().copied()
    }

    /// Whether a UAV with this id is in the plant.
    pub fn contains(&self, id: u32) -> bool {
        self.uavs.contains_key(&id)
    }

    /// Number of UAVs in the plant.
    pub fn len(&self) -> usize {
        self.uavs.len()
    }

    /// Whether the plant has no UAVs.
    pub fn is_empty(&self) -> bool {
        self.uavs.is_empty()
    }

    fn gps_fix(&self, rng: &mut Gauss) -> [f64; 3] {
        if self.config.gps_noise_sigma_m > 0.0 {
            rng.vec3(self.config.gps_noise_sigma_m)
        } else {
            [0.0; 3]
        }
    }
}
