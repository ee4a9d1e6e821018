//! Tables `sensitivity`, `claim_robustness`, `monotonicity`,
//! `monotonicity_grid` and `monotonicity_claims`.

use turret_pipeline::prelude::*;

use super::compute::Results;
use super::monotonicity::{DefinitionVerdict, GridCell};
use super::params::Params;
use super::settings::SettingRun;
use crate::attack_sim::sweep::SearchSummary;

pub fn write(_p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    out.write_table("sensitivity", &mut sensitivity_table(&r.runs)?)?;
    out.write_table("claim_robustness", &mut robustness_table(&r.runs)?)?;
    out.write_table("monotonicity", &mut summary_table(&r.cells)?)?;
    out.write_table("monotonicity_grid", &mut grid_table(&r.cells)?)?;
    out.write_table(
        "monotonicity_claims",
        &mut definition_table(&r.by_definition)?,
    )
}

/// xi = 1 leaves no goal force: no attack can arrive, by construction.
pub fn degenerate(xi: f64) -> bool {
    xi >= 1.0 - 1e-9
}

fn sensitivity_table(runs: &[SettingRun]) -> anyhow::Result<DataFrame> {
    let rows: Vec<(&SettingRun, &SearchSummary)> = runs
        .iter()
        .flat_map(|r| r.results.iter().map(move |x| (r, x)))
        .collect();
    Ok(df!(
        "setting" => rows.iter().map(|(r, _)| r.setting.label()).collect::<Vec<_>>(),
        "choice" => rows.iter().map(|(r, _)| r.setting.choice_name()).collect::<Vec<_>>(),
        "value" => rows.iter().map(|(r, _)| r.setting.value_text()).collect::<Vec<_>>(),
        "formation" => rows.iter().map(|(_, x)| x.case.formation.name()).collect::<Vec<_>>(),
        "strategy" => rows.iter().map(|(_, x)| x.case.strategy.name()).collect::<Vec<_>>(),
        "xi" => rows.iter().map(|(_, x)| x.case.xi).collect::<Vec<_>>(),
        "max_distance_m" => rows.iter().map(|(_, x)| x.max_distance).collect::<Vec<_>>(),
        "trials" => rows.iter().map(|(_, x)| x.trials as u32).collect::<Vec<_>>(),
        "degenerate" => rows.iter().map(|(_, x)| if degenerate(x.case.xi) { "xi = 1: no goal force" } else { "" }).collect::<Vec<_>>(),
    )?)
}
fn robustness_table(runs: &[SettingRun]) -> anyhow::Result<DataFrame> {
    let rows: Vec<(&SettingRun, &(&'static str, bool, String))> = runs
        .iter()
        .flat_map(|r| r.verdicts.iter().map(move |v| (r, v)))
        .collect();
    Ok(df!(
        "claim" => rows.iter().map(|(_, v)| v.0).collect::<Vec<_>>(),
        "choice" => rows.iter().map(|(r, _)| r.setting.choice_name()).collect::<Vec<_>>(),
        "value" => rows.iter().map(|(r, _)| r.setting.value_text()).collect::<Vec<_>>(),
        "holds" => rows.iter().map(|(_, v)| v.1).collect::<Vec<_>>(),
        "detail" => rows.iter().map(|(_, v)| v.2.clone()).collect::<Vec<_>>(),
    )?)
}

fn summary_table(cells: &[GridCell]) -> anyhow::Result<DataFrame> {
    let opt = |x: Option<f64>| x.unwrap_or(f64::NAN);
    Ok(df!(
        "setting" => cells.iter().map(|c| c.setting.clone()).collect::<Vec<_>>(),
        "formation" => cells.iter().map(|c| c.case().formation.name()).collect::<Vec<_>>(),
        "strategy" => cells.iter().map(|c| c.case().strategy.name()).collect::<Vec<_>>(),
        "xi" => cells.iter().map(|c| c.case().xi).collect::<Vec<_>>(),
        "grid_points" => cells.iter().map(|c| c.profile.outcomes.len() as u32).collect::<Vec<_>>(),
        "grid_end_m" => cells.iter().map(|c| c.profile.outcomes.last().map_or(f64::NAN, |o| o.0)).collect::<Vec<_>>(),
        "flips" => cells.iter().map(|c| c.profile.flips() as u32).collect::<Vec<_>>(),
        "monotone" => cells.iter().map(|c| c.profile.is_monotone()).collect::<Vec<_>>(),
        "search_max_m" => cells.iter().map(|c| c.search_max).collect::<Vec<_>>(),
        "first_failure_m" => cells.iter().map(|c| opt(c.first_failure())).collect::<Vec<_>>(),
        "initial_run_end_m" => cells.iter().map(GridCell::initial_run_end).collect::<Vec<_>>(),
        "last_success_m" => cells.iter().map(|c| opt(c.last_success())).collect::<Vec<_>>(),
        "flip_points" => cells.iter().map(GridCell::flip_points).collect::<Vec<_>>(),
    )?)
}

fn grid_table(cells: &[GridCell]) -> anyhow::Result<DataFrame> {
    let rows: Vec<(&GridCell, &(f64, bool))> = cells
        .iter()
        .flat_map(|c| c.profile.outcomes.iter().map(move |o| (c, o)))
        .collect();
    Ok(df!(
        "setting" => rows.iter().map(|(c, _)| c.setting.clone()).collect::<Vec<_>>(),
        "formation" => rows.iter().map(|(c, _)| c.case().formation.name()).collect::<Vec<_>>(),
        "strategy" => rows.iter().map(|(c, _)| c.case().strategy.name()).collect::<Vec<_>>(),
        "xi" => rows.iter().map(|(c, _)| c.case().xi).collect::<Vec<_>>(),
        "d_m" => rows.iter().map(|(_, o)| o.0).collect::<Vec<_>>(),
        "attack_succeeded" => rows.iter().map(|(_, o)| o.1).collect::<Vec<_>>(),
    )?)
}

fn definition_table(rows: &[DefinitionVerdict]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "setting" => rows.iter().map(|r| r.0.clone()).collect::<Vec<_>>(),
        "definition" => rows.iter().map(|r| r.1).collect::<Vec<_>>(),
        "claim" => rows.iter().map(|r| r.2).collect::<Vec<_>>(),
        "holds" => rows.iter().map(|r| r.3).collect::<Vec<_>>(),
        "detail" => rows.iter().map(|r| r.4.clone()).collect::<Vec<_>>(),
    )?)
}
