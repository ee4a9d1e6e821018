//! The safety circle and the radial survivable region.
//!
//! Inside the circle of radius `v` a drone can out-turn the turret: flying
//! along that circle at speed `v` sweeps 1 rad/s, the turret's full rate. A
//! drone that flies straight at the origin has the time the turret needs to
//! turn to it, `|alpha|`, to cover the gap to that circle, which gives the
//! radial region `rho(alpha) = v (1 + |alpha|)`.

use super::geometry::{bearing, relative_bearing, unit};
use nalgebra::Vector2;
use std::f64::consts::PI;

/// Radius of the safety circle: where the drone's angular rate at full speed
/// equals the turret's rate (1 rad/s), i.e. `v`.
pub fn safety_radius(v: f64) -> f64 {
    v
}

/// Largest start radius at relative bearing `alpha` (in [-pi, pi]) from which
/// flying radially inwards reaches the safety circle before the aim arrives.
pub fn radial_boundary(v: f64, alpha: f64) -> f64 {
    v * (1.0 + alpha.abs())
}

/// Largest radial start radius directly behind the turret (alpha = pi).
pub fn radial_behind_radius(v: f64) -> f64 {
    radial_boundary(v, PI)
}

/// Where a drone flying radially inwards from `p0` is shot, or `None` if it
/// reaches the safety circle first. The aim arrives after `|alpha|` seconds,
/// when the drone has closed `v |alpha|` of its distance.
pub fn radial_kill_point(v: f64, p0: Vector2<f64>, aim: f64) -> Option<Vector2<f64>> {
    let alpha = relative_bearing(p0, aim);
    let r0 = p0.norm();
    (r0 > radial_boundary(v, alpha)).then(|| (r0 - v * alpha.abs()) * unit(bearing(p0)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_drone_safety_radius_matches_turret_rate() {
        // Flying the circle of radius v at speed v sweeps v / v = 1 rad/s.
        for v in [0.3, 1.0, 2.5] {
            assert_eq!(safety_radius(v), v);
            assert!((v / safety_radius(v) - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn one_drone_radial_boundary_formula() {
        assert_eq!(radial_boundary(2.0, 0.0), 2.0);
        assert!((radial_boundary(2.0, -1.5) - 5.0).abs() < 1e-15);
        assert!((radial_behind_radius(1.0) - (1.0 + PI)).abs() < 1e-15);
    }

    #[test]
    fn one_drone_radial_kill_point_on_boundary_of_time_budget() {
        let v = 0.8;
        let aim = 0.3;
        let alpha: f64 = 2.0;
        let p0 = 6.0 * unit(aim + alpha);
        let pd = radial_kill_point(v, p0, aim).expect("outside the radial region");
        // It has flown exactly v * |alpha| inwards along its bearing.
        assert!(((p0 - pd).norm() - v * alpha).abs() < 1e-12);
        assert!((relative_bearing(pd, aim) - alpha).abs() < 1e-12);
        let inside = 0.99 * radial_boundary(v, alpha) * unit(aim + alpha);
        assert!(radial_kill_point(v, inside, aim).is_none());
    }
}
