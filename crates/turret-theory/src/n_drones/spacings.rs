//! The paper's two drone spacings and its closed-form path lengths.
//!
//! * Greedy-exploit spacing (eq. 8): drone j (1-based) at
//!   `alpha_j = pi * sum_{i=0}^{j-1} 2^{-(n-1-i)} - eps`, so the first drone is
//!   `2^{1-n} pi - eps` CCW and the last `2^{1-n} pi + eps` CW of the start.
//!   Published lengths: greedy `2 pi (1 - 2^-n) - eps` (eq. 9) and optimal
//!   `pi (1 + 2^{1-n}) - eps`.
//! * Doubling spacing (eq. 10): `alpha_opt = 2 pi / (2^ceil(n/2) +
//!   2^(floor(n/2)+1) - 2)`, drones at `+-alpha, +-3 alpha, +-7 alpha, ...`
//!   (`+-(2^j - 1) alpha`) and one at pi when n is odd; published length
//!   `2 pi - alpha_opt` for both turrets.
//!
//! These functions only build placements and evaluate the printed formulas;
//! the lengths to compare them with come from running the turrets.

use std::f64::consts::{PI, TAU};

/// Greedy-exploit placement (eq. 8) for `n` drones and offset `eps`.
pub fn greedy_exploit_spacing(n: usize, eps: f64) -> Vec<f64> {
    let mut angles = Vec::with_capacity(n);
    let mut partial = 0.0;
    for i in 0..n {
        partial += PI * 0.5_f64.powi((n - 1 - i) as i32);
        angles.push(partial - eps);
    }
    angles
}

/// Published greedy-turret length on the greedy-exploit spacing (eq. 9).
pub fn greedy_exploit_greedy_length_formula(n: usize, eps: f64) -> f64 {
    TAU * (1.0 - 0.5_f64.powi(n as i32)) - eps
}

/// Published optimal-turret length on the greedy-exploit spacing.
pub fn greedy_exploit_optimal_length_formula(n: usize, eps: f64) -> f64 {
    PI * (1.0 + 0.5_f64.powi(n as i32 - 1)) - eps
}

/// The optimal-turret length on the greedy-exploit spacing as derived in
/// paper/n-drones-radial.md (valid for `0 < eps < 2^{1-n} pi / 2`): the
/// printed formula's `-eps` becomes `+eps` for `n >= 3`, and one drone at
/// `pi - eps` costs only `pi - eps`.
pub fn greedy_exploit_optimal_length_derived(n: usize, eps: f64) -> f64 {
    match n {
        0 => 0.0,
        1 => PI - eps,
        2 => 1.5 * PI - eps,
        _ => PI * (1.0 + 0.5_f64.powi(n as i32 - 1)) + eps,
    }
}

/// The doubling unit angle alpha_opt (eq. 10).
pub fn alpha_opt(n: usize) -> f64 {
    let ceil_half = n.div_ceil(2) as i32;
    let floor_half = (n / 2) as i32;
    TAU / (2.0_f64.powi(ceil_half) + 2.0_f64.powi(floor_half + 1) - 2.0)
}

/// Doubling placement: `+-(2^j - 1) alpha_opt` for j = 1..n/2, and pi when
/// n is odd. Listed CCW drone first in each pair.
pub fn doubling_spacing(n: usize) -> Vec<f64> {
    let alpha = alpha_opt(n);
    let mut angles = Vec::with_capacity(n);
    for j in 1..=(n / 2) {
        let a = (2.0_f64.powi(j as i32) - 1.0) * alpha;
        angles.push(a);
        angles.push(-a);
    }
    if n % 2 == 1 {
        angles.push(PI);
    }
    angles
}

/// Published length forced by the doubling spacing: `2 pi - alpha_opt`.
pub fn doubling_length_formula(n: usize) -> f64 {
    TAU - alpha_opt(n)
}

#[cfg(test)]
mod tests {
    use super::super::exact::{optimal_length, optimal_plan};
    use super::super::greedy::{TieRule, greedy_path};
    use super::super::path::sweep_kills;
    use super::*;

    const EPS: f64 = 1e-6;

    #[test]
    fn n_drones_exploit_spacing_endpoints() {
        for n in 1..=15 {
            let s = greedy_exploit_spacing(n, EPS);
            let first = PI * 0.5_f64.powi(n as i32 - 1) - EPS;
            assert!((s[0] - first).abs() < 1e-12);
            // Last drone sits at -2^{1-n} pi - eps modulo 2 pi.
            assert!((s[n - 1] - TAU + PI * 0.5_f64.powi(n as i32 - 1) + EPS).abs() < 1e-12);
        }
    }

    #[test]
    fn n_drones_greedy_formula_matches_running_greedy() {
        for n in 1..=15 {
            let s = greedy_exploit_spacing(n, EPS);
            for rule in [TieRule::KeepDirection, TieRule::PreferCcw] {
                let run = greedy_path(&s, rule, 1e-12);
                assert!(
                    (run.length() - greedy_exploit_greedy_length_formula(n, EPS)).abs() < 1e-9,
                    "n={n}"
                );
                // The paper's narrative: it never turns CW.
                assert_eq!(run.waypoints.len(), 2);
            }
        }
    }

    #[test]
    fn n_drones_greedy_formula_needs_a_continuing_tie_rule() {
        // Every step after the first is an exact tie; breaking ties CW sends
        // the turret back at step 2, so the formula fails for n >= 3.
        let n = 6;
        let s = greedy_exploit_spacing(n, EPS);
        let run = greedy_path(&s, TieRule::PreferCw, 1e-12);
        assert!((run.length() - greedy_exploit_greedy_length_formula(n, EPS)).abs() > 1e-3);
    }

    #[test]
    fn n_drones_optimal_on_exploit_spacing_vs_formula() {
        for n in 1..=15 {
            let s = greedy_exploit_spacing(n, EPS);
            let run = optimal_length(&s);
            assert!(
                (run - greedy_exploit_optimal_length_derived(n, EPS)).abs() < 1e-9,
                "n={n}"
            );
            let printed = greedy_exploit_optimal_length_formula(n, EPS);
            match n {
                1 => assert!((run - printed).abs() > 3.0),
                2 => assert!((run - printed).abs() < 1e-9),
                _ => assert!((run - printed - 2.0 * EPS).abs() < 1e-9),
            }
        }
    }

    #[test]
    fn n_drones_doubling_formula_matches_both_turrets() {
        for n in 1..=15 {
            let s = doubling_spacing(n);
            assert_eq!(s.len(), n);
            let want = doubling_length_formula(n);
            assert!((optimal_length(&s) - want).abs() < 1e-9, "optimal n={n}");
            for rule in [
                TieRule::KeepDirection,
                TieRule::PreferCcw,
                TieRule::PreferCw,
            ] {
                let g = greedy_path(&s, rule, 1e-12);
                assert!((g.length() - want).abs() < 1e-9, "greedy {rule:?} n={n}");
            }
            // The optimal plan's path really sweeps every drone.
            let plan = optimal_plan(&s);
            assert!(
                sweep_kills(&plan.path(&s).waypoints, &s)
                    .iter()
                    .all(Option::is_some)
            );
        }
    }

    #[test]
    fn n_drones_alpha_opt_small_cases() {
        assert!((alpha_opt(1) - PI).abs() < 1e-15);
        assert!((alpha_opt(2) - PI / 2.0).abs() < 1e-15);
        assert!((alpha_opt(3) - PI / 3.0).abs() < 1e-15);
        assert!((alpha_opt(4) - PI / 5.0).abs() < 1e-15);
    }
}
