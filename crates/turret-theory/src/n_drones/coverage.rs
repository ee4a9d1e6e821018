//! How many of Fig. 3's trials each 95 % ellipse actually holds.
//!
//! [`ConfidenceEllipse`] is the normal-theory region of a sample. The
//! (optimal, greedy) path lengths are not normal: they are bounded by 2 pi,
//! skewed, and for n = 1 and n = 2 both turrets turn the same way (greedy is
//! optimal for two drones), so the sample lies on the diagonal and its
//! covariance has rank 1: its region is a segment, with the 1-dof scale. The
//! share of trials inside each ellipse is therefore a result to report, not a
//! given.
//!
//! The caption's "95 % confidence ellipse" has two readings: the *data*
//! ellipse (the sample covariance, expected to hold about 95 % of the trials),
//! which is what the stage draws, and the confidence region of the *mean*
//! (the covariance divided by the number of trials, which holds the mean with
//! 95 % confidence and only a few per cent of the trials). [`mean_ellipse`]
//! builds the second.
//!
//! Membership is decided here by the squared Mahalanobis distance from the
//! covariance's eigen-decomposition, over the directions the ellipse's rank
//! keeps (a pseudo-inverse when the covariance is singular);
//! [`ConfidenceEllipse::contains`] (rotation and semi-axes) is the
//! independent check in the tests.

use super::ellipse::ConfidenceEllipse;
use nalgebra::{Matrix2, SymmetricEigen, Vector2};

/// Squared Mahalanobis distance of `p` from the ellipse's centre under its
/// covariance, over the ellipse's rank: along a direction the rank drops
/// (zero variance) a point on the centre line contributes nothing and a
/// point off it is infinitely far.
pub fn mahalanobis_squared(e: &ConfidenceEllipse, p: [f64; 2]) -> f64 {
    let c = e.covariance;
    let eig = SymmetricEigen::new(Matrix2::new(c[0][0], c[0][1], c[1][0], c[1][1]));
    let d = Vector2::new(p[0] - e.center[0], p[1] - e.center[1]);
    let scale = eig.eigenvalues.amax().max(f64::MIN_POSITIVE);
    let norm = d.norm().max(scale.sqrt());
    // The eigenvalues in decreasing order: the first `rank` are kept.
    let mut order = [0, 1];
    if eig.eigenvalues[1] > eig.eigenvalues[0] {
        order = [1, 0];
    }
    order
        .iter()
        .enumerate()
        .map(|(i, &k)| {
            let along = eig.eigenvectors.column(k).dot(&d);
            if i < e.rank {
                along * along / eig.eigenvalues[k]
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
/// covariance divided by the sample size (the same rank).
pub fn mean_ellipse(
    xs: &[f64],
    ys: &[f64],
    level: f64,
    rank_tolerance: f64,
) -> Option<ConfidenceEllipse> {
    let data = ConfidenceEllipse::from_sample(xs, ys, level, rank_tolerance)?;
    let n = xs.len() as f64;
    let c = data.covariance;
    let cov = Matrix2::new(c[0][0], c[0][1], c[1][0], c[1][1]) / n;
    Some(ConfidenceEllipse::from_covariance(
        data.center,
        cov,
        level,
        rank_tolerance,
    ))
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

    /// The stage's declared rank tolerance.
    const TOL: f64 = 1e-12;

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
        let e = ConfidenceEllipse::from_sample(&xs, &ys, 0.95, TOL).unwrap();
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
            let e = ConfidenceEllipse::from_sample(&xs, &ys, level, TOL).unwrap();
            let c = coverage(&e, &xs, &ys).unwrap();
            let se = coverage_standard_error(level, xs.len());
            assert!((c - level).abs() < 4.0 * se, "level {level}: {c}");
        }
    }

    #[test]
    fn n_drones_coverage_of_a_degenerate_sample() {
        // n = 1 in Fig. 3: both turrets equal, uniform on [0, pi]. The data
        // ellipse is a segment (rank 1); a trial's squared distance is
        // (x - m)^2 / var <= (pi/2)^2 / (pi^2/12) = 3 < 3.841 (1 dof), so it
        // holds every trial; a point off the diagonal is outside.
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let xs: Vec<f64> = (0..500).map(|_| rng.random_range(0.0..TAU)).collect();
        let xs: Vec<f64> = xs.iter().map(|&a: &f64| a.min(TAU - a)).collect();
        let e = ConfidenceEllipse::from_sample(&xs, &xs, 0.95, TOL).unwrap();
        assert_eq!(e.rank, 1);
        assert_eq!(coverage(&e, &xs, &xs), Some(1.0));
        let c = e.center;
        assert!(mahalanobis_squared(&e, [c[0] + 0.1, c[1] - 0.1]).is_infinite());
    }

    /// A normal sample on the diagonal (rank 1): the 1-dof segment holds
    /// 95 % of it, the 2-dof scale about 98.6 %, far outside the band. This
    /// is why a rank-1 n of Fig. 3 cannot be judged at 2 dof.
    #[test]
    fn n_drones_coverage_of_a_line_needs_one_degree_of_freedom() {
        let (g, _) = gaussian(20_000, 11);
        let e = ConfidenceEllipse::from_sample(&g, &g, 0.95, TOL).unwrap();
        assert_eq!(e.rank, 1);
        let se = coverage_standard_error(0.95, g.len());
        let c = coverage(&e, &g, &g).unwrap();
        assert!((c - 0.95).abs() < 4.0 * se, "1 dof: {c}");
        let q2 = super::super::ellipse::chi_square_2dof_quantile(0.95);
        let at_2dof = g
            .iter()
            .filter(|&&x| mahalanobis_squared(&e, [x, x]) <= q2)
            .count() as f64
            / g.len() as f64;
        // P(|z| <= sqrt(5.991)) = erf(sqrt(5.991 / 2)) = 0.9856.
        assert!((at_2dof - 0.9856).abs() < 4.0 * se, "2 dof: {at_2dof}");
        assert!((at_2dof - 0.95).abs() > 10.0 * se);
    }

    #[test]
    fn n_drones_mean_ellipse_holds_few_trials_but_the_true_mean() {
        let (xs, ys) = gaussian(500, 10);
        let m = mean_ellipse(&xs, &ys, 0.95, TOL).unwrap();
        let c = coverage(&m, &xs, &ys).unwrap();
        // Shrunk by sqrt(500): about 1 - exp(-5.99 / 1000) ~ 0.6 % of trials.
        assert!(c < 0.03, "{c}");
        // Over many samples it holds the true mean (3, -1) 95 % of the time.
        let reps = 400_usize;
        let hits = (0..reps)
            .filter(|&k| {
                let (xs, ys) = gaussian(100, 1000 + k as u64);
                let m = mean_ellipse(&xs, &ys, 0.95, TOL).unwrap();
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
        let e =
            ConfidenceEllipse::from_sample(&[0.0, 1.0, 2.0], &[1.0, 0.0, 2.0], 0.95, TOL).unwrap();
        assert_eq!(coverage(&e, &[], &[]), None);
        assert_eq!(coverage(&e, &[1.0], &[]), None);
    }
}
