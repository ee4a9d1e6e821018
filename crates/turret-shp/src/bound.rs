//! Certified lower bound on the fixed-start, free-end SHP: the Held-Karp
//! 1-tree bound (Held and Karp 1970/71) with subgradient ascent, applied to
//! the phantom-vertex tour of [`crate::heuristic`].
//!
//! A Hamiltonian path from `s` plus the phantom `h` (edge `h-s` free, `h-v`
//! costing a constant `BIG`) is a tour, and every tour is a 1-tree: a
//! spanning tree on the real vertices plus two edges at `h`. For vertex
//! penalties `pi`, every tour costs at least
//! `w(pi) = min 1-tree under d(i,j) + pi_i + pi_j  -  2 sum pi`; subtracting
//! `BIG` gives a bound on the path. Subgradient ascent (degree - 2, Polyak
//! step towards the heuristic's length) raises `w`. Any `pi` gives a valid
//! bound provided the 1-tree is minimal over the *complete* graph, so the
//! ascent runs on the sparse candidate graph (Kruskal) for speed and the
//! reported bound is re-evaluated once with an exact dense Prim.

use crate::metric::Instance;

/// Knobs of the subgradient ascent.
#[derive(Debug, Clone, Copy)]
pub struct BoundOptions {
    /// Candidate neighbours per vertex for the sparse 1-trees.
    pub neighbours: usize,
    pub max_iterations: usize,
    /// Iterations without improvement before the step scale is halved.
    pub patience: usize,
}

impl Default for BoundOptions {
    fn default() -> Self {
        BoundOptions {
            neighbours: 10,
            max_iterations: 1000,
            patience: 10,
        }
    }
}

/// The bound and how it was reached.
#[derive(Debug, Clone)]
pub struct LowerBound {
    /// Certified: exact 1-tree at the best penalties.
    pub value: f64,
    /// The plain spanning-tree bound (penalties zero).
    pub mst: f64,
    pub iterations: usize,
    /// The vertex penalties `pi` at which `value` was reached (zeros for
    /// n <= 2): branch and cut eliminates edges with them
    /// ([`crate::elimination`]).
    pub penalties: Vec<f64>,
}

/// Cost of a phantom edge to a non-start vertex (any constant works here;
/// it cancels, but must exceed the real edges so that `h-s` is in the tree).
const BIG: f64 = 16.0;

/// Lower bound on the SHP from `start`; `upper` is a known path length (from
/// the heuristic) used for the step size.
pub fn held_karp_bound(
    inst: &Instance,
    start: usize,
    upper: f64,
    opts: &BoundOptions,
) -> LowerBound {
    let n = inst.len();
    if n <= 2 {
        let v = if n == 2 { inst.dist(0, 1) } else { 0.0 };
        return LowerBound {
            value: v,
            mst: v,
            iterations: 0,
            penalties: vec![0.0; n],
        };
    }
    let edges = candidate_edges(inst, opts.neighbours);
    let mut pi = vec![0.0; n];
    let (mst, _) = one_tree_dense(inst, start, &pi);
    let mut best = (mst, pi.clone());
    let mut lambda = 2.0;
    let mut since_best = 0;
    let mut iterations = 0;
    let mut prev_g = vec![0.0; n];
    for it in 0..opts.max_iterations {
        iterations = it + 1;
        let (w, deg) = one_tree_sparse(inst, start, &pi, &edges)
            .unwrap_or_else(|| one_tree_dense(inst, start, &pi));
        if w > best.0 + 1e-12 {
            best = (w, pi.clone());
            since_best = 0;
        } else {
            since_best += 1;
            if since_best >= opts.patience {
                // Overshooting: restart from the best penalties with half the step.
                lambda /= 2.0;
                since_best = 0;
                pi.copy_from_slice(&best.1);
                prev_g.iter_mut().for_each(|g| *g = 0.0);
                continue;
            }
        }
        // Volgenant-Jonker smoothing of the subgradient damps zig-zagging.
        let g: Vec<f64> = deg
            .iter()
            .zip(&prev_g)
            .map(|(&d, &pg)| 0.7 * (d as f64 - 2.0) + 0.3 * pg)
            .collect();
        let norm2: f64 = g.iter().map(|x| x * x).sum();
        if norm2 < 1e-18 || lambda < 1e-6 || upper - best.0 < 1e-12 * upper.max(1.0) {
            break;
        }
        // Polyak step towards the known path length, measured from the best
        // bound so far (from the current value it feeds back and diverges).
        let t = lambda * (upper - best.0).max(1e-9 * upper) / norm2;
        pi.iter_mut().zip(&g).for_each(|(p, gi)| *p += t * gi);
        prev_g = g;
    }
    let (value, _) = one_tree_dense(inst, start, &best.1);
    LowerBound {
        value,
        mst,
        iterations,
        penalties: best.1,
    }
}

/// Symmetric candidate edges (i < j) from the neighbour lists.
fn candidate_edges(inst: &Instance, k: usize) -> Vec<(usize, usize, f64)> {
    let mut edges: Vec<(usize, usize, f64)> = inst
        .neighbour_lists(k)
        .into_iter()
        .enumerate()
        .flat_map(|(i, nb)| nb.into_iter().map(move |j| (i.min(j), i.max(j))))
        .map(|(i, j)| (i, j, inst.dist(i, j)))
        .collect();
    edges.sort_by_key(|e| (e.0, e.1));
    edges.dedup_by(|a, b| a.0 == b.0 && a.1 == b.1);
    edges
}

/// Adds the two cheapest phantom edges to a penalised spanning tree and
/// returns the bound on the path (`w(pi) - BIG`).
fn close_one_tree(start: usize, pi: &[f64], tree_cost: f64, deg: &mut [u32]) -> f64 {
    // Phantom edges: to the start at 0 + pi_s, to v at BIG + pi_v.
    let mut cheapest: Vec<(f64, usize)> = pi
        .iter()
        .enumerate()
        .map(|(v, &p)| (if v == start { 0.0 } else { BIG } + p, v))
        .collect();
    cheapest.select_nth_unstable_by(1, |a, b| a.0.total_cmp(&b.0));
    let (e1, e2) = (cheapest[0], cheapest[1]);
    deg[e1.1] += 1;
    deg[e2.1] += 1;
    tree_cost + e1.0 + e2.0 - 2.0 * pi.iter().sum::<f64>() - BIG
}

/// Exact 1-tree by Prim on the complete graph, O(n^2).
fn one_tree_dense(inst: &Instance, start: usize, pi: &[f64]) -> (f64, Vec<u32>) {
    let (cost, parent) = minimum_spanning_tree(inst, pi);
    let mut deg = vec![0u32; pi.len()];
    for (v, &p) in parent.iter().enumerate().skip(1) {
        deg[v] += 1;
        deg[p] += 1;
    }
    let w = close_one_tree(start, pi, cost, &mut deg);
    (w, deg)
}

/// Minimum spanning tree of the complete graph under `d(i, j) + pi_i + pi_j`
/// by Prim from vertex 0, O(n^2): its cost (summed in the order the vertices
/// join) and `parent[v]` for `v > 0` (`parent[0] = 0`).
pub(crate) fn minimum_spanning_tree(inst: &Instance, pi: &[f64]) -> (f64, Vec<usize>) {
    let n = inst.len();
    let mut in_tree = vec![false; n];
    let mut key = vec![f64::INFINITY; n];
    let mut link = vec![usize::MAX; n];
    let mut cost = 0.0;
    key[0] = 0.0;
    for _ in 0..n {
        let u = (0..n)
            .filter(|&v| !in_tree[v])
            .min_by(|&a, &b| key[a].total_cmp(&key[b]))
            .unwrap();
        in_tree[u] = true;
        if link[u] != usize::MAX {
            cost += key[u];
        }
        for v in 0..n {
            if !in_tree[v] {
                let c = inst.dist(u, v) + pi[u] + pi[v];
                if c < key[v] {
                    key[v] = c;
                    link[v] = u;
                }
            }
        }
    }
    link[0] = 0;
    (cost, link)
}

/// 1-tree by Kruskal on the candidate graph; None if that graph is disconnected.
fn one_tree_sparse(
    _inst: &Instance,
    start: usize,
    pi: &[f64],
    edges: &[(usize, usize, f64)],
) -> Option<(f64, Vec<u32>)> {
    let n = pi.len();
    let mut order: Vec<(f64, usize, usize)> = edges
        .iter()
        .map(|&(i, j, d)| (d + pi[i] + pi[j], i, j))
        .collect();
    order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    let mut uf = UnionFind::new(n);
    let mut deg = vec![0u32; n];
    let (mut cost, mut joined) = (0.0, 0);
    for (c, i, j) in order {
        if uf.union(i, j) {
            cost += c;
            deg[i] += 1;
            deg[j] += 1;
            joined += 1;
            if joined == n - 1 {
                break;
            }
        }
    }
    (joined == n - 1).then(|| {
        let w = close_one_tree(start, pi, cost, &mut deg);
        (w, deg)
    })
}

struct UnionFind {
    parent: Vec<usize>,
}

impl UnionFind {
    fn new(n: usize) -> Self {
        UnionFind {
            parent: (0..n).collect(),
        }
    }
    fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] != x {
            self.parent[x] = self.parent[self.parent[x]];
            x = self.parent[x];
        }
        x
    }
    fn union(&mut self, a: usize, b: usize) -> bool {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            self.parent[ra] = rb;
        }
        ra != rb
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::exact_shp;
    use crate::heuristic::{HeuristicOptions, heuristic_shp};
    use crate::metric::Metric;
    use crate::points::{fibonacci_sphere, uniform_sphere};
    use rand::SeedableRng;

    #[test]
    fn bound_never_exceeds_the_exact_optimum() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(8);
        for metric in [Metric::Geodesic, Metric::PanTilt] {
            for n in 2..=12 {
                for trial in 0..4 {
                    let inst = Instance::new(uniform_sphere(n, &mut rng), metric);
                    let start = trial % n;
                    let opt = exact_shp(&inst, start).length;
                    let lb = held_karp_bound(&inst, start, opt, &BoundOptions::default());
                    assert!(
                        lb.value <= opt + 1e-9,
                        "{metric:?} n={n}: bound {} > optimum {opt}",
                        lb.value
                    );
                    assert!(lb.mst <= lb.value + 1e-9, "ascent must not lose ground");
                }
            }
        }
    }

    #[test]
    fn sparse_and_dense_one_trees_agree_without_penalties() {
        let inst = Instance::new(fibonacci_sphere(200), Metric::Geodesic);
        let pi = vec![0.0; 200];
        let edges = candidate_edges(&inst, 10);
        let (ws, ds) = one_tree_sparse(&inst, 0, &pi, &edges).unwrap();
        let (wd, dd) = one_tree_dense(&inst, 0, &pi);
        assert!((ws - wd).abs() < 1e-9);
        assert_eq!(ds.iter().sum::<u32>(), dd.iter().sum::<u32>());
    }

    #[test]
    fn bound_is_tight_on_a_moderate_instance() {
        let inst = Instance::new(fibonacci_sphere(200), Metric::Geodesic);
        let h = heuristic_shp(
            &inst,
            0,
            &HeuristicOptions {
                kicks: 500,
                ..Default::default()
            },
        );
        let lb = held_karp_bound(&inst, 0, h.length, &BoundOptions::default());
        let gap = (h.length - lb.value) / lb.value;
        assert!((0.0..0.05).contains(&gap), "gap {gap}");
    }
}
