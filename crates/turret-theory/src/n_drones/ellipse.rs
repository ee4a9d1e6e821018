//! The 95% confidence ellipse of a 2D sample (Fig. 3's ellipses).
//!
//! For a bivariate normal with covariance `S`, the squared Mahalanobis
//! distance `d^T S^-1 d` is chi-square with 2 degrees of freedom, whose
//! quantile has the closed form `-2 ln(1 - p)` (5.991 at p = 0.95). The ellipse
//! `{x : (x - m)^T S^-1 (x - m) <= q}` has semi-axes `sqrt(q * lambda_i)` along
//! the eigenvectors of `S`. `S` is the unbiased sample covariance.
//!
//! A sample on a line (both coordinates equal, as Fig. 3's greedy and optimal
//! lengths are for one or two drones) has a covariance of rank 1. Its normal
//! region is the segment `|z| <= sqrt(q)` along the line, and `z^2` is then
//! chi-square with *one* degree of freedom (3.841 at p = 0.95): the 2-dof
//! scale would stretch the segment to +-2.45 standard deviations and hold
//! about 98.6 % of a normal sample. The rank is decided by a tolerance the
//! caller declares: the smaller eigenvalue at most `rank_tolerance` times the
//! larger counts as zero.

use nalgebra::{Matrix2, SymmetricEigen, Vector2};
use turret_numeric::stats;

/// Quantile of the chi-square distribution with 2 degrees of freedom.
pub fn chi_square_2dof_quantile(p: f64) -> f64 {
    -2.0 * (1.0 - p).ln()
}

/// Quantile of the chi-square distribution with 1 degree of freedom, whose
/// CDF is `erf(sqrt(x / 2))`: the root of `erf(sqrt(x / 2)) = p`, for p in
/// (0, 1). (The bracket's top, 200, has `erf(10) = 1` in f64.)
pub fn chi_square_1dof_quantile(p: f64) -> f64 {
    let cdf_gap = |x: f64| libm::erf((x.max(0.0) / 2.0).sqrt()) - p;
    crate::numeric::find_root(&cdf_gap, 0.0, 200.0, 1e-13).unwrap_or(f64::NAN)
}

/// Quantile of the chi-square distribution with `dof` (1 or 2) degrees of
/// freedom; a rank-0 sample (every point equal) takes the 1-dof scale.
pub fn chi_square_quantile(dof: usize, p: f64) -> f64 {
    if dof >= 2 {
        chi_square_2dof_quantile(p)
    } else {
        chi_square_1dof_quantile(p)
    }
}

/// Number of eigenvalues of a covariance (major first) that count as
/// non-zero: above `rank_tolerance` times the larger one.
pub fn covariance_rank(eigenvalues: [f64; 2], rank_tolerance: f64) -> usize {
    let major = eigenvalues[0];
    if major.is_nan() || major <= 0.0 {
        0
    } else if eigenvalues[1] > rank_tolerance * major {
        2
    } else {
        1
    }
}

/// A confidence ellipse: centre, semi-axes (major first) and the angle of the
/// major axis from the x axis, in `(-pi/2, pi/2]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConfidenceEllipse {
    pub center: [f64; 2],
    pub semi_major: f64,
    pub semi_minor: f64,
    pub orientation: f64,
    /// Sample covariance `[[sxx, sxy], [sxy, syy]]`.
    pub covariance: [[f64; 2]; 2],
    /// Its eigenvalues, major first.
    pub eigenvalues: [f64; 2],
    /// The covariance's rank under the caller's tolerance (0, 1 or 2): the
    /// degrees of freedom of `scale` (at least 1).
    pub rank: usize,
    /// The chi-square scaling used.
    pub scale: f64,
}

impl ConfidenceEllipse {
    /// Ellipse at confidence `level` of the points `(xs[i], ys[i])`; needs at
    /// least two points of equal-length slices. The covariance's rank is
    /// decided with `rank_tolerance` (see [`covariance_rank`]).
    pub fn from_sample(xs: &[f64], ys: &[f64], level: f64, rank_tolerance: f64) -> Option<Self> {
        if xs.len() != ys.len() || xs.len() < 2 {
            return None;
        }
        let n = xs.len() as f64;
        let mean = Vector2::new(stats::mean(xs), stats::mean(ys));
        let mut s = Matrix2::zeros();
        for (&x, &y) in xs.iter().zip(ys) {
            let d = Vector2::new(x, y) - mean;
            s += d * d.transpose();
        }
        s /= n - 1.0;
        Some(Self::from_covariance(
            [mean.x, mean.y],
            s,
            level,
            rank_tolerance,
        ))
    }

    /// Ellipse for a known centre and covariance.
    pub fn from_covariance(
        center: [f64; 2],
        cov: Matrix2<f64>,
        level: f64,
        rank_tolerance: f64,
    ) -> Self {
        let eig = SymmetricEigen::new(cov);
        let (major, minor) = if eig.eigenvalues[0] >= eig.eigenvalues[1] {
            (0, 1)
        } else {
            (1, 0)
        };
        let eigenvalues = [eig.eigenvalues[major], eig.eigenvalues[minor]];
        let rank = covariance_rank(eigenvalues, rank_tolerance);
        let scale = chi_square_quantile(rank, level);
        let axis = eig.eigenvectors.column(major);
        let mut orientation = axis[1].atan2(axis[0]);
        // An axis has no sign: fold the angle into (-pi/2, pi/2].
        if orientation > std::f64::consts::FRAC_PI_2 {
            orientation -= std::f64::consts::PI;
        } else if orientation <= -std::f64::consts::FRAC_PI_2 {
            orientation += std::f64::consts::PI;
        }
        // Below rank 2 the region is a segment (or a point): no minor axis.
        let along = |k: usize| {
            if k < rank {
                (scale * eigenvalues[k].max(0.0)).sqrt()
            } else {
                0.0
            }
        };
        Self {
            center,
            semi_major: along(0),
            semi_minor: along(1),
            orientation,
            covariance: [[cov[(0, 0)], cov[(0, 1)]], [cov[(1, 0)], cov[(1, 1)]]],
            eigenvalues,
            rank,
            scale,
        }
    }

    /// Points on the ellipse outline (for plotting), `k` of them.
    pub fn outline(&self, k: usize) -> Vec<[f64; 2]> {
        let (c, s) = (self.orientation.cos(), self.orientation.sin());
        (0..=k)
            .map(|i| {
                let u = std::f64::consts::TAU * i as f64 / k as f64;
                let (x, y) = (self.semi_major * u.cos(), self.semi_minor * u.sin());
                [
                    self.center[0] + c * x - s * y,
                    self.center[1] + s * x + c * y,
                ]
            })
            .collect()
    }

    /// Whether a point lies inside, from the rotation and semi-axes (the
    /// geometric check of a rank-2 ellipse; membership of any rank is
    /// [`super::coverage::mahalanobis_squared`]).
    pub fn contains(&self, p: [f64; 2]) -> bool {
        let (c, s) = (self.orientation.cos(), self.orientation.sin());
        let (dx, dy) = (p[0] - self.center[0], p[1] - self.center[1]);
        let (u, v) = (c * dx + s * dy, -s * dx + c * dy);
        (u / self.semi_major).powi(2) + (v / self.semi_minor).powi(2) <= 1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use std::f64::consts::{PI, TAU};

    #[test]
    fn n_drones_chi_square_quantile() {
        assert!((chi_square_2dof_quantile(0.95) - 5.991_464_547).abs() < 1e-8);
        // CDF of chi2(2) is 1 - exp(-x/2): round trip.
        let q = chi_square_2dof_quantile(0.8);
        assert!((1.0 - (-q / 2.0).exp() - 0.8).abs() < 1e-12);
    }

    #[test]
    fn n_drones_chi_square_1dof_quantile_is_the_squared_normal_quantile() {
        // z_{0.975} = 1.959963985 (tables): q = z^2 = 3.841458821.
        assert!((chi_square_1dof_quantile(0.95) - 3.841_458_821).abs() < 1e-8);
        // z_{0.8413447} = 1 (one standard deviation either side).
        assert!((chi_square_1dof_quantile(0.682_689_492_137) - 1.0).abs() < 1e-9);
        assert_eq!(chi_square_quantile(2, 0.95), chi_square_2dof_quantile(0.95));
        assert_eq!(chi_square_quantile(1, 0.95), chi_square_1dof_quantile(0.95));
    }

    #[test]
    fn n_drones_ellipse_of_a_line_has_rank_one_and_the_one_dof_scale() {
        // Points on the diagonal: covariance [[v, v], [v, v]], eigenvalues 2v, 0.
        let xs = [0.0, 1.0, 2.0, 3.0, 4.0];
        let e = ConfidenceEllipse::from_sample(&xs, &xs, 0.95, 1e-12).unwrap();
        assert_eq!(e.rank, 1);
        assert_eq!(e.scale, chi_square_1dof_quantile(0.95));
        assert_eq!(e.semi_minor, 0.0);
        assert!((e.orientation - PI / 4.0).abs() < 1e-12);
        // var = 2.5 along each axis, 5 along the diagonal: +-sqrt(3.84 * 5).
        assert!((e.semi_major - (e.scale * 5.0).sqrt()).abs() < 1e-9);
        // A spread of 1e-7 off the line is rank 2 at this tolerance (ratio
        // about 1e-15 against 1e-12: no), and at 1e-16 it is.
        let ys = [0.0, 1.0 + 1e-7, 2.0, 3.0 - 1e-7, 4.0];
        assert_eq!(
            ConfidenceEllipse::from_sample(&xs, &ys, 0.95, 1e-12)
                .unwrap()
                .rank,
            1
        );
        assert_eq!(
            ConfidenceEllipse::from_sample(&xs, &ys, 0.95, 1e-16)
                .unwrap()
                .rank,
            2
        );
        assert_eq!(covariance_rank([0.0, 0.0], 1e-12), 0);
        assert_eq!(covariance_rank([1.0, 0.5], 1e-12), 2);
    }

    #[test]
    fn n_drones_ellipse_exact_covariance() {
        // Four points whose sample covariance is exactly R diag(9, 1) R^T.
        let theta: f64 = 0.4;
        let (c, s) = (theta.cos(), theta.sin());
        let k = 1.5_f64.sqrt();
        let z = [[k, 0.0], [-k, 0.0], [0.0, k], [0.0, -k]];
        let (xs, ys): (Vec<f64>, Vec<f64>) = z
            .iter()
            .map(|p| {
                (
                    2.0 + c * 3.0 * p[0] - s * p[1],
                    -1.0 + s * 3.0 * p[0] + c * p[1],
                )
            })
            .unzip();
        let e = ConfidenceEllipse::from_sample(&xs, &ys, 0.95, 1e-12).unwrap();
        let q = chi_square_2dof_quantile(0.95);
        assert!((e.center[0] - 2.0).abs() < 1e-12 && (e.center[1] + 1.0).abs() < 1e-12);
        assert!((e.semi_major - 3.0 * q.sqrt()).abs() < 1e-9);
        assert!((e.semi_minor - q.sqrt()).abs() < 1e-9);
        assert!((e.orientation - theta).abs() < 1e-9);
    }

    #[test]
    fn n_drones_ellipse_covers_95_percent_of_gaussian_sample() {
        // Correlated Gaussian via Box-Muller and a Cholesky factor of
        // S = [[4, 1.5], [1.5, 1]].
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        let (l11, l21) = (2.0, 0.75);
        let l22 = (1.0_f64 - l21 * l21).sqrt();
        let n = 20_000;
        let (mut xs, mut ys) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for _ in 0..n {
            let (u1, u2): (f64, f64) = (
                rng.random_range(f64::EPSILON..1.0),
                rng.random_range(0.0..1.0),
            );
            let r = (-2.0 * u1.ln()).sqrt();
            let (g1, g2) = (r * (TAU * u2).cos(), r * (TAU * u2).sin());
            xs.push(1.0 + l11 * g1);
            ys.push(-2.0 + l21 * g1 + l22 * g2);
        }
        let e = ConfidenceEllipse::from_sample(&xs, &ys, 0.95, 1e-12).unwrap();
        let truth = ConfidenceEllipse::from_covariance(
            [1.0, -2.0],
            Matrix2::new(4.0, 1.5, 1.5, 1.0),
            0.95,
            1e-12,
        );
        assert!((e.covariance[0][0] - 4.0).abs() < 0.15);
        assert!((e.covariance[0][1] - 1.5).abs() < 0.08);
        assert!((e.covariance[1][1] - 1.0).abs() < 0.04);
        assert!((e.semi_major / truth.semi_major - 1.0).abs() < 0.03);
        assert!((e.semi_minor / truth.semi_minor - 1.0).abs() < 0.03);
        assert!((e.orientation - truth.orientation).abs() < 0.03);
        assert!(truth.orientation > 0.0 && truth.orientation < PI / 4.0);
        let inside = xs
            .iter()
            .zip(&ys)
            .filter(|&(&x, &y)| e.contains([x, y]))
            .count();
        let frac = inside as f64 / n as f64;
        assert!((frac - 0.95).abs() < 0.006, "coverage {frac}");
    }
}
