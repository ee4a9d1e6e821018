//! The pan-tilt turret as a spherical robot: forward kinematics, Jacobian,
//! determinant and singular set.
//!
//! Joints follow the paper: pan `theta` about the base z-axis, then tilt `phi`
//! about the new y-axis, then a prismatic extension `d` along the resulting
//! z-axis (the barrel). `phi` is therefore the polar angle of the barrel from
//! the pan axis (0 = straight up), not an elevation above the horizon.
//!
//! Position: `p = R_z(theta) R_y(phi) (0, 0, d)
//!           = d (cos(theta) sin(phi), sin(theta) sin(phi), cos(phi))`.
//! Differentiating column by column gives the Jacobian printed in Sec. III; the
//! three columns are mutually orthogonal with lengths `d |sin(phi)|`, `d` and 1,
//! so the singular values are exactly those lengths and
//! `det J = -d^2 sin(phi)` (the sign because the column order is
//! (theta, phi, d), the reverse of the textbook (r, phi, theta) ordering).

use argmin::core::{CostFunction, Error as ArgminError, Executor};
use argmin::solver::brent::BrentOpt;
use nalgebra::{Matrix3, Rotation3, Vector3};

/// Joint coordinates of the spherical robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointState {
    /// Pan angle about the base z-axis (rad).
    pub pan: f64,
    /// Tilt: polar angle of the barrel from the pan axis (rad).
    pub tilt: f64,
    /// Prismatic extension along the barrel (m).
    pub extension: f64,
}

impl JointState {
    pub fn new(pan: f64, tilt: f64, extension: f64) -> Self {
        Self {
            pan,
            tilt,
            extension,
        }
    }

    /// Joint coordinates reaching position `p` with tilt in `[0, pi]`
    /// (pan is arbitrary on the pan axis, where it returns 0).
    pub fn reaching(p: &Vector3<f64>) -> Self {
        let rho = p.x.hypot(p.y);
        Self::new(p.y.atan2(p.x), rho.atan2(p.z), p.norm())
    }
}

/// Forward kinematics, composed from nalgebra rotations exactly as the paper
/// writes it (`R_z(theta) R_y(phi)`, then `d` along the current z-axis).
pub fn forward(q: &JointState) -> Vector3<f64> {
    let pan = Rotation3::from_axis_angle(&Vector3::z_axis(), q.pan);
    let tilt = Rotation3::from_axis_angle(&Vector3::y_axis(), q.tilt);
    pan * tilt * Vector3::new(0.0, 0.0, q.extension)
}

/// Analytic manipulator Jacobian `dp / d(theta, phi, d)`; identical to the
/// matrix printed in Sec. III.
pub fn jacobian(q: &JointState) -> Matrix3<f64> {
    let (st, ct) = q.pan.sin_cos();
    let (sp, cp) = q.tilt.sin_cos();
    let d = q.extension;
    Matrix3::new(
        -d * st * sp,
        d * ct * cp,
        ct * sp, //
        d * ct * sp,
        d * st * cp,
        st * sp, //
        0.0,
        -d * sp,
        cp,
    )
}

/// Central finite-difference Jacobian of [`forward`], the independent check.
pub fn jacobian_fd(q: &JointState, h: f64) -> Matrix3<f64> {
    let perturb = |i: usize, s: f64| {
        let mut x = *q;
        match i {
            0 => x.pan += s,
            1 => x.tilt += s,
            _ => x.extension += s,
        }
        forward(&x)
    };
    let cols: Vec<Vector3<f64>> = (0..3)
        .map(|i| (perturb(i, h) - perturb(i, -h)) / (2.0 * h))
        .collect();
    Matrix3::from_columns(&cols)
}

/// Closed-form determinant, `-d^2 sin(phi)`.
pub fn jacobian_det(q: &JointState) -> f64 {
    -q.extension * q.extension * q.tilt.sin()
}

/// Smallest singular value of the Jacobian, by nalgebra's SVD.
pub fn smallest_singular_value(q: &JointState) -> f64 {
    jacobian(q).svd(false, false).singular_values.min()
}

/// Closed form of the smallest singular value (orthogonal columns).
pub fn smallest_singular_value_closed_form(q: &JointState) -> f64 {
    let d = q.extension.abs();
    (d * q.tilt.sin().abs()).min(d).min(1.0)
}

/// Largest joint rates a drone at `p` moving at `speed` can demand of the turret
/// that tracks it: `speed` times the row norms of `J^-1` for pan and tilt.
/// `None` on the singular set, where tracking demands are unbounded.
pub fn joint_rate_demand(p: &Vector3<f64>, speed: f64) -> Option<(f64, f64)> {
    let inv = jacobian(&JointState::reaching(p)).try_inverse()?;
    Some((speed * inv.row(0).norm(), speed * inv.row(1).norm()))
}

/// One sample of the singularity scan.
#[derive(Debug, Clone, Copy)]
pub struct SingularSample {
    pub q: JointState,
    pub det: f64,
    pub sigma_min: f64,
}

/// Grid over (pan, tilt, extension) for the singularity scan.
#[derive(Debug, Clone, Copy)]
pub struct SingularGrid {
    pub n_pan: usize,
    /// Tilt samples over the full circle `[-pi/2, 3pi/2)`, so that both 0 and
    /// pi are interior and local minima there can be bracketed.
    pub n_tilt: usize,
    pub n_extension: usize,
    pub max_extension: f64,
}

impl SingularGrid {
    pub fn tilt(&self, k: usize) -> f64 {
        -std::f64::consts::FRAC_PI_2 + std::f64::consts::TAU * k as f64 / self.n_tilt as f64
    }
    pub fn pan(&self, i: usize) -> f64 {
        std::f64::consts::TAU * i as f64 / self.n_pan as f64
    }
    pub fn extension(&self, j: usize) -> f64 {
        self.max_extension * j as f64 / (self.n_extension - 1).max(1) as f64
    }

    /// Determinant and smallest singular value at every grid point.
    pub fn scan(&self) -> Vec<SingularSample> {
        let mut out = Vec::with_capacity(self.n_pan * self.n_tilt * self.n_extension);
        for i in 0..self.n_pan {
            for k in 0..self.n_tilt {
                for j in 0..self.n_extension {
                    let q = JointState::new(self.pan(i), self.tilt(k), self.extension(j));
                    out.push(SingularSample {
                        q,
                        det: jacobian_det(&q),
                        sigma_min: smallest_singular_value(&q),
                    });
                }
            }
        }
        out
    }
}

/// A singularity measure as a function of one joint, the others frozen: the
/// cost that Brent's method minimises to pin down where the singular set lies.
/// Along tilt it is `sigma_min` (SVD). Along the extension `sigma_min` has a
/// flat plateau at 1 (the range column) once `d |sin(phi)| > 1`, which defeats
/// a bracketing minimiser, so there the cost is `|det J|` (numerical
/// determinant), strictly increasing in `d`; both vanish exactly on the
/// singular set.
struct SingularityAlong {
    base: JointState,
    axis: usize,
}

impl CostFunction for SingularityAlong {
    type Param = f64;
    type Output = f64;
    fn cost(&self, x: &f64) -> Result<f64, ArgminError> {
        let mut q = self.base;
        Ok(match self.axis {
            1 => {
                q.tilt = *x;
                smallest_singular_value(&q)
            }
            _ => {
                q.extension = *x;
                jacobian(&q).determinant().abs()
            }
        })
    }
}

fn brent_minimum(
    base: JointState,
    axis: usize,
    lo: f64,
    hi: f64,
) -> Result<(f64, f64), ArgminError> {
    let solver = BrentOpt::new(lo, hi).set_tolerance(f64::EPSILON.sqrt(), 1e-12);
    let res = Executor::new(SingularityAlong { base, axis }, solver)
        .configure(|s| s.max_iters(200))
        .run()?;
    let st = res.state();
    Ok((st.best_param.unwrap_or(f64::NAN), st.best_cost))
}

/// Refines every local minimum of `sigma_min` along tilt (for each pan and each
/// positive extension of the grid) with Brent's method; returns the located
/// tilts and their `sigma_min`.
pub fn refine_singular_tilts(grid: &SingularGrid) -> Result<Vec<(JointState, f64)>, ArgminError> {
    let n = grid.n_tilt;
    let mut found = Vec::new();
    for i in 0..grid.n_pan {
        for j in 1..grid.n_extension {
            let base = JointState::new(grid.pan(i), 0.0, grid.extension(j));
            let sigma = |k: usize| {
                smallest_singular_value(&JointState {
                    tilt: grid.tilt(k),
                    ..base
                })
            };
            for k in 0..n {
                let (prev, next) = ((k + n - 1) % n, (k + 1) % n);
                let s = sigma(k);
                // relative margins: sigma_min has a flat plateau (= 1, the range
                // column) for d > 1, where rounding noise must not count
                if s <= sigma(prev) * (1.0 + 1e-12) && s < sigma(next) * (1.0 - 1e-9) {
                    let step = std::f64::consts::TAU / n as f64;
                    let (t, c) = brent_minimum(base, 1, grid.tilt(k) - step, grid.tilt(k) + step)?;
                    found.push((JointState { tilt: t, ..base }, c));
                }
            }
        }
    }
    Ok(found)
}

/// Minimises `|det J|` over the extension in `[0, max_extension]` at a fixed
/// pan and tilt; the minimiser is the `d = 0` singularity.
pub fn refine_singular_extension(
    pan: f64,
    tilt: f64,
    max_extension: f64,
) -> Result<(f64, f64), ArgminError> {
    brent_minimum(JointState::new(pan, tilt, 0.0), 2, 0.0, max_extension)
}

/// Distance of a tilt from the nearest of {0, pi} (mod 2 pi).
pub fn distance_to_singular_tilt(tilt: f64) -> f64 {
    let m = tilt.rem_euclid(std::f64::consts::PI);
    m.min(std::f64::consts::PI - m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_q(rng: &mut ChaCha8Rng) -> JointState {
        JointState::new(
            rng.random_range(-4.0..4.0),
            rng.random_range(-4.0..4.0),
            rng.random_range(0.0..20.0),
        )
    }

    #[test]
    fn regions_3d_forward_matches_spherical_coordinates() {
        let q = JointState::new(0.7, 1.1, 3.0);
        let p = forward(&q);
        let expect = 3.0
            * Vector3::new(
                0.7f64.cos() * 1.1f64.sin(),
                0.7f64.sin() * 1.1f64.sin(),
                1.1f64.cos(),
            );
        assert!((p - expect).norm() < 1e-12);
        let back = JointState::reaching(&p);
        assert!((forward(&back) - p).norm() < 1e-12);
    }

    #[test]
    fn regions_3d_jacobian_matches_finite_differences() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..200 {
            let q = random_q(&mut rng);
            let err = (jacobian(&q) - jacobian_fd(&q, 1e-6)).abs().max();
            assert!(err < 1e-7 * (1.0 + q.extension), "{q:?}: {err}");
        }
    }

    #[test]
    fn regions_3d_determinant_closed_form() {
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        for _ in 0..200 {
            let q = random_q(&mut rng);
            let d = jacobian(&q).determinant();
            assert!(
                (d - jacobian_det(&q)).abs() < 1e-9 * (1.0 + q.extension.powi(2)),
                "{q:?}"
            );
            // the magnitude is the textbook d^2 |sin phi|
            assert!(
                (d.abs() - q.extension.powi(2) * q.tilt.sin().abs()).abs()
                    < 1e-9 * (1.0 + q.extension.powi(2))
            );
        }
    }

    #[test]
    fn regions_3d_svd_matches_orthogonal_columns() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..200 {
            let q = random_q(&mut rng);
            let j = jacobian(&q);
            let gram = j.transpose() * j;
            assert!(
                (gram - Matrix3::from_diagonal(&gram.diagonal()))
                    .abs()
                    .max()
                    < 1e-9 * (1.0 + q.extension.powi(2))
            );
            assert!(
                (smallest_singular_value(&q) - smallest_singular_value_closed_form(&q)).abs()
                    < 1e-9
            );
        }
    }

    #[test]
    fn regions_3d_singular_set_found_numerically() {
        let grid = SingularGrid {
            n_pan: 6,
            n_tilt: 36,
            n_extension: 5,
            max_extension: 4.0,
        };
        let samples = grid.scan();
        let on_set =
            |q: &JointState| distance_to_singular_tilt(q.tilt) < 1e-9 || q.extension.abs() < 1e-12;
        for s in &samples {
            assert_eq!(s.sigma_min < 1e-9, on_set(&s.q), "{s:?}");
        }
        let refined = refine_singular_tilts(&grid).unwrap();
        // two minima (0 and pi) per (pan, positive extension)
        assert_eq!(refined.len(), grid.n_pan * (grid.n_extension - 1) * 2);
        for (q, c) in &refined {
            assert!(distance_to_singular_tilt(q.tilt) < 1e-7, "{q:?}");
            assert!(*c < 1e-6, "{q:?} {c}");
        }
        // Off-grid tilt: still the minimiser of sigma_min along d is d = 0.
        let (d, c) = refine_singular_extension(0.3, 1.234, 4.0).unwrap();
        assert!(d < 1e-6 && c < 1e-6, "{d} {c}");
    }

    #[test]
    fn regions_3d_joint_rate_demand_is_v_over_rho_and_v_over_r() {
        let p = Vector3::new(1.2, -0.5, 7.0);
        let (pan, tilt) = joint_rate_demand(&p, 5.0).unwrap();
        assert!((pan - 5.0 / p.xy().norm()).abs() < 1e-9);
        assert!((tilt - 5.0 / p.norm()).abs() < 1e-9);
        assert!(joint_rate_demand(&Vector3::new(0.0, 0.0, 3.0), 5.0).is_none());
    }
}
