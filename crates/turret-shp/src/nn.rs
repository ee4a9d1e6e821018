//! Nearest-neighbour path: from the current aim, always turn to the closest
//! drone not yet engaged (the paper's online rule, Sec. III-A).

use crate::metric::Instance;
use crate::path::ShpPath;

/// Greedy path from `start`; ties go to the lower index, so it is deterministic.
pub fn nearest_neighbour(inst: &Instance, start: usize) -> ShpPath {
    let n = inst.len();
    assert!(start < n, "start {start} out of range for {n} points");
    let mut visited = vec![false; n];
    let mut order = Vec::with_capacity(n);
    let mut length = 0.0;
    let mut cur = start;
    visited[cur] = true;
    order.push(cur);
    for _ in 1..n {
        // Rank by a key monotone in the distance (the dot product for an
        // uncached geodesic instance), then pay the true distance once.
        let (next, _) = (0..n)
            .filter(|&j| !visited[j])
            .map(|j| (j, inst.rank_key(cur, j)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("an unvisited point remains");
        let d = inst.dist(cur, next);
        visited[next] = true;
        order.push(next);
        length += d;
        cur = next;
    }
    ShpPath { order, length }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metric::Metric;
    use crate::points::fibonacci_sphere;

    #[test]
    fn nn_visits_everything_and_each_step_is_greedy() {
        let inst = Instance::new(fibonacci_sphere(60), Metric::Geodesic);
        let p = nearest_neighbour(&inst, 5);
        assert!(p.is_hamiltonian_from(5, 60));
        assert!((p.length - inst.path_length(&p.order)).abs() < 1e-12);
        for k in 1..60 {
            let step = inst.dist(p.order[k - 1], p.order[k]);
            let best_left = p.order[k..]
                .iter()
                .map(|&j| inst.dist(p.order[k - 1], j))
                .fold(f64::INFINITY, f64::min);
            assert!(step <= best_left + 1e-15);
        }
    }
}
