//! The paper's phantom point (Sec. III-A): how a closed tour through one
//! extra vertex is read back as a path with a fixed start.
//!
//! The paper gives the TSP solver a phantom point at distance zero from the
//! start and at the maximum distance from every other point; the optimal
//! tour then has the phantom between the start `s` and the path's end `v`.
//! A solver reports a tour as a cyclic order in either direction, so the
//! paper discards the phantom and "selects the direction through the tour
//! with the shortest first move". Leaving `s` away from the phantom, towards
//! its tour neighbour `a`, gives the path `s, a, ..., v`; the other way gives
//! `s, v, ..., a`, of length `L - d(s, a) + d(s, v)`. So the rule picks the
//! shorter of the two readings, and on an optimal tour it is always the
//! right one (otherwise the other reading would be a shorter path); on a
//! tour that is not optimal it can pick the wrong one.

use crate::metric::Instance;
use crate::path::ShpPath;

/// The phantom tour of a path from its first vertex: the path, then the
/// phantom vertex `n` (which closes back to the start).
pub fn phantom_tour(path: &ShpPath, n: usize) -> Vec<usize> {
    let mut tour = path.order.clone();
    tour.push(n);
    tour
}

/// A phantom tour read by the paper's rule.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleReading {
    /// The path in the direction the rule selects.
    pub path: ShpPath,
    /// The first move of that direction, and of the other one.
    pub first_move: f64,
    pub other_first_move: f64,
}

/// Discards the phantom vertex (`inst.len()`) from `tour`, a cyclic order
/// of `0..=n` in either direction with the phantom next to `start`, and
/// reads it from `start` in the direction of the shorter first move (ties go
/// to the direction the tour is listed in).
pub fn shortest_first_move(inst: &Instance, start: usize, tour: &[usize]) -> RuleReading {
    let n = inst.len();
    assert_eq!(
        tour.len(),
        n + 1,
        "a tour through every point and the phantom"
    );
    let at = tour
        .iter()
        .position(|&v| v == start)
        .expect("the start is on the tour");
    let cycle: Vec<usize> = (1..=n)
        .map(|k| tour[(at + k) % (n + 1)])
        .filter(|&v| v != n)
        .collect();
    let forward: Vec<usize> = std::iter::once(start)
        .chain(cycle.iter().copied())
        .collect();
    let backward: Vec<usize> = std::iter::once(start)
        .chain(cycle.iter().rev().copied())
        .collect();
    let first = |o: &[usize]| o.get(1).map_or(0.0, |&v| inst.dist(start, v));
    let (f, b) = (first(&forward), first(&backward));
    let (order, first_move, other_first_move) = if b < f {
        (backward, b, f)
    } else {
        (forward, f, b)
    };
    RuleReading {
        path: ShpPath {
            length: inst.path_length(&order),
            order,
        },
        first_move,
        other_first_move,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::exact_shp;
    use crate::metric::Metric;
    use crate::points::uniform_sphere;
    use nalgebra::Vector3;
    use rand::SeedableRng;

    #[test]
    fn the_rule_reads_an_optimal_tour_as_the_optimal_path_in_either_direction() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(41);
        for n in 3..=10 {
            let inst = Instance::new(uniform_sphere(n, &mut rng), Metric::Geodesic);
            let opt = exact_shp(&inst, 1);
            let tour = phantom_tour(&opt, n);
            let mut reversed = tour.clone();
            reversed.reverse();
            for t in [tour, reversed] {
                let r = shortest_first_move(&inst, 1, &t);
                assert!(r.path.is_hamiltonian_from(1, n));
                assert!((r.path.length - opt.length).abs() < 1e-12, "n={n}");
                assert!(r.first_move <= r.other_first_move);
            }
        }
    }

    /// On a tour that is not optimal the rule can leave the wrong way: here
    /// the path's end lies next to the start.
    #[test]
    fn the_rule_can_pick_the_wrong_direction_of_a_poor_tour() {
        let p = |deg: f64| {
            let a = deg.to_radians();
            Vector3::new(a.cos(), a.sin(), 0.0)
        };
        // Start 0 at 0 degrees; the path 0 -> 1 (90) -> 2 (100) -> 3 (5) ends next to it.
        let inst = Instance::new(vec![p(0.0), p(90.0), p(100.0), p(5.0)], Metric::Geodesic);
        let poor = ShpPath {
            order: vec![0, 1, 2, 3],
            length: inst.path_length(&[0, 1, 2, 3]),
        };
        let r = shortest_first_move(&inst, 0, &phantom_tour(&poor, 4));
        assert_eq!(
            r.path.order,
            vec![0, 3, 2, 1],
            "the shorter first move is to the end"
        );
        assert!(
            r.path.length < poor.length,
            "and that reading is a shorter path"
        );
    }
}
