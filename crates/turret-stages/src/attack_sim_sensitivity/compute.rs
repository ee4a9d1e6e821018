//! Everything `attack-sim-sensitivity` computes: the attack-sim sweep of every
//! setting, judged with attack-sim's own claims, and the distance grid of the
//! monotonicity check with the claims under each reading of "max distance".

use turret_pipeline::prelude::*;
use turret_sim::SearchResult;
use turret_sim::search::Job;

use super::monotonicity::{self, DefinitionVerdict, GridCell};
use super::params::Params;
use super::settings::{Setting, SettingRun};
use crate::attack_sim::{cases, claims::evaluate};

pub struct Results {
    /// One sweep per setting, the default first.
    pub runs: Vec<SettingRun>,
    /// The monotonicity grid's cells.
    pub cells: Vec<GridCell>,
    /// The attack-sim claims on the grid xis under each definition of the maximum.
    pub by_definition: Vec<DefinitionVerdict>,
}

pub fn compute(p: &Params, ctx: &ComputeContext) -> anyhow::Result<Results> {
    let all = p
        .settings()
        .map_err(|e| anyhow::anyhow!("{}: {}", e.field, e.rule))?;
    let searches: usize = all.iter().map(|s| cases(&s.params).len()).sum();
    let runs = ctx.with_progress(searches, "settings x cells", |tick| {
        sweep_settings(all, ctx.seed(), tick)
    });
    let cells = monotonicity::check(p, &runs, ctx.seed(), ctx);
    let by_definition = monotonicity::definition_verdicts(p, &cells);
    Ok(Results {
        runs,
        cells,
        by_definition,
    })
}

/// Every setting's sweep as one flat job list (better load balance than
/// setting by setting), each judged with attack-sim's claims. `tick` is
/// called once per finished search.
pub fn sweep_settings(all: Vec<Setting>, seed: u64, tick: &(dyn Fn() + Sync)) -> Vec<SettingRun> {
    let cfgs: Vec<_> = all.iter().map(|s| s.params.sim_config(seed)).collect();
    let owners: Vec<usize> = all
        .iter()
        .enumerate()
        .flat_map(|(i, s)| std::iter::repeat_n(i, cases(&s.params).len()))
        .collect();
    let jobs: Vec<Job> = all
        .iter()
        .zip(&cfgs)
        .flat_map(|(s, cfg)| cases(&s.params).into_iter().map(move |c| (cfg, c)))
        .collect();
    // Only outcomes and distances are used; the event lists are dropped.
    let flat = turret_sim::sweep(&jobs, false, tick);
    let mut per: Vec<Vec<SearchResult>> = vec![Vec::new(); all.len()];
    for (i, r) in owners.into_iter().zip(flat) {
        per[i].push(r);
    }
    all.into_iter()
        .zip(per)
        .map(|(setting, results)| {
            let verdicts = evaluate(&setting.params, &results)
                .into_iter()
                .map(|(id, v)| match v {
                    Reproduced::Holds { holds, detail } => (id, holds, detail),
                    other => (id, false, format!("unexpected {other:?}")),
                })
                .collect();
            SettingRun {
                setting,
                results,
                verdicts,
            }
        })
        .collect()
}
