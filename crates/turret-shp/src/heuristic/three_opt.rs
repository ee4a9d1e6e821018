//! Sequential 3-opt moves (the first three levels of a Lin-Kernighan step,
//! Lin and Kernighan 1973; evaluated by position tests as in Helsgaun's LKH,
//! so only improving moves touch the tour).
//!
//! From `t1` and a tour neighbour `t2`, remove `(t1, t2)`, add `(t2, t3)` for
//! a candidate `t3` of `t2` with positive partial gain, remove `(t3, t4)` for
//! either tour neighbour `t4` of `t3`. With `t4` on the `t2` side the tour
//! closes by adding `(t4, t1)` (a 2-opt move) or goes one level deeper; with
//! `t4` on the far side `(t2, t3)` closes a cycle that a third exchange
//! `(t5, t6)` inside it must break (a segment insertion, with or without
//! reversal: the pure 3-opt moves a chain of 2-opt moves cannot reach
//! through improving steps). The best move found from `(t1, t2)` is applied
//! as one to three 2-opt exchanges.

use super::{EPS, Search};

pub(crate) fn flag(name: &'static str) -> bool {
    use std::sync::OnceLock;
    static FLAGS: OnceLock<Vec<String>> = OnceLock::new();
    FLAGS
        .get_or_init(|| std::env::vars().map(|(k, _)| k).filter(|k| k.starts_with('X')).collect())
        .iter()
        .any(|k| k == name)
}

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

impl Search<'_> {
    /// Applies the best improving sequential 2- or 3-opt move from `t1`.
    pub(super) fn improve_3opt(&mut self, t1: usize) -> bool {
        let mut best: Option<(f64, Move, usize)> = None;
        for forward in [true, false] {
            if best.is_none() {
                self.best_from(t1, forward, &mut best);
            }
        }
        let Some((gain, mv, t1)) = best else {
            return false;
        };
        self.apply(t1, mv);
        self.length -= gain;
        true
    }

    /// Next and previous vertex when the tour is read so that `t2` follows `t1`.
    #[inline(always)]
    fn step(&self, v: usize, forward: bool) -> (usize, usize) {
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

    fn offer(best: &mut Option<(f64, Move, usize)>, gain: f64, mv: Move, t1: usize) {
        if gain > EPS && best.is_none_or(|b| gain > b.0) {
            *best = Some((gain, mv, t1));
        }
    }

    /// Every sequential move from `t1` with `t2` after it in direction `forward`.
    fn best_from(&self, t1: usize, forward: bool, best: &mut Option<(f64, Move, usize)>) {
        let (t2, _) = self.step(t1, forward);
        let g0 = self.cost(t1, t2);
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
                if far && t4 == t1 {
                    continue;
                }
                let gg1 = g1 + self.cost(t3, t4);
                if !far {
                    Self::offer(best, gg1 - self.cost(t4, t1), Move::Two { t2, t3, t4 }, t1);
                    if best.is_some() {
                        return;
                    }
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
                        let gain = g2 + self.cost(t5, t6) - self.cost(t6, t1);
                        let mv = Move::Three {
                            t2,
                            t3,
                            t4,
                            t5,
                            t6,
                            far,
                            t6_after,
                        };
                        Self::offer(best, gain, mv, t1);
                        if best.is_some() {
                            return;
                        }
                    }
                }
            }
        }
    }

    /// Carries out `mv` as 2-opt exchanges and marks its endpoints dirty.
    fn apply(&mut self, t1: usize, mv: Move) {
        match mv {
            Move::Two { t2, t3, t4 } => {
                self.move2(t1, t2, t4, t3);
                [t1, t2, t3, t4].into_iter().for_each(|v| self.push(v));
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
                if !far {
                    // Two 2-opt exchanges in sequence.
                    self.move2(t1, t2, t4, t3);
                    self.move2(t1, t4, t6, t5);
                } else if t6_after {
                    // t6 follows t5 (reading t1 -> t2): swap the segments
                    // t2..t5 and t6..t3 without reversing either.
                    self.segment_swap(t1, t2, t3, t4, t5, t6);
                } else {
                    // t6 precedes t5: reverse t2..t6 and t5..t3 in place.
                    self.move2(t1, t2, t6, t5);
                    self.move2(t2, t5, t3, t4);
                }
                [t1, t2, t3, t4, t5, t6]
                    .into_iter()
                    .for_each(|v| self.push(v));
            }
        }
    }

    /// `t1 [t2..t5] [t6..t3] t4` becomes `t1 [t6..t3] [t2..t5] t4`, as three
    /// reversals: the whole block, then each part back.
    fn segment_swap(&mut self, t1: usize, t2: usize, t3: usize, t4: usize, t5: usize, t6: usize) {
        self.move2(t1, t2, t3, t4);
        self.move2(t1, t3, t6, t5);
        self.move2(t3, t5, t2, t4);
    }
}

#[cfg(test)]
mod tests {
    use super::super::{HeuristicOptions, Search};
    use crate::metric::{Instance, Metric};
    use crate::nn::nearest_neighbour;
    use crate::points::uniform_sphere;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn recomputed(s: &Search) -> f64 {
        (0..s.size())
            .map(|i| s.cost(s.order[i], s.order[(i + 1) % s.size()]))
            .sum()
    }

    #[test]
    fn every_applied_move_gains_what_it_promised() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for metric in [Metric::Geodesic, Metric::PanTilt] {
            for n in [6, 9, 15, 40, 120] {
                let inst = Instance::new(uniform_sphere(n, &mut rng), metric);
                let opts = HeuristicOptions {
                    neighbours: 6,
                    three_opt: true,
                    ..Default::default()
                };
                let mut s = Search::new(&inst, 0, &nearest_neighbour(&inst, 0).order, &opts);
                for t1 in (0..n).cycle().take(20 * n) {
                    let before = s.length;
                    if s.improve_3opt(t1) {
                        assert!(s.length < before);
                        let exact = recomputed(&s);
                        assert!((s.length - exact).abs() < 1e-9, "{metric:?} n={n}: {} vs {exact}", s.length);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod debug {
    use super::super::{HeuristicOptions, Search};
    use crate::metric::{Instance, Metric};
    use crate::nn::nearest_neighbour;
    use crate::points::fibonacci_sphere;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn debug_kicks() {
        for three in [false, true] {
            let inst = Instance::new(fibonacci_sphere(300), Metric::PanTilt);
            let opts = HeuristicOptions { three_opt: three, ..Default::default() };
            let mut s = Search::new(&inst, 0, &nearest_neighbour(&inst, 0).order, &opts);
            s.local_search();
            let l0 = s.length;
            let mut rng = ChaCha8Rng::seed_from_u64(1);
            let (mut better, mut worse, mut same) = (0, 0, 0);
            for _ in 0..300 {
                let before = s.length;
                let (o, p) = (s.order.clone(), s.pos.clone());
                if three { s.double_bridge4(&mut rng, 50) } else { s.double_bridge(&mut rng, 50) };
                let kicked = s.length;
                s.local_search();
                if s.length > before { worse += 1; s.order = o; s.pos = p; s.length = before; }
                else if s.length < before - 1e-12 { better += 1 } else { same += 1 }
                if worse < 3 { eprintln!("{three} kick {before} -> {kicked} -> {}", s.length); }
            }
            eprintln!("three={three} l0={l0} final={} better={better} worse={worse} same={same}", s.length);
        }
    }
}
