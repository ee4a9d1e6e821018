//! Candidate neighbour lists of the local search.
//!
//! The `k` nearest points, for both metrics; pan-tilt also gets its own
//! neighbourhoods, searched in a second, independent run.
//! Under `max(|d pan|, |d tilt|)` a point's distance ignores the smaller
//! axis turn, so the points on a square around it are all equally near, and
//! on the Fibonacci spiral many of them are tied exactly (same |d pan| when
//! pan dominates); plain "k nearest, ties by index" then keeps an arbitrary
//! few of the tied points and can leave a whole side of the square without a
//! candidate. So the pan-tilt lists (Helsgaun's quadrant neighbours, LKH) take
//! the nearest `per_quadrant` points in each quadrant of (d pan, d tilt)
//! and fill up to `k` with the nearest of the rest, distances within
//! [`TIE_TOLERANCE`] ranked by the smaller sum of the two axis turns (the NN
//! tie rule's second key), then by index.

use crate::metric::{Instance, angle_between, pan_tilt_angles};
use crate::nn::TIE_TOLERANCE;

/// The `k` nearest points of every vertex with their distances, closest
/// first (ties by index), and an empty list for the phantom (index `n`).
pub(super) fn nearest(inst: &Instance, k: usize) -> Vec<Vec<(usize, f64)>> {
    with_distances(inst, inst.neighbour_lists(k))
}

/// Pan-tilt quadrant lists (module doc) with their distances, closest first,
/// and an empty list for the phantom.
pub(super) fn quadrant(inst: &Instance, k: usize, per_quadrant: usize) -> Vec<Vec<(usize, f64)>> {
    with_distances(inst, pan_tilt_lists(inst, k, per_quadrant))
}

fn with_distances(inst: &Instance, lists: Vec<Vec<usize>>) -> Vec<Vec<(usize, f64)>> {
    let mut cand: Vec<Vec<(usize, f64)>> = lists
        .into_iter()
        .enumerate()
        .map(|(i, l)| l.into_iter().map(|j| (j, inst.dist(i, j))).collect())
        .collect();
    cand.push(vec![]);
    cand
}

/// One other point seen from a vertex: distance, second key, index.
#[derive(Clone, Copy)]
struct Near {
    d: f64,
    turns: f64,
    j: usize,
}

/// `a` ranks before `b`: nearer, or tied and with the smaller axis turns, or
/// tied in both and the lower index.
fn before(a: &Near, b: &Near) -> bool {
    if (a.d - b.d).abs() > TIE_TOLERANCE {
        a.d < b.d
    } else if (a.turns - b.turns).abs() > TIE_TOLERANCE {
        a.turns < b.turns
    } else {
        a.j < b.j
    }
}

/// Keeps `list` as the best `cap` entries seen, in rank order.
fn offer(list: &mut Vec<Near>, cap: usize, x: Near) {
    if cap == 0 {
        return;
    }
    let at = list
        .iter()
        .position(|y| before(&x, y))
        .unwrap_or(list.len());
    if at < cap {
        list.insert(at, x);
        list.truncate(cap);
    }
}

fn pan_tilt_lists(inst: &Instance, k: usize, per_quadrant: usize) -> Vec<Vec<usize>> {
    let n = inst.len();
    let k = k.min(n.saturating_sub(1));
    let per_quadrant = per_quadrant.min(k / 4);
    let ang: Vec<(f64, f64)> = inst.points.iter().map(pan_tilt_angles).collect();
    let mut by_tilt: Vec<usize> = (0..n).collect();
    by_tilt.sort_by(|&a, &b| ang[a].1.total_cmp(&ang[b].1).then(a.cmp(&b)));
    let mut rank = vec![0; n];
    by_tilt.iter().enumerate().for_each(|(r, &i)| rank[i] = r);
    (0..n)
        .map(|i| {
            let (pi, ti) = ang[i];
            let mut quadrants: [Vec<Near>; 4] = Default::default();
            let mut nearest: Vec<Near> = Vec::with_capacity(k + 1);
            // A list with no room bounds nothing; one not yet full, everything.
            let worst = |l: &Vec<Near>, cap: usize| match cap {
                0 => f64::NEG_INFINITY,
                _ if l.len() < cap => f64::INFINITY,
                _ => l[cap - 1].d,
            };
            // Sweep outwards in tilt, up then down: the distance is at least
            // the tilt difference, so a direction is done once that exceeds
            // the farthest entry any list it feeds could still replace.
            for dir in [1isize, -1] {
                let mut r = rank[i] as isize + dir;
                while (0..n as isize).contains(&r) {
                    let j = by_tilt[r as usize];
                    let (pj, tj) = ang[j];
                    let up = usize::from(tj >= ti);
                    let bound = worst(&nearest, k)
                        .max(worst(&quadrants[up], per_quadrant))
                        .max(worst(&quadrants[2 + up], per_quadrant));
                    // Slack: the tilt bound holds exactly, the lists rank with a tolerance.
                    if (tj - ti).abs() > bound + 2.0 * TIE_TOLERANCE {
                        break;
                    }
                    let x = Near {
                        d: inst.dist(i, j),
                        turns: angle_between(pi, pj) + (tj - ti).abs(),
                        j,
                    };
                    // Which way the pan turns: the shorter way round.
                    let ccw = (pj - pi).rem_euclid(std::f64::consts::TAU) < std::f64::consts::PI;
                    offer(&mut quadrants[usize::from(ccw) * 2 + up], per_quadrant, x);
                    // k entries of the overall order always cover the fill below.
                    offer(&mut nearest, k, x);
                    r += dir;
                }
            }
            let mut chosen: Vec<Near> = quadrants.concat();
            for x in nearest {
                if chosen.len() >= k {
                    break;
                }
                if !chosen.iter().any(|y| y.j == x.j) {
                    chosen.push(x);
                }
            }
            let mut ranked = Vec::with_capacity(chosen.len());
            chosen.into_iter().for_each(|x| offer(&mut ranked, k, x));
            ranked.into_iter().map(|x| x.j).collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metric::Metric;
    use crate::points::fibonacci_sphere;
    use nalgebra::Vector3;

    /// The same lists from every other point, ranked by a full sort.
    fn brute_force(inst: &Instance, k: usize, per_quadrant: usize) -> Vec<Vec<usize>> {
        let ang: Vec<(f64, f64)> = inst.points.iter().map(pan_tilt_angles).collect();
        (0..inst.len())
            .map(|i| {
                let (pi, ti) = ang[i];
                let mut all: Vec<(Near, usize)> = (0..inst.len())
                    .filter(|&j| j != i)
                    .map(|j| {
                        let (pj, tj) = ang[j];
                        let ccw =
                            (pj - pi).rem_euclid(std::f64::consts::TAU) < std::f64::consts::PI;
                        let q = usize::from(ccw) * 2 + usize::from(tj >= ti);
                        let turns = angle_between(pi, pj) + (tj - ti).abs();
                        (
                            Near {
                                d: inst.dist(i, j),
                                turns,
                                j,
                            },
                            q,
                        )
                    })
                    .collect();
                // Insertion by `before` (the order the lists use).
                let mut sorted: Vec<(Near, usize)> = vec![];
                for x in all.drain(..) {
                    let at = sorted
                        .iter()
                        .position(|y| before(&x.0, &y.0))
                        .unwrap_or(sorted.len());
                    sorted.insert(at, x);
                }
                let mut chosen: Vec<Near> = vec![];
                for q in 0..4 {
                    chosen.extend(
                        sorted
                            .iter()
                            .filter(|x| x.1 == q)
                            .take(per_quadrant)
                            .map(|x| x.0),
                    );
                }
                for x in &sorted {
                    if chosen.len() < k && !chosen.iter().any(|y| y.j == x.0.j) {
                        chosen.push(x.0);
                    }
                }
                sorted
                    .iter()
                    .filter(|x| chosen.iter().any(|y| y.j == x.0.j))
                    .map(|x| x.0.j)
                    .collect()
            })
            .collect()
    }

    #[test]
    fn pruned_quadrant_lists_match_a_full_sort() {
        for n in [7, 60, 211] {
            let inst = Instance::new(fibonacci_sphere(n), Metric::PanTilt);
            for (k, q) in [(6, 1), (8, 2), (6, 0)] {
                assert_eq!(
                    pan_tilt_lists(&inst, k, q),
                    brute_force(&inst, k, q),
                    "n={n} k={k} q={q}"
                );
            }
        }
    }

    #[test]
    fn every_quadrant_gets_a_candidate_although_another_side_is_nearer() {
        let at = |pan: f64, tilt: f64| {
            let (p, t) = (pan.to_radians(), tilt.to_radians());
            Vector3::new(t.cos() * p.cos(), t.cos() * p.sin(), t.sin())
        };
        // From (0, 0): five points close by on the upper right, one farther
        // in each of the other three quadrants.
        let mut pts = vec![at(0.0, 0.0)];
        pts.extend((1..=5).map(|i| at(i as f64, i as f64 * 0.5)));
        pts.extend([at(-20.0, 1.0), at(-20.0, -1.0), at(20.0, -1.0)]);
        let inst = Instance::new(pts, Metric::PanTilt);
        // Nearest only: the five upper-right points and one of the rest.
        assert_eq!(inst.neighbour_lists(6)[0][..5], [1, 2, 3, 4, 5]);
        let l = &pan_tilt_lists(&inst, 6, 1)[0];
        for far in [6, 7, 8] {
            assert!(l.contains(&far), "{l:?} misses {far}");
        }
        assert_eq!(l[..3], [1, 2, 3]);
    }

    #[test]
    fn a_distance_tie_ranks_the_smaller_other_axis_turn_first() {
        let at = |pan: f64, tilt: f64| {
            let (p, t) = (pan.to_radians(), tilt.to_radians());
            Vector3::new(t.cos() * p.cos(), t.cos() * p.sin(), t.sin())
        };
        // Points 1 and 2 are both 30 degrees of pan away (point 1 a rounding
        // error nearer), 2 with the smaller tilt: 2 ranks first.
        let pts = vec![
            at(0.0, 0.0),
            at(30.0 - 1e-13, 10.0),
            at(-30.0, 5.0),
            at(90.0, 0.0),
        ];
        let inst = Instance::new(pts, Metric::PanTilt);
        assert_eq!(pan_tilt_lists(&inst, 3, 0)[0], vec![2, 1, 3]);
    }
}
