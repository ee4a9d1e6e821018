//! Everything `n-drones-radial` computes: Monte Carlo trials and their
//! ellipses, both turrets on each spacing, the best-spacing LP, and the
//! turret paths the recording animates.

use rand::RngExt;
use std::f64::consts::TAU;
use turret_numeric::stats;
use turret_pipeline::prelude::*;
use turret_theory::n_drones::coverage::{coverage, mean_ellipse};
use turret_theory::n_drones::exploit_steps::{cw_legs, greedy_decisions};
use turret_theory::n_drones::{
    ConfidenceEllipse, TieRule, TurretPath, alpha_opt, best_spacing_lp, doubling_length_formula,
    doubling_spacing, greedy_exploit_greedy_length_formula, greedy_exploit_optimal_length_derived,
    greedy_exploit_optimal_length_formula, greedy_exploit_spacing, greedy_path, optimal_length,
    optimal_plan, sorted_offsets,
};

use super::params::{Params, TieRuleName};

pub struct Results {
    pub trials: Vec<Trial>,
    pub summary: Vec<Summary>,
    pub lp: Vec<LpRow>,
    pub spacings: Vec<SpacingRow>,
    /// The turret paths of the recording, for every `record_n`.
    pub recorded: Vec<RecordedCase>,
    /// The greedy turret's decisions on eq. (8)'s spacing, per n and tie rule.
    pub exploit_steps: Vec<ExploitSteps>,
    /// Per tie rule: the largest |eq. (9) - greedy run| on eq. (8)'s
    /// spacing, n = 1..spacing_n_max (the readings of the greedy claims).
    pub greedy_exploit_by_rule: Vec<(TieRuleName, f64)>,
}

pub fn compute(p: &Params, ctx: &ComputeContext) -> anyhow::Result<Results> {
    let trials = monte_carlo(p, ctx);
    let summary = summarise(p, &trials);
    let lp = lp_spacings(p)?;
    let spacings = spacing_runs(p, &lp);
    let recorded = recorded_cases(p, &lp);
    let greedy_exploit_by_rule = TieRuleName::ALL
        .iter()
        .map(|&t| (t, greedy_exploit_error(p, t.rule())))
        .collect();
    Ok(Results {
        exploit_steps: exploit_steps(p),
        greedy_exploit_by_rule,
        trials,
        summary,
        lp,
        spacings,
        recorded,
    })
}

/// The greedy turret on eq. (8)'s spacing for one n and tie rule.
pub struct ExploitSteps {
    pub n: usize,
    pub rule: TieRuleName,
    /// Clockwise legs of the greedy path.
    pub cw_legs: usize,
    /// Smallest (CW distance - CCW distance) over the decisions after the
    /// first move (infinite when there is none): 0 means an exact tie.
    pub min_margin_after_first: f64,
}

/// Clockwise legs and decision margins, n = 1..spacing_n_max, every tie rule.
pub fn exploit_steps(p: &Params) -> Vec<ExploitSteps> {
    let mut out = Vec::new();
    for n in 1..=p.spacing_n_max {
        let s = greedy_exploit_spacing(n, p.epsilon);
        for rule in TieRuleName::ALL {
            let path = greedy_path(&s, rule.rule(), p.tie_tolerance);
            let decisions = greedy_decisions(&s, rule.rule(), p.tie_tolerance);
            out.push(ExploitSteps {
                n,
                rule,
                cw_legs: cw_legs(&path),
                min_margin_after_first: decisions
                    .iter()
                    .skip(1)
                    .map(|d| d.margin())
                    .fold(f64::INFINITY, f64::min),
            });
        }
    }
    out
}

/// Largest |eq. (9) - greedy run| on eq. (8)'s spacing under tie rule `rule`.
pub fn greedy_exploit_error(p: &Params, rule: TieRule) -> f64 {
    (1..=p.spacing_n_max)
        .map(|n| {
            let s = greedy_exploit_spacing(n, p.epsilon);
            let run = greedy_path(&s, rule, p.tie_tolerance).length();
            (greedy_exploit_greedy_length_formula(n, p.epsilon) - run).abs()
        })
        .fold(0.0, f64::max)
}

/// One random placement and both turrets' lengths.
#[derive(Debug, Clone)]
pub struct Trial {
    pub n: usize,
    pub trial: usize,
    pub optimal: f64,
    pub greedy: f64,
}

/// Uniform random bearings; the generator stream is n, so each n's trials
/// are the same whichever other n are run (and whichever thread runs them).
pub fn monte_carlo(p: &Params, ctx: &ComputeContext) -> Vec<Trial> {
    let rule = p.greedy_tie_rule.rule();
    let ns: Vec<usize> = (1..=p.mc_n_max).collect();
    let per_n = ctx.par_map(&ns, "random trials (per n)", |&n| {
        let mut rng = ctx.rng(n as u64);
        (0..p.mc_trials)
            .map(|trial| {
                let angles: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..TAU)).collect();
                Trial {
                    n,
                    trial,
                    optimal: optimal_length(&angles),
                    greedy: greedy_path(&angles, rule, p.tie_tolerance).length(),
                }
            })
            .collect::<Vec<_>>()
    });
    per_n.into_iter().flatten().collect()
}

/// Per-n statistics of the (optimal, greedy) pairs.
#[derive(Debug, Clone)]
pub struct Summary {
    pub n: usize,
    pub trials: usize,
    pub mean_optimal: f64,
    pub std_optimal: f64,
    pub mean_greedy: f64,
    pub std_greedy: f64,
    pub max_optimal: f64,
    pub max_greedy: f64,
    pub greedy_worse_fraction: f64,
    /// Largest |greedy - optimal| over the trials: 0 up to rounding where
    /// greedy is optimal (n <= 2, proved in the write-up).
    pub max_abs_greedy_minus_optimal: f64,
    /// Its rank (`ellipse.rank`) decides whether Fig. 3's check judges it.
    pub ellipse: ConfidenceEllipse,
    /// The covariance's smaller eigenvalue over its larger: what the rank
    /// rule compares with `ellipse_rank_tolerance`.
    pub eigenvalue_ratio: f64,
    /// Share of this n's trials inside its data ellipse (drawn in Fig. 3).
    pub coverage: f64,
    /// Share inside the confidence region of the mean (covariance / trials).
    pub mean_coverage: f64,
}

pub fn summarise(p: &Params, trials: &[Trial]) -> Vec<Summary> {
    (1..=p.mc_n_max)
        .map(|n| {
            let (xs, ys): (Vec<f64>, Vec<f64>) = trials
                .iter()
                .filter(|t| t.n == n)
                .map(|t| (t.optimal, t.greedy))
                .unzip();
            let (mean_optimal, std_optimal) = stats::mean_std(&xs);
            let (mean_greedy, std_greedy) = stats::mean_std(&ys);
            let worse = xs
                .iter()
                .zip(&ys)
                .filter(|(o, g)| **g > **o + 1e-12)
                .count();
            let tol = p.ellipse_rank_tolerance;
            let ellipse = ConfidenceEllipse::from_sample(&xs, &ys, p.confidence_level, tol)
                .expect("validated: at least two trials per n");
            let mean = mean_ellipse(&xs, &ys, p.confidence_level, tol)
                .expect("validated: at least two trials per n");
            Summary {
                coverage: coverage(&ellipse, &xs, &ys).expect("non-empty sample"),
                mean_coverage: coverage(&mean, &xs, &ys).expect("non-empty sample"),
                eigenvalue_ratio: ellipse.eigenvalues[1] / ellipse.eigenvalues[0],
                ellipse,
                n,
                trials: xs.len(),
                mean_optimal,
                std_optimal,
                mean_greedy,
                std_greedy,
                max_optimal: xs.iter().copied().fold(0.0, f64::max),
                max_greedy: ys.iter().copied().fold(0.0, f64::max),
                greedy_worse_fraction: worse as f64 / xs.len() as f64,
                max_abs_greedy_minus_optimal: xs
                    .iter()
                    .zip(&ys)
                    .map(|(o, g)| (g - o).abs())
                    .fold(0.0, f64::max),
            }
        })
        .collect()
}

/// The LP's best spacing for one n, beside the paper's doubling spacing.
#[derive(Debug, Clone)]
pub struct LpRow {
    pub n: usize,
    pub lp_optimum: f64,
    pub dual_bound: f64,
    pub exact_at_lp_angles: f64,
    pub doubling_length: f64,
    /// LP optimum - (2 pi - alpha_opt).
    pub difference: f64,
    pub alpha_opt: f64,
    pub angles: Vec<f64>,
    pub doubling_angles: Vec<f64>,
    pub max_angle_deviation: f64,
    pub face_width: f64,
    /// The same at a tenth of the slack: a single optimal vertex shrinks
    /// its near-optimal set in proportion, a flat optimal face does not.
    pub face_width_tenth_slack: f64,
}

pub fn lp_spacings(p: &Params) -> anyhow::Result<Vec<LpRow>> {
    (1..=p.lp_n_max)
        .map(|n| {
            let lp = best_spacing_lp(n, p.lp_face_slack)
                .with_context(|| format!("best-spacing LP for n = {n}"))?;
            let tenth = best_spacing_lp(n, p.lp_face_slack / 10.0)
                .with_context(|| format!("best-spacing LP for n = {n}"))?;
            let doubling_angles = sorted_offsets(&doubling_spacing(n));
            let max_angle_deviation = lp
                .angles
                .iter()
                .zip(&doubling_angles)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            Ok(LpRow {
                n,
                lp_optimum: lp.value,
                dual_bound: lp.dual_value,
                exact_at_lp_angles: lp.exact_value,
                doubling_length: doubling_length_formula(n),
                difference: lp.value - doubling_length_formula(n),
                alpha_opt: alpha_opt(n),
                angles: lp.angles,
                doubling_angles,
                max_angle_deviation,
                face_width: lp.face_width,
                face_width_tenth_slack: tenth.face_width,
            })
        })
        .collect()
}

/// One turret run on one spacing, beside the formula it should match.
#[derive(Debug, Clone)]
pub struct SpacingRow {
    pub n: usize,
    pub spacing: &'static str,
    pub turret: &'static str,
    pub formula: &'static str,
    pub formula_length: f64,
    /// Our own closed form where it differs from the printed one.
    pub derived_length: Option<f64>,
    pub simulated_length: f64,
    /// |formula - run|.
    pub abs_error: f64,
}

impl SpacingRow {
    /// The run of `turret` on `spacing` at `n` beside `(formula, its length)`.
    fn new(
        (n, spacing, turret): (usize, &'static str, &'static str),
        (formula, formula_length): (&'static str, f64),
        derived_length: Option<f64>,
        simulated_length: f64,
    ) -> Self {
        Self {
            n,
            spacing,
            turret,
            formula,
            formula_length,
            derived_length,
            simulated_length,
            abs_error: (formula_length - simulated_length).abs(),
        }
    }
}

/// The placements the stage studies, by name.
pub fn spacing_angles(p: &Params, spacing: &str, n: usize, lp: &[LpRow]) -> Option<Vec<f64>> {
    match spacing {
        "greedy-exploit" => Some(greedy_exploit_spacing(n, p.epsilon)),
        "doubling" => Some(doubling_spacing(n)),
        "lp" => lp.iter().find(|r| r.n == n).map(|r| r.angles.clone()),
        _ => None,
    }
}

pub fn spacing_runs(p: &Params, lp: &[LpRow]) -> Vec<SpacingRow> {
    let rule = p.greedy_tie_rule.rule();
    let mut rows = vec![];
    let n_max = p.spacing_n_max.max(p.lp_n_max);
    for n in 1..=n_max {
        let eps = p.epsilon;
        let greedy = |a: &[f64]| greedy_path(a, rule, p.tie_tolerance).length();
        if n <= p.spacing_n_max {
            let s = greedy_exploit_spacing(n, eps);
            rows.push(SpacingRow::new(
                (n, "greedy-exploit", "greedy"),
                (
                    "2pi(1-2^-n)-eps",
                    greedy_exploit_greedy_length_formula(n, eps),
                ),
                None,
                greedy(&s),
            ));
            rows.push(SpacingRow::new(
                (n, "greedy-exploit", "optimal"),
                (
                    "pi(1+2^(1-n))-eps",
                    greedy_exploit_optimal_length_formula(n, eps),
                ),
                Some(greedy_exploit_optimal_length_derived(n, eps)),
                optimal_length(&s),
            ));
            let d = doubling_spacing(n);
            for (turret, len) in [("greedy", greedy(&d)), ("optimal", optimal_length(&d))] {
                rows.push(SpacingRow::new(
                    (n, "doubling", turret),
                    ("2pi-alpha_opt", doubling_length_formula(n)),
                    None,
                    len,
                ));
            }
        }
        if let Some(r) = lp.iter().find(|r| r.n == n) {
            for (turret, len) in [
                ("greedy", greedy(&r.angles)),
                ("optimal", optimal_length(&r.angles)),
            ] {
                rows.push(SpacingRow::new(
                    (n, "lp", turret),
                    ("LP optimum", r.lp_optimum),
                    None,
                    len,
                ));
            }
        }
    }
    rows
}

/// The spacings and turrets the recording animates.
pub const RECORDED_SPACINGS: [&str; 3] = ["greedy-exploit", "doubling", "lp"];
pub const RECORDED_TURRETS: [&str; 2] = ["greedy", "optimal"];

/// One animated case: a placement and the path one turret takes through it.
pub struct RecordedCase {
    pub n: usize,
    pub spacing: &'static str,
    pub turret: &'static str,
    pub angles: Vec<f64>,
    pub path: TurretPath,
}

fn recorded_cases(p: &Params, lp: &[LpRow]) -> Vec<RecordedCase> {
    let rule = p.greedy_tie_rule.rule();
    let mut out = vec![];
    for &n in &p.record_n {
        for spacing in RECORDED_SPACINGS {
            let Some(angles) = spacing_angles(p, spacing, n, lp) else {
                continue;
            };
            for turret in RECORDED_TURRETS {
                let path = match turret {
                    "greedy" => greedy_path(&angles, rule, p.tie_tolerance),
                    _ => optimal_plan(&angles).path(&angles),
                };
                out.push(RecordedCase {
                    n,
                    spacing,
                    turret,
                    angles: angles.clone(),
                    path,
                });
            }
        }
    }
    out
}
