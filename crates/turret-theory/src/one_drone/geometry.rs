//! Angles and bearings in the plane of the turret.

use nalgebra::Vector2;
use std::f64::consts::PI;

/// Angle folded into (-pi, pi], the paper's `arctan(cos x, sin x)`.
pub fn wrap_angle(x: f64) -> f64 {
    let w = x.sin().atan2(x.cos());
    // atan2 returns -pi only for a negative-zero sine; report it as +pi.
    if w == -PI { PI } else { w }
}

/// Bearing theta of a point seen from the turret at the origin.
pub fn bearing(p: Vector2<f64>) -> f64 {
    p.y.atan2(p.x)
}

/// Relative bearing alpha of a drone at `p` from a turret aimed at `aim`.
pub fn relative_bearing(p: Vector2<f64>, aim: f64) -> f64 {
    wrap_angle(bearing(p) - aim)
}

/// Unit vector at angle `a`.
pub fn unit(a: f64) -> Vector2<f64> {
    Vector2::new(a.cos(), a.sin())
}

/// `+1` for non-negative `x`, `-1` otherwise. The tangent escape needs a side
/// even at alpha = 0, where both tangents are mirror images.
pub fn side(x: f64) -> f64 {
    if x < 0.0 { -1.0 } else { 1.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_drone_wrap_angle_range_and_identity() {
        for k in -20..=20 {
            let x = 0.37 * k as f64;
            let w = wrap_angle(x);
            assert!(w > -PI && w <= PI);
            assert!(((x - w) / (2.0 * PI) - ((x - w) / (2.0 * PI)).round()).abs() < 1e-12);
        }
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
    }

    #[test]
    fn one_drone_relative_bearing_quadrants() {
        let p = Vector2::new(0.0, 2.0);
        assert!((relative_bearing(p, 0.0) - PI / 2.0).abs() < 1e-15);
        assert!((relative_bearing(p, PI) + PI / 2.0).abs() < 1e-15);
        assert!((relative_bearing(p, -PI / 2.0).abs() - PI).abs() < 1e-15);
    }
}
