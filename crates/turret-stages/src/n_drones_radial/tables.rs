//! Tables `trials`, `summary` (ellipse parameters and coverage), `spacings`,
//! `exploit_steps` and `lp_spacing`.

use turret_pipeline::prelude::*;

use super::compute::Results;
use super::compute::{LpRow, SpacingRow, Summary, Trial};
use super::params::Params;

pub fn write(_p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    out.write_table("trials", &mut trials_table(&r.trials)?)?;
    out.write_table("summary", &mut summary_table(&r.summary)?)?;
    out.write_table("spacings", &mut spacings_table(&r.spacings)?)?;
    let e = &r.exploit_steps;
    out.write_table(
        "exploit_steps",
        &mut df!(
            "n" => e.iter().map(|x| x.n as u32).collect::<Vec<_>>(),
            "tie_rule" => e.iter().map(|x| x.rule.name()).collect::<Vec<_>>(),
            "cw_legs" => e.iter().map(|x| x.cw_legs as u32).collect::<Vec<_>>(),
            "min_margin_after_first" => e.iter().map(|x| x.min_margin_after_first).collect::<Vec<_>>(),
        )?,
    )?;
    out.write_table("lp_spacing", &mut lp_table(&r.lp)?)
}

fn join(angles: &[f64]) -> String {
    angles
        .iter()
        .map(|a| format!("{a:.12}"))
        .collect::<Vec<_>>()
        .join(" ")
}

fn trials_table(t: &[Trial]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "n" => t.iter().map(|r| r.n as u32).collect::<Vec<_>>(),
        "trial" => t.iter().map(|r| r.trial as u32).collect::<Vec<_>>(),
        "optimal" => t.iter().map(|r| r.optimal).collect::<Vec<_>>(),
        "greedy" => t.iter().map(|r| r.greedy).collect::<Vec<_>>(),
    )?)
}

fn summary_table(s: &[Summary]) -> anyhow::Result<DataFrame> {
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
        "max_abs_greedy_minus_optimal" => col(&|r| r.max_abs_greedy_minus_optimal),
        "ellipse_center_optimal" => col(&|r| r.ellipse.center[0]),
        "ellipse_center_greedy" => col(&|r| r.ellipse.center[1]),
        "ellipse_semi_major" => col(&|r| r.ellipse.semi_major),
        "ellipse_semi_minor" => col(&|r| r.ellipse.semi_minor),
        "ellipse_orientation" => col(&|r| r.ellipse.orientation),
        "cov_optimal_optimal" => col(&|r| r.ellipse.covariance[0][0]),
        "cov_optimal_greedy" => col(&|r| r.ellipse.covariance[0][1]),
        "cov_greedy_greedy" => col(&|r| r.ellipse.covariance[1][1]),
        "eigenvalue_ratio" => col(&|r| r.eigenvalue_ratio),
        "covariance_rank" => s.iter().map(|r| r.ellipse.rank as u32).collect::<Vec<_>>(),
        "chi2_scale" => col(&|r| r.ellipse.scale),
        "coverage" => col(&|r| r.coverage),
        "mean_ellipse_coverage" => col(&|r| r.mean_coverage),
    )?)
}

fn spacings_table(rows: &[SpacingRow]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "n" => rows.iter().map(|r| r.n as u32).collect::<Vec<_>>(),
        "spacing" => rows.iter().map(|r| r.spacing).collect::<Vec<_>>(),
        "turret" => rows.iter().map(|r| r.turret).collect::<Vec<_>>(),
        "formula" => rows.iter().map(|r| r.formula).collect::<Vec<_>>(),
        "formula_length" => rows.iter().map(|r| r.formula_length).collect::<Vec<_>>(),
        "derived_length" => rows.iter().map(|r| r.derived_length).collect::<Vec<_>>(),
        "simulated_length" => rows.iter().map(|r| r.simulated_length).collect::<Vec<_>>(),
        "abs_error" => rows.iter().map(|r| r.abs_error).collect::<Vec<_>>(),
    )?)
}

fn lp_table(rows: &[LpRow]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "n" => rows.iter().map(|r| r.n as u32).collect::<Vec<_>>(),
        "lp_optimum" => rows.iter().map(|r| r.lp_optimum).collect::<Vec<_>>(),
        "dual_bound" => rows.iter().map(|r| r.dual_bound).collect::<Vec<_>>(),
        "exact_at_lp_angles" => rows.iter().map(|r| r.exact_at_lp_angles).collect::<Vec<_>>(),
        "two_pi_minus_alpha_opt" => rows.iter().map(|r| r.doubling_length).collect::<Vec<_>>(),
        "difference" => rows.iter().map(|r| r.difference).collect::<Vec<_>>(),
        "alpha_opt" => rows.iter().map(|r| r.alpha_opt).collect::<Vec<_>>(),
        "angles" => rows.iter().map(|r| join(&r.angles)).collect::<Vec<_>>(),
        "doubling_angles" => rows.iter().map(|r| join(&r.doubling_angles)).collect::<Vec<_>>(),
        "max_angle_deviation" => rows.iter().map(|r| r.max_angle_deviation).collect::<Vec<_>>(),
        "face_width" => rows.iter().map(|r| r.face_width).collect::<Vec<_>>(),
        "face_width_tenth_slack" => rows.iter().map(|r| r.face_width_tenth_slack).collect::<Vec<_>>(),
    )?)
}
