//! Strong heuristic for the shortest Hamiltonian path with a fixed start and a
//! free end: iterated local search over 2-opt and Or-opt moves.
//!
//! The open path is solved as a closed tour through one extra *phantom*
//! vertex, as the paper does with Concorde (Sec. III-A, after Jonker and
//! Volgenant's asymmetric-to-symmetric reduction): the phantom is at distance
//! 0 from the start and at a large constant `BIG` from every other vertex. A
//! tour then costs `path + BIG` when the phantom sits between the start and
//! the path's end, and at least `path' + 2 BIG` otherwise; since a fixed-start
//! path is at most one edge (<= pi) longer than a free path, `BIG > 3 pi`
//! makes every improving move keep the phantom next to the start. Cutting the
//! tour at the phantom returns the path, and both path ends stay free to move
//! (a 2-opt move through the phantom edge is a change of the end vertex).
//!
//! Local search: 2-opt and Or-opt (segments of 1-3 vertices, both
//! orientations) on candidate neighbour lists with a work queue of "dirty"
//! vertices (don't-look bits). Perturbation: a segment-local double bridge
//! (swap two consecutive tour segments of random length below a window),
//! kept when the re-optimised tour is no longer. All randomness comes from a
//! seeded ChaCha8 stream, so results are reproducible for a seed.

use crate::exact::exact_shp;
use crate::metric::{Instance, MAX_DISTANCE};
use crate::nn::nearest_neighbour;
use crate::path::ShpPath;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::VecDeque;

mod three_opt;

/// Knobs of the iterated local search.
#[derive(Debug, Clone, Copy)]
pub struct HeuristicOptions {
    /// Candidate neighbours per vertex.
    pub neighbours: usize,
    /// Number of double-bridge perturbations.
    pub kicks: usize,
    /// Largest total length (in tour positions) of the two swapped segments.
    pub kick_window: usize,
    pub seed: u64,
    /// Extra candidates: the nearest this many in each (pan, tilt) quadrant.
    pub quadrant_neighbours: usize,
    /// Sequential 3-opt moves (else 2-opt only) besides Or-opt.
    pub three_opt: bool,
}

impl Default for HeuristicOptions {
    fn default() -> Self {
        HeuristicOptions {
            neighbours: 10,
            kicks: 2000,
            kick_window: 50,
            seed: 0,
            quadrant_neighbours: 0,
            three_opt: false,
        }
    }
}

/// Phantom-edge cost to every vertex but the start; see the module doc.
const BIG: f64 = 4.0 * MAX_DISTANCE;
/// Smallest gain counted as an improvement.
const EPS: f64 = 1e-12;

/// Heuristic SHP from `start`, seeded with the nearest-neighbour path.
pub fn heuristic_shp(inst: &Instance, start: usize, opts: &HeuristicOptions) -> ShpPath {
    let n = inst.len();
    if n <= 4 {
        return exact_shp(inst, start);
    }
    let init = nearest_neighbour(inst, start);
    let mut search = Search::new(inst, start, &init.order, opts);
    search.local_search();
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    let (mut saved_order, mut saved_pos) = (search.order.clone(), search.pos.clone());
    for _ in 0..opts.kicks {
        saved_order.copy_from_slice(&search.order);
        saved_pos.copy_from_slice(&search.pos);
        let before = search.length;
        if three_opt::flag("XK4") {
            search.double_bridge4(&mut rng, opts.kick_window);
        } else {
            search.double_bridge(&mut rng, opts.kick_window);
        }
        search.local_search();
        if search.length > before {
            search.order.copy_from_slice(&saved_order);
            search.pos.copy_from_slice(&saved_pos);
            search.length = before;
        }
    }
    search.into_path()
}

struct Search<'a> {
    inst: &'a Instance,
    start: usize,
    phantom: usize,
    /// Candidate neighbours of each vertex with their distances, closest first.
    cand: Vec<Vec<(usize, f64)>>,
    order: Vec<usize>,
    pos: Vec<usize>,
    length: f64,
    queue: VecDeque<usize>,
    queued: Vec<bool>,
    three_opt: bool,
}

impl<'a> Search<'a> {
    fn new(inst: &'a Instance, start: usize, path: &[usize], opts: &HeuristicOptions) -> Self {
        let n = inst.len();
        let phantom = n;
        let mut order = vec![phantom];
        order.extend_from_slice(path);
        let mut pos = vec![0; n + 1];
        order.iter().enumerate().for_each(|(i, &v)| pos[v] = i);
        let mut cand: Vec<Vec<(usize, f64)>> = inst
            .quadrant_neighbour_lists(opts.neighbours, opts.quadrant_neighbours)
            .into_iter()
            .enumerate()
            .map(|(i, l)| l.into_iter().map(|j| (j, inst.dist(i, j))).collect())
            .collect();
        cand.push(vec![]);
        let mut s = Search {
            inst,
            start,
            phantom,
            cand,
            order,
            pos,
            length: 0.0,
            queue: VecDeque::new(),
            queued: vec![false; n + 1],
            three_opt: opts.three_opt,
        };
        s.length = (0..=n)
            .map(|i| s.cost(s.order[i], s.order[(i + 1) % (n + 1)]))
            .sum();
        (0..n).for_each(|v| s.push(v));
        s
    }

    #[inline(always)]
    fn cost(&self, i: usize, j: usize) -> f64 {
        if i == self.phantom || j == self.phantom {
            if i + j - self.phantom == self.start {
                0.0
            } else {
                BIG
            }
        } else {
            self.inst.dist(i, j)
        }
    }

    #[inline(always)]
    fn size(&self) -> usize {
        self.order.len()
    }

    #[inline(always)]
    fn succ(&self, v: usize) -> usize {
        let p = self.pos[v] + 1;
        self.order[if p == self.size() { 0 } else { p }]
    }

    #[inline(always)]
    fn pred(&self, v: usize) -> usize {
        let p = self.pos[v];
        self.order[if p == 0 { self.size() - 1 } else { p - 1 }]
    }

    /// Steps forward from tour position `from` to position `to`, in `0..size`.
    #[inline(always)]
    fn offset(&self, from: usize, to: usize) -> usize {
        if to >= from {
            to - from
        } else {
            to + self.size() - from
        }
    }

    fn push(&mut self, v: usize) {
        if v != self.phantom && !self.queued[v] {
            self.queued[v] = true;
            self.queue.push_back(v);
        }
    }

    /// Reverses the tour path from `x` forward to `y`, or equivalently (same
    /// cyclic tour, read backwards) its complement when that is shorter.
    fn reverse_path(&mut self, x: usize, y: usize) {
        let size = self.size();
        let (mut i, mut j) = (self.pos[x], self.pos[y]);
        let mut len = (j + size - i) % size + 1;
        if 2 * len > size {
            (i, j) = ((j + 1) % size, (i + size - 1) % size);
            len = size - len;
        }
        for _ in 0..len / 2 {
            let (a, b) = (self.order[i], self.order[j]);
            self.order[i] = b;
            self.pos[b] = i;
            self.order[j] = a;
            self.pos[a] = j;
            i = if i + 1 == size { 0 } else { i + 1 };
            j = if j == 0 { size - 1 } else { j - 1 };
        }
    }

    /// 2-opt exchange: removes edges (a, b) and (c, d), adds (a, c) and (b, d).
    /// The edges must be parallel (b = succ a and d = succ c, or both pred).
    fn move2(&mut self, a: usize, b: usize, c: usize, d: usize) {
        if self.succ(a) == b {
            self.reverse_path(b, c);
        } else {
            self.reverse_path(a, d);
        }
    }

    fn local_search(&mut self) {
        while let Some(a) = self.queue.pop_front() {
            self.queued[a] = false;
            let better = if self.three_opt {
                self.improve_3opt(a)
            } else {
                self.improve_2opt(a)
            };
            if better || self.improve_or_opt(a) {
                self.push(a);
            }
        }
    }

    fn improve_2opt(&mut self, a: usize) -> bool {
        for forward in [true, false] {
            let b = if forward { self.succ(a) } else { self.pred(a) };
            let d_ab = self.cost(a, b);
            for idx in 0..self.cand[a].len() {
                let (c, d_ac) = self.cand[a][idx];
                let g1 = d_ab - d_ac;
                if g1 <= EPS {
                    break;
                }
                let d = if forward { self.succ(c) } else { self.pred(c) };
                if c == b || d == a {
                    continue;
                }
                let gain = g1 + self.cost(c, d) - self.cost(b, d);
                if gain > EPS {
                    self.move2(a, b, c, d);
                    self.length -= gain;
                    [a, b, c, d].into_iter().for_each(|v| self.push(v));
                    return true;
                }
            }
        }
        false
    }

    /// Tries to move a segment of 1-3 vertices that starts or ends at `a`.
    fn improve_or_opt(&mut self, a: usize) -> bool {
        for seg_len in 1..=3 {
            if self.size() < seg_len + 4 {
                break;
            }
            for a_is_first in [true, false] {
                let (mut f, mut l) = (a, a);
                for _ in 1..seg_len {
                    if a_is_first {
                        l = self.succ(l)
                    } else {
                        f = self.pred(f)
                    }
                }
                if (f == self.phantom || l == self.phantom) && seg_len > 1 {
                    continue;
                }
                if self.try_segment(f, l, seg_len) {
                    return true;
                }
                if seg_len == 1 {
                    break;
                }
            }
        }
        false
    }

    fn in_segment(&self, v: usize, f: usize, seg_len: usize) -> bool {
        self.offset(self.pos[f], self.pos[v]) < seg_len
    }

    /// Best first insertion of the forward segment f..l elsewhere in the tour.
    fn try_segment(&mut self, f: usize, l: usize, seg_len: usize) -> bool {
        let (p, q) = (self.pred(f), self.succ(l));
        let g0 = self.cost(p, f) + self.cost(l, q) - self.cost(p, q);
        if g0 <= EPS {
            return false;
        }
        for end in [f, l] {
            for idx in 0..self.cand[end].len() {
                let (c, d_ec) = self.cand[end][idx];
                let g1 = g0 - d_ec;
                if g1 <= EPS {
                    break;
                }
                if self.in_segment(c, f, seg_len) {
                    continue;
                }
                for (x, y) in [(c, self.succ(c)), (self.pred(c), c)] {
                    if y == p || self.in_segment(x, f, seg_len) || self.in_segment(y, f, seg_len) {
                        continue;
                    }
                    // Which segment end meets x decides the orientation.
                    let f_meets_x = (end == f) == (x == c);
                    let added = if f_meets_x {
                        self.cost(x, f) + self.cost(l, y)
                    } else {
                        self.cost(x, l) + self.cost(f, y)
                    };
                    let gain = g0 + self.cost(x, y) - added;
                    if gain > EPS {
                        self.or_move(f, l, p, q, x, y, f_meets_x);
                        self.length -= gain;
                        [f, l, p, q, x, y].into_iter().for_each(|v| self.push(v));
                        return true;
                    }
                }
            }
        }
        false
    }

    /// Moves segment f..l (between p and q) into edge (x, y), as two or three
    /// 2-opt exchanges: first reversed (x-l..f-y), then flipped if needed.
    #[allow(clippy::too_many_arguments)]
    fn or_move(
        &mut self,
        f: usize,
        l: usize,
        p: usize,
        q: usize,
        x: usize,
        y: usize,
        f_meets_x: bool,
    ) {
        self.move2(p, f, x, y);
        if x != q {
            self.move2(p, x, q, l);
        }
        if f_meets_x && f != l {
            self.move2(x, l, f, y);
        }
    }

    /// Swaps two consecutive tour segments (a segment-local double bridge).
    fn double_bridge(&mut self, rng: &mut ChaCha8Rng, window: usize) {
        let size = self.size();
        let w = window.min(size - 1).max(2);
        let i = rng.random_range(0..size);
        let o1 = rng.random_range(1..w);
        let o2 = rng.random_range(o1 + 1..=w);
        let at = |k: usize| (i + k) % size;
        let ends = [at(0), at(1), at(o1), at(o1 + 1), at(o2), at(o2 + 1)];
        let ends = ends.map(|k| self.order[k]);
        let old: [f64; 3] = [
            self.cost(ends[0], ends[1]),
            self.cost(ends[2], ends[3]),
            self.cost(ends[4], ends[5]),
        ];
        let seg_b: Vec<usize> = (1..=o1).map(|k| self.order[at(k)]).collect();
        let seg_c: Vec<usize> = (o1 + 1..=o2).map(|k| self.order[at(k)]).collect();
        for (k, v) in seg_c.into_iter().chain(seg_b).enumerate() {
            let slot = at(k + 1);
            self.order[slot] = v;
            self.pos[v] = slot;
        }
        // A C B D: new edges a_end-c_start, c_end-b_start, b_end-d_start.
        let new =
            self.cost(ends[0], ends[3]) + self.cost(ends[4], ends[1]) + self.cost(ends[2], ends[5]);
        self.length += new - old.iter().sum::<f64>();
        ends.into_iter().for_each(|v| self.push(v));
    }

    /// Reorders three consecutive tour segments B C D as D C B, each kept in
    /// its direction: a double bridge (two alternating cycles of two
    /// exchanges each), which no sequential 3-opt move undoes.
    fn double_bridge4(&mut self, rng: &mut ChaCha8Rng, window: usize) {
        let size = self.size();
        if three_opt::flag("XNEAR") {
            let v = rng.random_range(0..size - 1);
            let k = self.cand[v].len();
            if k >= 3 {
                let mut pick = [0usize; 3];
                let mut idx: Vec<usize> = (0..k).collect();
                for slot in &mut pick {
                    let r = rng.random_range(0..idx.len());
                    *slot = self.cand[v][idx.swap_remove(r)].0;
                }
                let mut offs = pick.map(|x| (self.pos[x] + size - self.pos[v]) % size);
                offs.sort_unstable();
                return self.double_bridge_at(self.pos[v], offs[0], offs[1], offs[2]);
            }
        }
        let mut w = window.min(size - 1).max(3);
        if three_opt::flag("XGLOBAL") && rng.random_range(0..10) == 0 {
            w = size - 1;
        }
        let i = rng.random_range(0..size);
        let o1 = rng.random_range(1..w - 1);
        let o2 = rng.random_range(o1 + 1..w);
        let o3 = rng.random_range(o2 + 1..=w);
        self.double_bridge_at(i, o1, o2, o3);
    }

    /// The double bridge after tour positions i, i + o1, i + o2, i + o3.
    fn double_bridge_at(&mut self, i: usize, o1: usize, o2: usize, o3: usize) {
        let size = self.size();
        let at = |k: usize| (i + k) % size;
        let v = |k: usize| self.order[at(k)];
        // Junctions a|b, b|c, c|d, d|e by their end vertices.
        let (a, b0, b1, c0, c1, d0, d1, e) =
            (v(0), v(1), v(o1), v(o1 + 1), v(o2), v(o2 + 1), v(o3), v(o3 + 1));
        let old = self.cost(a, b0) + self.cost(b1, c0) + self.cost(c1, d0) + self.cost(d1, e);
        let new = self.cost(a, d0) + self.cost(d1, c0) + self.cost(c1, b0) + self.cost(b1, e);
        let seg = |lo: usize, hi: usize| (lo..=hi).map(v).collect::<Vec<usize>>();
        let (sb, sc, sd) = (seg(1, o1), seg(o1 + 1, o2), seg(o2 + 1, o3));
        for (k, x) in sd.into_iter().chain(sc).chain(sb).enumerate() {
            let slot = at(k + 1);
            self.order[slot] = x;
            self.pos[x] = slot;
        }
        self.length += new - old;
        [a, b0, b1, c0, c1, d0, d1, e]
            .into_iter()
            .for_each(|x| self.push(x));
    }

    /// Cuts the tour at the phantom and returns the path from the start.
    fn into_path(self) -> ShpPath {
        let size = self.size();
        let at_ph = self.pos[self.phantom];
        let step = if self.succ(self.phantom) == self.start {
            1
        } else {
            size - 1
        };
        assert_eq!(
            self.order[(at_ph + step) % size],
            self.start,
            "phantom must stay next to the start"
        );
        let order: Vec<usize> = (1..size)
            .map(|k| self.order[(at_ph + k * step) % size])
            .collect();
        let length = self.inst.path_length(&order);
        ShpPath { order, length }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::exact_shp;
    use crate::metric::Metric;
    use crate::points::{fibonacci_sphere, uniform_sphere};

    #[test]
    fn heuristic_finds_the_exact_optimum_on_small_instances() {
        let mut rng = ChaCha8Rng::seed_from_u64(77);
        let opts = HeuristicOptions {
            kicks: 200,
            ..Default::default()
        };
        let mut cases = 0;
        for metric in [Metric::Geodesic, Metric::PanTilt] {
            for n in 2..=12 {
                for trial in 0..6 {
                    let pts = if trial == 0 {
                        fibonacci_sphere(n)
                    } else {
                        uniform_sphere(n, &mut rng)
                    };
                    let inst = Instance::new(pts, metric);
                    let start = trial % n;
                    let h = heuristic_shp(&inst, start, &opts);
                    let x = exact_shp(&inst, start);
                    assert!(h.is_hamiltonian_from(start, n));
                    assert!(
                        h.length <= x.length + 1e-9,
                        "{metric:?} n={n} trial={trial}: {} vs {}",
                        h.length,
                        x.length
                    );
                    cases += 1;
                }
            }
        }
        assert_eq!(cases, 2 * 11 * 6);
    }

    #[test]
    fn heuristic_improves_on_nn_and_is_deterministic() {
        let inst = Instance::new(fibonacci_sphere(300), Metric::Geodesic);
        let opts = HeuristicOptions {
            kicks: 300,
            seed: 4,
            ..Default::default()
        };
        let a = heuristic_shp(&inst, 0, &opts);
        let b = heuristic_shp(&inst, 0, &opts);
        assert_eq!(a, b);
        assert!(a.is_hamiltonian_from(0, 300));
        assert!(a.length < nearest_neighbour(&inst, 0).length);
    }

    #[test]
    fn tracked_length_matches_recomputed_length() {
        let inst = Instance::new(fibonacci_sphere(120), Metric::PanTilt);
        let opts = HeuristicOptions {
            neighbours: 8,
            ..Default::default()
        };
        let mut s = Search::new(&inst, 3, &nearest_neighbour(&inst, 3).order, &opts);
        s.local_search();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for _ in 0..50 {
            s.double_bridge(&mut rng, 30);
            s.local_search();
        }
        let exact: f64 = (0..s.size())
            .map(|i| s.cost(s.order[i], s.order[(i + 1) % s.size()]))
            .sum();
        assert!((s.length - exact).abs() < 1e-9, "{} vs {exact}", s.length);
    }
}
