//! The tangent-survivable region: an involute of the safety circle.
//!
//! Parametrise the boundary by the time `gamma` the turret needs to reach the
//! tangent point. On the boundary the drone arrives exactly then, so its leg
//! is `v |gamma|` long and the tangent point has bearing `aim + gamma`;
//! unwinding a string of that length from the circle gives the start
//!
//! `p0(gamma) = v [cos(gamma+phi) + gamma sin(gamma+phi), sin(gamma+phi) - gamma cos(gamma+phi)]`,
//!
//! the involute of the circle of radius `v`, at radius `v sqrt(1 + gamma^2)`.
//! Its relative bearing is `alpha = gamma - atan(gamma)` (because `beta =
//! atan(L / v) = atan(gamma)`), increasing in `gamma`. The two branches
//! (`+gamma` and `-gamma`) meet directly behind the turret, `alpha = pi`, i.e.
//! `gamma - atan(gamma) = pi`; for gamma in (pi, 3 pi/2) that is
//! `atan(gamma) = gamma - pi`, i.e. `tan(gamma) = gamma`: gamma_max.

use super::geometry::unit;
use super::tangent::tangent_escape;
use crate::numeric::brent_root;
use nalgebra::Vector2;
use std::f64::consts::{FRAC_PI_2, PI};

/// gamma_max: the root of `tan g = g` in (pi, 3 pi/2), found as the root of
/// `g cos g - sin g` (same zeros there, no pole) with Brent's method.
pub fn gamma_max() -> f64 {
    brent_root(|g| g * g.cos() - g.sin(), PI, 1.5 * PI)
}

/// Start point `p0(gamma)` on the involute boundary for a turret aimed at `phi`.
pub fn involute_start(v: f64, gamma: f64, phi: f64) -> Vector2<f64> {
    let a = gamma + phi;
    v * Vector2::new(a.cos() + gamma * a.sin(), a.sin() - gamma * a.cos())
}

/// `n >= 2` points of the involute boundary, gamma uniform on
/// [-gamma_max, gamma_max]; the first and last coincide behind the turret.
pub fn involute_boundary(v: f64, aim: f64, n: usize) -> Vec<Vector2<f64>> {
    assert!(n >= 2, "involute_boundary needs at least 2 samples");
    let gm = gamma_max();
    (0..n)
        .map(|i| -gm + 2.0 * gm * i as f64 / (n - 1) as f64)
        .map(|g| involute_start(v, g, aim))
        .collect()
}

/// The involute parameter `gamma >= 0` of the boundary point at relative
/// bearing `alpha`: the root of `gamma - atan(gamma) = |alpha|`. Since
/// `gamma - atan(gamma) > gamma - pi/2`, the root lies in [0, |alpha| + pi/2].
pub fn involute_parameter(alpha: f64) -> f64 {
    let a = alpha.abs();
    if a == 0.0 {
        return 0.0;
    }
    brent_root(|g| g - g.atan() - a, 0.0, a + FRAC_PI_2)
}

/// Radius of the tangent-survivable region at relative bearing `alpha` in
/// [-pi, pi]: `v sqrt(1 + gamma^2)` with `gamma = involute_parameter(alpha)`.
pub fn tangent_boundary(v: f64, alpha: f64) -> f64 {
    let g = involute_parameter(alpha);
    v * (1.0 + g * g).sqrt()
}

/// Largest tangent-survivable start radius directly behind the turret: the
/// distance of the involute's end point `p0(gamma_max)`.
pub fn tangent_behind_radius(v: f64) -> f64 {
    involute_start(v, gamma_max(), 0.0).norm()
}

/// Whether a drone at `p0` survives by the tangent escape.
pub fn survives_tangent(v: f64, p0: Vector2<f64>, aim: f64) -> bool {
    tangent_escape(v, p0, aim).reaches_tangent
}

/// The tangent point for the involute parameter `gamma` (bearing `phi + gamma`).
pub fn involute_tangent_point(v: f64, gamma: f64, phi: f64) -> Vector2<f64> {
    v * unit(gamma + phi)
}

#[cfg(test)]
mod tests {
    use super::super::geometry::relative_bearing;
    use super::super::regions::radial_boundary;
    use super::super::tangent::{tangent_meet_angle, tangent_point};
    use super::*;

    #[test]
    fn one_drone_gamma_max_solves_tan_g_eq_g() {
        let g = gamma_max();
        assert!(g > PI && g < 1.5 * PI);
        assert!((g.tan() - g).abs() < 1e-9 * g.tan().abs().max(1.0));
        // Equivalent form: the involute is directly behind the turret.
        assert!((g - g.atan() - PI).abs() < 1e-12);
    }

    #[test]
    fn one_drone_involute_leg_equals_turret_time() {
        let (v, phi) = (1.7, 0.9);
        let gm = gamma_max();
        for i in 1..100 {
            let gamma = -gm + 2.0 * gm * i as f64 / 100.0;
            if gamma.abs() < 1e-9 {
                continue;
            }
            let p = involute_start(v, gamma, phi);
            let r = p.norm();
            let alpha = relative_bearing(p, phi);
            let beta = tangent_meet_angle(v, r, alpha);
            let leg = (r * r - v * v).sqrt();
            // Leg length = v * (time the turret needs to reach the tangent).
            assert!(
                (leg - v * (alpha.abs() + beta.abs())).abs() < 1e-10,
                "gamma {gamma}"
            );
            assert!((leg - v * gamma.abs()).abs() < 1e-10);
            let tp = tangent_point(v, p, phi);
            assert!((tp - involute_tangent_point(v, gamma, phi)).norm() < 1e-10);
        }
    }

    #[test]
    fn one_drone_involute_normal_is_the_leg() {
        // Involute property: the curve's tangent is perpendicular to the
        // unwound string (the leg), checked by a central finite difference.
        let (v, phi) = (1.0, -0.4);
        for gamma in [-4.0, -2.0, -0.5, 0.3, 1.0, 3.0, 4.4] {
            let h = 1e-6;
            let d =
                (involute_start(v, gamma + h, phi) - involute_start(v, gamma - h, phi)) / (2.0 * h);
            let leg = involute_start(v, gamma, phi) - involute_tangent_point(v, gamma, phi);
            assert!(d.dot(&leg).abs() < 1e-6 * d.norm() * leg.norm());
        }
    }

    #[test]
    fn one_drone_involute_closes_behind_the_turret() {
        let v = 2.0;
        let gm = gamma_max();
        let a = involute_start(v, gm, 0.0);
        let b = involute_start(v, -gm, 0.0);
        assert!((a - b).norm() < 1e-9);
        assert!(a.x < 0.0 && a.y.abs() < 1e-9);
        assert!((tangent_behind_radius(v) - v * (1.0 + gm * gm).sqrt()).abs() < 1e-12);
        assert!((tangent_behind_radius(v) - tangent_boundary(v, PI)).abs() < 1e-9);
        let pts = involute_boundary(v, 0.0, 101);
        assert!((pts[0] - pts[100]).norm() < 1e-9);
        assert!((pts[50] - Vector2::new(v, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn one_drone_tangent_boundary_matches_involute_and_escape() {
        let (v, phi) = (0.6, 2.5);
        for i in 1..60 {
            let alpha = -PI + 2.0 * PI * i as f64 / 60.0;
            if alpha.abs() < 1e-9 {
                continue;
            }
            let rho = tangent_boundary(v, alpha);
            let g = alpha.signum() * involute_parameter(alpha);
            let p = involute_start(v, g, phi);
            assert!((p.norm() - rho).abs() < 1e-10);
            assert!((relative_bearing(p, phi) - alpha).abs() < 1e-10);
            let dir = unit(phi + alpha);
            assert!(survives_tangent(v, 0.999 * rho * dir, phi));
            assert!(!survives_tangent(v, 1.001 * rho * dir, phi));
            // The tangent region contains the radial one.
            assert!(rho >= radial_boundary(v, alpha) - 1e-12);
        }
    }
}
