//! Everything `attack-sim-sensitivity` computes: the attack-sim sweep of every
//! setting, judged with attack-sim's own claims, and the distance grid of the
//! monotonicity check with the claims under each reading of "max distance".
//!
//! The stage's cells are its settings: cell `i` is the whole sweep of setting
//! `i`, the distance grids of attack-sim's discontinuity count under that
//! setting, and its monotonicity grids if it has any, so a shard runs whole
//! settings and the reduction only relabels and judges.

use anyhow::{anyhow, ensure};
use turret_pipeline::prelude::*;
use turret_sim::distance_grid::{SuccessProfile, success_profile};
use turret_sim::{Case, SearchResult, SimConfig};

use super::monotonicity::{self, DefinitionVerdict, GridCell};
use super::params::Params;
use super::settings::{Setting, SettingRun};
use crate::attack_sim::Params as BaseParams;
use crate::attack_sim::claims::judge as judge_claims;
use crate::attack_sim::discontinuity_grids;
use crate::attack_sim::sweep::{SearchSummary, summaries_of, summarise, sweep};
use crate::attack_sim::verdicts::{reading_verdicts, verdict};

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
    /// The outcomes on each of attack-sim's discontinuity grids under this
    /// setting, in `attack_sim::discontinuity_grids` order.
    pub discontinuities: Vec<Vec<(f64, bool)>>,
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
    let results = sweep(&setting.params, seed);
    let searches = summarise(&results);
    let grids = monotonicity::grid_outcomes(p, &setting, &searches, seed);
    let known: Vec<(Case, &[(f64, bool)])> = if grids.is_empty() {
        Vec::new()
    } else {
        let cases = monotonicity::grid_searches(p, &searches).into_iter();
        cases
            .map(|s| s.case)
            .zip(grids.iter().map(Vec::as_slice))
            .collect()
    };
    let discontinuities = discontinuity_outcomes(&setting.params, &results, &known, seed);
    Ok(SettingCell {
        searches: searches
            .iter()
            .map(|s| (s.max_distance, s.trials))
            .collect(),
        grids,
        discontinuities,
    })
}

/// The outcomes on attack-sim's discontinuity grids of a sweep under
/// `params` (the grids follow each cell's search max, as in attack-sim).
/// An engagement is deterministic given the setting, the case and d, so a
/// grid that starts a `known` grid of the same case (the monotonicity grid:
/// same d_min and step, often the same xis and a longer reach) is read off
/// it instead of being simulated twice.
pub fn discontinuity_outcomes(
    params: &BaseParams,
    sweep: &[SearchResult],
    known: &[(Case, &[(f64, bool)])],
    seed: u64,
) -> Vec<Vec<(f64, bool)>> {
    let cfg: SimConfig = params.sim_config(seed);
    discontinuity_grids(params, sweep)
        .into_iter()
        .map(|(case, grid)| {
            known
                .iter()
                .filter(|(c, _)| *c == case)
                .find_map(|(_, outcomes)| prefix_on(outcomes, &grid))
                .unwrap_or_else(|| success_profile(&cfg, case, &grid).outcomes)
        })
        .collect()
}

/// The first `grid.len()` outcomes, if their distances are exactly `grid`.
fn prefix_on(outcomes: &[(f64, bool)], grid: &[f64]) -> Option<Vec<(f64, bool)>> {
    let head = outcomes.get(..grid.len())?;
    head.iter()
        .zip(grid)
        .all(|(o, d)| o.0 == *d)
        .then(|| head.to_vec())
}

/// Stored discontinuity outcomes back into profiles, with the cases of
/// attack-sim's grids for `results`; `label` names the setting in the error.
fn profiles_of(
    params: &BaseParams,
    label: &str,
    results: &[SearchSummary],
    outcomes: Vec<Vec<(f64, bool)>>,
) -> anyhow::Result<Vec<SuccessProfile>> {
    let for_claims: Vec<SearchResult> = results.iter().map(SearchSummary::for_claims).collect();
    let grids = discontinuity_grids(params, &for_claims);
    ensure!(
        grids.len() == outcomes.len(),
        "setting {label}: {} discontinuity grids for {} cells",
        outcomes.len(),
        grids.len()
    );
    Ok(grids
        .into_iter()
        .zip(outcomes)
        .map(|((case, _), outcomes)| SuccessProfile { case, outcomes })
        .collect())
}

/// Every setting's cell, in setting order, into the results.
pub fn reduce(p: &Params, cells: Vec<SettingCell>) -> anyhow::Result<Results> {
    let all = settings(p)?;
    let mut runs = Vec::with_capacity(all.len());
    let mut grid = Vec::new();
    for (setting, cell) in paired(all, cells, "settings")? {
        let label = setting.label();
        let results = summaries_of(&setting.params, &label, cell.searches)?;
        let profiles = profiles_of(&setting.params, &label, &results, cell.discontinuities)?;
        let run = judge(setting, results, &profiles);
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

/// A setting's searches and discontinuity grids judged with every
/// attack-sim claim.
fn judge(setting: Setting, results: Vec<SearchSummary>, profiles: &[SuccessProfile]) -> SettingRun {
    let for_claims: Vec<SearchResult> = results.iter().map(SearchSummary::for_claims).collect();
    let mut verdicts = Vec::new();
    let mut readings = Vec::new();
    for (id, v) in judge_claims(&setting.params, &for_claims, profiles) {
        readings.extend(reading_verdicts(id, &v));
        verdicts.push(verdict(id, v));
    }
    SettingRun {
        setting,
        results,
        verdicts,
        readings,
    }
}
