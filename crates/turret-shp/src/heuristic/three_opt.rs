//! Lin-Kernighan-style local search (Lin and Kernighan 1973) whose basic
//! move is a sequential 3-opt move, evaluated by position tests as in
//! Helsgaun's LKH so that only moves that are made touch the tour.
//!
//! From `t1` and a tour neighbour `t2`, remove `(t1, t2)`, add `(t2, t3)` for
//! a candidate `t3` of `t2` with positive partial gain, remove `(t3, t4)` for
//! either tour neighbour `t4` of `t3`. With `t4` on the `t2` side the tour
//! closes by adding `(t4, t1)` (a 2-opt move) or goes one level deeper; with
//! `t4` on the far side `(t2, t3)` closes a cycle that a third exchange
//! `(t5, t6)` inside it must break (a segment insertion, with or without
//! reversal: the pure 3-opt moves a chain of 2-opt moves cannot reach
//! through improving steps). The first improving move found is made, as one
//! to three 2-opt exchanges. When there is none, the valid move with the
//! largest open gain is made tentatively and the search continues from `t1`
//! and its new neighbour (the LK chain), the gain counted from the chain's
//! start, until a move improves on the starting tour or the chain is
//! `lk_depth` moves long; then it is undone. Edges the chain removed are
//! not added back, nor added edges removed.

use super::{EPS, Search};

/// Which tour exchanges make up a sequential move, all from one `t1`.
#[derive(Debug, Clone, Copy)]
enum Move {
    /// Remove (t1,t2),(t3,t4); add (t2,t3),(t4,t1).
    Two { t2: usize, t3: usize, t4: usize },
    /// Remove (t1,t2),(t3,t4),(t5,t6); add (t2,t3),(t4,t5),(t6,t1).
    Three {
        t2: usize,
        t3: usize,
        t4: usize,
        t5: usize,
        t6: usize,
        /// t4 follows t3 seen from t1 -> t2 (the first exchange alone would
        /// split the tour).
        far: bool,
        /// t6 follows t5 seen from t1 -> t2.
        t6_after: bool,
    },
}

/// The edge `{a, b}` as an ordered pair, to compare.
#[inline(always)]
fn edge(a: usize, b: usize) -> (usize, usize) {
    (a.min(b), a.max(b))
}

/// A scan's results: the first improving move and the valid move with the
/// largest open gain (what the chain continues with).
type Scan = (Option<(f64, Move)>, Option<(f64, Move)>);

impl Search<'_> {
    /// From `t1`, the first improving sequential 2- or 3-opt move; when there
    /// is none, a Lin-Kernighan chain: the move with the largest open gain
    /// is made tentatively and the search goes on from `t1` and the new
    /// neighbour, up to `lk_depth` moves, with the gain counted from the
    /// start of the chain. Nothing improving: the chain is undone.
    pub(super) fn improve_3opt(&mut self, t1: usize) -> bool {
        let l0 = self.length;
        self.journal.clear();
        self.chain_removed.clear();
        self.chain_added.clear();
        let mut t2: Option<usize> = None;
        let mut g0 = 0.0;
        for depth in 0..self.lk_depth.max(1) {
            let dirs: &[bool] = match t2 {
                None => &[true, false],
                Some(t2) if self.succ(t1) == t2 => &[true],
                Some(_) => &[false],
            };
            let mut open: Option<(f64, Move)> = None;
            for &forward in dirs {
                let base = t2.map(|_| g0);
                let (found, o) = self.scan(t1, forward, base);
                if let Some((gain, mv)) = found {
                    self.apply(t1, mv);
                    self.length = l0 - gain;
                    let touched: Vec<usize> = self.journal.iter().flatten().copied().collect();
                    touched.into_iter().for_each(|v| self.push(v));
                    return true;
                }
                if let Some(o) = o
                    && open.is_none_or(|b| o.0 > b.0)
                {
                    open = Some(o);
                }
            }
            let Some((g, mv)) = open else {
                break;
            };
            if depth + 1 >= self.lk_depth {
                break;
            }
            let last = self.apply(t1, mv);
            self.length = l0 - (g - self.cost(t1, last));
            t2 = Some(last);
            g0 = g;
        }
        while let Some([a, b, c, d]) = self.journal.pop() {
            self.move2(a, c, b, d);
        }
        self.length = l0;
        false
    }

    /// Next and previous vertex when the tour is read so that `t2` follows `t1`.
    #[inline(always)]
    pub(super) fn step(&self, v: usize, forward: bool) -> (usize, usize) {
        if forward {
            (self.succ(v), self.pred(v))
        } else {
            (self.pred(v), self.succ(v))
        }
    }

    /// True when `b` lies on the path from `a` to `c` in reading direction `forward`.
    #[inline(always)]
    fn between(&self, a: usize, b: usize, c: usize, forward: bool) -> bool {
        let (a, b, c) = (self.pos[a], self.pos[b], self.pos[c]);
        if forward {
            self.offset(a, b) <= self.offset(a, c)
        } else {
            self.offset(b, a) <= self.offset(c, a)
        }
    }

    /// Inside a chain, an edge it removed is not added back and an edge it
    /// added is not removed (Lin and Kernighan's rule; it also ends chains).
    #[inline(always)]
    fn tabu(&self, add: (usize, usize), remove: (usize, usize)) -> bool {
        !self.chain_added.is_empty()
            && (self.chain_removed.contains(&edge(add.0, add.1))
                || self.chain_added.contains(&edge(remove.0, remove.1)))
    }

    /// Every sequential move from `t1` with `t2` after it in direction
    /// `forward`; `base` is the chain's open gain so far (none: the first
    /// move, whose removed edge (t1, t2) is the base).
    fn scan(&self, t1: usize, forward: bool, base: Option<f64>) -> Scan {
        let (t2, _) = self.step(t1, forward);
        let g0 = base.unwrap_or_else(|| self.cost(t1, t2));
        let mut open: Option<(f64, Move)> = None;
        let mut offer_open = |g: f64, mv: Move| {
            if g > EPS && open.is_none_or(|b| g > b.0) {
                open = Some((g, mv));
            }
        };
        for &(t3, d23) in &self.cand[t2] {
            let g1 = g0 - d23;
            if g1 <= EPS {
                break;
            }
            let (t3_next, t3_prev) = self.step(t3, forward);
            if t3 == t1 || t3_next == t2 || t3_prev == t2 {
                continue;
            }
            for (t4, far) in [(t3_prev, false), (t3_next, true)] {
                // A far t4 = t1 would move t1 alone: Or-opt's move.
                if far && t4 == t1 || self.tabu((t2, t3), (t3, t4)) {
                    continue;
                }
                let gg1 = g1 + self.cost(t3, t4);
                if !far {
                    let mv = Move::Two { t2, t3, t4 };
                    let gain = gg1 - self.cost(t1, t4);
                    if gain > EPS {
                        return (Some((gain, mv)), None);
                    }
                    offer_open(gg1, mv);
                }
                for &(t5, d45) in &self.cand[t4] {
                    let g2 = gg1 - d45;
                    if g2 <= EPS {
                        break;
                    }
                    if t5 == t3 || t5 == t1 {
                        continue;
                    }
                    let (t5_next, t5_prev) = self.step(t5, forward);
                    let t6s: [Option<(usize, bool)>; 2] = if far {
                        // t5 must lie in the cycle t2..t3, and so must t6.
                        if !self.between(t2, t5, t3, forward) {
                            continue;
                        }
                        [
                            (t5 != t3).then_some((t5_next, true)),
                            (t5 != t2).then_some((t5_prev, false)),
                        ]
                    } else {
                        // After the 2-opt exchange the path t2..t4 runs backwards,
                        // so the neighbour of t5 towards t1 flips side there.
                        let t6 = if self.between(t2, t5, t4, forward) {
                            (t5_next, true)
                        } else {
                            (t5_prev, false)
                        };
                        [(t6.0 != t4).then_some(t6), None]
                    };
                    for (t6, t6_after) in t6s.into_iter().flatten() {
                        if self.tabu((t4, t5), (t5, t6)) {
                            continue;
                        }
                        let g3 = g2 + self.cost(t5, t6);
                        let mv = Move::Three {
                            t2,
                            t3,
                            t4,
                            t5,
                            t6,
                            far,
                            t6_after,
                        };
                        let gain = g3 - self.cost(t1, t6);
                        if gain > EPS {
                            return (Some((gain, mv)), None);
                        }
                        offer_open(g3, mv);
                    }
                }
            }
        }
        (None, open)
    }

    /// Carries out `mv` as 2-opt exchanges (each logged in the journal, so a
    /// chain can be undone) and returns the vertex now next to `t1`.
    fn apply(&mut self, t1: usize, mv: Move) -> usize {
        match mv {
            Move::Two { t2, t3, t4 } => {
                self.chain_removed.extend([edge(t1, t2), edge(t3, t4)]);
                self.chain_added.extend([edge(t2, t3), edge(t4, t1)]);
                self.flip(t1, t2, t4, t3);
                t4
            }
            Move::Three {
                t2,
                t3,
                t4,
                t5,
                t6,
                far,
                t6_after,
            } => {
                self.chain_removed
                    .extend([edge(t1, t2), edge(t3, t4), edge(t5, t6)]);
                self.chain_added
                    .extend([edge(t2, t3), edge(t4, t5), edge(t6, t1)]);
                if !far {
                    // Two 2-opt exchanges in sequence.
                    self.flip(t1, t2, t4, t3);
                    self.flip(t1, t4, t6, t5);
                } else if t6_after {
                    // t6 follows t5 (reading t1 -> t2): `t1 [t2..t5] [t6..t3]
                    // t4` becomes `t1 [t6..t3] [t2..t5] t4`, as three
                    // reversals: the whole block, then each part back.
                    self.flip(t1, t2, t3, t4);
                    self.flip(t1, t3, t6, t5);
                    self.flip(t3, t5, t2, t4);
                } else {
                    // t6 precedes t5: reverse t2..t6 and t5..t3 in place.
                    self.flip(t1, t2, t6, t5);
                    self.flip(t2, t5, t3, t4);
                }
                t6
            }
        }
    }

    /// A logged 2-opt exchange ([`Search::move2`]).
    fn flip(&mut self, a: usize, b: usize, c: usize, d: usize) {
        self.move2(a, b, c, d);
        self.journal.push([a, b, c, d]);
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::tour_length as recomputed;
    use super::super::{Search, candidates};
    use crate::metric::{Instance, Metric};
    use crate::nn::nearest_neighbour;
    use crate::points::uniform_sphere;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn every_applied_move_gains_what_it_promised() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for metric in [Metric::Geodesic, Metric::PanTilt] {
            for n in [6, 9, 15, 40, 120] {
                let inst = Instance::new(uniform_sphere(n, &mut rng), metric);
                let nn = nearest_neighbour(&inst, 0).order;
                let mut s = Search::new(&inst, 0, &nn, candidates::nearest(&inst, 6), 5, false);
                for t1 in (0..n).cycle().take(20 * n) {
                    let before = s.length;
                    let order = s.order.clone();
                    if s.improve_3opt(t1) {
                        assert!(s.length < before);
                    } else {
                        // An unsuccessful chain leaves the same cyclic tour.
                        let k = order.iter().position(|&v| v == s.order[0]).unwrap();
                        let mut rot: Vec<usize> =
                            order[k..].iter().chain(&order[..k]).copied().collect();
                        if rot != s.order {
                            rot[1..].reverse();
                        }
                        assert_eq!(rot, s.order);
                        assert_eq!(s.length, before);
                    }
                    let exact = recomputed(&s);
                    assert!(
                        (s.length - exact).abs() < 1e-9,
                        "{metric:?} n={n}: {} vs {exact}",
                        s.length
                    );
                }
            }
        }
    }
}
