//! The max-start-distance search (paper Sec. III-C): after a successful
//! attack move the start distance out, after a failed one move it in, halving
//! the step at every reversal, until the step is below `step_min`. The answer
//! is the largest distance at which an attack succeeded. Success need not be
//! monotone in `d`; the search reports what it saw, as the paper's did. A
//! distance the walk returns to is not simulated again (the engagement is
//! deterministic): about a fifth of a sweep's trials are such returns.
//! [`sweep`] runs many searches in parallel: the one sweep the pipeline's
//! attack stages and the example share. A search that provably repeats an
//! earlier one of the same sweep (at xi = 1 the strategy does not act, see
//! [`repeats`]) is not run again but copied.

use rayon::prelude::*;

use crate::config::SimConfig;
use crate::engagement::{EngagementResult, Setup, simulate};
use crate::formation::Formation;
use crate::strategy::Strategy;

/// One (formation, strategy, xi) cell of the sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case {
    pub formation: Formation,
    pub strategy: Strategy,
    pub xi: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SearchResult {
    pub case: Case,
    /// Largest start distance with a successful attack, m (0 if none).
    pub max_distance: f64,
    /// Every engagement the search ran, in order.
    pub trials: Vec<EngagementResult>,
}

/// One engagement of `case` from start distance `d`.
fn engage(cfg: &SimConfig, case: Case, d: f64) -> EngagementResult {
    simulate(
        cfg,
        Setup {
            formation: case.formation,
            strategy: case.strategy,
            xi: case.xi,
            distance: d,
        },
    )
}

/// Searches the largest start distance from which `case` still destroys the turret.
pub fn max_start_distance(cfg: &SimConfig, case: Case) -> SearchResult {
    let s = &cfg.search;
    let (mut d, mut step) = (s.d_start.clamp(s.d_min, s.d_max), s.step_start);
    let mut best: f64 = 0.0;
    let mut last: Option<bool> = None;
    let mut trials: Vec<EngagementResult> = Vec::new();
    while trials.len() < s.max_trials {
        let result = repeated(&trials, d)
            .cloned()
            .unwrap_or_else(|| engage(cfg, case, d));
        let success = result.outcome.attack_succeeded();
        trials.push(result);
        if success {
            best = best.max(d);
        }
        if last.is_some_and(|prev| prev != success) {
            step *= 0.5;
        }
        let at_wall = (success && d >= s.d_max) || (!success && d <= s.d_min);
        if step < s.step_min || at_wall {
            break;
        }
        last = Some(success);
        d = if success { d + step } else { d - step }.clamp(s.d_min, s.d_max);
    }
    SearchResult {
        case,
        max_distance: best,
        trials,
    }
}

/// The trial already run at exactly `d`, if any. The walk often comes back
/// to a distance it has tried (after a success it steps out by the halved
/// step onto the failure it turned at), and an engagement is a deterministic
/// function of the config, the case and `d`, so the earlier result is the
/// one a rerun would give, bit for bit.
fn repeated(trials: &[EngagementResult], d: f64) -> Option<&EngagementResult> {
    trials
        .iter()
        .find(|t| t.setup.distance.to_bits() == d.to_bits())
}

/// The first failing start distance of a cell, found without the walk:
/// success need not be monotone in `d`, and the walk's max can be an island
/// beyond failures it never tried.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstFailure {
    /// The smallest start distance found to fail, m (`d_min` if the attack
    /// fails there; infinite if it never fails up to `d_max`).
    pub first_failure: f64,
    /// The largest distance below it known to succeed, m (0 if none).
    pub success_below: f64,
}

/// Scans up from `d_min` every `scan` metres to the first failure, then
/// halves the bracket (last success, first failure) down to `resolution`.
/// A failure narrower than `scan` can be missed; the scan says how fine.
pub fn first_failure(cfg: &SimConfig, case: Case, scan: f64, resolution: f64) -> FirstFailure {
    let s = &cfg.search;
    let succeeds = |d: f64| engage(cfg, case, d).outcome.attack_succeeded();
    let (mut lo, mut d) = (0.0, s.d_min);
    while succeeds(d) {
        if d >= s.d_max {
            return FirstFailure {
                first_failure: f64::INFINITY,
                success_below: d,
            };
        }
        lo = d;
        d = (d + scan).min(s.d_max);
    }
    let mut hi = d;
    if lo > 0.0 {
        while hi - lo > resolution {
            let mid = 0.5 * (lo + hi);
            if succeeds(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
    }
    FirstFailure {
        first_failure: hi,
        success_below: lo,
    }
}

/// One search of a sweep: the config to simulate with and the cell.
pub type Job<'a> = (&'a SimConfig, Case);

/// Every search of `jobs`, in parallel; the result order (and every number)
/// is the same for any thread count because each search is independent and
/// `collect` keeps the input order. Jobs may use different configs (the
/// sensitivity study runs one sweep per setting as one flat job list, which
/// balances the load better than setting by setting). `done` is called once
/// per finished search, from any thread (a progress tick). With
/// `keep_events` false each trial's event list is dropped as soon as its
/// search ends, for callers that use only outcomes and distances.
///
/// A job that [`repeats`] an earlier one is not searched: it gets the earlier
/// search's result with its own case (every number the same, bit for bit).
pub fn sweep(jobs: &[Job<'_>], keep_events: bool, done: &(dyn Fn() + Sync)) -> Vec<SearchResult> {
    let source: Vec<Option<usize>> = (0..jobs.len()).map(|k| repeats(jobs, k)).collect();
    let run: Vec<usize> = (0..jobs.len()).filter(|&k| source[k].is_none()).collect();
    let searched: Vec<SearchResult> = run
        .par_iter()
        .map(|&k| {
            let (cfg, case) = jobs[k];
            let mut r = max_start_distance(cfg, case);
            if !keep_events {
                r.trials.iter_mut().for_each(|t| t.events.clear());
            }
            done();
            r
        })
        .collect();
    let mut by_job: Vec<Option<SearchResult>> = vec![None; jobs.len()];
    for (k, r) in run.into_iter().zip(searched) {
        by_job[k] = Some(r);
    }
    for k in 0..jobs.len() {
        if let Some(j) = source[k] {
            let copy = by_job[j].as_ref().map(|r| relabelled(r, jobs[k].1));
            by_job[k] = copy;
            done();
        }
    }
    by_job.into_iter().flatten().collect()
}

/// The earlier job of `jobs` whose search `jobs[k]` repeats exactly, if any:
/// one with the same config (the same one, not an equal copy), formation and
/// xi = 1.
///
/// At xi = 1 the blend `(1 - xi) F_g + xi F_r` gives the goal force the
/// weight `+0.0`, so the strategy (which only chooses `F_g`, a unit or zero
/// vector) cannot act: each component of the blend is `F_r`'s, exactly,
/// except that a zero may take the other sign. No sign of zero reaches the
/// motors: the command reads the blend's norm and squares, and adds the
/// hover thrust `(+0, +0, W)` to the net force, which turns a `-0` into
/// `+0`. So direct and indirect attack fly the same engagement bit for bit
/// at xi = 1 (`tests::at_xi_one_the_strategy_does_not_act` checks it on
/// every choice of the fingerprint configs), and so do their searches.
pub fn repeats(jobs: &[Job<'_>], k: usize) -> Option<usize> {
    let (cfg, case) = jobs[k];
    if case.xi != 1.0 {
        return None;
    }
    jobs[..k].iter().position(|&(c, other)| {
        other.xi == 1.0 && other.formation == case.formation && std::ptr::eq(c, cfg)
    })
}

/// `r` as the search of `case`, which flies the same engagements (see
/// [`repeats`]): only the case and each trial's setup name the other cell.
fn relabelled(r: &SearchResult, case: Case) -> SearchResult {
    let mut copy = r.clone();
    copy.case = case;
    for t in &mut copy.trials {
        t.setup.strategy = case.strategy;
    }
    copy
}

/// The grid of a sweep: every formation x strategy x xi, in that nesting.
pub fn grid(formations: &[Formation], xis: &[f64]) -> Vec<Case> {
    let mut cases = Vec::new();
    for &formation in formations {
        for strategy in Strategy::ALL {
            for &xi in xis {
                cases.push(Case {
                    formation,
                    strategy,
                    xi,
                });
            }
        }
    }
    cases
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{FormationConfig, SearchConfig};

    fn small() -> SimConfig {
        SimConfig {
            formation: FormationConfig {
                n: 6,
                rows: 2,
                ..FormationConfig::default()
            },
            search: SearchConfig {
                d_start: 20.0,
                step_start: 8.0,
                step_min: 2.0,
                max_trials: 8,
                ..SearchConfig::default()
            },
            ..SimConfig::default()
        }
    }

    #[test]
    fn sweep_is_identical_for_one_and_two_threads() {
        let cfg = small();
        let jobs: Vec<Job> = grid(&Formation::ALL, &[0.0, 0.5])
            .into_iter()
            .map(|c| (&cfg, c))
            .collect();
        let run = |threads| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| sweep(&jobs, true, &|| ()))
        };
        let one = run(1);
        assert_eq!(one.len(), 12);
        assert_eq!(one, run(2));
    }

    #[test]
    fn at_xi_one_the_strategy_does_not_act() {
        // Independent of `repeats`: direct and indirect attack simulated
        // separately, under the default and under choices that change the
        // thrust policy, the cone, the turret and the indirect legs, give the
        // same engagement in every field but the strategy's name.
        let mut configs = vec![small(), SimConfig::default()];
        let variants: [fn(&mut SimConfig); 5] = [
            |c| c.repulsion.full_effort = false,
            |c| c.repulsion.cone = std::f64::consts::FRAC_PI_3,
            |c| {
                c.indirect.dive_height = 0.0;
                c.indirect.horizontal_unit_offset = true;
            },
            |c| c.turret.tilt_limits = Some((-std::f64::consts::FRAC_PI_2, std::f64::consts::PI)),
            |c| c.turret.slew_acceleration = Some((3.0, 3.0)),
        ];
        for f in variants {
            let mut c = small();
            f(&mut c);
            configs.push(c);
        }
        let mut compared = 0;
        for cfg in &configs {
            for formation in Formation::ALL {
                for d in [5.0, 12.5, 30.0] {
                    let at = |strategy| {
                        simulate(
                            cfg,
                            Setup {
                                formation,
                                strategy,
                                xi: 1.0,
                                distance: d,
                            },
                        )
                    };
                    let (direct, mut indirect) = (at(Strategy::Direct), at(Strategy::Indirect));
                    indirect.setup.strategy = Strategy::Direct;
                    assert_eq!(direct, indirect, "{formation:?} at {d} m");
                    compared += 1;
                }
            }
        }
        assert_eq!(compared, 7 * 3 * 3);
        // The check has teeth: below xi = 1 the strategies do differ.
        let cfg = small();
        let at = |strategy| {
            simulate(
                &cfg,
                Setup {
                    formation: Formation::Cylinder,
                    strategy,
                    xi: 0.9,
                    distance: 20.0,
                },
            )
            .drone_steps
        };
        assert_ne!(at(Strategy::Direct), at(Strategy::Indirect));
    }

    #[test]
    fn a_sweep_that_copies_a_repeated_search_equals_searching_it() {
        // Two configs in one job list (as the sensitivity study builds
        // them): only xi = 1 jobs of the same config and formation repeat.
        let (a, mut b) = (small(), small());
        b.repulsion.full_effort = false;
        let mut jobs: Vec<Job> = Vec::new();
        for cfg in [&a, &b] {
            jobs.extend(
                grid(&Formation::ALL, &[0.5, 1.0])
                    .into_iter()
                    .map(|c| (cfg, c)),
            );
        }
        let copied: Vec<usize> = (0..jobs.len())
            .filter(|&k| repeats(&jobs, k).is_some())
            .collect();
        // Per config: formation x (direct, indirect) x (0.5, 1): the indirect
        // xi = 1 job of each formation repeats the direct one.
        assert_eq!(copied, vec![3, 7, 11, 15, 19, 23]);
        let ticks = std::sync::atomic::AtomicUsize::new(0);
        let swept = sweep(&jobs, true, &|| {
            ticks.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        });
        assert_eq!(ticks.into_inner(), jobs.len());
        let searched: Vec<SearchResult> = jobs
            .iter()
            .map(|&(cfg, case)| max_start_distance(cfg, case))
            .collect();
        assert_eq!(swept, searched);
    }

    #[test]
    fn sweep_ticks_once_per_search_and_can_drop_events() {
        let cfg = small();
        let jobs: Vec<Job> = grid(&[Formation::Plane], &[0.0])
            .into_iter()
            .map(|c| (&cfg, c))
            .collect();
        let ticks = std::sync::atomic::AtomicUsize::new(0);
        let tick = || {
            ticks.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        };
        let kept = sweep(&jobs, true, &tick);
        let dropped = sweep(&jobs, false, &tick);
        assert_eq!(ticks.into_inner(), 2 * jobs.len());
        assert!(
            kept.iter()
                .flat_map(|r| &r.trials)
                .any(|t| !t.events.is_empty())
        );
        assert!(
            dropped
                .iter()
                .flat_map(|r| &r.trials)
                .all(|t| t.events.is_empty())
        );
        for (k, d) in kept.iter().zip(&dropped) {
            assert_eq!(k.max_distance, d.max_distance);
        }
    }

    #[test]
    fn a_distance_the_walk_returns_to_gives_the_trial_a_rerun_gives() {
        // The default search of the default config (45.0 m for the direct
        // cylinder at xi = 0.5) returns to distances it has tried; every trial,
        // reused or not, must equal a fresh engagement at its distance.
        let cfg = SimConfig::default();
        let r = max_start_distance(
            &cfg,
            Case {
                formation: Formation::Cylinder,
                strategy: Strategy::Direct,
                xi: 0.5,
            },
        );
        let distances: Vec<u64> = r
            .trials
            .iter()
            .map(|t| t.setup.distance.to_bits())
            .collect();
        let returns = (0..distances.len())
            .filter(|&k| distances[..k].contains(&distances[k]))
            .count();
        assert!(returns > 0, "no return in {distances:?}");
        for t in &r.trials {
            assert_eq!(*t, simulate(&cfg, t.setup));
        }
    }

    #[test]
    fn the_first_failure_matches_a_fine_brute_force_scan_below_it() {
        // Independent check: every distance on a fine grid below the
        // reported first failure succeeds, and the failure itself fails.
        let cfg = small();
        for xi in [0.0, 0.5] {
            let case = Case {
                formation: Formation::HalfCylinder,
                strategy: Strategy::Direct,
                xi,
            };
            let f = first_failure(&cfg, case, 2.0, 0.25);
            assert!(f.first_failure.is_finite(), "{f:?}");
            assert!(f.first_failure - f.success_below <= 0.25 + 1e-12, "{f:?}");
            let at = |d: f64| {
                simulate(
                    &cfg,
                    Setup {
                        formation: case.formation,
                        strategy: case.strategy,
                        xi,
                        distance: d,
                    },
                )
                .outcome
                .attack_succeeded()
            };
            assert!(!at(f.first_failure));
            // Midway between the scan's own distances, which it never tried.
            let mut d = cfg.search.d_min + 1.0;
            while d < f.success_below {
                assert!(at(d), "a failure at {d} below the reported {f:?}");
                d += 2.0;
            }
            // The walk's max is at least the last success below the first failure.
            let walk = max_start_distance(&cfg, case).max_distance;
            assert!(walk + 2.0 >= f.success_below, "walk {walk} vs {f:?}");
        }
    }

    #[test]
    fn search_reports_the_largest_success_and_steps_as_described() {
        let cfg = small();
        let r = max_start_distance(
            &cfg,
            Case {
                formation: Formation::Cylinder,
                strategy: Strategy::Direct,
                xi: 0.0,
            },
        );
        let best = r
            .trials
            .iter()
            .filter(|t| t.outcome.attack_succeeded())
            .map(|t| t.setup.distance)
            .fold(0.0, f64::max);
        assert_eq!(r.max_distance, best);
        for w in r.trials.windows(2) {
            let moved_out = w[1].setup.distance > w[0].setup.distance;
            assert_eq!(
                moved_out,
                w[0].outcome.attack_succeeded(),
                "out after success, in after failure"
            );
        }
    }
}
