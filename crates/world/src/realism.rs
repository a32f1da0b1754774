//! Optional realism of the plant: actuator response (lag, acceleration limit), gusts and GPS noise.
//!
//! Everything here is off in [`crate::PlantConfig::default`], which is the paper's model exactly.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Stream offsets so that each UAV's gusts and GPS noise are independent streams of one seed.
/// A stream depends only on (seed, id), so adding or removing a UAV never changes another's noise.
const GUST_STREAM: u64 = 0;
const GPS_STREAM: u64 = 1 << 32;

/// Standard normal samples from a seeded ChaCha8 stream (Box–Muller, both outputs used).
#[derive(Debug, Clone)]
pub(crate) struct Gauss {
    rng: ChaCha8Rng,
    spare: Option<f64>,
}

impl Gauss {
    fn new(seed: u64, stream: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        Self { rng, spare: None }
    }

    /// Stream of gust noise for one UAV.
    pub(crate) fn gust(seed: u64, id: u32) -> Self {
        Self::new(seed, GUST_STREAM | u64::from(id))
    }

    /// Stream of GPS noise for one UAV.
    pub(crate) fn gps(seed: u64, id: u32) -> Self {
        Self::new(seed, GPS_STREAM | u64::from(id))
    }

    /// One N(0, 1) sample.
    pub(crate) fn sample(&mut self) -> f64 {
        if let Some(s) = self.spare.take() {
            return s;
        }
        // 1 - u is in (0, 1], so ln never sees 0.
        let u1: f64 = 1.0 - self.rng.random::<f64>();
        let u2: f64 = self.rng.random::<f64>();
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }

    /// Three independent N(0, sigma^2) samples.
    pub(crate) fn vec3(&mut self, sigma: f64) -> [f64; 3] {
        [
            sigma * self.sample(),
            sigma * self.sample(),
            sigma * self.sample(),
        ]
    }
}

/// How the applied velocity follows the command: first-order lag, then an acceleration limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Actuator {
    /// Fraction of the remaining error closed per step (1 = no lag).
    lag_gain: f64,
    /// Largest change of the applied velocity per step (norm, m/s), if limited.
    max_dv: Option<f64>,
}

impl Actuator {
    pub(crate) fn new(period_s: f64, lag_tau_s: Option<f64>, accel_limit: Option<f64>) -> Self {
        // Exact discretisation of dv/dt = (u - v) / tau over one step of constant u.
        let lag_gain = lag_tau_s.map_or(1.0, |tau| 1.0 - (-period_s / tau).exp());
        Self {
            lag_gain,
            max_dv: accel_limit.map(|a| a * period_s),
        }
    }

    /// The velocity applied over the next step, given the one applied over the last step.
    pub(crate) fn next(&self, applied: [f64; 3], command: [f64; 3]) -> [f64; 3] {
        // Without lag the target is the command itself (not applied + (u - applied), which
        // can differ in the last bit), so the paper's model stays exact.
        let target = if self.lag_gain < 1.0 {
            std::array::from_fn(|i| applied[i] + (command[i] - applied[i]) * self.lag_gain)
        } else {
            command
        };
        let Some(max_dv) = self.max_dv else {
            return target;
        };
        let dv: [f64; 3] = std::array::from_fn(|i| target[i] - applied[i]);
        let n = norm(dv);
        if n <= max_dv {
            return target;
        }
        let k = max_dv / n;
        std::array::from_fn(|i| applied[i] + dv[i] * k)
    }
}

/// Horizontal gusts: a first-order Gauss–Markov process per UAV with stationary sigma.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GustModel {
    sigma: f64,
    /// Correlation kept from one step to the next.
    a: f64,
    /// Innovation scale that keeps the stationary deviation at sigma.
    b: f64,
}

impl GustModel {
    pub(crate) fn new(period_s: f64, sigma: f64, time_constant_s: f64) -> Self {
        let a = if time_constant_s > 0.0 {
            (-period_s / time_constant_s).exp()
        } else {
            0.0
        };
        Self {
            sigma,
            a,
            b: sigma * (1.0 - a * a).sqrt(),
        }
    }

    pub(crate) fn enabled(&self) -> bool {
        self.sigma > 0.0
    }

    /// A first gust value, drawn from the stationary distribution.
    pub(crate) fn initial(&self, rng: &mut Gauss) -> [f64; 2] {
        if !self.enabled() {
            return [0.0; 2];
        }
        [self.sigma * rng.sample(), self.sigma * rng.sample()]
    }

    pub(crate) fn next(&self, gust: [f64; 2], rng: &mut Gauss) -> [f64; 2] {
        if !self.enabled() {
            return [0.0; 2];
        }
        [
            self.a * gust[0] + self.b * rng.sample(),
            self.a * gust[1] + self.b * rng.sample(),
        ]
    }
}

pub(crate) fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_has_unit_variance_and_zero_mean() {
        let mut g = Gauss::gps(7, 1);
        let n = 20_000;
        let xs: Vec<f64> = (0..n).map(|_| g.sample()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        // 5 standard errors: fixed seed, so this is deterministic; the margin documents intent.
        assert!(mean.abs() < 5.0 / (n as f64).sqrt(), "mean {mean}");
        assert!((var - 1.0).abs() < 0.05, "var {var}");
    }

    #[test]
    fn streams_differ_per_id_and_kind() {
        let a = Gauss::gps(1, 5).sample();
        let b = Gauss::gps(1, 6).sample();
        let c = Gauss::gust(1, 5).sample();
        assert_ne!(a, b);
        assert_ne!(a, c);
        assert_eq!(a, Gauss::gps(1, 5).sample());
    }

    #[test]
    fn lag_gain_is_exact_discretisation() {
        let act = Actuator::new(0.1, Some(1.0), None);
        let v = act.next([0.0; 3], [1.0, 0.0, 0.0]);
        assert!((v[0] - (1.0 - (-0.1f64).exp())).abs() < 1e-15);
    }

    #[test]
    fn gust_stationary_sigma() {
        let m = GustModel::new(0.1, 2.0, 3.0);
        let mut rng = Gauss::gust(3, 9);
        let mut g = m.initial(&mut rng);
        let mut sum_sq = 0.0;
        let n = 50_000;
        for _ in 0..n {
            g = m.next(g, &mut rng);
            sum_sq += g[0] * g[0];
        }
        let sigma = (sum_sq / n as f64).sqrt();
        // Correlated samples: the effective sample count is ~n / 60, so allow 20 %.
        assert!((sigma - 2.0).abs() < 0.4, "sigma {sigma}");
    }
}
