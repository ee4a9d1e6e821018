//! Nearest-neighbour path: from the current aim, always turn to the closest
//! drone not yet engaged (the paper's online rule, Sec. III-A).
//!
//! Ties are real on the Fibonacci spiral under the pan-tilt metric: when
//! pan dominates, two points with the same pan difference are equally far
//! in exact arithmetic, and the last bit of two computed distances would
//! decide between them. So the rule is stated with a tolerance: every
//! unvisited point within [`TIE_TOLERANCE`] of the nearest distance is
//! tied, the tie goes to the smallest second key (the sum of the two axis
//! turns, [`axis_turns`]: under pan-tilt, the same slew time with the
//! smaller move of the other axis), and a tie in that too (within the same
//! tolerance) to the lower index.

use crate::metric::{Instance, pan_tilt_angles};
use crate::path::ShpPath;
use nalgebra::Vector3;

/// Distances (rad) within this of the nearest count as equal: six orders
/// above the rounding of one distance (1e-15 rad), four below the spacing
/// of 20,000 evenly spread points (0.025 rad).
pub const TIE_TOLERANCE: f64 = 1e-9;

/// The NN tie-break key: |d pan| (wrapped) + |d tilt|, in radians.
pub fn axis_turns(u: &Vector3<f64>, v: &Vector3<f64>) -> f64 {
    let (pu, tu) = pan_tilt_angles(u);
    let (pv, tv) = pan_tilt_angles(v);
    crate::metric::angle_between(pu, pv) + (tu - tv).abs()
}

/// Greedy path from `start` with the tie rule of the module doc.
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
        let next = nearest_unvisited(inst, cur, &visited);
        visited[next] = true;
        order.push(next);
        length += inst.dist(cur, next);
        cur = next;
    }
    ShpPath { order, length }
}

/// The point NN turns to from `cur`.
fn nearest_unvisited(inst: &Instance, cur: usize, visited: &[bool]) -> usize {
    let unvisited = || (0..inst.len()).filter(|&j| !visited[j]);
    // Rank by a key monotone in the distance (the negative dot product for
    // an uncached geodesic instance, whose tolerance band then holds every
    // tie and a few more, sorted out by the true distance below).
    let (first, key) = unvisited()
        .map(|j| (j, inst.rank_key(cur, j)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("an unvisited point remains");
    let near: Vec<(usize, f64)> = unvisited()
        .filter(|&j| j == first || inst.rank_key(cur, j) <= key + TIE_TOLERANCE)
        .map(|j| (j, inst.dist(cur, j)))
        .collect();
    if near.len() == 1 {
        return first;
    }
    let d_min = near.iter().map(|c| c.1).fold(f64::INFINITY, f64::min);
    let p = &inst.points;
    let tied: Vec<(usize, f64)> = near
        .into_iter()
        .filter(|c| c.1 <= d_min + TIE_TOLERANCE)
        .map(|(j, _)| (j, axis_turns(&p[cur], &p[j])))
        .collect();
    let s_min = tied.iter().map(|c| c.1).fold(f64::INFINITY, f64::min);
    tied.into_iter()
        .find(|c| c.1 <= s_min + TIE_TOLERANCE)
        .expect("the smallest key is within tolerance of itself")
        .0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metric::Metric;
    use crate::points::fibonacci_sphere;
    use rand::{RngExt, SeedableRng};

    fn at(pan_deg: f64, tilt_deg: f64) -> Vector3<f64> {
        let (p, t) = (pan_deg.to_radians(), tilt_deg.to_radians());
        Vector3::new(t.cos() * p.cos(), t.cos() * p.sin(), t.sin())
    }

    #[test]
    fn nn_visits_everything_and_each_step_is_greedy() {
        for metric in [Metric::Geodesic, Metric::PanTilt] {
            let inst = Instance::new(fibonacci_sphere(60), metric);
            let p = nearest_neighbour(&inst, 5);
            assert!(p.is_hamiltonian_from(5, 60));
            assert!((p.length - inst.path_length(&p.order)).abs() < 1e-12);
            for k in 1..60 {
                let step = inst.dist(p.order[k - 1], p.order[k]);
                let best_left = p.order[k..]
                    .iter()
                    .map(|&j| inst.dist(p.order[k - 1], j))
                    .fold(f64::INFINITY, f64::min);
                assert!(step <= best_left + TIE_TOLERANCE);
            }
        }
    }

    #[test]
    fn a_pan_tilt_tie_goes_to_the_smaller_other_axis_turn() {
        // From (0, 0): A and B are both 30 degrees of pan away, A with 10
        // degrees of tilt, B with 5, so B wins although it has the higher
        // index; C is far.
        let pts = vec![at(0.0, 0.0), at(30.0, 10.0), at(-30.0, 5.0), at(90.0, 0.0)];
        let inst = Instance::new(pts.clone(), Metric::PanTilt);
        assert_eq!(nearest_neighbour(&inst, 0).order[1], 2);
        // Now A is a rounding error nearer than B (1e-14 rad, what the
        // order of floating-point operations can change): still a tie,
        // still B, whichever index it has.
        let (a, b) = (at(30.0 - 1e-12, 10.0), at(-30.0, 5.0));
        let da = Metric::PanTilt.distance(&pts[0], &a);
        let db = Metric::PanTilt.distance(&pts[0], &b);
        assert!(da < db && db - da < 1e-12, "{da} vs {db}");
        for (a_first, want) in [(true, 2), (false, 1)] {
            let mut p = vec![pts[0]];
            if a_first {
                p.extend([a, b]);
            } else {
                p.extend([b, a]);
            }
            p.push(pts[3]);
            let inst = Instance::new(p, Metric::PanTilt);
            assert_eq!(nearest_neighbour(&inst, 0).order[1], want);
        }
    }

    #[test]
    fn pan_tilt_nn_does_not_depend_on_the_last_bits() {
        // Moving every point by ~1e-13 rad changes which of two tied
        // distances rounds lower, but not the path.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for n in [100, 300, 543] {
            let pts = fibonacci_sphere(n);
            let nudged: Vec<Vector3<f64>> = pts
                .iter()
                .map(|p| {
                    let j = Vector3::new(
                        rng.random::<f64>() - 0.5,
                        rng.random::<f64>() - 0.5,
                        rng.random::<f64>() - 0.5,
                    );
                    (p + 1e-13 * j).normalize()
                })
                .collect();
            let a = nearest_neighbour(&Instance::new(pts, Metric::PanTilt), 0);
            let b = nearest_neighbour(&Instance::new(nudged, Metric::PanTilt), 0);
            assert_eq!(a.order, b.order, "n = {n}");
        }
    }
}
