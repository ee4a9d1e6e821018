//! Folding angles into (-pi, pi].
//!
//! Two foldings, both into (-pi, pi], because they differ in the last bits
//! and the results of the stages are pinned bit for bit:
//! [`wrap_angle`] folds by remainder (no trigonometry; the time-stepped loops
//! of the 3D evasion and the attack simulation use it), and
//! [`wrap_angle_atan2`] goes once around the unit circle, the paper's
//! `arctan(cos x, sin x)` (exact for small angles; the 2D analysis uses it).

use std::f64::consts::{PI, TAU};

/// `a` folded into (-pi, pi] by remainder.
pub fn wrap_angle(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(TAU) - PI;
    if w <= -PI { w + TAU } else { w }
}

/// `x` folded into (-pi, pi] as the angle of `(cos x, sin x)`, the paper's
/// `arctan(cos x, sin x)`: small angles come back unchanged.
pub fn wrap_angle_atan2(x: f64) -> f64 {
    let w = x.sin().atan2(x.cos());
    // atan2 returns -pi only for a negative-zero sine; report it as +pi.
    if w == -PI { PI } else { w }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both foldings land in (-pi, pi] and differ from the input by a whole
    /// number of turns.
    #[test]
    fn both_foldings_are_into_the_half_open_interval_and_keep_the_direction() {
        for k in -40..=40 {
            let x = 0.37 * k as f64;
            for w in [wrap_angle(x), wrap_angle_atan2(x)] {
                assert!(w > -PI && w <= PI, "{x} -> {w}");
                let turns = (x - w) / TAU;
                assert!((turns - turns.round()).abs() < 1e-12, "{x} -> {w}");
                assert!((w.cos() - x.cos()).abs() < 1e-12 && (w.sin() - x.sin()).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn the_ends_of_the_interval() {
        for w in [wrap_angle, wrap_angle_atan2] {
            assert_eq!(w(PI), PI);
            assert_eq!(w(-PI), PI);
            assert!((w(0.25) - 0.25).abs() < 1e-15);
        }
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
    }

    #[test]
    fn the_atan2_folding_keeps_tiny_angles_the_remainder_folding_rounds_them() {
        assert_eq!(wrap_angle_atan2(1e-20), 1e-20);
        assert_eq!(wrap_angle(1e-20), 0.0);
    }
}
