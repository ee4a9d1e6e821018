//! Reduced-cost edge elimination from the Held-Karp 1-tree (Volgenant and
//! Jonker 1982): which edges a path shorter than a known one may still use.
//!
//! For vertex penalties `pi`, every Hamiltonian path from `s` (a tour through
//! the phantom vertex `h`, as in [`crate::bound`]) is a 1-tree: a spanning
//! tree of the real vertices plus the phantom edges `h-s` and `h-v` to its
//! end `v`. Under the costs `c'(i, j) = d(i, j) + pi_i + pi_j` (a phantom
//! edge `h-v` costs `pi_v`) every path costs at least
//! `w = MST' + pi_s + min_{v != s} pi_v - 2 sum pi`. The cheapest 1-tree that
//! contains a given edge costs more:
//!
//! * a real edge `(i, j)`: `w + c'(i, j) - max c'` on the tree path from `i`
//!   to `j` (the tree edge it replaces);
//! * a phantom edge `h-v`: `w + pi_v - min_{u != s} pi_u`.
//!
//! An edge whose 1-tree bound reaches the cutoff is in no path shorter than
//! the cutoff, so the exact search ([`crate::branch_cut`]) can leave it out
//! and still be exact over the complete graph. Any `pi` gives valid bounds;
//! the ascent's best penalties make them tight, and most edges go.

use crate::bound::minimum_spanning_tree;
use crate::metric::Instance;

/// The edges that survive, and the 1-tree bound they were judged with.
#[derive(Debug, Clone, PartialEq)]
pub struct Survivors {
    /// Real edges `(i, j)`, `i < j`, in lexicographic order.
    pub edges: Vec<(usize, usize)>,
    /// Vertices that may end the path (their phantom edge survives), ascending.
    pub ends: Vec<usize>,
    /// The 1-tree bound `w` at the given penalties.
    pub one_tree: f64,
}

/// Edges (and path ends) whose 1-tree bound at penalties `pi` stays below
/// `cutoff`; needs at least 2 points.
pub fn surviving_edges(inst: &Instance, start: usize, pi: &[f64], cutoff: f64) -> Survivors {
    let n = inst.len();
    assert!(n >= 2 && pi.len() == n && start < n);
    let cost = |i: usize, j: usize| inst.dist(i, j) + pi[i] + pi[j];
    let (mst, parent) = minimum_spanning_tree(inst, pi);
    let cheapest_end = (0..n)
        .filter(|&v| v != start)
        .map(|v| pi[v])
        .fold(f64::INFINITY, f64::min);
    let one_tree = mst + pi[start] + cheapest_end - 2.0 * pi.iter().sum::<f64>();
    let tree = adjacency(&parent);
    let mut edges = vec![];
    for i in 0..n {
        let widest = widest_tree_edge_from(i, &tree, cost);
        for (j, &w) in widest.iter().enumerate().skip(i + 1) {
            if one_tree + cost(i, j) - w < cutoff {
                edges.push((i, j));
            }
        }
    }
    let ends = (0..n)
        .filter(|&v| v != start && one_tree + pi[v] - cheapest_end < cutoff)
        .collect();
    Survivors {
        edges,
        ends,
        one_tree,
    }
}

fn adjacency(parent: &[usize]) -> Vec<Vec<usize>> {
    let mut adj = vec![vec![]; parent.len()];
    for (v, &p) in parent.iter().enumerate().skip(1) {
        adj[v].push(p);
        adj[p].push(v);
    }
    adj
}

/// For every vertex `j`, the largest edge cost on the tree path from `root`
/// to `j` (0 at the root), by one traversal of the tree.
fn widest_tree_edge_from(
    root: usize,
    tree: &[Vec<usize>],
    cost: impl Fn(usize, usize) -> f64,
) -> Vec<f64> {
    let mut widest = vec![f64::NEG_INFINITY; tree.len()];
    widest[root] = 0.0;
    let mut stack = vec![root];
    while let Some(u) = stack.pop() {
        for &v in &tree[u] {
            if widest[v] == f64::NEG_INFINITY && v != root {
                widest[v] = widest[u].max(cost(u, v));
                stack.push(v);
            }
        }
    }
    widest
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bound::{BoundOptions, held_karp_bound};
    use crate::exact::exact_shp;
    use crate::metric::Metric;
    use crate::points::{fibonacci_sphere, uniform_sphere};
    use rand::SeedableRng;

    #[test]
    fn the_one_tree_value_is_the_held_karp_bound() {
        let inst = Instance::new(fibonacci_sphere(80), Metric::Geodesic);
        let lb = held_karp_bound(&inst, 3, 40.0, &BoundOptions::default());
        let s = surviving_edges(&inst, 3, &lb.penalties, f64::INFINITY);
        assert!(
            (s.one_tree - lb.value).abs() < 1e-9,
            "{} vs {}",
            s.one_tree,
            lb.value
        );
        assert_eq!(
            s.edges.len(),
            80 * 79 / 2,
            "an infinite cutoff keeps every edge"
        );
        assert_eq!(s.ends.len(), 79);
    }

    /// Every edge of an optimal path survives a cutoff just above the optimum,
    /// at the ascent's penalties and at arbitrary ones (the bounds hold for any pi).
    #[test]
    fn optimal_paths_use_only_surviving_edges() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(31);
        for metric in [Metric::Geodesic, Metric::PanTilt] {
            for n in 3..=11 {
                let inst = Instance::new(uniform_sphere(n, &mut rng), metric);
                let opt = exact_shp(&inst, 0);
                let ascent = held_karp_bound(&inst, 0, opt.length, &BoundOptions::default());
                let random: Vec<f64> = (0..n).map(|i| 0.1 * ((i * 7 % 5) as f64 - 2.0)).collect();
                for pi in [ascent.penalties, random] {
                    let s = surviving_edges(&inst, 0, &pi, opt.length + 1e-9);
                    assert!(s.one_tree <= opt.length + 1e-9);
                    for w in opt.order.windows(2) {
                        let e = (w[0].min(w[1]), w[0].max(w[1]));
                        assert!(
                            s.edges.contains(&e),
                            "{metric:?} n={n}: edge {e:?} eliminated"
                        );
                    }
                    assert!(s.ends.contains(opt.order.last().unwrap()));
                }
            }
        }
    }

    #[test]
    fn a_tight_bound_eliminates_most_edges() {
        let inst = Instance::new(fibonacci_sphere(150), Metric::Geodesic);
        let lb = held_karp_bound(&inst, 0, 39.5, &BoundOptions::default());
        // A cutoff 0.5 % above the bound (the heuristic is within 0.3 %).
        let s = surviving_edges(&inst, 0, &lb.penalties, 1.005 * lb.value);
        assert!(s.edges.len() < 10 * 150, "{} edges survive", s.edges.len());
        assert!(s.edges.len() >= 149);
    }
}
