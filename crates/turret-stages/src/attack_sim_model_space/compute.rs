//! Everything `attack-sim-model-space` computes: the attack-sim sweep of
//! every setting of the design, judged with attack-sim's own claims.
//!
//! The cells are the settings: cell `i` is the whole max-start-distance
//! sweep (formations x strategies x xis) of setting `i` (0 = the default).
//! A degenerate setting is not run (its cell is empty). The reduction only
//! judges; the shares, effects and nearest settings are read off the
//! verdicts in [`super::analysis`].

use anyhow::{anyhow, ensure};
use turret_pipeline::prelude::*;

use super::analysis::{self, Effect, Share};
use super::design::{Factor, Setting};
use super::params::Params;
use super::setting_run::SettingRun;
use crate::attack_sim::claims::indirect_ahead_share;
use crate::attack_sim::sweep::{SearchSummary, summaries_of, summarise, sweep};
use crate::attack_sim::verdicts::findings;

/// One cell: one setting's searches as (max distance, trials), in case order;
/// empty for a degenerate setting.
#[derive(Debug, Serialize, Deserialize)]
pub struct SettingCell {
    pub searches: Vec<(f64, usize)>,
}

pub struct Results {
    /// Every setting, the default first.
    pub runs: Vec<SettingRun>,
    pub factors: Vec<Factor>,
    /// Each finding's share, then the joint one.
    pub shares: Vec<Share>,
    pub effects: Vec<Effect>,
    /// (setting, distance) of the all-five settings nearest the default.
    pub nearest: Vec<(usize, f64)>,
    /// Each run's [`analysis::distance_to_default`], in `runs` order.
    pub distances_to_default: Vec<f64>,
    /// Each run's share of cells in which indirect attack is significantly
    /// ahead ([`indirect_ahead_share`]; None for a degenerate setting).
    pub indirect_ahead_shares: Vec<Option<f64>>,
}

/// Cell `index`: setting `index`'s sweep (nothing for a degenerate one).
pub fn setting_cell(p: &Params, index: usize, seed: u64) -> anyhow::Result<SettingCell> {
    let s = p
        .setting(index)
        .map_err(|e| anyhow!("{}: {}", e.field, e.rule))?;
    if s.degenerate.is_some() {
        return Ok(SettingCell { searches: vec![] });
    }
    let searches = summarise(&sweep(&s.params, seed))
        .into_iter()
        .map(|x| (x.max_distance, x.trials))
        .collect();
    Ok(SettingCell { searches })
}

/// Every setting's cell, in setting order, judged.
pub fn reduce(p: &Params, cells: Vec<SettingCell>) -> anyhow::Result<Results> {
    let all = p
        .settings()
        .map_err(|e| anyhow!("{}: {}", e.field, e.rule))?;
    let runs = paired(all, cells, "settings")?
        .into_iter()
        .map(|(setting, cell)| judge(p, setting, cell))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let factors = p
        .factor_list()
        .map_err(|e| anyhow!("{}: {}", e.field, e.rule))?;
    Ok(analysed(p, runs, factors))
}

/// The judged runs (the default first) with everything read off them.
pub fn analysed(p: &Params, runs: Vec<SettingRun>, factors: Vec<Factor>) -> Results {
    let shares = analysis::shares(&runs, &p.findings, &p.analysis);
    let effects = analysis::effects(&runs, &factors, &p.findings, &p.analysis);
    let nearest = analysis::nearest_all_hold(&runs, &factors, p.analysis.nearest);
    let default = &runs[0].setting.values;
    let distances_to_default = runs
        .iter()
        .map(|x| analysis::distance_to_default(&factors, default, &x.setting.values))
        .collect();
    let indirect_ahead_shares = runs
        .iter()
        .map(|x| {
            (!x.results.is_empty()).then(|| {
                let sweep: Vec<_> = x.results.iter().map(SearchSummary::for_claims).collect();
                indirect_ahead_share(&x.setting.params, &sweep)
            })
        })
        .collect();
    Results {
        indirect_ahead_shares,
        distances_to_default,
        runs,
        factors,
        shares,
        effects,
        nearest,
    }
}

fn judge(p: &Params, setting: Setting, cell: SettingCell) -> anyhow::Result<SettingRun> {
    if setting.degenerate.is_some() {
        ensure!(
            cell.searches.is_empty(),
            "degenerate setting {} has searches",
            setting.index
        );
        return Ok(SettingRun {
            setting,
            results: vec![],
            verdicts: vec![],
        });
    }
    let results = summaries_of(&setting.params, &setting.index.to_string(), cell.searches)?;
    let all = findings(&setting.params, &results);
    let verdicts = p
        .findings
        .iter()
        .map(|f| {
            all.iter()
                .find(|v| v.0 == f)
                .map(|v| (f.clone(), v.1, v.2.clone()))
                .ok_or_else(|| anyhow!("attack-sim has no claim {f:?}"))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    Ok(SettingRun {
        setting,
        results,
        verdicts,
    })
}
