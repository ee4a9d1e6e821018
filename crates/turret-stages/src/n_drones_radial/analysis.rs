//! The computations behind the stage: Monte Carlo trials and their ellipses,
//! both turrets on each spacing, and the best-spacing LP, with their tables.

use super::Params;
use turret_pipeline::prelude::*;
use rand::RngExt;
use std::f64::consts::TAU;
use turret_theory::n_drones::{
    ConfidenceEllipse, alpha_opt, best_spacing_lp, doubling_length_formula, doubling_spacing,
    greedy_exploit_greedy_length_formula, greedy_exploit_optimal_length_derived,
    greedy_exploit_optimal_length_formula, greedy_exploit_spacing, greedy_path, optimal_length,
    sorted_offsets,
};

/// One random placement and both turrets' lengths.
#[derive(Debug, Clone)]
pub struct Trial {
    pub n: usize,
    pub trial: usize,
    pub optimal: f64,
    pub greedy: f64,
}

/// Uniform random bearings; the generator stream is n, so each n's trials
/// are the same whichever other n are run.
pub fn monte_carlo(p: &Params, ctx: &StageContext) -> Vec<Trial> {
    let pb = ctx.progress((p.mc_n_max * p.mc_trials) as u64, "random trials");
    let rule = p.greedy_tie_rule.rule();
    let mut trials = Vec::with_capacity(p.mc_n_max * p.mc_trials);
    for n in 1..=p.mc_n_max {
        let mut rng = ctx.rng(n as u64);
        for trial in 0..p.mc_trials {
            let angles: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..TAU)).collect();
            let optimal = optimal_length(&angles);
            let greedy = greedy_path(&angles, rule, p.tie_tolerance).length();
            trials.push(Trial {
                n,
                trial,
                optimal,
                greedy,
            });
            pb.inc(1);
        }
    }
    pb.finish_and_clear();
    trials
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
    pub ellipse: ConfidenceEllipse,
}

fn mean_std(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|y| (y - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, v.sqrt())
}

pub fn summarise(p: &Params, trials: &[Trial]) -> Vec<Summary> {
    (1..=p.mc_n_max)
        .map(|n| {
            let (xs, ys): (Vec<f64>, Vec<f64>) = trials
                .iter()
                .filter(|t| t.n == n)
                .map(|t| (t.optimal, t.greedy))
                .unzip();
            let (mean_optimal, std_optimal) = mean_std(&xs);
            let (mean_greedy, std_greedy) = mean_std(&ys);
            let worse = xs
                .iter()
                .zip(&ys)
                .filter(|(o, g)| **g > **o + 1e-12)
                .count();
            Summary {
                n,
                trials: xs.len(),
                mean_optimal,
                std_optimal,
                mean_greedy,
                std_greedy,
                max_optimal: xs.iter().copied().fold(0.0, f64::max),
                max_greedy: ys.iter().copied().fold(0.0, f64::max),
                greedy_worse_fraction: worse as f64 / xs.len() as f64,
                ellipse: ConfidenceEllipse::from_sample(&xs, &ys, p.confidence_level)
                    .expect("validated: at least two trials per n"),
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
            rows.push(SpacingRow {
                n,
                spacing: "greedy-exploit",
                turret: "greedy",
                formula: "2pi(1-2^-n)-eps",
                formula_length: greedy_exploit_greedy_length_formula(n, eps),
                derived_length: None,
                simulated_length: greedy(&s),
            });
            rows.push(SpacingRow {
                n,
                spacing: "greedy-exploit",
                turret: "optimal",
                formula: "pi(1+2^(1-n))-eps",
                formula_length: greedy_exploit_optimal_length_formula(n, eps),
                derived_length: Some(greedy_exploit_optimal_length_derived(n, eps)),
                simulated_length: optimal_length(&s),
            });
            let d = doubling_spacing(n);
            for (turret, len) in [("greedy", greedy(&d)), ("optimal", optimal_length(&d))] {
                rows.push(SpacingRow {
                    n,
                    spacing: "doubling",
                    turret,
                    formula: "2pi-alpha_opt",
                    formula_length: doubling_length_formula(n),
                    derived_length: None,
                    simulated_length: len,
                });
            }
        }
        if let Some(r) = lp.iter().find(|r| r.n == n) {
            for (turret, len) in [
                ("greedy", greedy(&r.angles)),
                ("optimal", optimal_length(&r.angles)),
            ] {
                rows.push(SpacingRow {
                    n,
                    spacing: "lp",
                    turret,
                    formula: "LP optimum",
                    formula_length: r.lp_optimum,
                    derived_length: None,
                    simulated_length: len,
                });
            }
        }
    }
    rows
}

fn join(angles: &[f64]) -> String {
    angles
        .iter()
        .map(|a| format!("{a:.12}"))
        .collect::<Vec<_>>()
        .join(" ")
}

pub fn trials_table(t: &[Trial]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "n" => t.iter().map(|r| r.n as u32).collect::<Vec<_>>(),
        "trial" => t.iter().map(|r| r.trial as u32).collect::<Vec<_>>(),
        "optimal" => t.iter().map(|r| r.optimal).collect::<Vec<_>>(),
        "greedy" => t.iter().map(|r| r.greedy).collect::<Vec<_>>(),
    )?)
}

pub fn summary_table(s: &[Summary]) -> anyhow::Result<DataFrame> {
    let col = |f: &dyn Fn(&Summary) -> f64| s.iter().map(f).collect::<Vec<f64>>();
    Ok(df!(
        "n" => s.iter().map(|r| r.n as u32).collect::<Vec<_>>(),
        "trials" => s.iter().map(|r| r.trials as u32).collect::<Vec<_>>(),
        "mean_optimal" => col(&|r| r.mean_optimal),
        "std_optimal" => col(&|r| r.std_optimal),
        "mean_greedy" => col(&|r| r.mean_greedy),
        "std_greedy" => col(&|r| r.std_greedy),
        "max_optimal" => col(&|r| r.max_optimal),
        "max_greedy" => col(&|r| r.max_greedy),
        "greedy_worse_fraction" => col(&|r| r.greedy_worse_fraction),
        "ellipse_center_optimal" => col(&|r| r.ellipse.center[0]),
        "ellipse_center_greedy" => col(&|r| r.ellipse.center[1]),
        "ellipse_semi_major" => col(&|r| r.ellipse.semi_major),
        "ellipse_semi_minor" => col(&|r| r.ellipse.semi_minor),
        "ellipse_orientation" => col(&|r| r.ellipse.orientation),
        "cov_optimal_optimal" => col(&|r| r.ellipse.covariance[0][0]),
        "cov_optimal_greedy" => col(&|r| r.ellipse.covariance[0][1]),
        "cov_greedy_greedy" => col(&|r| r.ellipse.covariance[1][1]),
        "chi2_scale" => col(&|r| r.ellipse.scale),
    )?)
}

pub fn spacings_table(rows: &[SpacingRow]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "n" => rows.iter().map(|r| r.n as u32).collect::<Vec<_>>(),
        "spacing" => rows.iter().map(|r| r.spacing).collect::<Vec<_>>(),
        "turret" => rows.iter().map(|r| r.turret).collect::<Vec<_>>(),
        "formula" => rows.iter().map(|r| r.formula).collect::<Vec<_>>(),
        "formula_length" => rows.iter().map(|r| r.formula_length).collect::<Vec<_>>(),
        "derived_length" => rows.iter().map(|r| r.derived_length).collect::<Vec<_>>(),
        "simulated_length" => rows.iter().map(|r| r.simulated_length).collect::<Vec<_>>(),
        "abs_error" => rows.iter().map(|r| (r.formula_length - r.simulated_length).abs()).collect::<Vec<_>>(),
    )?)
}

pub fn lp_table(rows: &[LpRow]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "n" => rows.iter().map(|r| r.n as u32).collect::<Vec<_>>(),
        "lp_optimum" => rows.iter().map(|r| r.lp_optimum).collect::<Vec<_>>(),
        "dual_bound" => rows.iter().map(|r| r.dual_bound).collect::<Vec<_>>(),
        "exact_at_lp_angles" => rows.iter().map(|r| r.exact_at_lp_angles).collect::<Vec<_>>(),
        "two_pi_minus_alpha_opt" => rows.iter().map(|r| r.doubling_length).collect::<Vec<_>>(),
        "difference" => rows.iter().map(|r| r.lp_optimum - r.doubling_length).collect::<Vec<_>>(),
        "alpha_opt" => rows.iter().map(|r| r.alpha_opt).collect::<Vec<_>>(),
        "angles" => rows.iter().map(|r| join(&r.angles)).collect::<Vec<_>>(),
        "doubling_angles" => rows.iter().map(|r| join(&r.doubling_angles)).collect::<Vec<_>>(),
        "max_angle_deviation" => rows.iter().map(|r| r.max_angle_deviation).collect::<Vec<_>>(),
        "face_width" => rows.iter().map(|r| r.face_width).collect::<Vec<_>>(),
        "face_width_tenth_slack" => rows.iter().map(|r| r.face_width_tenth_slack).collect::<Vec<_>>(),
    )?)
}
