//! How many of Fig. 3's trials each 95 % ellipse actually holds.
//!
//! [`ConfidenceEllipse`] is the normal-theory region of a sample. The
//! (optimal, greedy) path lengths are not normal: they are bounded by 2 pi,
//! skewed, and for n = 1 both turrets turn the same way, so the sample lies on
//! the diagonal and its covariance is singular. The share of trials inside
//! each ellipse is therefore a result to report, not a given.
//!
//! The caption's "95 % confidence ellipse" has two readings: the *data*
//! ellipse (the sample covariance, expected to hold about 95 % of the trials),
//! which is what the stage draws, and the confidence region of the *mean*
//! (the covariance divided by the number of trials, which holds the mean with
//! 95 % confidence and only a few per cent of the trials). [`mean_ellipse`]
//! builds the second.
//!
//! Membership is decided here by the squared Mahalanobis distance from the
//! covariance's eigen-decomposition, with a pseudo-inverse when the
//! covariance is singular; [`ConfidenceEllipse::contains`] (rotation and
//! semi-axes) is the independent check in the tests.

use super::ellipse::ConfidenceEllipse;
use nalgebra::{Matrix2, SymmetricEigen, Vector2};

/// Eigenvalues below this fraction of the largest count as zero (a
/// degenerate, line-shaped sample).
const RANK_TOLERANCE: f64 = 1e-12;

/// Squared Mahalanobis distance of `p` from the ellipse's centre under its
/// covariance. Along a zero-variance direction a point on the centre line
/// contributes nothing and a point off it is infinitely far.
pub fn mahalanobis_squared(e: &ConfidenceEllipse, p: [f64; 2]) -> f64 {
    let c = e.covariance;
    let eig = SymmetricEigen::new(Matrix2::new(c[0][0], c[0][1], c[1][0], c[1][1]));
    let d = Vector2::new(p[0] - e.center[0], p[1] - e.center[1]);
    let scale = eig.eigenvalues.amax().max(f64::MIN_POSITIVE);
    let norm = d.norm().max(scale.sqrt());
    (0..2)
        .map(|k| {
            let along = eig.eigenvectors.column(k).dot(&d);
            let lambda = eig.eigenvalues[k];
            if lambda > RANK_TOLERANCE * scale {
                along * along / lambda
            } else if along.abs() <= 1e-9 * norm {
                0.0
            } else {
                f64::INFINITY
            }
        })
        .sum()
}

/// Fraction of the points `(xs[i], ys[i])` inside the ellipse (squared
/// Mahalanobis distance at most its chi-square scale); `None` for an empty or
/// ragged sample.
pub fn coverage(e: &ConfidenceEllipse, xs: &[f64], ys: &[f64]) -> Option<f64> {
    if xs.is_empty() || xs.len() != ys.len() {
        return None;
    }
    let inside = xs
        .iter()
        .zip(ys)
        .filter(|&(&x, &y)| mahalanobis_squared(e, [x, y]) <= e.scale)
        .count();
    Some(inside as f64 / xs.len() as f64)
}

/// The confidence region of the sample *mean* at `level`: the data ellipse's
/// covariance divided by the sample size.
pub fn mean_ellipse(xs: &[f64], ys: &[f64], level: f64) -> Option<ConfidenceEllipse> {
    let data = ConfidenceEllipse::from_sample(xs, ys, level)?;
    let n = xs.len() as f64;
    let c = data.covariance;
    let cov = Matrix2::new(c[0][0], c[0][1], c[1][0], c[1][1]) / n;
    Some(ConfidenceEllipse::from_covariance(data.center, cov, level))
}

/// Binomial standard error of a coverage fraction `p` measured on `n` trials.
pub fn coverage_standard_error(p: f64, n: usize) -> f64 {
    (p * (1.0 - p) / n as f64).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use std::f64::consts::TAU;

    /// A correlated Gaussian sample (Box-Muller through a Cholesky factor).
    fn gaussian(n: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                let u1: f64 = rng.random_range(f64::EPSILON..1.0);
                let u2: f64 = rng.random_range(0.0..1.0);
                let r = (-2.0 * u1.ln()).sqrt();
                let (g1, g2) = (r * (TAU * u2).cos(), r * (TAU * u2).sin());
                (3.0 + 1.2 * g1, -1.0 + 0.5 * g1 + 0.3 * g2)
            })
            .unzip()
    }

    #[test]
    fn n_drones_coverage_agrees_with_the_ellipse_geometry() {
        let (xs, ys) = gaussian(3000, 8);
        let e = ConfidenceEllipse::from_sample(&xs, &ys, 0.95).unwrap();
        for (&x, &y) in xs.iter().zip(&ys) {
            let m = mahalanobis_squared(&e, [x, y]);
            // Points clearly off the outline are classified alike by both.
            if (m / e.scale - 1.0).abs() > 1e-9 {
                assert_eq!(m <= e.scale, e.contains([x, y]), "({x}, {y})");
            }
        }
    }

    #[test]
    fn n_drones_coverage_of_a_gaussian_is_the_level() {
        let (xs, ys) = gaussian(20_000, 9);
        for level in [0.5, 0.9, 0.95] {
            let e = ConfidenceEllipse::from_sample(&xs, &ys, level).unwrap();
            let c = coverage(&e, &xs, &ys).unwrap();
            let se = coverage_standard_error(level, xs.len());
            assert!((c - level).abs() < 4.0 * se, "level {level}: {c}");
        }
    }

    #[test]
    fn n_drones_coverage_of_a_degenerate_sample() {
        // n = 1 in Fig. 3: both turrets equal, uniform on [0, pi]. The data
        // ellipse is a segment of half-length sqrt(5.99 var) = 2.22 > pi / 2,
        // so it holds every trial; a point off the diagonal is outside.
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let xs: Vec<f64> = (0..500).map(|_| rng.random_range(0.0..TAU)).collect();
        let xs: Vec<f64> = xs.iter().map(|&a: &f64| a.min(TAU - a)).collect();
        let e = ConfidenceEllipse::from_sample(&xs, &xs, 0.95).unwrap();
        assert_eq!(coverage(&e, &xs, &xs), Some(1.0));
        let c = e.center;
        assert!(mahalanobis_squared(&e, [c[0] + 0.1, c[1] - 0.1]).is_infinite());
    }

    #[test]
    fn n_drones_mean_ellipse_holds_few_trials_but_the_true_mean() {
        let (xs, ys) = gaussian(500, 10);
        let m = mean_ellipse(&xs, &ys, 0.95).unwrap();
        let c = coverage(&m, &xs, &ys).unwrap();
        // Shrunk by sqrt(500): about 1 - exp(-5.99 / 1000) ~ 0.6 % of trials.
        assert!(c < 0.03, "{c}");
        // Over many samples it holds the true mean (3, -1) 95 % of the time.
        let reps = 400_usize;
        let hits = (0..reps)
            .filter(|&k| {
                let (xs, ys) = gaussian(100, 1000 + k as u64);
                let m = mean_ellipse(&xs, &ys, 0.95).unwrap();
                mahalanobis_squared(&m, [3.0, -1.0]) <= m.scale
            })
            .count();
        let share = hits as f64 / reps as f64;
        assert!(
            (share - 0.95).abs() < 4.0 * coverage_standard_error(0.95, reps),
            "{share}"
        );
    }

    #[test]
    fn n_drones_coverage_rejects_bad_samples() {
        let e = ConfidenceEllipse::from_sample(&[0.0, 1.0, 2.0], &[1.0, 0.0, 2.0], 0.95).unwrap();
        assert_eq!(coverage(&e, &[], &[]), None);
        assert_eq!(coverage(&e, &[1.0], &[]), None);
    }
}
