//! Strong heuristic for the shortest Hamiltonian path with a fixed start and a
//! free end: iterated Lin-Kernighan-style local search.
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
//! Start: the greedy-edge path ([`greedy`]). Local search ([`three_opt`]):
//! sequential 2- and 3-opt moves on candidate neighbour lists, chained
//! Lin-Kernighan style up to `lk_depth` moves, with a work queue of "dirty"
//! vertices (don't-look bits); optionally Or-opt segment moves ([`or_opt`])
//! where the scan finds nothing. Perturbation: a segment-local double bridge
//! (three consecutive tour segments of random length within a window
//! reordered, which no sequential 3-opt move undoes), kept when the
//! re-optimised tour is no longer. All randomness comes from a seeded
//! ChaCha8 stream, so results are reproducible for a seed.

use crate::exact::exact_shp;
use crate::metric::{Instance, MAX_DISTANCE, Metric};
use crate::path::ShpPath;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::VecDeque;

mod candidates;
mod greedy;
mod or_opt;
mod three_opt;

/// Knobs of the iterated local search.
#[derive(Debug, Clone, Copy)]
pub struct HeuristicOptions {
    /// Candidate neighbours per vertex.
    pub neighbours: usize,
    /// Number of double-bridge perturbations.
    pub kicks: usize,
    /// Largest total length (in tour positions) of the three reordered segments.
    pub kick_window: usize,
    /// Most moves in one Lin-Kernighan chain (1: plain 3-opt).
    pub lk_depth: usize,
    /// Pan-tilt only: nearest candidates per quadrant of (d pan, d tilt) in
    /// the second of two half-budget searches ([`candidates`]); 0: one
    /// search on the nearest lists, as for the geodesic metric.
    pub quadrant_neighbours: usize,
    /// Or-opt moves ([`or_opt`]) for a vertex where the Lin-Kernighan scan
    /// finds nothing.
    pub or_opt: bool,
    pub seed: u64,
}

impl Default for HeuristicOptions {
    fn default() -> Self {
        HeuristicOptions {
            neighbours: 6,
            kicks: 2000,
            kick_window: 50,
            lk_depth: 12,
            quadrant_neighbours: 1,
            or_opt: false,
            seed: 0,
        }
    }
}

/// Phantom-edge cost to every vertex but the start; see the module doc.
const BIG: f64 = 4.0 * MAX_DISTANCE;
/// Smallest gain counted as an improvement.
const EPS: f64 = 1e-12;

/// Heuristic SHP from `start`, from the greedy-edge path.
pub fn heuristic_shp(inst: &Instance, start: usize, opts: &HeuristicOptions) -> ShpPath {
    let n = inst.len();
    if n <= 4 {
        return exact_shp(inst, start);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    let search = |cand: Vec<Vec<(usize, f64)>>, kicks: usize, rng: &mut ChaCha8Rng| {
        let init = greedy::greedy_path(inst, start, &cand);
        Search::new(inst, start, &init, cand, opts.lk_depth, opts.or_opt).iterate(
            rng,
            kicks,
            opts.kick_window,
        )
    };
    let nearest = candidates::nearest(inst, opts.neighbours);
    if inst.metric != Metric::PanTilt || opts.quadrant_neighbours == 0 {
        return search(nearest, opts.kicks, &mut rng);
    }
    // Pan-tilt: half the kicks on each neighbourhood, independently (their
    // local optima differ: each finds the shorter path at sizes where the
    // other stalls); the shorter path is kept, the first on a tie.
    let half = opts.kicks / 2;
    let a = search(nearest, half, &mut rng);
    let quadrant = candidates::quadrant(inst, opts.neighbours, opts.quadrant_neighbours);
    let b = search(quadrant, opts.kicks - half, &mut rng);
    if b.length < a.length { b } else { a }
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
    /// Most moves in one Lin-Kernighan chain.
    lk_depth: usize,
    /// The 2-opt exchanges of the current chain, to undo it.
    journal: Vec<[usize; 4]>,
    chain_removed: Vec<(usize, usize)>,
    chain_added: Vec<(usize, usize)>,
    /// Or-opt moves when the Lin-Kernighan scan finds nothing.
    or_opt: bool,
}

impl<'a> Search<'a> {
    fn new(
        inst: &'a Instance,
        start: usize,
        path: &[usize],
        cand: Vec<Vec<(usize, f64)>>,
        lk_depth: usize,
        or_opt: bool,
    ) -> Self {
        let n = inst.len();
        let phantom = n;
        let mut order = vec![phantom];
        order.extend_from_slice(path);
        let mut pos = vec![0; n + 1];
        order.iter().enumerate().for_each(|(i, &v)| pos[v] = i);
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
            lk_depth,
            journal: vec![],
            chain_removed: vec![],
            chain_added: vec![],
            or_opt,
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

    /// Local search, then `kicks` double-bridge kicks, each kept when the
    /// re-optimised tour is no longer; the path of the final tour.
    fn iterate(mut self, rng: &mut ChaCha8Rng, kicks: usize, window: usize) -> ShpPath {
        self.local_search();
        let (mut saved_order, mut saved_pos) = (self.order.clone(), self.pos.clone());
        for _ in 0..kicks {
            saved_order.copy_from_slice(&self.order);
            saved_pos.copy_from_slice(&self.pos);
            let before = self.length;
            self.double_bridge(rng, window);
            self.local_search();
            if self.length > before {
                self.order.copy_from_slice(&saved_order);
                self.pos.copy_from_slice(&saved_pos);
                self.length = before;
            }
        }
        self.into_path()
    }

    fn local_search(&mut self) {
        while let Some(a) = self.queue.pop_front() {
            self.queued[a] = false;
            if self.improve_3opt(a) || (self.or_opt && self.improve_or_opt(a)) {
                self.push(a);
            }
        }
    }

    /// Reorders three consecutive tour segments B C D as D C B, each kept in
    /// its direction: a double bridge (two alternating cycles of two
    /// exchanges each), which no sequential 3-opt move undoes.
    fn double_bridge(&mut self, rng: &mut ChaCha8Rng, window: usize) {
        let size = self.size();
        let w = window.min(size - 1).max(3);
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
        let (a, b0, b1, c0, c1, d0, d1, e) = (
            v(0),
            v(1),
            v(o1),
            v(o1 + 1),
            v(o2),
            v(o2 + 1),
            v(o3),
            v(o3 + 1),
        );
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
    use crate::nn::nearest_neighbour;
    use crate::points::{fibonacci_sphere, uniform_sphere};

    #[test]
    fn heuristic_finds_the_exact_optimum_on_small_instances() {
        let mut rng = ChaCha8Rng::seed_from_u64(77);
        let opts = HeuristicOptions {
            kicks: 200,
            ..Default::default()
        };
        let mut cases = 0;
        for (metric, or_opt) in [
            (Metric::Geodesic, false),
            (Metric::Geodesic, true),
            (Metric::PanTilt, false),
            (Metric::PanTilt, true),
        ] {
            let opts = HeuristicOptions { or_opt, ..opts };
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
        assert_eq!(cases, 4 * 11 * 6);
    }

    #[test]
    fn pan_tilt_keeps_the_shorter_of_its_two_searches() {
        let inst = Instance::new(fibonacci_sphere(250), Metric::PanTilt);
        let both = HeuristicOptions {
            kicks: 400,
            seed: 3,
            ..Default::default()
        };
        let one = |kicks| {
            heuristic_shp(
                &inst,
                0,
                &HeuristicOptions {
                    kicks,
                    quadrant_neighbours: 0,
                    ..both
                },
            )
        };
        let h = heuristic_shp(&inst, 0, &both);
        assert!(h.is_hamiltonian_from(0, 250));
        assert!((h.length - inst.path_length(&h.order)).abs() < 1e-9);
        // Its first half is the one-search run with half the kicks.
        assert!(h.length <= one(200).length);
        assert_eq!(h, heuristic_shp(&inst, 0, &both));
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
        let nn = nearest_neighbour(&inst, 3).order;
        let mut s = Search::new(&inst, 3, &nn, candidates::nearest(&inst, 8), 12, true);
        s.local_search();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for _ in 0..50 {
            let before = s.length;
            s.double_bridge(&mut rng, 30);
            // A kick changes four edges, and the tracked length with them.
            assert!((s.length - tour_length(&s)).abs() < 1e-9);
            assert_ne!(s.length, before);
            s.local_search();
            assert!((s.length - tour_length(&s)).abs() < 1e-9, "{}", s.length);
        }
    }

    /// The search's tour length summed afresh (the tracked one must match).
    pub(super) fn tour_length(s: &Search) -> f64 {
        (0..s.size())
            .map(|i| s.cost(s.order[i], s.order[(i + 1) % s.size()]))
            .sum()
    }

    #[test]
    fn double_bridge_reorders_three_segments_in_place() {
        let inst = Instance::new(fibonacci_sphere(20), Metric::Geodesic);
        let path: Vec<usize> = (0..20).collect();
        let mut s = Search::new(&inst, 0, &path, candidates::nearest(&inst, 5), 1, false);
        // Tour: phantom 0 1 .. 19. After position 2: B = 2 3, C = 4, D = 5 6 7.
        s.double_bridge_at(2, 2, 3, 6);
        let want = [20, 0, 1, 5, 6, 7, 4, 2, 3, 8];
        assert_eq!(&s.order[..10], &want);
        assert!(s.order.iter().enumerate().all(|(i, &v)| s.pos[v] == i));
        assert!((s.length - tour_length(&s)).abs() < 1e-12);
    }
}
