//! Angle helpers shared by the drone and the turret: wrapping, and the
//! conversion between a direction and its pan and elevation (turret at the
//! origin, pan from +x toward +y, elevation from the horizontal).
//!
//! They live apart from both users so that neither `drone` nor `turret`
//! depends on the other, and `config` depends on neither.

use std::f64::consts::{PI, TAU};

use nalgebra::Vector3;

/// Wraps an angle to (-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    let r = rem_tau(a + PI) - PI;
    if r <= -PI { r + TAU } else { r }
}

/// `x.rem_euclid(TAU)` without the `fmod` call for the arguments the
/// simulator produces (within one turn of [0, 2 pi)). The shortcuts are exact:
/// on [0, 2 pi) the remainder is `x` itself; on (-2 pi, 0) `rem_euclid`
/// computes `x + 2 pi`; on [2 pi, 4 pi) the remainder is `x - 2 pi`, which is
/// computed exactly (Sterbenz: `x` is within a factor 2 of `2 pi`).
fn rem_tau(x: f64) -> f64 {
    if (0.0..TAU).contains(&x) {
        x
    } else if x < 0.0 && x > -TAU {
        x + TAU
    } else if (TAU..2.0 * TAU).contains(&x) {
        x - TAU
    } else {
        x.rem_euclid(TAU)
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
    fn rem_tau_is_rem_euclid_bit_for_bit() {
        let edges = [
            0.0,
            -0.0,
            TAU,
            -TAU,
            2.0 * TAU,
            3.0 * TAU,
            PI,
            -PI,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            1e300,
            -1e300,
            f64::INFINITY,
            f64::NAN,
        ];
        let nudged = edges.iter().flat_map(|&e: &f64| {
            [
                e,
                f64::from_bits(e.to_bits() + 1),
                f64::from_bits(e.to_bits().wrapping_sub(1)),
            ]
        });
        let scan = (0..200_000).map(|k| -15.0 + 30.0 * k as f64 / 200_000.0 + 1e-7);
        for x in nudged.chain(scan) {
            assert_eq!(
                rem_tau(x).to_bits(),
                x.rem_euclid(TAU).to_bits(),
                "x = {x:e}"
            );
        }
    }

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
