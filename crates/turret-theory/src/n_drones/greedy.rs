//! The greedy turret: always turn toward the surviving drone that is nearest
//! along the circle.
//!
//! After sorting, the surviving drones are a contiguous block of the sorted
//! order (the swept set is an arc), so the nearest one is either the next
//! drone CCW or the next one CW: two pointers, O(n) after the sort. When the
//! two distances agree to within `tie_tolerance` a [`TieRule`] decides; the
//! tolerance matters because the paper's spacings are built from exact ties
//! that floating-point arithmetic only reproduces to rounding.

use super::path::{Kill, Turn, TurretPath, offset};
use std::f64::consts::TAU;

/// What the greedy turret does when both neighbours are equally near.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TieRule {
    /// Keep turning the way it was turning (CCW on the very first move).
    KeepDirection,
    /// Always take the CCW drone.
    PreferCcw,
    /// Always take the CW drone.
    PreferCw,
}

impl TieRule {
    fn pick(self, heading: Option<Turn>) -> Turn {
        match self {
            TieRule::KeepDirection => heading.unwrap_or(Turn::Ccw),
            TieRule::PreferCcw => Turn::Ccw,
            TieRule::PreferCw => Turn::Cw,
        }
    }
}

/// Runs the greedy turret on bearings `angles` (radians from the start aim).
pub fn greedy_path(angles: &[f64], rule: TieRule, tie_tolerance: f64) -> TurretPath {
    let mut drones: Vec<(f64, usize)> = angles
        .iter()
        .enumerate()
        .map(|(i, &a)| (offset(a), i))
        .collect();
    drones.sort_unstable_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    // Survivors are drones[next_ccw..end]; CCW they sit at phi, CW at phi - 2pi.
    let (mut next_ccw, mut end) = (0, drones.len());
    let mut kills = Vec::with_capacity(drones.len());
    let mut waypoints = vec![0.0];
    let (mut aim, mut time) = (0.0_f64, 0.0_f64);
    let mut heading: Option<Turn> = None;
    while next_ccw < end && drones[next_ccw].0 == 0.0 {
        kills.push(Kill {
            drone: drones[next_ccw].1,
            time: 0.0,
        });
        next_ccw += 1;
    }
    while next_ccw < end {
        let to_ccw = drones[next_ccw].0 - aim;
        let to_cw = aim - (drones[end - 1].0 - TAU);
        let turn = if (to_ccw - to_cw).abs() <= tie_tolerance {
            rule.pick(heading)
        } else if to_ccw < to_cw {
            Turn::Ccw
        } else {
            Turn::Cw
        };
        if heading.is_some_and(|h| h != turn) {
            waypoints.push(aim);
        }
        match turn {
            Turn::Ccw => {
                time += to_ccw;
                aim = drones[next_ccw].0;
                while next_ccw < end && drones[next_ccw].0 <= aim {
                    kills.push(Kill {
                        drone: drones[next_ccw].1,
                        time,
                    });
                    next_ccw += 1;
                }
            }
            Turn::Cw => {
                time += to_cw;
                aim = drones[end - 1].0 - TAU;
                while next_ccw < end && drones[end - 1].0 - TAU >= aim {
                    kills.push(Kill {
                        drone: drones[end - 1].1,
                        time,
                    });
                    end -= 1;
                }
            }
        }
        heading = Some(turn);
    }
    if heading.is_some() {
        waypoints.push(aim);
    }
    TurretPath { waypoints, kills }
}

#[cfg(test)]
mod tests {
    use super::super::exact::optimal_length;
    use super::super::path::sweep_kills;
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A literal greedy: from the current aim, among survivors pick the
    /// smallest circular distance (ties by the rule), turn that way, and let
    /// the sweep simulator decide who died on the way. Quadratic, no arcs.
    fn naive_greedy(angles: &[f64], rule: TieRule, tol: f64) -> f64 {
        let mut alive: Vec<bool> = vec![true; angles.len()];
        let (mut aim, mut total) = (0.0_f64, 0.0);
        let mut heading = None;
        for (d, &a) in angles.iter().enumerate() {
            if offset(a) == 0.0 {
                alive[d] = false;
            }
        }
        while alive.iter().any(|&x| x) {
            let (mut best_ccw, mut best_cw) = (f64::INFINITY, f64::INFINITY);
            for (d, &a) in angles.iter().enumerate() {
                if alive[d] {
                    best_ccw = best_ccw.min(offset(a - aim));
                    best_cw = best_cw.min(offset(aim - a));
                }
            }
            let turn = if (best_ccw - best_cw).abs() <= tol {
                rule.pick(heading)
            } else if best_ccw < best_cw {
                Turn::Ccw
            } else {
                Turn::Cw
            };
            let target = if turn == Turn::Ccw {
                aim + best_ccw
            } else {
                aim - best_cw
            };
            for (d, t) in sweep_kills(&[aim, target], angles).iter().enumerate() {
                if t.is_some() {
                    alive[d] = false;
                }
            }
            total += (target - aim).abs();
            aim = target;
            heading = Some(turn);
        }
        total
    }

    #[test]
    fn n_drones_greedy_matches_naive_greedy_and_kills_all() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for n in 1..=30 {
            for _ in 0..30 {
                let angles: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..TAU)).collect();
                for rule in [
                    TieRule::KeepDirection,
                    TieRule::PreferCcw,
                    TieRule::PreferCw,
                ] {
                    let path = greedy_path(&angles, rule, 1e-12);
                    let naive = naive_greedy(&angles, rule, 1e-12);
                    assert!((path.length() - naive).abs() < 1e-9, "n={n}");
                    // Every drone dies, and no earlier than the sweep says.
                    let sweep = sweep_kills(&path.waypoints, &angles);
                    assert_eq!(path.kills.len(), n);
                    for k in &path.kills {
                        assert!((sweep[k.drone].unwrap() - k.time).abs() < 1e-9);
                    }
                    assert!(path.length() + 1e-12 >= optimal_length(&angles));
                }
            }
        }
    }

    /// With one or two drones the greedy turret is optimal (the proof is in
    /// paper/n-drones-radial.md: any path must first reach one drone, at
    /// least the nearer one's distance, then the other, at least their
    /// circular distance, which is what greedy turns). Checked on every
    /// pair of a 1-degree grid, under every tie rule; with three drones it
    /// is not, so the check can tell.
    #[test]
    fn n_drones_greedy_is_optimal_for_one_and_two_drones() {
        let rules = [
            TieRule::KeepDirection,
            TieRule::PreferCcw,
            TieRule::PreferCw,
        ];
        let grid: Vec<f64> = (0..360).map(|k| (k as f64).to_radians()).collect();
        let mut worst = 0.0_f64;
        for &a in &grid {
            for rule in rules {
                worst = worst.max(greedy_path(&[a], rule, 1e-12).length() - optimal_length(&[a]));
            }
            for &b in &grid {
                for rule in rules {
                    let g = greedy_path(&[a, b], rule, 1e-12).length();
                    worst = worst.max((g - optimal_length(&[a, b])).abs());
                }
            }
        }
        assert!(worst < 1e-12, "greedy - optimal up to {worst}");
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let beaten = (0..200)
            .filter(|_| {
                let a: Vec<f64> = (0..3).map(|_| rng.random_range(0.0..TAU)).collect();
                greedy_path(&a, TieRule::KeepDirection, 1e-12).length() > optimal_length(&a) + 0.1
            })
            .count();
        assert!(beaten > 0, "three drones: greedy never worse in 200 trials");
    }

    #[test]
    fn n_drones_greedy_tie_rule_is_applied() {
        // Symmetric pair: the first move is a tie.
        let pair = [1.0, -1.0];
        let ccw = greedy_path(&pair, TieRule::PreferCcw, 1e-12);
        let cw = greedy_path(&pair, TieRule::PreferCw, 1e-12);
        assert_eq!(ccw.kills[0].drone, 0);
        assert_eq!(cw.kills[0].drone, 1);
        assert!((ccw.length() - 3.0).abs() < 1e-12 && (cw.length() - 3.0).abs() < 1e-12);
        // Drones at 1, then 3 and -1.0: from 1 both are 2 away. Keeping the
        // direction goes on to 3 (then 3 -> -1 the short way CCW is 2pi-4).
        let tri = [1.0, 3.0, -1.0];
        let keep = greedy_path(&tri, TieRule::KeepDirection, 1e-9);
        assert_eq!(
            keep.kills.iter().map(|k| k.drone).collect::<Vec<_>>(),
            vec![0, 1, 2]
        );
        let back = greedy_path(&tri, TieRule::PreferCw, 1e-9);
        // PreferCw already breaks the first tie (1 vs 1) toward -1.
        assert_eq!(back.kills[0].drone, 2);
        // An asymmetric gap is not a tie: nearest wins regardless of rule.
        let near = greedy_path(&[0.5, -0.6], TieRule::PreferCw, 1e-12);
        assert_eq!(near.kills[0].drone, 0);
    }

    #[test]
    fn n_drones_greedy_never_exceeds_two_pi() {
        // The reversal argument in paper/n-drones-radial.md bounds greedy by
        // 2pi; try to break it with random and adversarially bunched cases.
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for n in 1..=40 {
            for _ in 0..50 {
                let scale: f64 = rng.random_range(0.0..1.0);
                let angles: Vec<f64> = (0..n)
                    .map(|_| rng.random_range(-1.0..1.0) * scale.powi(3) * 7.0)
                    .collect();
                for rule in [
                    TieRule::KeepDirection,
                    TieRule::PreferCcw,
                    TieRule::PreferCw,
                ] {
                    assert!(greedy_path(&angles, rule, 1e-12).length() <= TAU);
                }
            }
        }
    }
}
