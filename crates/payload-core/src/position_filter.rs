//! The position the payload flies by: GPS fixes blended with the measured velocity.
//!
//! A GPS fix is noisy (metres), the velocity the autopilot reports is not (it comes from the
//! same filter on the real autopilot, from the true motion in the plant). Flying by the raw fix
//! put that noise into every decision and every heartbeat: the altitude loop chased it (so a
//! swarm with σ = 2 m never had every UAV "at altitude" at once and never started its mission),
//! landings touched down off the pad and neighbours' positions jumped. This complementary
//! filter predicts the position with the velocity and pulls it towards each fix by
//! [`FIX_GAIN`]: the noise of the estimate is `sqrt(k / (2 − k))` ≈ 0.23 of the fix's, and with
//! an exact fix the estimate stays within a few centimetres (the reported velocity lags the
//! position by one sample, so a change of velocity shows up as a small, decaying offset).

use glam::DVec3;
use proto::plant_to_uav::StateSample;

/// Share of the difference between fix and prediction taken at each sample.
pub const FIX_GAIN: f64 = 0.1;
/// A gap longer than this (s), or a fix this far (m) from the prediction, restarts the filter
/// from the fix: a stalled plant or a jump in the simulation is not noise to average out.
const MAX_GAP_S: f64 = 1.0;
const MAX_JUMP_M: f64 = 50.0;

/// The filter's state.
#[derive(Clone, Debug, Default)]
pub struct PositionFilter {
    last: Option<(f64, DVec3)>,
}

impl PositionFilter {
    /// The sample with its position replaced by the filtered estimate.
    pub fn filter(&mut self, sample: StateSample) -> StateSample {
        let fix = DVec3::from(sample.position);
        let velocity = DVec3::from(sample.velocity);
        if !fix.is_finite() || !sample.t_s.is_finite() {
            return sample;
        }
        let estimate = match self.last {
            Some((t, previous)) if velocity.is_finite() => {
                let dt = sample.t_s - t;
                let predicted = previous + velocity * dt;
                let fresh = dt > 0.0 && dt <= MAX_GAP_S;
                if fresh && predicted.distance(fix) <= MAX_JUMP_M {
                    predicted + (fix - predicted) * FIX_GAIN
                } else {
                    fix
                }
            }
            _ => fix,
        };
        self.last = Some((sample.t_s, estimate));
        StateSample {
            position: estimate.to_array(),
            ..sample
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic noise in [-a, a] (uniform, σ = a / √3), from a SplitMix64 hash of `k`.
    fn noise(k: u64, a: f64) -> f64 {
        let mut x = k.wrapping_add(0x9E37_79B9_7F4A_7C15);
        x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        x ^= x >> 31;
        ((x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * a
    }

    fn sample(t_s: f64, position: DVec3, velocity: DVec3) -> StateSample {
        StateSample {
            t_s,
            position: position.to_array(),
            velocity: velocity.to_array(),
        }
    }

    #[test]
    fn the_noise_of_the_fixes_shrinks_about_four_fold() {
        let mut f = PositionFilter::default();
        let v = DVec3::new(5.0, -1.0, 0.0);
        let (mut raw, mut filtered) = (0.0, 0.0);
        let n = 3000;
        for k in 0..n {
            let t = k as f64 * 0.1;
            let truth = v * t;
            let err = DVec3::new(
                noise(3 * k, 3.0),
                noise(3 * k + 1, 3.0),
                noise(3 * k + 2, 3.0),
            );
            let out = f.filter(sample(t, truth + err, v));
            if k > 100 {
                raw += err.length_squared();
                filtered += (DVec3::from(out.position) - truth).length_squared();
            }
        }
        let ratio = (filtered / raw).sqrt();
        assert!(ratio < 0.3, "{ratio}");
    }

    #[test]
    fn exact_fixes_stay_exact_at_constant_velocity_and_close_while_turning() {
        let mut f = PositionFilter::default();
        let v0 = DVec3::new(5.0, 0.0, 0.0);
        // Positions p[k - 2], p[k - 1], p[k]: the plant reports (p[k-1] - p[k-2]) / T with p[k]
        // (its velocity lags the position by one step).
        let (mut older, mut old, mut p) = (-v0 * 0.2, -v0 * 0.1, DVec3::ZERO);
        let mut worst: f64 = 0.0;
        for k in 0..600 {
            let t = k as f64 * 0.1;
            let out = f.filter(sample(t, p, (old - older) / 0.1));
            worst = worst.max((DVec3::from(out.position) - p).length());
            if k == 299 {
                assert!(worst < 1e-9, "{worst}");
            }
            let v = if k >= 300 {
                DVec3::new((t * 0.2).cos(), (t * 0.2).sin(), 0.0) * 5.0
            } else {
                v0
            };
            (older, old, p) = (old, p, p + v * 0.1);
        }
        assert!(worst < 0.5, "{worst}");
    }

    #[test]
    fn a_jump_or_a_gap_restarts_from_the_fix() {
        let mut f = PositionFilter::default();
        f.filter(sample(0.0, DVec3::ZERO, DVec3::ZERO));
        let jumped = f.filter(sample(0.1, DVec3::new(500.0, 0.0, 0.0), DVec3::ZERO));
        assert_eq!(jumped.position, [500.0, 0.0, 0.0]);
        let later = f.filter(sample(5.0, DVec3::new(0.0, 9.0, 0.0), DVec3::ZERO));
        assert_eq!(later.position, [0.0, 9.0, 0.0]);
        let bad = f.filter(sample(5.1, DVec3::splat(f64::NAN), DVec3::ZERO));
        assert!(bad.position[0].is_nan());
    }
}
