//! The max-start-distance search (paper Sec. III-C): after a successful
//! attack move the start distance out, after a failed one move it in, halving
//! the step at every reversal, until the step is below `step_min`. The answer
//! is the largest distance at which an attack succeeded. Success need not be
//! monotone in `d`; the search reports what it saw, as the paper's did.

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

/// Searches the largest start distance from which `case` still destroys the turret.
pub fn max_start_distance(cfg: &SimConfig, case: Case) -> SearchResult {
    let s = &cfg.search;
    let (mut d, mut step) = (s.d_start.clamp(s.d_min, s.d_max), s.step_start);
    let mut best: f64 = 0.0;
    let mut last: Option<bool> = None;
    let mut trials = Vec::new();
    while trials.len() < s.max_trials {
        let result = simulate(
            cfg,
            Setup {
                formation: case.formation,
                strategy: case.strategy,
                xi: case.xi,
                distance: d,
            },
        );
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

/// All cases of a sweep, in parallel; the result order (and every number)
/// is the same for any thread count because each case is independent and
/// `collect` keeps the input order.
pub fn sweep(cfg: &SimConfig, cases: &[Case]) -> Vec<SearchResult> {
    cases
        .par_iter()
        .map(|&case| max_start_distance(cfg, case))
        .collect()
}

/// The full grid: every formation x strategy x xi.
pub fn grid(xis: &[f64]) -> Vec<Case> {
    let mut cases = Vec::new();
    for formation in Formation::ALL {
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
        let cases = grid(&[0.0, 0.5]);
        let run = |threads| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| sweep(&cfg, &cases))
        };
        let one = run(1);
        assert_eq!(one.len(), 12);
        assert_eq!(one, run(2));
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
