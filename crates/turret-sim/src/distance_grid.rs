//! Discontinuities in the attack outcome (paper Sec. III-D: "the plots show
//! more discontinuities in starting distance"), counted two ways:
//!
//! * on a *distance grid*: simulate one (formation, strategy, xi) cell at
//!   evenly spaced start distances and count the success/failure changes
//!   ([`SuccessProfile::flips`]). A cell whose success is monotone in `d`
//!   flips once (or never); every extra flip is a pocket of failures inside
//!   the success range or an island of success beyond it;
//! * on a *curve*: count the jumps of the max-distance-vs-xi curve (the
//!   paper's plots), a jump being a change between neighbouring xi larger
//!   than a declared threshold ([`curve_jumps`]).
//!
//! The grid is simulated in parallel; results keep the grid's order, so
//! they do not depend on the thread count.

use rayon::prelude::*;

use crate::config::SimConfig;
use crate::engagement::{Setup, simulate};
use crate::search::Case;

/// Attack outcomes of one cell at increasing start distances.
#[derive(Debug, Clone, PartialEq)]
pub struct SuccessProfile {
    pub case: Case,
    /// `(d, attack succeeded)`, increasing `d`.
    pub outcomes: Vec<(f64, bool)>,
}

impl SuccessProfile {
    /// Number of neighbouring grid points with different outcomes.
    pub fn flips(&self) -> usize {
        self.outcomes
            .windows(2)
            .filter(|w| w[0].1 != w[1].1)
            .count()
    }

    /// Successes, then failures (either run may be empty).
    pub fn is_monotone(&self) -> bool {
        self.extra_flips() == 0
    }

    /// Flips beyond the one a monotone profile (successes, then failures)
    /// may have.
    pub fn extra_flips(&self) -> usize {
        let first_is_failure = self.outcomes.first().is_some_and(|o| !o.1);
        // A profile that starts with a failure needs a flip to succeed at
        // all, so every flip of it is extra.
        if first_is_failure {
            self.flips()
        } else {
            self.flips().saturating_sub(1)
        }
    }
}

/// Start distances `d_min, d_min + step, ...` up to and including `d_max`
/// (to rounding).
pub fn distances(d_min: f64, d_max: f64, step: f64) -> Vec<f64> {
    assert!(
        step > 0.0 && d_max >= d_min,
        "need step > 0 and d_max >= d_min"
    );
    let n = ((d_max - d_min) / step + 1e-9).floor() as usize;
    (0..=n).map(|k| d_min + k as f64 * step).collect()
}

/// Simulates `case` at every distance of `grid`.
pub fn success_profile(cfg: &SimConfig, case: Case, grid: &[f64]) -> SuccessProfile {
    let outcomes = grid
        .par_iter()
        .map(|&d| {
            let setup = Setup {
                formation: case.formation,
                strategy: case.strategy,
                xi: case.xi,
                distance: d,
            };
            (d, simulate(cfg, setup).outcome.attack_succeeded())
        })
        .collect();
    SuccessProfile { case, outcomes }
}

/// Jumps of a curve `(xi, max distance)` (sorted by xi): neighbouring points
/// whose values differ by more than `threshold`.
pub fn curve_jumps(curve: &[(f64, f64)], threshold: f64) -> usize {
    curve
        .windows(2)
        .filter(|w| (w[1].1 - w[0].1).abs() > threshold)
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::FormationConfig;
    use crate::formation::Formation;
    use crate::strategy::Strategy;

    fn profile(bits: &[bool]) -> SuccessProfile {
        SuccessProfile {
            case: Case {
                formation: Formation::Plane,
                strategy: Strategy::Direct,
                xi: 0.0,
            },
            outcomes: bits
                .iter()
                .enumerate()
                .map(|(k, &b)| (k as f64, b))
                .collect(),
        }
    }

    #[test]
    fn flips_count_changes_and_extra_flips_discount_the_edge() {
        assert_eq!(profile(&[true, true, false, false]).flips(), 1);
        assert_eq!(profile(&[true, true, false, false]).extra_flips(), 0);
        assert_eq!(profile(&[true, false, true, false]).extra_flips(), 2);
        assert_eq!(profile(&[false, true, false]).extra_flips(), 2);
        assert_eq!(profile(&[true, true]).extra_flips(), 0);
        assert_eq!(profile(&[]).flips(), 0);
        // Monotone means successes then failures, checked pairwise here.
        for bits in [
            &[true, true, false][..],
            &[false, false],
            &[false, true],
            &[true, false, true],
            &[],
        ] {
            let pairwise = bits.windows(2).all(|w| w[0] || !w[1]);
            assert_eq!(profile(bits).is_monotone(), pairwise, "{bits:?}");
        }
    }

    #[test]
    fn distances_include_both_ends() {
        assert_eq!(distances(5.0, 8.0, 1.0), vec![5.0, 6.0, 7.0, 8.0]);
        assert_eq!(distances(5.0, 5.0, 1.0), vec![5.0]);
        assert_eq!(distances(0.0, 0.3, 0.1).len(), 4);
    }

    #[test]
    fn curve_jumps_use_the_threshold() {
        let c = [
            (0.0, 10.0),
            (0.1, 10.4),
            (0.2, 20.0),
            (0.3, 19.0),
            (0.4, 9.0),
        ];
        assert_eq!(curve_jumps(&c, 0.5), 3);
        assert_eq!(curve_jumps(&c, 2.0), 2);
        assert_eq!(curve_jumps(&c, 100.0), 0);
    }

    #[test]
    fn a_simulated_profile_succeeds_near_and_fails_far() {
        // A small formation: success close in, failure far out, and the
        // profile's grid is the one asked for, in order.
        let cfg = SimConfig {
            formation: FormationConfig {
                n: 6,
                rows: 2,
                ..FormationConfig::default()
            },
            ..SimConfig::default()
        };
        let case = Case {
            formation: Formation::Cylinder,
            strategy: Strategy::Direct,
            xi: 0.0,
        };
        let grid = distances(5.0, 125.0, 30.0);
        let p = success_profile(&cfg, case, &grid);
        assert_eq!(p.outcomes.iter().map(|o| o.0).collect::<Vec<_>>(), grid);
        assert!(p.outcomes[0].1, "5 m must succeed");
        assert!(!p.outcomes.last().unwrap().1, "125 m must fail");
        assert!(p.flips() >= 1);
    }
}
