//! Angle helpers shared by the drone and the turret: wrapping, and the
//! conversion between a direction and its pan and elevation (turret at the
//! origin, pan from +x toward +y, elevation from the horizontal).
//!
//! They live apart from both users so that neither `drone` nor `turret`
//! depends on the other, and `config` depends on neither.

use nalgebra::Vector3;

/// Wraps an angle to (-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let r = (a + std::f64::consts::PI).rem_euclid(two_pi) - std::f64::consts::PI;
    if r <= -std::f64::consts::PI {
        r + two_pi
    } else {
        r
    }
}

/// Unit vector for pan `pan` and elevation `tilt`.
pub fn aim_vector(pan: f64, tilt: f64) -> Vector3<f64> {
    Vector3::new(tilt.cos() * pan.cos(), tilt.cos() * pan.sin(), tilt.sin())
}

/// Pan and elevation of the direction to `p` (turret at the origin).
pub fn pan_tilt_of(p: &Vector3<f64>) -> (f64, f64) {
    (p.y.atan2(p.x), p.z.atan2(p.x.hypot(p.y)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_angle_range() {
        for a in [-10.0, -3.2, -1.0, 0.0, 3.2, 7.0, std::f64::consts::PI] {
            let w = wrap_angle(a);
            assert!(w > -std::f64::consts::PI - 1e-12 && w <= std::f64::consts::PI + 1e-12);
            assert!(
                ((a - w) / std::f64::consts::TAU).fract().abs() < 1e-9
                    || ((a - w) / std::f64::consts::TAU).fract().abs() > 1.0 - 1e-9
            );
        }
    }
}
