//! Or-opt (Or 1976): move a segment of one to three consecutive vertices to
//! another place in the tour, in either orientation.
//!
//! Every Or-opt move is a sequential 3-opt move, so the Lin-Kernighan scan
//! ([`super::three_opt`]) can in principle find it, but only through a
//! rotation of its exchanges whose partial gains are all positive and whose
//! added edges are all on candidate lists. Under the pan-tilt metric many
//! distances tie exactly (the smaller axis turn is free), partial gains of
//! zero are common, and the scan's strict positive-gain rule prunes such
//! moves. Here the segment's removal gain is computed first and every
//! insertion next to a candidate neighbour of either segment end is
//! evaluated in full; the best improving one is made, as the same logged
//! 2-opt exchanges as a 3-opt move (so the tracked length and the don't-look
//! queue work as for the scan).

use super::{EPS, Search};

/// Longest segment moved.
const MAX_SEGMENT: usize = 3;

impl Search<'_> {
    /// The best improving Or-opt move of a segment that starts at `s1` (read
    /// forward or backward), made; false when there is none.
    pub(super) fn improve_or_opt(&mut self, s1: usize) -> bool {
        let mut best: Option<(f64, [usize; 6], bool)> = None;
        for forward in [true, false] {
            let (_, p) = self.step(s1, forward);
            let mut s2 = s1;
            for _ in 0..MAX_SEGMENT {
                let (q, _) = self.step(s2, forward);
                if q == p {
                    break;
                }
                self.or_opt_insertions(p, s1, s2, q, forward, &mut best);
                s2 = q;
            }
        }
        let Some((gain, [p, s1, s2, q, c, d], reversed)) = best else {
            return false;
        };
        self.journal.clear();
        let l0 = self.length;
        // Reading from p towards s1: p [s1..s2] [q..c] d, made into
        // p [q..c] [s1..s2] d, or with the segment reversed.
        self.move2(p, s1, c, d);
        self.journal.push([p, s1, c, d]);
        self.move2(p, c, q, s2);
        self.journal.push([p, c, q, s2]);
        if !reversed {
            self.move2(c, s2, s1, d);
            self.journal.push([c, s2, s1, d]);
        }
        self.length = l0 - gain;
        let touched: Vec<usize> = self.journal.iter().flatten().copied().collect();
        touched.into_iter().for_each(|v| self.push(v));
        true
    }

    /// Offers every insertion of the segment `s1..s2` (between `p` and `q`,
    /// read in direction `forward`) next to a candidate of either end.
    fn or_opt_insertions(
        &self,
        p: usize,
        s1: usize,
        s2: usize,
        q: usize,
        forward: bool,
        best: &mut Option<(f64, [usize; 6], bool)>,
    ) {
        let removal = self.cost(p, s1) + self.cost(s2, q) - self.cost(p, q);
        if removal <= EPS {
            return;
        }
        let inside = |v: usize| self.on_segment(s1, s2, v, forward);
        for (end, other) in [(s1, s2), (s2, s1)] {
            for &(x, d_ex) in &self.cand[end] {
                let g1 = removal - d_ex;
                if g1 <= EPS {
                    break;
                }
                if inside(x) {
                    continue;
                }
                let (x_next, x_prev) = self.step(x, forward);
                for (y, after) in [(x_next, true), (x_prev, false)] {
                    if inside(y) {
                        continue;
                    }
                    // The edge (c, d) with d after c, reading p -> s1.
                    let (c, d) = if after { (x, y) } else { (y, x) };
                    if c == q || d == p {
                        continue;
                    }
                    let gain = g1 + self.cost(c, d) - self.cost(other, y);
                    if gain > EPS && best.is_none_or(|b| gain > b.0) {
                        // s1 next to c: kept in its orientation; next to d: reversed.
                        let reversed = (end == s1) != after;
                        *best = Some((gain, [p, s1, s2, q, c, d], reversed));
                    }
                }
            }
        }
    }

    /// True when `v` is one of the (at most three) vertices from `s1` to `s2`.
    #[inline(always)]
    fn on_segment(&self, s1: usize, s2: usize, v: usize, forward: bool) -> bool {
        let mut u = s1;
        loop {
            if u == v {
                return true;
            }
            if u == s2 {
                return false;
            }
            u = self.step(u, forward).0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::tour_length as recomputed;
    use super::super::{Search, candidates};
    use crate::metric::{Instance, Metric};
    use crate::nn::nearest_neighbour;
    use crate::points::{fibonacci_sphere, uniform_sphere};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// The tour's edges as sorted pairs.
    fn edges(s: &Search) -> Vec<(usize, usize)> {
        let mut e: Vec<(usize, usize)> = (0..s.size())
            .map(|i| {
                let (a, b) = (s.order[i], s.order[(i + 1) % s.size()]);
                (a.min(b), a.max(b))
            })
            .collect();
        e.sort();
        e
    }

    #[test]
    fn every_move_is_the_segment_moved_and_gains_what_it_promised() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut moves = 0;
        for metric in [Metric::Geodesic, Metric::PanTilt] {
            for n in [7, 12, 40, 150] {
                let inst = Instance::new(uniform_sphere(n, &mut rng), metric);
                let nn = nearest_neighbour(&inst, 0).order;
                let mut s = Search::new(&inst, 0, &nn, candidates::nearest(&inst, 6), 5, true);
                for v in (0..n).cycle().take(10 * n) {
                    let (before, old_edges) = (s.length, edges(&s));
                    if !s.improve_or_opt(v) {
                        assert_eq!(edges(&s), old_edges);
                        continue;
                    }
                    moves += 1;
                    assert!(s.length < before);
                    assert!((s.length - recomputed(&s)).abs() < 1e-9);
                    assert!(s.order.iter().enumerate().all(|(i, &u)| s.pos[u] == i));
                    // An Or-opt move exchanges exactly three edges.
                    let new_edges = edges(&s);
                    let kept = new_edges.iter().filter(|e| old_edges.contains(e)).count();
                    assert_eq!(kept, s.size() - 3, "{metric:?} n={n}");
                }
            }
        }
        assert!(moves > 20, "{moves}");
    }

    #[test]
    fn a_point_left_out_of_its_row_is_moved_back() {
        // Fibonacci points visited in index order (a good tour there) except
        // that point 5 comes last: the only improving three-edge change is
        // to put it back, which the Or-opt move finds from point 5.
        let n = 30;
        let inst = Instance::new(fibonacci_sphere(n), Metric::Geodesic);
        let mut path: Vec<usize> = (0..n).filter(|&v| v != 5).collect();
        path.push(5);
        let mut s = Search::new(&inst, 0, &path, candidates::nearest(&inst, 6), 1, true);
        let before = s.length;
        assert!(s.improve_or_opt(5));
        assert!(s.length < before);
        // 5 is no longer the path's end (next to the phantom, vertex n).
        assert!(s.pred(5) != n && s.succ(5) != n);
    }
}
