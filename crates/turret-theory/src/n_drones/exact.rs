//! The optimal turret against n fixed bearings.
//!
//! Sort the bearings' offsets from the start aim into `0 <= phi_1 <= ... <=
//! phi_n < 2 pi` and set `phi_0 = 0`, `phi_{n+1} = 2 pi`. Whatever the turret
//! does, the set of aim angles it has swept is an interval `[-a, b]` around its
//! start, and it has killed exactly the drones whose bearing lies in that
//! interval modulo 2 pi. If it reaches `-a` first it has turned at least
//! `a + (a + b)`, otherwise at least `b + (b + a)`, so any path costs at least
//! `f(a, b) = a + b + min(a, b)`, and the path that goes to the nearer end and
//! then straight to the other achieves it. The uncovered arc `(b, 2 pi - a)`
//! must hold no drone, so it sits inside one gap `(phi_k, phi_{k+1})`, whence
//! `b >= phi_k` and `a >= 2 pi - phi_{k+1}`; `f` grows in both arguments, so
//! covering exactly to the gap's ends is best (covering the whole circle costs
//! at least 2 pi, more than going once round to `phi_n`). Hence
//!
//! `L* = min_{k = 0..n} f(2 pi - phi_{k+1}, phi_k)`,
//!
//! a single pass over the sorted offsets. The full proof is in
//! `paper/n-drones-radial.md`.

use super::path::{Kill, Turn, TurretPath, offset, sweep_kills};
use std::f64::consts::TAU;

/// The optimal plan: turn `first` to the nearer end, then to the other end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OptimalPlan {
    /// Total angle turned.
    pub length: f64,
    /// Direction of the first leg.
    pub first: Turn,
    /// How far CCW the sweep reaches (`b = phi_k`).
    pub ccw_extent: f64,
    /// How far CW the sweep reaches (`a = 2 pi - phi_{k+1}`).
    pub cw_extent: f64,
}

impl OptimalPlan {
    /// The plan as waypoints, with the kills found by the sweep simulator.
    pub fn path(&self, angles: &[f64]) -> TurretPath {
        let (b, a) = (self.ccw_extent, -self.cw_extent);
        let mut waypoints = vec![0.0];
        let legs = match self.first {
            Turn::Ccw => [b, a],
            Turn::Cw => [a, b],
        };
        for w in legs {
            if w != 0.0 {
                waypoints.push(w);
            }
        }
        let times = sweep_kills(&waypoints, angles);
        let mut kills: Vec<Kill> = times
            .iter()
            .enumerate()
            .filter_map(|(drone, t)| t.map(|time| Kill { drone, time }))
            .collect();
        kills.sort_by(|x, y| x.time.total_cmp(&y.time));
        TurretPath { waypoints, kills }
    }
}

/// Offsets of the bearings from the start aim, in `[0, 2 pi)`, sorted.
pub fn sorted_offsets(angles: &[f64]) -> Vec<f64> {
    let mut phi: Vec<f64> = angles.iter().map(|&a| offset(a)).collect();
    phi.sort_unstable_by(f64::total_cmp);
    phi
}

/// The optimal plan for bearings `angles` (radians from the start aim).
pub fn optimal_plan(angles: &[f64]) -> OptimalPlan {
    optimal_plan_sorted(&sorted_offsets(angles))
}

/// Length of the optimal turret path.
pub fn optimal_length(angles: &[f64]) -> f64 {
    optimal_plan(angles).length
}

/// The optimal plan for already sorted offsets in `[0, 2 pi)`: O(n).
pub fn optimal_plan_sorted(phi: &[f64]) -> OptimalPlan {
    let n = phi.len();
    let mut best = OptimalPlan {
        length: f64::INFINITY,
        first: Turn::Ccw,
        ccw_extent: 0.0,
        cw_extent: 0.0,
    };
    if n == 0 {
        best.length = 0.0;
        return best;
    }
    // Gap k lies between phi_k and phi_{k+1}; the turret leaves it unswept.
    for k in 0..=n {
        let b = if k == 0 { 0.0 } else { phi[k - 1] };
        let a = if k == n { 0.0 } else { TAU - phi[k] };
        let length = a + b + a.min(b);
        if length < best.length {
            let first = if b <= a { Turn::Ccw } else { Turn::Cw };
            best = OptimalPlan {
                length,
                first,
                ccw_extent: b,
                cw_extent: a,
            };
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Circular distance between two bearings.
    fn circ(x: f64, y: f64) -> f64 {
        let d = offset(y - x);
        d.min(TAU - d)
    }

    /// Brute force over every visiting order: a path that kills all drones
    /// reaches them in some order and each leg is at least the circular
    /// distance; conversely every order is realisable. Knows nothing of arcs.
    fn brute_force(angles: &[f64]) -> f64 {
        fn dfs(pos: f64, left: &mut Vec<f64>, acc: f64, best: &mut f64) {
            if left.is_empty() {
                *best = best.min(acc);
                return;
            }
            for i in 0..left.len() {
                let a = left.swap_remove(i);
                dfs(a, left, acc + circ(pos, a), best);
                left.push(a);
                let last = left.len() - 1;
                left.swap(i, last);
            }
        }
        let mut best = f64::INFINITY;
        dfs(0.0, &mut angles.to_vec(), 0.0, &mut best);
        best
    }

    #[test]
    fn n_drones_exact_matches_brute_force_small_n() {
        let mut rng = ChaCha8Rng::seed_from_u64(31);
        for n in 1..=8 {
            let cases = if n <= 6 { 200 } else { 25 };
            for _ in 0..cases {
                let angles: Vec<f64> = (0..n).map(|_| rng.random_range(-10.0..10.0)).collect();
                let plan = optimal_plan(&angles);
                let bf = brute_force(&angles);
                assert!(
                    (plan.length - bf).abs() < 1e-9,
                    "n={n} {angles:?}: {} vs {bf}",
                    plan.length
                );
                // The plan really kills everyone, the last kill at its end.
                let path = plan.path(&angles);
                assert_eq!(path.kills.len(), n);
                assert!((path.length() - plan.length).abs() < 1e-12);
                assert!((path.kills.last().unwrap().time - plan.length).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn n_drones_exact_clustered_and_degenerate() {
        // Coincident drones, drones at the start, a drone straight behind.
        assert_eq!(optimal_length(&[]), 0.0);
        assert_eq!(optimal_length(&[0.0, TAU, -TAU]), 0.0);
        let a = [0.3, 0.3, -0.2, 0.0];
        assert!((optimal_length(&a) - brute_force(&a)).abs() < 1e-12);
        assert!((optimal_length(&[std::f64::consts::PI]) - std::f64::consts::PI).abs() < 1e-12);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..100 {
            // Drones bunched on a few bearings stress ties between gaps.
            let grid: Vec<f64> = (0..7)
                .map(|_| f64::from(rng.random_range(0..6_u32)) * 1.1)
                .collect();
            assert!(
                (optimal_length(&grid) - brute_force(&grid)).abs() < 1e-9,
                "{grid:?}"
            );
        }
    }

    #[test]
    fn n_drones_exact_never_reaches_two_pi() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for n in [1, 2, 5, 50, 2000] {
            for _ in 0..20 {
                let angles: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..TAU)).collect();
                let l = optimal_length(&angles);
                assert!((0.0..TAU).contains(&l));
            }
        }
    }
}
