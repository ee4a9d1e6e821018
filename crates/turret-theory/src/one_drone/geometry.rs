//! Angles and bearings in the plane of the turret.

use nalgebra::Vector2;
use turret_numeric::angle::wrap_angle_atan2;

/// Bearing theta of a point seen from the turret at the origin.
pub fn bearing(p: Vector2<f64>) -> f64 {
    p.y.atan2(p.x)
}

/// Relative bearing alpha of a drone at `p` from a turret aimed at `aim`.
pub fn relative_bearing(p: Vector2<f64>, aim: f64) -> f64 {
    wrap_angle_atan2(bearing(p) - aim)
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
    use std::f64::consts::PI;

    #[test]
    fn one_drone_relative_bearing_quadrants() {
        let p = Vector2::new(0.0, 2.0);
        assert!((relative_bearing(p, 0.0) - PI / 2.0).abs() < 1e-15);
        assert!((relative_bearing(p, PI) + PI / 2.0).abs() < 1e-15);
        assert!((relative_bearing(p, -PI / 2.0).abs() - PI).abs() < 1e-15);
    }
}
