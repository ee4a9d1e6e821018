//! The single-drone survivability test used once one of the two drones is
//! dead (paper Sec. II-A), on top of the `one_drone` involute: this module
//! adds only the survivor-test readings and the involute continued past
//! `gamma_max`.
//!
//! A drone at bearing `alpha` from the turret's aim (in `(-pi, pi]`) that flies
//! straight to the safety-circle tangent point on the side away from the
//! turret survives iff it starts inside the involute
//! `p0(g) = v [cos g + g sin g, sin g - g cos g]`, i.e. at distance at most
//! `v sqrt(1 + g^2)` where `g - atan(g) = |alpha|` (`g` is the tangent leg in
//! units of v, equal to the time the turret needs to reach the tangent point).
//! At `|alpha| = pi` the parameter is `gamma_max` (tan g = g, ~4.493) and the
//! radius is `sqrt(1 + gamma_max^2) v ~ 4.603 v`.
//!
//! The involute is only a winning region if the drone chooses its side after
//! the turret commits to a turn direction (for `g > pi` the turret turning the
//! long way would otherwise catch a drone that had committed first); this is
//! the reading the paper uses for drone 2 ("away from the turret's direction
//! of motion"). `SurvivorTest::InvoluteOneWay` continues the involute past
//! `gamma_max` for a turret that keeps turning the same way after its first
//! kill: the gap is then measured in that direction only, up to 2 pi.

pub use crate::one_drone::{gamma_max, involute_parameter};
use std::f64::consts::PI;
pub use turret_numeric::angle::wrap_angle_atan2 as wrap;

/// How the survivor of the first kill is judged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SurvivorTest {
    /// It keeps flying radially in: safe iff `d <= v (1 + |alpha|)`.
    Radial,
    /// It flies to the tangent point away from the turret, whichever way the
    /// turret then chooses to turn: safe iff `d <= v sqrt(1 + g(|alpha|)^2)`.
    Involute,
    /// As `Involute`, but the turret keeps its turn direction after the first
    /// kill, so the gap is measured one way and may exceed pi.
    InvoluteOneWay,
}

/// Distance from the turret of the involute point whose gap to the aim is
/// `gap >= 0`: the one-drone tangent boundary, continued past `pi` (up to
/// `2 pi`) for a turret that keeps turning one way.
pub fn involute_radius(v: f64, gap: f64) -> f64 {
    crate::one_drone::tangent_boundary(v, gap)
}

/// The safety-region radius at relative bearing `alpha` (wrapped to
/// `(-pi, pi]`) for a turret whose current turn direction is `turn` (+1 CCW,
/// -1 CW; only used by `InvoluteOneWay`).
pub fn survivable_radius(test: SurvivorTest, v: f64, alpha: f64, turn: f64) -> f64 {
    match test {
        SurvivorTest::Radial => v * (1.0 + alpha.abs()),
        SurvivorTest::Involute => involute_radius(v, alpha.abs()),
        SurvivorTest::InvoluteOneWay => involute_radius(v, (turn * alpha).rem_euclid(2.0 * PI)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_max_solves_tan_g_eq_g_and_lies_behind_the_turret() {
        let g = gamma_max();
        assert!((g.tan() - g).abs() < 1e-8);
        // The involute start point for gamma_max sits at bearing pi.
        assert!((g - g.atan() - PI).abs() < 1e-10);
        assert!((involute_radius(1.0, PI) - (1.0 + g * g).sqrt()).abs() < 1e-10);
    }

    #[test]
    fn involute_contains_radial_region() {
        for i in 0..=40 {
            let a = PI * i as f64 / 40.0;
            assert!(involute_radius(1.0, a) >= 1.0 + a - 1e-12);
        }
    }

    /// Independent check of the involute boundary: the tangent leg from the
    /// involute point takes exactly as long as the turret takes to reach the
    /// tangent point, and the turret never crosses the drone's bearing earlier.
    #[test]
    fn involute_point_is_a_tie_with_the_turret() {
        for &gap in &[0.3, 1.0, 2.0, 3.0] {
            let g = involute_parameter(gap);
            let (c, s) = (g.cos(), g.sin());
            let p0 = [c + g * s, s - g * c];
            let bearing0 = p0[1].atan2(p0[0]);
            assert!((bearing0 - gap).abs() < 1e-9);
            // sample the flight: drone bearing stays ahead of the aim t.
            for k in 1..100 {
                let t = g * k as f64 / 100.0;
                let x = p0[0] - t * s;
                let y = p0[1] + t * c;
                assert!(y.atan2(x).rem_euclid(2.0 * PI) > t);
            }
        }
    }
}
