//! Tuning parameters of the avoidance and their validation.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Which apex the cone of a moving neighbour gets (section 3.3.1 and its reciprocal variants).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Variant {
    /// Classic velocity obstacle of the paper: the cone is translated by `v_B`, so the own UAV
    /// takes the whole avoidance effort.
    #[default]
    Vo,
    /// Reciprocal velocity obstacle: the cone is translated by `(v_A + v_B) / 2`, each of two
    /// equal-priority UAVs takes half of the effort.
    Rvo,
    /// Not this crate's method: ORCA (optimal reciprocal collision avoidance, van den Berg et
    /// al. 2011), which the payload core runs instead of [`crate::decide`] so that users can
    /// compare the two on the same radio, plant and judge. Handed to [`crate::decide`] anyway,
    /// it builds reciprocal cones, as [`Variant::Rvo`].
    Orca,
}

/// Parameters of one decision. `Default` gives the paper's values (section 4, Case 4 and §5) and
/// the margins measured in this crate's flight tests.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// The safe width `R` by which static obstacles are expanded (Figure 11; 15 m in the
    /// paper, the same as its UAV-to-UAV safe distance). Between two UAVs the safe distance is
    /// `r_A + r_B` from their radii ([`crate::Agent::radius_m`], [`crate::Neighbour::radius_m`]);
    /// half of this value each gives the paper's setting.
    pub safe_distance_m: f64,
    /// Planning margin added to the safe distance inside every cone and to `R` for obstacles, so
    /// that discretisation (a command holds for one period) and extrapolation errors do not eat
    /// into the safe distance.
    pub margin_m: f64,
    /// `V_M`: the largest horizontal speed commanded.
    pub max_speed_mps: f64,
    /// Bounds the reachable set over one command period: a command differs from the current
    /// horizontal velocity by at most `max_accel_mps2 * command_period_s`. `f64::INFINITY` means
    /// unlimited.
    pub max_accel_mps2: f64,
    /// Time between two commands (0.25 s at 4 Hz).
    pub command_period_s: f64,
    /// `rang1`: horizontal range within which neighbours are considered (Step 1).
    pub max_range_m: f64,
    /// `rang2`: height difference within which two UAVs count as a pair (Step 1; the judge's
    /// vertical gate). The avoidance considers neighbours up to this plus `margin_m`
    /// ([`Params::height_gate_m`]).
    pub max_height_diff_m: f64,
    /// `τ` of section 3.3.2: a velocity towards a static obstacle is allowed when it takes longer
    /// than this to reach the expanded obstacle, so that a UAV can approach a target close to an
    /// obstacle slowly. Applied to circles and polygon pieces alike; `f64::INFINITY` gives the
    /// untruncated cone.
    pub obstacle_tau_s: f64,
    /// Step 4: static obstacles whose expanded boundary is farther than this are ignored.
    pub obstacle_range_m: f64,
    /// Apex of the neighbour cones.
    pub variant: Variant,
    /// COLREGS restriction of the candidates to the regions S2 and S3 (Figures 7 and 8).
    pub pass_on_right: bool,
    /// Step 2: the speed at which a UAV closer than `safe_distance_m` must move apart from the
    /// intruder (relative to the cone apex), until the safe distance is restored.
    pub separation_speed_mps: f64,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            safe_distance_m: 15.0,
            margin_m: 3.0,
            max_speed_mps: 5.0,
            max_accel_mps2: 2.0,
            command_period_s: 0.25,
            max_range_m: 75.0,
            max_height_diff_m: 10.0,
            obstacle_tau_s: 5.0,
            obstacle_range_m: 100.0,
            variant: Variant::Vo,
            pass_on_right: true,
            separation_speed_mps: 1.0,
        }
    }
}

/// Why [`Params::validated`] rejected a parameter set.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ParamsError {
    /// The field is NaN, or infinite where only a finite value makes sense.
    #[error("parameter `{field}` must be a finite number, got {value}")]
    NotFinite {
        /// Name of the field in [`Params`].
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The field must be strictly positive.
    #[error("parameter `{field}` must be greater than zero, got {value}")]
    NotPositive {
        /// Name of the field in [`Params`].
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The field must not be negative.
    #[error("parameter `{field}` must not be negative, got {value}")]
    Negative {
        /// Name of the field in [`Params`].
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// Separating faster than the UAV can fly is impossible.
    #[error("separation_speed_mps ({separation}) exceeds max_speed_mps ({max})")]
    SeparationAboveMaxSpeed {
        /// `separation_speed_mps`.
        separation: f64,
        /// `max_speed_mps`.
        max: f64,
    },
}

fn positive(field: &'static str, value: f64, allow_inf: bool) -> Result<(), ParamsError> {
    if value.is_nan() || (!allow_inf && value.is_infinite()) {
        return Err(ParamsError::NotFinite { field, value });
    }
    if value <= 0.0 {
        return Err(ParamsError::NotPositive { field, value });
    }
    Ok(())
}

fn non_negative(field: &'static str, value: f64) -> Result<(), ParamsError> {
    if !value.is_finite() {
        return Err(ParamsError::NotFinite { field, value });
    }
    if value < 0.0 {
        return Err(ParamsError::Negative { field, value });
    }
    Ok(())
}

impl Params {
    /// Checks every field: finite (only `max_accel_mps2` and `obstacle_tau_s` may be
    /// `+∞`), periods, speeds, distances and ranges positive, margins not negative.
    pub fn validated(self) -> Result<Self, ParamsError> {
        positive("safe_distance_m", self.safe_distance_m, false)?;
        non_negative("margin_m", self.margin_m)?;
        positive("max_speed_mps", self.max_speed_mps, false)?;
        positive("max_accel_mps2", self.max_accel_mps2, true)?;
        positive("command_period_s", self.command_period_s, false)?;
        positive("max_range_m", self.max_range_m, false)?;
        non_negative("max_height_diff_m", self.max_height_diff_m)?;
        positive("obstacle_tau_s", self.obstacle_tau_s, true)?;
        non_negative("obstacle_range_m", self.obstacle_range_m)?;
        non_negative("separation_speed_mps", self.separation_speed_mps)?;
        if self.separation_speed_mps > self.max_speed_mps {
            return Err(ParamsError::SeparationAboveMaxSpeed {
                separation: self.separation_speed_mps,
                max: self.max_speed_mps,
            });
        }
        Ok(self)
    }

    /// The height difference within which a neighbour is considered: `max_height_diff_m`
    /// (rang2, the judge's vertical gate) plus `margin_m`, so that the error of a neighbour's
    /// estimated height does not drop a pair the judge counts.
    pub fn height_gate_m(&self) -> f64 {
        let d = Params::default();
        nonneg(self.max_height_diff_m, d.max_height_diff_m) + nonneg(self.margin_m, d.margin_m)
    }

    /// The parameters `decide` actually uses: every invalid field is replaced by its default,
    /// so that `decide` stays total even when handed unvalidated parameters.
    pub(crate) fn resolve(&self) -> Resolved {
        let d = Params::default();
        let pos = |v: f64, dv: f64, inf: bool| {
            if v > 0.0 && (v.is_finite() || (inf && v == f64::INFINITY)) {
                v
            } else {
                dv
            }
        };
        let vmax = pos(self.max_speed_mps, d.max_speed_mps, false);
        let accel = pos(self.max_accel_mps2, d.max_accel_mps2, true);
        let period = pos(self.command_period_s, d.command_period_s, false);
        let range = pos(self.max_range_m, d.max_range_m, false);
        Resolved {
            margin: nonneg(self.margin_m, d.margin_m),
            vmax,
            dv: accel * period,
            period,
            range_sq: range * range,
            height: self.height_gate_m(),
            variant: self.variant,
            side_rule: self.pass_on_right,
            separation: nonneg(self.separation_speed_mps, d.separation_speed_mps).min(vmax),
            tau: pos(self.obstacle_tau_s, d.obstacle_tau_s, true),
            obstacle_range: nonneg(self.obstacle_range_m, d.obstacle_range_m),
        }
    }
}

/// `v` if it is a usable non-negative value, else the default `dv`.
fn nonneg(v: f64, dv: f64) -> f64 {
    if v.is_finite() && v >= 0.0 { v } else { dv }
}

/// Sanitised parameters used inside one decision.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Resolved {
    pub margin: f64,
    pub vmax: f64,
    /// Largest velocity change in one command period (may be infinite).
    pub dv: f64,
    /// The command period (s).
    pub period: f64,
    pub range_sq: f64,
    /// [`Params::height_gate_m`].
    pub height: f64,
    pub variant: Variant,
    pub side_rule: bool,
    pub separation: f64,
    pub tau: f64,
    pub obstacle_range: f64,
}
