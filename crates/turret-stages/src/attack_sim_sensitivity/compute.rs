//! Everything `attack-sim-sensitivity` computes: the attack-sim sweep of every
//! setting, judged with attack-sim's own claims, and the distance grid of the
//! monotonicity check with the claims under each reading of "max distance".
//!
//! The stage's cells are its settings: cell `i` is the whole sweep of setting
//! `i` (and its monotonicity grids, if it has any), so a shard runs whole
//! settings and the reduction only relabels and judges.

use anyhow::{anyhow, ensure};
use turret_pipeline::prelude::*;
use turret_sim::SearchResult;
use turret_sim::search::Job;

use super::monotonicity::{self, DefinitionVerdict, GridCell};
use super::params::Params;
use super::settings::{Search, Setting, SettingRun};
use crate::attack_sim::Params as BaseParams;
use crate::attack_sim::{cases, claims::evaluate};

pub struct Results {
    /// One sweep per setting, the default first.
    pub runs: Vec<SettingRun>,
    /// The monotonicity grid's cells.
    pub cells: Vec<GridCell>,
    /// The attack-sim claims on the grid xis under each definition of the maximum.
    pub by_definition: Vec<DefinitionVerdict>,
}

/// One cell: one setting's sweep and grids, as plain numbers.
#[derive(Debug, Serialize, Deserialize)]
pub struct SettingCell {
    /// (max distance, trials) of each search, in the order of `cases`.
    pub searches: Vec<(f64, usize)>,
    /// The grid outcomes of each grid search (see `monotonicity::grid_outcomes`).
    pub grids: Vec<Vec<(f64, bool)>>,
}

/// The settings of `p` (already validated, so an error here is a bug upstream).
pub fn settings(p: &Params) -> anyhow::Result<Vec<Setting>> {
    p.settings().map_err(|e| anyhow!("{}: {}", e.field, e.rule))
}

/// Cell `index`: setting `index`'s sweep and, for a grid setting, its grids.
pub fn setting_cell(p: &Params, index: usize, seed: u64) -> anyhow::Result<SettingCell> {
    let setting = settings(p)?
        .into_iter()
        .nth(index)
        .ok_or_else(|| anyhow!("no setting {index}"))?;
    let results = sweep_setting(&setting, seed);
    let searches = summarise(&results);
    let grids = monotonicity::grid_outcomes(p, &setting, &searches, seed);
    Ok(SettingCell {
        searches: searches
            .iter()
            .map(|s| (s.max_distance, s.trials))
            .collect(),
        grids,
    })
}

/// Every setting's cell, in setting order, into the results.
pub fn reduce(p: &Params, cells: Vec<SettingCell>) -> anyhow::Result<Results> {
    let all = settings(p)?;
    ensure!(
        all.len() == cells.len(),
        "{} cells for {} settings",
        cells.len(),
        all.len()
    );
    let mut runs = Vec::with_capacity(all.len());
    let mut grid = Vec::new();
    for (setting, cell) in all.into_iter().zip(cells) {
        let results = searches_of(&setting.params, &setting.label(), cell.searches)?;
        let run = judge(setting, results);
        let expected = if monotonicity::has_grid(p, &run.setting.label()) {
            monotonicity::grid_searches(p, &run.results).len()
        } else {
            0
        };
        ensure!(
            cell.grids.len() == expected,
            "setting {}: {} grids for {expected} grid searches",
            run.setting.label(),
            cell.grids.len()
        );
        grid.extend(monotonicity::grid_cells(p, &run, cell.grids));
        runs.push(run);
    }
    let by_definition = monotonicity::definition_verdicts(p, &grid);
    Ok(Results {
        runs,
        cells: grid,
        by_definition,
    })
}

/// A cell's stored (max distance, trials) back into the searches of the
/// sweep under `params`, in case order; `label` names the setting in the error.
pub fn searches_of(
    params: &BaseParams,
    label: &str,
    searches: Vec<(f64, usize)>,
) -> anyhow::Result<Vec<Search>> {
    let cases = cases(params);
    ensure!(
        cases.len() == searches.len(),
        "setting {label}: {} searches for {} cases",
        searches.len(),
        cases.len()
    );
    Ok(cases
        .into_iter()
        .zip(searches)
        .map(|(case, (max_distance, trials))| Search {
            case,
            max_distance,
            trials,
        })
        .collect())
}

/// One setting's attack-sim sweep (searches in parallel, in case order).
pub fn sweep_setting(setting: &Setting, seed: u64) -> Vec<SearchResult> {
    sweep_params(&setting.params, seed)
}

/// The attack-sim sweep under `params` (searches in parallel, in case order).
pub fn sweep_params(params: &BaseParams, seed: u64) -> Vec<SearchResult> {
    let cfg = params.sim_config(seed);
    let jobs: Vec<Job> = cases(params).into_iter().map(|c| (&cfg, c)).collect();
    // Only outcomes and distances are used; the event lists are dropped.
    turret_sim::sweep(&jobs, false, &|| ())
}

pub fn summarise(results: &[SearchResult]) -> Vec<Search> {
    results
        .iter()
        .map(|r| Search {
            case: r.case,
            max_distance: r.max_distance,
            trials: r.trials.len(),
        })
        .collect()
}

/// A setting's searches judged with attack-sim's claims.
fn judge(setting: Setting, results: Vec<Search>) -> SettingRun {
    let verdicts = verdicts(&setting.params, &results);
    SettingRun {
        setting,
        results,
        verdicts,
    }
}

/// Every attack-sim claim on `results`, as (claim id, holds, detail), in
/// attack-sim's order (judged by attack-sim's own code and thresholds).
pub fn verdicts(params: &BaseParams, results: &[Search]) -> Vec<(&'static str, bool, String)> {
    let for_claims: Vec<SearchResult> = results.iter().map(Search::for_claims).collect();
    evaluate(params, &for_claims)
        .into_iter()
        .map(|(id, v)| match v {
            Reproduced::Holds { holds, detail } | Reproduced::HoldsAt { holds, detail, .. } => {
                (id, holds, detail)
            }
            other => (id, false, format!("unexpected {other:?}")),
        })
        .collect()
}
