//! Small cuts of a weighted undirected graph by Stoer and Wagner (1997): the
//! exact separation of subtour constraints in [`crate::branch_cut`].
//!
//! Each phase orders the (contracted) vertices by maximum adjacency; the
//! last one's weight to the rest is a cut (the "cut of the phase"), and the
//! global minimum cut is the smallest of them. Every cut of the phase below a
//! threshold is returned, not only the minimum, so one call can give several
//! violated constraints. Adjacency is sparse (the LP support graph has few
//! edges per vertex) and each phase uses a binary heap: O(V E log V) in all.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// One side of a cut and the total weight across it.
#[derive(Debug, Clone, PartialEq)]
pub struct Cut {
    /// Vertices on the side of the phase's last vertex, ascending.
    pub side: Vec<usize>,
    pub value: f64,
}

/// The cuts of the phases whose weight is below `below`, in phase order, and
/// the global minimum cut (None for fewer than 2 vertices). `edges` are
/// `(u, v, weight)` with `u != v`, weights non-negative; parallel edges add up.
pub fn phase_cuts(n: usize, edges: &[(usize, usize, f64)], below: f64) -> (Vec<Cut>, Option<Cut>) {
    if n < 2 {
        return (vec![], None);
    }
    let mut adj: Vec<Vec<(usize, f64)>> = vec![vec![]; n];
    for &(u, v, w) in edges {
        add_weight(&mut adj[u], v, w);
        add_weight(&mut adj[v], u, w);
    }
    let mut members: Vec<Vec<usize>> = (0..n).map(|v| vec![v]).collect();
    let mut alive: Vec<bool> = vec![true; n];
    let mut found = vec![];
    let mut best: Option<Cut> = None;
    for remaining in (2..=n).rev() {
        let (s, t, value) = phase(&adj, &alive, remaining);
        let mut side = members[t].clone();
        side.sort_unstable();
        let cut = Cut { side, value };
        if value < below {
            found.push(cut.clone());
        }
        if best.as_ref().is_none_or(|b| value < b.value) {
            best = Some(cut);
        }
        merge(&mut adj, &mut members, &mut alive, s, t);
    }
    (found, best)
}

fn add_weight(list: &mut Vec<(usize, f64)>, to: usize, w: f64) {
    match list.iter_mut().find(|(v, _)| *v == to) {
        Some(entry) => entry.1 += w,
        None => list.push((to, w)),
    }
}

/// Heap entry: a vertex and its adjacency to the growing set (largest first,
/// ties to the lower index, so the order is deterministic).
#[derive(PartialEq)]
struct Key(f64, usize);

impl Eq for Key {}
impl PartialOrd for Key {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Key {
    fn cmp(&self, other: &Self) -> Ordering {
        self.0.total_cmp(&other.0).then(other.1.cmp(&self.1))
    }
}

/// One maximum-adjacency ordering of the `remaining` live vertices: the last
/// two vertices and the last one's weight to all others.
fn phase(adj: &[Vec<(usize, f64)>], alive: &[bool], remaining: usize) -> (usize, usize, f64) {
    let n = adj.len();
    let mut weight = vec![0.0; n];
    let mut added = vec![false; n];
    let mut heap = BinaryHeap::new();
    let first = alive.iter().position(|&a| a).expect("a live vertex");
    heap.push(Key(0.0, first));
    let (mut prev, mut last, mut last_weight) = (first, first, 0.0);
    let mut count = 0;
    while count < remaining {
        // Vertices no edge reaches (a disconnected graph) join with weight 0.
        let Key(w, u) = heap.pop().unwrap_or_else(|| {
            let u = (0..n)
                .find(|&v| alive[v] && !added[v])
                .expect("a vertex left");
            Key(0.0, u)
        });
        if added[u] || w < weight[u] {
            continue;
        }
        added[u] = true;
        count += 1;
        (prev, last, last_weight) = (last, u, w);
        for &(v, wv) in &adj[u] {
            if alive[v] && !added[v] {
                weight[v] += wv;
                heap.push(Key(weight[v], v));
            }
        }
    }
    (prev, last, last_weight)
}

/// Contracts `t` into `s`.
fn merge(
    adj: &mut [Vec<(usize, f64)>],
    members: &mut [Vec<usize>],
    alive: &mut [bool],
    s: usize,
    t: usize,
) {
    let moved = std::mem::take(&mut members[t]);
    members[s].extend(moved);
    alive[t] = false;
    let t_edges = std::mem::take(&mut adj[t]);
    for (v, w) in t_edges {
        adj[v].retain(|&(x, _)| x != t);
        if v != s {
            add_weight(&mut adj[s], v, w);
            add_weight(&mut adj[v], s, w);
        }
    }
    adj[s].retain(|&(x, _)| x != t);
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// Brute force over every bipartition (vertex 0 on the far side).
    fn brute_min_cut(n: usize, edges: &[(usize, usize, f64)]) -> f64 {
        (1..(1usize << (n - 1)))
            .map(|mask| {
                let inside = |v: usize| v > 0 && mask & (1 << (v - 1)) != 0;
                edges
                    .iter()
                    .filter(|&&(u, v, _)| inside(u) != inside(v))
                    .map(|e| e.2)
                    .sum::<f64>()
            })
            .fold(f64::INFINITY, f64::min)
    }

    fn cut_weight(edges: &[(usize, usize, f64)], side: &[usize]) -> f64 {
        edges
            .iter()
            .filter(|&&(u, v, _)| side.contains(&u) != side.contains(&v))
            .map(|e| e.2)
            .sum()
    }

    #[test]
    fn minimum_cut_matches_brute_force_and_phase_cuts_are_real_cuts() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for n in 2..=10 {
            for _ in 0..20 {
                let edges: Vec<(usize, usize, f64)> = (0..2 * n)
                    .map(|_| {
                        (
                            rng.random_range(0..n),
                            rng.random_range(0..n),
                            rng.random::<f64>(),
                        )
                    })
                    .filter(|e| e.0 != e.1)
                    .collect();
                let (cuts, best) = phase_cuts(n, &edges, f64::INFINITY);
                let best = best.unwrap();
                assert!(
                    (best.value - brute_min_cut(n, &edges)).abs() < 1e-12,
                    "n={n}"
                );
                assert_eq!(cuts.len(), n - 1);
                for c in cuts.iter().chain([&best]) {
                    assert!(!c.side.is_empty() && c.side.len() < n);
                    assert!((c.value - cut_weight(&edges, &c.side)).abs() < 1e-12);
                }
            }
        }
    }

    #[test]
    fn a_disconnected_graph_has_a_zero_cut() {
        let edges = [(0, 1, 1.0), (1, 2, 1.0), (3, 4, 2.0)];
        let (cuts, best) = phase_cuts(5, &edges, 0.5);
        assert_eq!(best.unwrap().value, 0.0);
        assert!(!cuts.is_empty() && cuts.iter().all(|c| c.value == 0.0));
    }
}
