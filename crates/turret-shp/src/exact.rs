//! Exact shortest Hamiltonian path with a fixed start and free end, by the
//! Held-Karp (Bellman 1962) dynamic programme over subsets: `best[S][j]` is
//! the shortest path from the start through exactly the set `S` ending at
//! `j`. O(2^n n^2) time, so it is limited to n <= [`MAX_EXACT`].

use crate::metric::Instance;
use crate::path::ShpPath;

/// Largest instance the dynamic programme accepts.
pub const MAX_EXACT: usize = 15;

/// Exact SHP from `start`; panics above [`MAX_EXACT`] points.
pub fn exact_shp(inst: &Instance, start: usize) -> ShpPath {
    let n = inst.len();
    assert!(
        n <= MAX_EXACT,
        "exact DP limited to {MAX_EXACT} points, got {n}"
    );
    assert!(start < n);
    // Non-start vertices are relabelled 0..m and addressed by bit.
    let others: Vec<usize> = (0..n).filter(|&v| v != start).collect();
    let m = others.len();
    if m == 0 {
        return ShpPath {
            order: vec![start],
            length: 0.0,
        };
    }
    let full = (1usize << m) - 1;
    let mut best = vec![f64::INFINITY; (full + 1) * m];
    let mut parent = vec![usize::MAX; (full + 1) * m];
    for j in 0..m {
        best[(1 << j) * m + j] = inst.dist(start, others[j]);
    }
    for set in 1..=full {
        for j in (0..m).filter(|j| set & (1 << j) != 0) {
            let here = best[set * m + j];
            if !here.is_finite() {
                continue;
            }
            for k in (0..m).filter(|k| set & (1 << k) == 0) {
                let next = set | (1 << k);
                let cand = here + inst.dist(others[j], others[k]);
                if cand < best[next * m + k] {
                    best[next * m + k] = cand;
                    parent[next * m + k] = j;
                }
            }
        }
    }
    let (mut j, length) = (0..m)
        .map(|j| (j, best[full * m + j]))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    let mut order = Vec::with_capacity(n);
    let mut set = full;
    while j != usize::MAX {
        order.push(others[j]);
        let p = parent[set * m + j];
        set &= !(1 << j);
        j = p;
    }
    order.push(start);
    order.reverse();
    ShpPath { order, length }
}

/// Exhaustive search over all orders of the non-start vertices (tests only
/// use it, for n <= 9): the independent reference for [`exact_shp`].
pub fn brute_force_shp(inst: &Instance, start: usize) -> ShpPath {
    let mut rest: Vec<usize> = (0..inst.len()).filter(|&v| v != start).collect();
    let mut best = ShpPath {
        order: vec![],
        length: f64::INFINITY,
    };
    permute(&mut rest, 0, &mut |perm| {
        let mut order = vec![start];
        order.extend_from_slice(perm);
        let length = inst.path_length(&order);
        if length < best.length {
            best = ShpPath { order, length };
        }
    });
    best
}

fn permute(items: &mut Vec<usize>, k: usize, visit: &mut impl FnMut(&[usize])) {
    if k == items.len() {
        visit(items);
        return;
    }
    for i in k..items.len() {
        items.swap(k, i);
        permute(items, k + 1, visit);
        items.swap(k, i);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metric::Metric;
    use crate::points::uniform_sphere;
    use rand::SeedableRng;

    #[test]
    fn dp_matches_brute_force() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(21);
        for metric in [Metric::Geodesic, Metric::PanTilt] {
            for n in 1..=8 {
                for trial in 0..4 {
                    let inst = Instance::new(uniform_sphere(n, &mut rng), metric);
                    let start = trial % n;
                    let dp = exact_shp(&inst, start);
                    let bf = brute_force_shp(&inst, start);
                    assert!(dp.is_hamiltonian_from(start, n));
                    assert!(
                        (dp.length - bf.length).abs() < 1e-12,
                        "{metric:?} n={n}: {} vs {}",
                        dp.length,
                        bf.length
                    );
                    assert!((dp.length - inst.path_length(&dp.order)).abs() < 1e-12);
                }
            }
        }
    }
}
