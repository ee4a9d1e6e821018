//! Greedy-edge start path (Bentley 1992's greedy matching, as the start of
//! local search recommended by Johnson and McGeoch): take candidate edges
//! shortest first whenever both ends still have a free side and no cycle
//! closes (the start keeps one side for the phantom), then chain the
//! fragments from the start, each time to the nearest free fragment end.

use crate::metric::Instance;

/// A Hamiltonian path from `start` built from greedy fragments.
pub fn greedy_path(inst: &Instance, start: usize, cand: &[Vec<(usize, f64)>]) -> Vec<usize> {
    let n = inst.len();
    let mut edges: Vec<(f64, usize, usize)> = cand
        .iter()
        .take(n)
        .enumerate()
        .flat_map(|(i, l)| {
            l.iter()
                .filter(move |c| i < c.0)
                .map(move |&(j, d)| (d, i, j))
        })
        .collect();
    edges.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let mut adj = vec![[usize::MAX; 2]; n];
    let deg = |adj: &Vec<[usize; 2]>, v: usize| adj[v].iter().filter(|&&x| x != usize::MAX).count();
    let mut root: Vec<usize> = (0..n).collect();
    fn find(root: &mut [usize], mut v: usize) -> usize {
        while root[v] != v {
            root[v] = root[root[v]];
            v = root[v];
        }
        v
    }
    for (_, i, j) in edges {
        let cap = |v: usize| if v == start { 1 } else { 2 };
        if deg(&adj, i) >= cap(i) || deg(&adj, j) >= cap(j) {
            continue;
        }
        let (ri, rj) = (find(&mut root, i), find(&mut root, j));
        if ri == rj {
            continue;
        }
        root[ri] = rj;
        let slot = |a: &mut [usize; 2], v: usize| {
            let k = if a[0] == usize::MAX { 0 } else { 1 };
            a[k] = v;
        };
        slot(&mut adj[i], j);
        slot(&mut adj[j], i);
    }
    // Walk fragments; `used` marks visited vertices.
    let mut used = vec![false; n];
    let mut path = Vec::with_capacity(n);
    let mut cur = start;
    loop {
        // Traverse the fragment from `cur` (an end).
        let mut prev = usize::MAX;
        let mut v = cur;
        loop {
            used[v] = true;
            path.push(v);
            let next = adj[v]
                .iter()
                .copied()
                .find(|&x| x != usize::MAX && x != prev && !used[x]);
            match next {
                Some(x) => {
                    prev = v;
                    v = x;
                }
                None => break,
            }
        }
        if path.len() == n {
            return path;
        }
        // Nearest free fragment end (degree < 2) not yet used.
        let end = v;
        cur = (0..n)
            .filter(|&x| !used[x] && deg(&adj, x) < 2)
            .min_by(|&a, &b| inst.dist(end, a).total_cmp(&inst.dist(end, b)))
            .expect("a fragment remains");
    }
}

#[cfg(test)]
mod tests {
    use super::super::candidates;
    use super::*;
    use crate::metric::Metric;
    use crate::nn::nearest_neighbour;
    use crate::path::ShpPath;
    use crate::points::{fibonacci_sphere, uniform_sphere};
    use rand::SeedableRng;

    #[test]
    fn greedy_paths_are_hamiltonian_from_the_start_and_short() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        for metric in [Metric::Geodesic, Metric::PanTilt] {
            for (pts, start) in [
                (fibonacci_sphere(5), 0),
                (fibonacci_sphere(300), 0),
                (uniform_sphere(200, &mut rng), 17),
            ] {
                let n = pts.len();
                let inst = Instance::new(pts, metric);
                let order = greedy_path(&inst, start, &candidates::nearest(&inst, 6));
                let length = inst.path_length(&order);
                let p = ShpPath { order, length };
                assert!(p.is_hamiltonian_from(start, n), "{metric:?} n = {n}");
                if n > 100 {
                    // Greedy matching beats the greedy walk on spread points.
                    assert!(length < nearest_neighbour(&inst, start).length);
                }
            }
        }
    }
}
