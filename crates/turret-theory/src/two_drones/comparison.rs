//! Comparisons across the strategy families: the checks behind the II-C
//! statements that are not single numbers.
//!
//! * [`family_peak`]: a family's largest `r_max` over an alpha1 interval and
//!   where it is (a grid, then argmin's Brent minimiser around the best grid
//!   point), for "the optimal alpha1 is pi/2" and the radial maximum;
//! * [`drone2_start_scan`]: `r_max` as a function of drone 2's start bearing
//!   for the radial and tangent families, to test the paper's placement
//!   (`pi + alpha1` below pi/2, `-alpha1` from pi/2 on) against every other;
//! * [`r_max_with_drone2_further`]: the general optimiser with drone 2
//!   starting `k >= 1` times as far out as drone 1, for "both drones should
//!   start at the same radial distance";
//! * [`rank_families`]: every family's `r_max` at one alpha1, best first,
//!   for the strategy each Fig. 5 panel shows.

use super::engagement::{Leg, drones_margin, engage, turret_options};
use super::escape::wrap;
use super::optimiser::{Reaction, general_legs, general_optimum, params_of};
use super::search::{largest_winning_radius, minimise_1d, nelder_mead};
use super::strategies::{Family, Optimum, Readings, paper_drone2_start, tangent_legs};
use std::f64::consts::PI;

/// The largest `r_max` of `family` over alpha1 in `[lo, hi]`: the best of
/// `grid + 1` evenly spaced samples, refined by Brent within one grid step.
/// The refinement works on the offset from the grid point, so Brent's
/// relative tolerance resolves alpha1 to ~1e-10 even at a kink (the radial
/// maximum at pi/2 is one).
pub fn family_peak(family: Family, rd: &Readings, lo: f64, hi: f64, grid: usize) -> Optimum {
    let r_at = |a: f64| family.optimum(rd, a.clamp(lo, hi)).r_max;
    let step = (hi - lo) / grid.max(1) as f64;
    let best = (0..=grid.max(1))
        .map(|i| lo + step * i as f64)
        .max_by(|a, b| r_at(*a).total_cmp(&r_at(*b)))
        .expect("the grid is not empty");
    let (x, neg) = minimise_1d(&|x| -r_at(best + x), -step, step, 1e-12);
    let alpha1 = if -neg > r_at(best) {
        (best + x).clamp(lo, hi)
    } else {
        best
    };
    family.optimum(rd, alpha1)
}

/// The two first legs of the radial or a tangent family with drone 2 at
/// start bearing `a2` instead of the paper's placement.
pub fn legs_with_start(family: Family, rd: &Readings, alpha1: f64, a2: f64, r: f64) -> [Leg; 2] {
    match family {
        Family::Radial => [
            Leg::from_polar(r, alpha1, alpha1 + PI),
            Leg::from_polar(r, a2, a2 + PI),
        ],
        Family::Tangent(side) => tangent_legs(rd, alpha1, a2, r, side),
        other => {
            panic!("drone 2's start is only free in the radial and tangent families, not {other:?}")
        }
    }
}

/// The survivor test of `family`: the radial family's survivor dives
/// radially, every other family's uses the readings' test.
pub fn survivor_test(family: Family, rd: &Readings) -> super::escape::SurvivorTest {
    if family == Family::Radial {
        super::escape::SurvivorTest::Radial
    } else {
        rd.survivor
    }
}

/// `r_max` of the radial or a tangent family with drone 2 at `a2`.
pub fn r_max_with_start(family: Family, rd: &Readings, alpha1: f64, a2: f64) -> f64 {
    let test = survivor_test(family, rd);
    let margin = |r: f64| {
        drones_margin(
            &legs_with_start(family, rd, alpha1, a2, r),
            rd.v,
            rd.first_target,
            test,
        )
    };
    largest_winning_radius(&margin, rd.v, rd.r_hi).unwrap_or(rd.v)
}

/// Drone 2's start bearings against the paper's placement at one alpha1.
#[derive(Debug, Clone, PartialEq)]
pub struct StartScan {
    pub alpha1: f64,
    /// `(a2, r_max)` on the scan grid over `(-pi, pi]`.
    pub samples: Vec<(f64, f64)>,
    /// The paper's placement and its `r_max`.
    pub paper_start: f64,
    pub paper_r_max: f64,
    /// The best start found (grid, then Brent) and its `r_max`.
    pub best_start: f64,
    pub best_r_max: f64,
}

impl StartScan {
    /// Total width (rad) of the grid starts within `tol` of the best `r_max`:
    /// about one grid step for a unique optimum, more for a flat one.
    pub fn optimal_width(&self, tol: f64) -> f64 {
        let step = 2.0 * PI / self.samples.len() as f64;
        let near = self
            .samples
            .iter()
            .filter(|s| s.1 >= self.best_r_max - tol)
            .count();
        near as f64 * step
    }
}

/// Scans drone 2's start bearing on `n` evenly spaced points of `(-pi, pi]`
/// for the radial or literal tangent family, refines the best one, and
/// evaluates the paper's placement.
pub fn drone2_start_scan(family: Family, rd: &Readings, alpha1: f64, n: usize) -> StartScan {
    let r_at = |a2: f64| r_max_with_start(family, rd, alpha1, a2);
    let step = 2.0 * PI / n as f64;
    let samples: Vec<(f64, f64)> = (1..=n)
        .map(|i| -PI + step * i as f64)
        .map(|a2| (a2, r_at(a2)))
        .collect();
    let &(centre, grid_best) = samples
        .iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .expect("n >= 1");
    let (x, neg) = minimise_1d(&|x| -r_at(centre + x), -step, step, 1e-12);
    let (best_start, best_r_max) = if -neg > grid_best {
        (wrap(centre + x), -neg)
    } else {
        (centre, grid_best)
    };
    let paper_start = paper_drone2_start(alpha1);
    StartScan {
        alpha1,
        samples,
        paper_start,
        paper_r_max: r_at(paper_start),
        best_start,
        best_r_max,
    }
}

/// The general optimiser's legs with drone 2's start moved out to `k r`
/// (its heading, an offset from its own inward radial, is unchanged).
fn legs_drone2_further(alpha1: f64, r: f64, k: f64, x: &[f64]) -> [Leg; 2] {
    let [d1, mut d2] = general_legs(alpha1, r, x);
    d2.start *= k;
    [d1, d2]
}

fn r_max_further(rd: &Readings, alpha1: f64, k: f64, x: &[f64]) -> f64 {
    let margin = |r: f64| {
        drones_margin(
            &legs_drone2_further(alpha1, r, k, x),
            rd.v,
            rd.first_target,
            rd.survivor,
        )
    };
    largest_winning_radius(&margin, rd.v, rd.r_hi).unwrap_or(rd.v)
}

/// Nelder-Mead seeds for [`r_max_with_drone2_further`] at `alpha1`: the
/// general optimum (drones at the same radius) and every family's optimum,
/// as general parameters, each also with the roles swapped. Computed once
/// per alpha1 and reused for every k.
///
/// A swapped seed puts drone 2 at `-alpha1` just inside and just outside the
/// first-target tie (`SWAP_TIE_OFFSET`), with drone 1's heading offset and
/// drone 2's exchanged and mirrored: inside the tie the turret engages drone
/// 2 first, so it is the decoy and drone 1 the survivor. Drone 2's start
/// moves out with k, so which drone is the better decoy changes with k, and
/// the same-radius seeds alone miss the swapped plan (at alpha1 = 1.45,
/// k = 1.05 by 0.29 v).
pub fn further_seeds(rd: &Readings, alpha1: f64) -> Vec<Vec<f64>> {
    let (_, general) = general_optimum(rd, alpha1, Reaction::Fixed);
    let mut seeds = vec![general];
    for f in Family::ALL {
        let o = f.optimum(rd, alpha1);
        seeds.push(params_of(alpha1, &f.legs(rd, alpha1, o.r_max, &o.x), rd.v));
    }
    let a = alpha1.abs();
    let swapped: Vec<Vec<f64>> = seeds
        .iter()
        .flat_map(|x| [-SWAP_TIE_OFFSET, SWAP_TIE_OFFSET].map(|d| vec![-x[2], -(a - d), -x[0]]))
        .collect();
    seeds.extend(swapped);
    seeds
}

/// How far (rad) a role-swapped seed puts drone 2 from the first-target tie
/// `|a2| = alpha1`: well beyond the rule's 1e-9 tie band, well inside the
/// initial simplex (0.1 rad).
const SWAP_TIE_OFFSET: f64 = 1e-3;

/// The best plan with drone 2 starting further out.
#[derive(Debug, Clone, PartialEq)]
pub struct FurtherOptimum {
    /// Drone 1's start radius.
    pub r_max: f64,
    /// General parameters (see [`general_legs`]).
    pub x: Vec<f64>,
    /// Which drone (1 or 2) the turret kills first, just below `r_max`
    /// against its best reply: the decoy of the plan (None if no kill).
    pub decoy: Option<usize>,
    /// Convergence: how many distinct seeds' searches end within
    /// [`CONVERGED_TIE`] v of the best, of how many distinct seeds.
    pub agreeing: usize,
    pub seeds: usize,
    /// What the restart from the best plan (a fresh simplex) gained (>= 0).
    pub restart_gain: f64,
}

/// Margin (in v) within which two searches reach the same r_max.
pub const CONVERGED_TIE: f64 = 1e-6;

/// How [`r_max_with_drone2_further`] spends its searches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Search {
    /// A full Nelder-Mead search (300 iterations) from every seed.
    Full,
    /// A short search (40 iterations) from every seed, then the three best
    /// searched on in full: most seeds end in the same few basins, so this
    /// costs about a third; the restart shows whether it converged.
    Screened,
}

impl Search {
    fn iters(self) -> u64 {
        match self {
            Search::Full => FULL_ITERS,
            Search::Screened => 40,
        }
    }
}

const FULL_ITERS: u64 = 300;
/// Screened plans searched on in full.
const CONTINUED_SEEDS: usize = 3;

/// The best `r_max` (drone 1's start radius) over drone 1's heading and drone
/// 2's start bearing and heading when drone 2 starts `k >= 1` times as far
/// out. Multi-start Nelder-Mead from `seeds` ([`further_seeds`]): seeded at
/// the same-radius optimum and every family's, in both role orders, the
/// search for `k > 1` is at least as well started as the one it is compared
/// with. Its convergence is shown: the best plan is restarted with a fresh
/// simplex, and the seeds that reach the best are counted.
pub fn r_max_with_drone2_further(
    rd: &Readings,
    alpha1: f64,
    k: f64,
    seeds: &[Vec<f64>],
    search: Search,
) -> FurtherOptimum {
    assert!(
        k >= 1.0,
        "drone 2 starts at least as far out as drone 1, got k = {k}"
    );
    let neg = |x: &[f64]| -r_max_further(rd, alpha1, k, x);
    // A seed listed twice gives the same search twice: searched once (the
    // first copy, which the fold below would keep on a tie anyway).
    let mut distinct: Vec<&Vec<f64>> = Vec::with_capacity(seeds.len());
    for x0 in seeds {
        if !distinct.contains(&x0) {
            distinct.push(x0);
        }
    }
    let mut runs: Vec<(Vec<f64>, f64)> = distinct
        .iter()
        .map(|x0| nelder_mead(&neg, x0, 0.1, search.iters(), 1e-12))
        .collect();
    if let Search::Screened = search {
        // The most promising screened plans searched on from where they
        // stopped (a fresh simplex).
        let mut order: Vec<usize> = (0..runs.len()).collect();
        order.sort_by(|&i, &j| runs[i].1.total_cmp(&runs[j].1).then(i.cmp(&j)));
        for &i in order.iter().take(CONTINUED_SEEDS) {
            let y = nelder_mead(&neg, &runs[i].0, 0.1, FULL_ITERS, 1e-12);
            if y.1 < runs[i].1 {
                runs[i] = y;
            }
        }
    }
    let (x, neg_r) = runs
        .iter()
        .cloned()
        .fold((vec![], -rd.v), |m, y| if y.1 < m.1 { y } else { m });
    let agreeing = runs
        .iter()
        .filter(|y| y.1 <= neg_r + CONVERGED_TIE * rd.v)
        .count();
    // The restart: a fresh simplex around the best plan. A search that had
    // stalled short of a maximum moves on from here.
    let restart = (!x.is_empty()).then(|| nelder_mead(&neg, &x, 0.1, FULL_ITERS, 1e-12));
    let (x, neg_r, restart_gain) = match restart {
        Some(y) if y.1 < neg_r => (y.0, y.1, neg_r - y.1),
        _ => (x, neg_r, 0.0),
    };
    let r_max = -neg_r;
    let decoy = (!x.is_empty())
        .then(|| {
            decoy_of(
                rd,
                &legs_drone2_further(alpha1, r_max * (1.0 - 1e-6), k, &x),
            )
        })
        .flatten();
    FurtherOptimum {
        r_max,
        x,
        decoy,
        agreeing,
        seeds: distinct.len(),
        restart_gain,
    }
}

/// The drone the turret kills first, against the reply that is worst for the
/// drones.
fn decoy_of(rd: &Readings, legs: &[Leg; 2]) -> Option<usize> {
    turret_options(rd.first_target, legs, rd.v)
        .into_iter()
        .map(|turn| engage(legs, rd.v, turn, rd.survivor))
        .min_by(|a, b| a.margin.total_cmp(&b.margin))
        .and_then(|o| o.first_kill)
        .map(|(i, _)| i + 1)
}

/// Every family's `r_max` at `alpha1`, best first (stable for ties, in
/// [`Family::ALL`] order).
pub fn rank_families(rd: &Readings, alpha1: f64) -> Vec<(Family, f64)> {
    let mut out: Vec<(Family, f64)> = Family::ALL
        .iter()
        .map(|f| (*f, f.optimum(rd, alpha1).r_max))
        .collect();
    out.sort_by(|a, b| b.1.total_cmp(&a.1));
    out
}

#[cfg(test)]
mod tests {
    use super::super::engagement::FirstTarget;
    use super::super::replay::replay;
    use super::super::strategies::continued_involute_r_max;
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn nearest() -> Readings {
        Readings {
            first_target: FirstTarget::Nearest,
            ..Readings::default()
        }
    }

    #[test]
    fn two_drones_radial_peak_is_at_pi_over_2() {
        // Closed form: v (1 + pi + alpha1) below pi/2, v (1 + 2 pi - alpha1) above.
        let o = family_peak(Family::Radial, &nearest(), 0.0, PI, 30);
        assert!((o.alpha1 - FRAC_PI_2).abs() < 1e-7, "{}", o.alpha1);
        assert!((o.r_max - (1.0 + 1.5 * PI)).abs() < 1e-7, "{}", o.r_max);
    }

    #[test]
    fn two_drones_peak_search_finds_an_interior_maximum() {
        // The transition family's peak (1.4487 in the write-up) from a grid
        // that does not contain it.
        let rd = nearest();
        let o = family_peak(Family::Transition, &rd, 1.40, FRAC_PI_2, 8);
        let left = Family::Transition.optimum(&rd, o.alpha1 - 0.01).r_max;
        let right = Family::Transition.optimum(&rd, o.alpha1 + 0.01).r_max;
        assert!(o.r_max > left && o.r_max > right, "{o:?}");
        assert!(o.alpha1 > 1.42 && o.alpha1 < 1.48, "{}", o.alpha1);
    }

    #[test]
    fn two_drones_radial_start_scan_agrees_with_the_closed_form() {
        // Below pi/2 the opposite start is the unique best (the turret needs
        // pi + alpha1); above it the best is 2 pi - alpha1 and flat in a2.
        let rd = nearest();
        let low = drone2_start_scan(Family::Radial, &rd, 1.0, 90);
        assert!((low.best_r_max - (1.0 + PI + 1.0)).abs() < 1e-6);
        assert!((low.paper_r_max - low.best_r_max).abs() < 1e-7);
        assert!(low.optimal_width(1e-6) <= 2.0 * 2.0 * PI / 90.0);
        let high = drone2_start_scan(Family::Radial, &rd, 2.0, 90);
        assert!((high.best_r_max - (1.0 + 2.0 * PI - 2.0)).abs() < 1e-6);
        assert!((high.paper_r_max - high.best_r_max).abs() < 1e-7);
        assert!(
            high.optimal_width(1e-6) > 0.5,
            "{}",
            high.optimal_width(1e-6)
        );
        // A start next to drone 1 is much worse.
        assert!(r_max_with_start(Family::Radial, &rd, 1.0, 1.2) < low.best_r_max - 1.0);
    }

    #[test]
    fn two_drones_drone2_further_out_does_not_help() {
        let rd = nearest();
        // alpha1 = 1 (hybrid): drone 2 is the survivor and must be behind
        // the aim at R_behind when drone 1 dies, so starting further out
        // costs r_max.
        let seeds = further_seeds(&rd, 1.0);
        let same = r_max_with_drone2_further(&rd, 1.0, 1.0, &seeds, Search::Full).r_max;
        let further = r_max_with_drone2_further(&rd, 1.0, 1.2, &seeds, Search::Full).r_max;
        assert!(further < same - 1e-3, "{further} vs {same}");
        // alpha1 = 2: the drones can swap roles. Drone 2, further out, is
        // the decoy and drone 1 rides the continued involute, so r_max stays
        // at its closed form: no gain, but no strict loss either.
        let closed = continued_involute_r_max(1.0, 2.0);
        let seeds = further_seeds(&rd, 2.0);
        for k in [1.0, 1.2] {
            let r = r_max_with_drone2_further(&rd, 2.0, k, &seeds, Search::Full).r_max;
            assert!((r - closed).abs() < 1e-6, "k {k}: {r} vs {closed}");
        }
    }

    /// At alpha1 = 1.45 and k = 1.05 the best plan swaps the roles: drone 2
    /// starts just inside the first-target tie, the turret engages it first
    /// and it dies first. The same-radius seeds alone found only 6.023 v
    /// here; with the swapped seeds r_max is about 0.008 v below its k = 1
    /// value and falls monotonically in k. The swapped plan is replayed in
    /// the time-stepped simulation: a win just below, a loss just above.
    #[test]
    fn two_drones_drone2_further_finds_the_role_swap() {
        let rd = nearest();
        let a = 1.45;
        let seeds = further_seeds(&rd, a);
        let r: Vec<FurtherOptimum> = [1.0, 1.05, 1.2, 1.5]
            .iter()
            .map(|&k| r_max_with_drone2_further(&rd, a, k, &seeds, Search::Full))
            .collect();
        let drop = r[0].r_max - r[1].r_max;
        assert!(drop > 1e-3 && drop < 0.02, "drop {drop}");
        assert!(
            r.windows(2).all(|w| w[1].r_max <= w[0].r_max + 1e-9),
            "{r:?}"
        );
        assert_eq!(r[1].decoy, Some(2), "{:?}", r[1]);
        // Converged: the restart gains nothing that matters, several seeds
        // reach the optimum, and the screened search finds it too.
        for o in &r {
            assert!(o.restart_gain <= CONVERGED_TIE, "{o:?}");
            assert!(o.agreeing >= 2 && o.agreeing <= o.seeds, "{o:?}");
        }
        let screened = r_max_with_drone2_further(&rd, a, 1.05, &seeds, Search::Screened);
        assert!((screened.r_max - r[1].r_max).abs() < 1e-8, "{screened:?}");
        assert!(r[1].x[1].abs() < a, "drone 2 inside the tie: {:?}", r[1].x);
        for (scale, win) in [(1.0 - 2e-3, true), (1.0 + 2e-3, false)] {
            let legs = legs_drone2_further(a, r[1].r_max * scale, 1.05, &r[1].x);
            let sim = replay(&legs, rd.v, rd.first_target, rd.survivor, 2e-4, usize::MAX);
            assert_eq!(sim.drones_win, win, "scale {scale}: {:?}", sim.deaths);
            assert_eq!(sim.deaths.first().map(|d| d.0), Some(1), "{:?}", sim.deaths);
        }
    }

    #[test]
    fn two_drones_rank_is_sorted_and_complete() {
        let r = rank_families(&nearest(), 1.0);
        assert_eq!(r.len(), Family::ALL.len());
        assert!(r.windows(2).all(|w| w[0].1 >= w[1].1));
        assert_eq!(r[0].0, Family::Hybrid);
    }
}
