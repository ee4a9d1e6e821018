//! Case-resampling bootstrap: how far a statistic of `n` cases (for example
//! the log-log slope fitted over the swept values of n) moves when the cases
//! are drawn again with replacement.
//!
//! The statistic sees a resample as a list of case indices (repeats allowed),
//! so any estimator over any data can be bootstrapped without copying the
//! data. Resamples on which the statistic is undefined (it returns `None`,
//! e.g. a slope through a single distinct x) are skipped and counted. The
//! interval is the percentile interval: the `(1 - level) / 2` and
//! `(1 + level) / 2` quantiles of the resampled statistic (linear
//! interpolation between order statistics). The generator is ChaCha8 seeded
//! with `seed` and the resamples are drawn in sequence, so the interval
//! depends on nothing but the inputs.
//!
//! With few cases the percentile interval is too narrow (it ignores the
//! small-sample widening of a t interval); callers that judge a claim with it
//! should have at least a few tens of cases.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::stats::quantile;

/// A bootstrap percentile interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// The statistic on the original cases.
    pub estimate: f64,
    pub lo: f64,
    pub hi: f64,
    pub level: f64,
    /// Resamples on which the statistic was defined.
    pub used: usize,
    /// Resamples skipped because the statistic was undefined.
    pub skipped: usize,
}

impl Interval {
    pub fn contains(&self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    pub fn half_width(&self) -> f64 {
        0.5 * (self.hi - self.lo)
    }
}

/// The percentile interval at `level` (in (0, 1)) of `statistic` over
/// `resamples` case resamples of `n_cases` cases. `None` when the statistic
/// is undefined on the original cases or on every resample.
pub fn percentile_interval(
    n_cases: usize,
    statistic: impl Fn(&[usize]) -> Option<f64>,
    resamples: usize,
    level: f64,
    seed: u64,
) -> Option<Interval> {
    assert!(
        level > 0.0 && level < 1.0,
        "level must lie in (0, 1), got {level}"
    );
    let all: Vec<usize> = (0..n_cases).collect();
    let estimate = statistic(&all)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut draws = Vec::with_capacity(resamples);
    let mut idx = vec![0; n_cases];
    for _ in 0..resamples {
        for slot in idx.iter_mut() {
            *slot = rng.random_range(0..n_cases);
        }
        if let Some(s) = statistic(&idx).filter(|s| s.is_finite()) {
            draws.push(s);
        }
    }
    if draws.is_empty() {
        return None;
    }
    draws.sort_by(f64::total_cmp);
    Some(Interval {
        estimate,
        lo: quantile(&draws, 0.5 * (1.0 - level)),
        hi: quantile(&draws, 0.5 * (1.0 + level)),
        level,
        used: draws.len(),
        skipped: resamples - draws.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// Standard normal deviates (Box-Muller).
    fn normals(n: usize, seed: u64) -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                let u1: f64 = rng.random_range(f64::EPSILON..1.0);
                let u2: f64 = rng.random_range(0.0..1.0);
                (-2.0 * u1.ln()).sqrt() * (TAU * u2).cos()
            })
            .collect()
    }

    /// Ordinary least-squares slope of the cases `idx` (test-only; the
    /// stages use their own statistics module).
    fn slope(x: &[f64], y: &[f64], idx: &[usize]) -> Option<f64> {
        let k = idx.len() as f64;
        let mx = idx.iter().map(|&i| x[i]).sum::<f64>() / k;
        let my = idx.iter().map(|&i| y[i]).sum::<f64>() / k;
        let sxx: f64 = idx.iter().map(|&i| (x[i] - mx).powi(2)).sum();
        let sxy: f64 = idx.iter().map(|&i| (x[i] - mx) * (y[i] - my)).sum();
        (sxx > 1e-12).then(|| sxy / sxx)
    }

    /// ln n for 28 log-spaced n in [50, 2000], like the full sweep's fit range.
    fn log_spaced_ln_n() -> Vec<f64> {
        (0..28)
            .map(|k| 50f64.ln() + (2000f64 / 50.0).ln() * k as f64 / 27.0)
            .collect()
    }

    #[test]
    fn bootstrap_interval_of_a_mean_matches_the_normal_interval() {
        let x: Vec<f64> = normals(400, 1).iter().map(|z| 10.0 + 2.0 * z).collect();
        let mean = |idx: &[usize]| Some(idx.iter().map(|&i| x[i]).sum::<f64>() / idx.len() as f64);
        let b = percentile_interval(x.len(), mean, 4000, 0.95, 7).unwrap();
        let m = mean(&(0..x.len()).collect::<Vec<_>>()).unwrap();
        let s = (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64).sqrt();
        let half = 1.959964 * s / (x.len() as f64).sqrt();
        assert_eq!(b.estimate, m);
        assert!(
            (b.half_width() / half - 1.0).abs() < 0.1,
            "{} vs {half}",
            b.half_width()
        );
        assert!((0.5 * (b.lo + b.hi) - m).abs() < 0.1 * half);
        assert_eq!((b.used, b.skipped), (4000, 0));
    }

    #[test]
    fn bootstrap_slope_interval_covers_the_true_slope_about_95_percent() {
        // 28 log-spaced n in [50, 2000], ln L = 0.5 ln n + noise (sd 0.02):
        // over 200 data sets the interval holds 0.5 in about 95 % of them
        // (the percentile interval runs a little narrow with 28 cases).
        let ln_n = log_spaced_ln_n();
        let sets = 200;
        let hits = (0..sets)
            .filter(|&s| {
                let y: Vec<f64> = normals(28, 100 + s as u64)
                    .iter()
                    .zip(&ln_n)
                    .map(|(z, x)| 1.3 + 0.5 * x + 0.02 * z)
                    .collect();
                percentile_interval(28, |idx| slope(&ln_n, &y, idx), 500, 0.95, s as u64)
                    .unwrap()
                    .contains(0.5)
            })
            .count();
        let share = hits as f64 / sets as f64;
        assert!(share > 0.87 && share <= 1.0, "{share}");
    }

    #[test]
    fn bootstrap_slope_interval_rejects_an_n_to_the_0_55_law() {
        // The same design with the exponent 0.55: the interval excludes 0.5
        // and contains 0.55.
        let ln_n = log_spaced_ln_n();
        let y: Vec<f64> = normals(28, 3)
            .iter()
            .zip(&ln_n)
            .map(|(z, x)| 1.3 + 0.55 * x + 0.02 * z)
            .collect();
        let b = percentile_interval(28, |idx| slope(&ln_n, &y, idx), 2000, 0.95, 11).unwrap();
        assert!(!b.contains(0.5) && b.contains(0.55), "{b:?}");
        assert!(b.half_width() < 0.025, "{b:?}");
    }

    #[test]
    fn bootstrap_is_seeded_and_skips_undefined_resamples() {
        let x = [1.0, 1.0, 1.0, 2.0];
        let y = [0.0, 0.0, 0.0, 1.0];
        let stat = |idx: &[usize]| slope(&x, &y, idx);
        let a = percentile_interval(4, stat, 300, 0.9, 5).unwrap();
        assert_eq!(a, percentile_interval(4, stat, 300, 0.9, 5).unwrap());
        // A resample without case 3 has one distinct x: about (3/4)^4 = 32 %.
        assert!(a.skipped > 50 && a.skipped < 150, "{a:?}");
        assert_eq!(a.used + a.skipped, 300);
        assert_eq!(percentile_interval(4, |_| None, 10, 0.9, 5), None);
    }
}
