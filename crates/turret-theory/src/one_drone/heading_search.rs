//! Direct searches that recompute the Sec. II-A results without their closed
//! forms: the checks behind the one-drone ledger rows.
//!
//! Every search judges a *straight flight*: the drone starts at `r0` on
//! relative bearing `alpha` (aim along +x) and flies a fixed heading at speed
//! `v`; the turret turns the short way, towards `sign(alpha)`, at 1 rad/s. The
//! flight is the two-drone module's [`Leg`]: its first entry into the safety
//! circle comes from the ray-circle quadratic and its bearing from the swept
//! angle, so neither the meet angle `acos(v / r0)`, nor the tangent heading,
//! nor the involute enters. While the drone is outside the circle its bearing
//! moves slower than the aim (at most `v / |p| < 1` rad/s), so the aim-to-drone
//! gap only shrinks; the flight survives iff that gap is still non-negative
//! when it reaches the circle. That gap is [`straight_margin`].
//!
//! * [`best_heading`]: the heading that maximises the margin at one start,
//!   by a dense grid over all headings refined with argmin's Brent minimiser;
//! * [`search_boundary`]: the largest survivable `r0` at a bearing over all
//!   straight headings (the paper's "angle that maximises this region"), to
//!   compare with the involute, and the heading and meet angle found there;
//! * [`radial_search_boundary`]: the same for the inward heading only (eq. 1);
//! * [`radial_kill_point_by_flight`]: where the radial dive is shot, from the
//!   flight's own kill root;
//! * [`safety_radius_by_search`]: the radius at which the fastest bearing rate
//!   of a drone equals the turret's rate, by finite differences over headings;
//! * [`simulated_boundary`]: the tangent-region boundary located by bisection
//!   on the time-stepped simulation of [`super::sim`].

use super::geometry::{side, unit};
use super::sim::simulate_tangent_escape;
use crate::numeric::{find_root, minimise_1d};
use crate::two_drones::engagement::Leg;
use nalgebra::Vector2;
use std::f64::consts::{PI, TAU};
use turret_numeric::angle::wrap_angle_atan2 as wrap_angle;

/// Headings on the coarse grid of [`best_heading`].
pub const HEADING_GRID: usize = 1440;

/// Upper end of the radius brackets, in units of `v`: beyond every
/// survivable start (the involute ends at `sqrt(1 + gamma_max^2) v ~ 4.6 v`).
pub const SEARCH_R_HI: f64 = 12.0;

/// Stand-in margin for a heading that never meets the safety circle: worse
/// than any real margin (which exceeds `-r0 / v`), finite so that Brent's
/// parabolic steps stay well defined.
fn missed(v: f64, r0: f64) -> f64 {
    -(1.0 + r0 / v)
}

/// The flight from `r0` at bearing `alpha` along absolute `heading`.
fn flight(r0: f64, alpha: f64, heading: f64) -> Leg {
    Leg::from_polar(r0, alpha, heading)
}

/// Aim-to-drone gap (s) when the straight flight reaches the safety circle,
/// or `None` if it never does. Positive: the drone gets there first.
pub fn straight_margin(v: f64, r0: f64, alpha: f64, heading: f64) -> Option<f64> {
    let leg = flight(r0, alpha, heading);
    let t = leg.safe_time(v)?;
    let gained = side(alpha) * (leg.bearing(v, t) - alpha);
    Some(alpha.abs() + gained - t)
}

/// Minimum of `cost` over all headings: the best of [`HEADING_GRID`] evenly
/// spaced headings, refined by Brent within one grid step of it. Brent's
/// relative tolerance applies to the offset from the grid point, not to the
/// heading, so the refined heading is resolved to ~1e-11 rad.
fn minimise_over_headings(cost: &dyn Fn(f64) -> f64) -> (f64, f64) {
    let step = TAU / HEADING_GRID as f64;
    let centre = (0..HEADING_GRID)
        .map(|i| step * i as f64)
        .min_by(|a, b| cost(*a).total_cmp(&cost(*b)))
        .expect("the grid is not empty");
    let (x, c) = minimise_1d(&|x| cost(centre + x), -step, step, 1e-15);
    if c <= cost(centre) {
        (wrap_angle(centre + x), c)
    } else {
        (centre, cost(centre))
    }
}

/// The best straight heading from `(r0, alpha)` and its margin.
pub fn best_heading(v: f64, r0: f64, alpha: f64) -> (f64, f64) {
    let (h, c) = minimise_over_headings(&|h| {
        -straight_margin(v, r0, alpha, h).unwrap_or_else(|| missed(v, r0))
    });
    (h, -c)
}

/// What the heading search finds at one bearing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundarySearch {
    pub alpha: f64,
    /// Largest start radius from which some straight heading survives.
    pub r_max: f64,
    /// The best heading there (absolute, aim along +x).
    pub heading: f64,
    /// Bearing of the point where that flight meets the circle, minus the
    /// start's bearing (the search's own meet angle).
    pub meet_angle: f64,
}

/// Largest `r0` in `(v, SEARCH_R_HI v]` at which `margin(r0) >= 0`, or `None`
/// when the margin does not change sign there (on the aim ray, `alpha = 0`,
/// the drone is shot at once from any radius).
fn largest_survivable(v: f64, margin: &dyn Fn(f64) -> f64) -> Option<f64> {
    let (lo, hi) = (v * (1.0 + 1e-9), SEARCH_R_HI * v);
    if margin(lo) <= 0.0 || margin(hi) >= 0.0 {
        return None;
    }
    find_root(margin, lo, hi, 1e-13 * v)
}

/// The survivable radius over all straight headings at relative bearing
/// `alpha`; `None` on the aim ray (`alpha = 0`), where there is none.
pub fn search_boundary(v: f64, alpha: f64) -> Option<BoundarySearch> {
    let r_max = largest_survivable(v, &|r0| best_heading(v, r0, alpha).1)?;
    let (heading, _) = best_heading(v, r_max, alpha);
    let leg = flight(r_max, alpha, heading);
    let meet_angle = leg.safe_time(v).map_or(0.0, |t| leg.bearing(v, t) - alpha);
    Some(BoundarySearch {
        alpha,
        r_max,
        heading,
        meet_angle,
    })
}

/// The survivable radius of the radial dive (heading `alpha + pi`); `None`
/// on the aim ray.
pub fn radial_search_boundary(v: f64, alpha: f64) -> Option<f64> {
    largest_survivable(v, &|r0| {
        straight_margin(v, r0, alpha, alpha + PI).unwrap_or_else(|| missed(v, r0))
    })
}

/// Where the radial dive from `r0` at bearing `alpha` is shot (aim along +x),
/// from the flight's kill root; `None` if it reaches the circle first.
pub fn radial_kill_point_by_flight(v: f64, r0: f64, alpha: f64) -> Option<Vector2<f64>> {
    let leg = flight(r0, alpha, alpha + PI);
    leg.kill_time(v, side(alpha)).map(|t| leg.position(v, t))
}

/// Fastest bearing rate of a drone at distance `r` (flying at `v`), by a
/// forward difference over `h` seconds, maximised over headings.
fn fastest_bearing_rate(v: f64, r: f64, h: f64) -> f64 {
    let rate = |heading: f64| {
        let leg = Leg::from_polar(r, 0.0, heading);
        (leg.bearing(v, h) - leg.bearing(v, 0.0)).abs() / h
    };
    -minimise_over_headings(&|x| -rate(x)).1
}

/// Radius at which a drone's fastest bearing rate equals the turret's 1 rad/s
/// (the safety circle), found as a root of the finite-difference rate.
pub fn safety_radius_by_search(v: f64) -> f64 {
    let h = 1e-7;
    let f = |r: f64| fastest_bearing_rate(v, r, h) - 1.0;
    find_root(&f, 0.1 * v, 10.0 * v, 1e-12 * v).expect("the rate crosses 1 between 0.1 v and 10 v")
}

/// The tangent-region boundary at bearing `alpha` as the time-stepped
/// simulation sees it: bisection on `r0` between a survivor and a casualty of
/// [`simulate_tangent_escape`] (aim along +x), to `tol`.
pub fn simulated_boundary(v: f64, alpha: f64, dt: f64, tol: f64) -> f64 {
    let survives = |r0: f64| simulate_tangent_escape(v, r0 * unit(alpha), 0.0, dt).survived;
    let (mut lo, mut hi) = (v * (1.0 + 1e-6), SEARCH_R_HI * v);
    debug_assert!(survives(lo) && !survives(hi));
    while hi - lo > tol {
        let mid = 0.5 * (lo + hi);
        if survives(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::super::involute::tangent_boundary;
    use super::super::regions::{radial_boundary, radial_kill_point};
    use super::super::tangent::{tangent_meet_angle, tangent_point};
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn alphas() -> Vec<f64> {
        (1..=12)
            .map(|k| PI * k as f64 / 12.0)
            .chain([-0.4, -2.9])
            .collect()
    }

    #[test]
    fn one_drone_heading_search_finds_the_involute_and_the_tangent() {
        let v = 1.3;
        for alpha in alphas() {
            let s = search_boundary(v, alpha).expect("off the aim ray");
            let rho = tangent_boundary(v, alpha);
            assert!(
                (s.r_max - rho).abs() < 1e-8 * v,
                "alpha {alpha}: {} vs {rho}",
                s.r_max
            );
            // The best heading points at the tangent point, on the far side.
            let p0 = s.r_max * unit(alpha);
            let tp = tangent_point(v, p0, 0.0);
            let to_tp = (tp - p0).y.atan2((tp - p0).x);
            assert!(wrap_angle(s.heading - to_tp).abs() < 1e-4, "alpha {alpha}");
            let beta = tangent_meet_angle(v, s.r_max, alpha);
            assert!((s.meet_angle - beta).abs() < 1e-4, "alpha {alpha}");
        }
    }

    #[test]
    fn one_drone_heading_search_margin_is_zero_on_the_boundary() {
        // On the searched boundary the best flight ties with the aim; a bit
        // further out every heading loses, a bit further in one wins.
        let (v, alpha) = (1.0, 2.0);
        let s = search_boundary(v, alpha).expect("off the aim ray");
        assert!(best_heading(v, s.r_max, alpha).1.abs() < 1e-9);
        assert!(best_heading(v, s.r_max * 1.001, alpha).1 < 0.0);
        assert!(best_heading(v, s.r_max * 0.999, alpha).1 > 0.0);
    }

    #[test]
    fn one_drone_heading_search_can_tell_a_worse_heading() {
        // The margin of the radial dive is below that of the best heading
        // wherever the drone is not already on the circle.
        let (v, r0) = (1.0, 3.0);
        for alpha in [0.5, 1.5, 3.0] {
            let dive = straight_margin(v, r0, alpha, alpha + PI).unwrap();
            assert!(best_heading(v, r0, alpha).1 > dive + 0.05, "alpha {alpha}");
            // The dive's margin is the closed form |alpha| - (r0 - v) / v.
            assert!((dive - (alpha - (r0 - v) / v)).abs() < 1e-12);
        }
    }

    #[test]
    fn one_drone_radial_search_matches_eq_1() {
        let v = 0.7;
        for alpha in alphas() {
            let r = radial_search_boundary(v, alpha).unwrap();
            assert!(
                (r - radial_boundary(v, alpha)).abs() < 1e-10,
                "alpha {alpha}"
            );
        }
        // On the aim ray neither search has a boundary.
        assert_eq!(radial_search_boundary(v, 0.0), None);
        assert_eq!(search_boundary(v, 0.0), None);
    }

    #[test]
    fn one_drone_radial_kill_point_by_flight_matches_the_formula() {
        let v = 1.0;
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..200 {
            let r0 = rng.random_range(1.01..9.0);
            let alpha = rng.random_range(-PI..PI);
            let p0 = r0 * unit(alpha);
            let by_flight = radial_kill_point_by_flight(v, r0, alpha);
            match (radial_kill_point(v, p0, 0.0), by_flight) {
                (Some(a), Some(b)) => assert!((a - b).norm() < 1e-9, "{a:?} vs {b:?}"),
                (None, None) => {}
                (a, b) => {
                    // Only exactly on the boundary may the two disagree.
                    let margin = radial_boundary(v, alpha) - r0;
                    assert!(margin.abs() < 1e-9, "{a:?} vs {b:?} at margin {margin}");
                }
            }
        }
    }

    #[test]
    fn one_drone_safety_radius_by_search_is_v() {
        for v in [0.5, 1.0, 2.5] {
            let r = safety_radius_by_search(v);
            assert!((r / v - 1.0).abs() < 1e-6, "v {v}: {r}");
        }
    }

    #[test]
    fn one_drone_simulated_boundary_meets_the_involute() {
        let (v, dt) = (1.0, 1e-3);
        for alpha in [0.3, 1.0, 2.0, 3.0] {
            let r = simulated_boundary(v, alpha, dt, 1e-5);
            let rho = tangent_boundary(v, alpha);
            // Survival is decided to within a step: the boundary to ~ v dt.
            assert!(
                (r - rho).abs() < 3.0 * v * dt,
                "alpha {alpha}: {r} vs {rho}"
            );
        }
    }
}
