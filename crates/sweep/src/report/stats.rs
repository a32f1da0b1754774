//! 95 % intervals: Wilson score for proportions, exact Poisson (Garwood) for counts per exposure.

use serde::{Deserialize, Serialize};

/// The two-sided 95 % normal quantile z₀.₉₇₅.
pub const Z95: f64 = 1.959_963_984_540_054;

/// The Wilson score interval (95 %) of `k` successes in `n` trials; `None` when `n` is 0.
///
/// Unlike the normal (Wald) interval it stays inside [0, 1] and is not degenerate at 0/n or n/n:
/// 0/10 gives [0, 0.2775], 10/10 gives [0.7225, 1].
pub fn wilson(k: u64, n: u64) -> Option<(f64, f64)> {
    if n == 0 {
        return None;
    }
    let k = k.min(n);
    let (kf, nf) = (k as f64, n as f64);
    let p = kf / nf;
    let z2 = Z95 * Z95;
    let denom = 1.0 + z2 / nf;
    let centre = (p + z2 / (2.0 * nf)) / denom;
    let half = Z95 * (p * (1.0 - p) / nf + z2 / (4.0 * nf * nf)).sqrt() / denom;
    let lo = if k == 0 {
        0.0
    } else {
        (centre - half).max(0.0)
    };
    let hi = if k == n {
        1.0
    } else {
        (centre + half).min(1.0)
    };
    Some((lo, hi))
}

/// A proportion: `count` of `total` runs, with its Wilson 95 % interval.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rate {
    /// Runs that have the property.
    pub count: u64,
    /// Runs considered.
    pub total: u64,
    /// `count / total`; `None` when `total` is 0.
    pub rate: Option<f64>,
    /// Wilson score 95 % interval `[low, high]`; `None` when `total` is 0.
    pub ci95: Option<(f64, f64)>,
}

impl Rate {
    /// `count` of `total`, with its interval.
    pub fn new(count: u64, total: u64) -> Self {
        Self {
            count,
            total,
            rate: (total > 0).then(|| count.min(total) as f64 / total as f64),
            ci95: wilson(count, total),
        }
    }

    /// `"12.5 % [8.1, 18.7] (25/200)"`, or `"n/a (0/0)"`.
    pub fn display(&self) -> String {
        match (self.rate, self.ci95) {
            (Some(r), Some((lo, hi))) => format!(
                "{:.1} % [{:.1}, {:.1}] ({}/{})",
                100.0 * r,
                100.0 * lo,
                100.0 * hi,
                self.count,
                self.total
            ),
            _ => format!("n/a ({}/{})", self.count, self.total),
        }
    }
}

/// How an [`Intensity`] interval was computed.
pub const POISSON_EXACT: &str = "poisson_exact_garwood";
/// Above [`EXACT_MAX_COUNT`] events: the normal approximation `(x ± z·√x) / exposure`.
pub const POISSON_NORMAL: &str = "poisson_normal_approx";
/// Counts up to this use the exact interval; above it the normal approximation is exact enough.
pub const EXACT_MAX_COUNT: u64 = 100_000;

/// A count of events per unit of exposure (per run, per UAV-hour) with a 95 % interval that
/// assumes the events are Poisson (independent). Violations cluster within runs, so the real
/// uncertainty is larger: read it as a lower bound of the spread.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Intensity {
    /// Events counted.
    pub count: u64,
    /// Exposure: runs, or UAV-hours.
    pub exposure: f64,
    /// `count / exposure`; `None` when the exposure is 0 (or not finite).
    pub rate: Option<f64>,
    /// 95 % interval of the rate; `None` when the exposure is 0.
    pub ci95: Option<(f64, f64)>,
    /// [`POISSON_EXACT`] or [`POISSON_NORMAL`].
    pub method: String,
}

impl Intensity {
    /// `count` events over `exposure`.
    pub fn new(count: u64, exposure: f64) -> Self {
        let usable = exposure.is_finite() && exposure > 0.0;
        let (lo, hi, method) = poisson_ci(count);
        Self {
            count,
            exposure: if exposure.is_finite() { exposure } else { 0.0 },
            rate: usable.then(|| count as f64 / exposure),
            ci95: usable.then(|| (lo / exposure, hi / exposure)),
            method: method.to_string(),
        }
    }

    /// `"0.350 [0.270, 0.446]"` (rate per unit of exposure), or `"n/a"`.
    pub fn display(&self) -> String {
        match (self.rate, self.ci95) {
            (Some(r), Some((lo, hi))) => format!("{r:.3} [{lo:.3}, {hi:.3}]"),
            _ => "n/a".to_string(),
        }
    }
}

/// The 95 % interval of a Poisson mean given `x` observed events, and the method used.
pub fn poisson_ci(x: u64) -> (f64, f64, &'static str) {
    if x > EXACT_MAX_COUNT {
        let xf = x as f64;
        let h = Z95 * xf.sqrt();
        return ((xf - h).max(0.0), xf + h, POISSON_NORMAL);
    }
    let alpha = 1.0 - 0.95;
    let xf = x as f64;
    // Lower: P(X >= x | mu) = alpha/2, i.e. the regularized lower gamma P(x, mu) = alpha/2.
    let lo = if x == 0 {
        0.0
    } else {
        solve_increasing(|mu| gamma_p(xf, mu), alpha / 2.0, xf)
    };
    // Upper: P(X <= x | mu) = alpha/2, i.e. P(x + 1, mu) = 1 - alpha/2.
    let hi = solve_increasing(|mu| gamma_p(xf + 1.0, mu), 1.0 - alpha / 2.0, xf + 1.0);
    (lo, hi, POISSON_EXACT)
}

/// The `mu >= 0` where the increasing `f` reaches `target`, by bisection (`guess` ~ the answer).
fn solve_increasing(f: impl Fn(f64) -> f64, target: f64, guess: f64) -> f64 {
    let mut lo = 0.0;
    let mut hi = guess.max(1.0) * 2.0 + 10.0;
    while f(hi) < target && hi < 1e12 {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-12 * hi.max(1.0) {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// ln Γ(x) for x > 0 (Lanczos, g = 7, n = 9; ~15 significant digits).
fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection.
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + G + 0.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// The regularized lower incomplete gamma function P(a, x), a > 0 (series or continued fraction).
fn gamma_p(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    let ln_pre = a * x.ln() - x - ln_gamma(a);
    if x < a + 1.0 {
        let mut sum = 1.0 / a;
        let mut term = sum;
        let mut n = a;
        for _ in 0..100_000 {
            n += 1.0;
            term *= x / n;
            sum += term;
            if term.abs() < sum.abs() * 1e-15 {
                break;
            }
        }
        (sum.ln() + ln_pre).exp().clamp(0.0, 1.0)
    } else {
        // Lentz's continued fraction for Q(a, x).
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..100_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let del = d * c;
            h *= del;
            if (del - 1.0).abs() < 1e-15 {
                break;
            }
        }
        (1.0 - (ln_pre.exp() * h)).clamp(0.0, 1.0)
    }
}

/// Equal-width bins over `[lo, hi]`: the bin of `v` (the last bin includes `hi`).
pub(crate) fn bin_of(v: f64, lo: f64, hi: f64, bins: usize) -> usize {
    if bins <= 1 || hi <= lo || !v.is_finite() {
        return 0;
    }
    let i = ((v - lo) / (hi - lo) * bins as f64).floor();
    if i.is_nan() || i < 0.0 {
        0
    } else {
        (i as usize).min(bins - 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn poisson_known_values() {
        let (lo, hi, _) = poisson_ci(0);
        assert_eq!(lo, 0.0);
        assert!((hi - 3.688_879).abs() < 1e-5, "{hi}");
        let (lo, hi, _) = poisson_ci(5);
        assert!((lo - 1.623_486).abs() < 1e-5, "{lo}");
        assert!((hi - 11.668_332).abs() < 1e-5, "{hi}");
        let (lo, hi, _) = poisson_ci(1);
        assert!((lo - 0.025_318).abs() < 1e-5, "{lo}");
        assert!((hi - 5.571_643).abs() < 1e-5, "{hi}");
    }

    #[test]
    fn poisson_large_counts_are_near_normal() {
        let (lo, hi, m) = poisson_ci(10_000);
        assert_eq!(m, POISSON_EXACT);
        assert!(
            (lo - 9804.0).abs() < 2.0 && (hi - 10_197.0).abs() < 3.0,
            "{lo} {hi}"
        );
    }

    #[test]
    fn ln_gamma_factorials() {
        assert!((ln_gamma(5.0) - 24f64.ln()).abs() < 1e-12);
        assert!((ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln()).abs() < 1e-12);
    }
}
