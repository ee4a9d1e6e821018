//! Is success monotone in the start distance? For a few settings, every
//! formation x strategy x xi of `monotonicity.xis` is simulated on a grid of
//! start distances and the success/failure changes ("flips") are counted.
//!
//! Definitions (also in the write-up): the search's max distance is the
//! largest distance at which the search saw a success. On the grid,
//! `first_failure_m` is the first grid distance that fails (the end of the
//! success run from d_min: the answer a monotone reading would give) and
//! `last_success_m` the largest grid distance that succeeds (the search's own
//! definition applied to the grid); `initial_run_end_m` is the last success
//! before the first failure (0 if d_min already fails). On a monotone grid
//! the initial run end and the last success coincide. `definition_verdicts`
//! judges the attack-sim claims on the grid xis under each definition, to show
//! whether a verdict depends on which maximum is meant.

use rayon::prelude::*;
use turret_sim::{Case, Setup, simulate};

use turret_sim::SearchResult;

use super::SettingRun;
use super::params::Params;
use turret_pipeline::prelude::*;
use crate::attack_sim::claims;

/// One cell's grid.
pub struct GridCell {
    pub setting: String,
    pub case: Case,
    pub search_max: f64,
    /// (d, attack succeeded), increasing d.
    pub outcomes: Vec<(f64, bool)>,
}

impl GridCell {
    pub fn flips(&self) -> usize {
        self.outcomes
            .windows(2)
            .filter(|w| w[0].1 != w[1].1)
            .count()
    }

    /// Successes then failures (either run may be empty).
    pub fn monotone(&self) -> bool {
        self.outcomes.windows(2).all(|w| w[0].1 || !w[1].1)
    }

    pub fn first_failure(&self) -> Option<f64> {
        self.outcomes.iter().find(|o| !o.1).map(|o| o.0)
    }

    /// The end of the run of successes that starts at the grid's first point.
    pub fn initial_run_end(&self) -> f64 {
        self.outcomes
            .iter()
            .take_while(|o| o.1)
            .last()
            .map_or(0.0, |o| o.0)
    }

    pub fn last_success(&self) -> Option<f64> {
        self.outcomes.iter().rev().find(|o| o.1).map(|o| o.0)
    }

    /// Distances where the outcome changes, as "d1->d2: S/F".
    pub fn flip_points(&self) -> String {
        let s = |b: bool| if b { "S" } else { "F" };
        self.outcomes
            .windows(2)
            .filter(|w| w[0].1 != w[1].1)
            .map(|w| format!("{}{}@{:.1}", s(w[0].1), s(w[1].1), w[1].0))
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// The grid of start distances for a cell whose search found `search_max`.
pub fn distances(p: &Params, search_max: f64) -> Vec<f64> {
    let m = &p.monotonicity;
    let d_min = p.base.d_min_m;
    let end = (m.extent * search_max).max(d_min + m.min_span_m);
    let n = ((end - d_min) / m.step_m).floor() as usize;
    (0..=n).map(|k| d_min + k as f64 * m.step_m).collect()
}

pub fn check(p: &Params, runs: &[SettingRun], seed: u64, ctx: &StageContext) -> Vec<GridCell> {
    let mut cells = Vec::new();
    for run in runs
        .iter()
        .filter(|r| p.monotonicity.settings.contains(&r.setting.label()))
    {
        for r in run.results.iter().filter(|r| {
            p.monotonicity
                .xis
                .iter()
                .any(|&x| (x - r.case.xi).abs() < 1e-9)
        }) {
            cells.push((run, r.case, r.max_distance));
        }
    }
    let jobs: Vec<(usize, f64)> = cells
        .iter()
        .enumerate()
        .flat_map(|(i, c)| distances(p, c.2).into_iter().map(move |d| (i, d)))
        .collect();
    let cfgs: Vec<_> = cells
        .iter()
        .map(|c| c.0.setting.params.sim_config(seed))
        .collect();
    let pb = ctx.progress(jobs.len() as u64, "monotonicity grid");
    let outcomes: Vec<(usize, f64, bool)> = jobs
        .par_iter()
        .map(|&(i, d)| {
            let c = cells[i].1;
            let setup = Setup {
                formation: c.formation,
                strategy: c.strategy,
                xi: c.xi,
                distance: d,
            };
            let ok = simulate(&cfgs[i], setup).outcome.attack_succeeded();
            pb.inc(1);
            (i, d, ok)
        })
        .collect();
    pb.finish_and_clear();
    cells
        .iter()
        .enumerate()
        .map(|(i, (run, case, search_max))| GridCell {
            setting: run.setting.label(),
            case: *case,
            search_max: *search_max,
            outcomes: outcomes
                .iter()
                .filter(|o| o.0 == i)
                .map(|o| (o.1, o.2))
                .collect(),
        })
        .collect()
}

pub fn summary_table(cells: &[GridCell]) -> anyhow::Result<DataFrame> {
    let opt = |x: Option<f64>| x.unwrap_or(f64::NAN);
    Ok(df!(
        "setting" => cells.iter().map(|c| c.setting.clone()).collect::<Vec<_>>(),
        "formation" => cells.iter().map(|c| c.case.formation.name()).collect::<Vec<_>>(),
        "strategy" => cells.iter().map(|c| c.case.strategy.name()).collect::<Vec<_>>(),
        "xi" => cells.iter().map(|c| c.case.xi).collect::<Vec<_>>(),
        "grid_points" => cells.iter().map(|c| c.outcomes.len() as u32).collect::<Vec<_>>(),
        "grid_end_m" => cells.iter().map(|c| c.outcomes.last().map_or(f64::NAN, |o| o.0)).collect::<Vec<_>>(),
        "flips" => cells.iter().map(|c| c.flips() as u32).collect::<Vec<_>>(),
        "monotone" => cells.iter().map(GridCell::monotone).collect::<Vec<_>>(),
        "search_max_m" => cells.iter().map(|c| c.search_max).collect::<Vec<_>>(),
        "first_failure_m" => cells.iter().map(|c| opt(c.first_failure())).collect::<Vec<_>>(),
        "initial_run_end_m" => cells.iter().map(GridCell::initial_run_end).collect::<Vec<_>>(),
        "last_success_m" => cells.iter().map(|c| opt(c.last_success())).collect::<Vec<_>>(),
        "flip_points" => cells.iter().map(GridCell::flip_points).collect::<Vec<_>>(),
    )?)
}

pub fn grid_table(cells: &[GridCell]) -> anyhow::Result<DataFrame> {
    let rows: Vec<(&GridCell, &(f64, bool))> = cells
        .iter()
        .flat_map(|c| c.outcomes.iter().map(move |o| (c, o)))
        .collect();
    Ok(df!(
        "setting" => rows.iter().map(|(c, _)| c.setting.clone()).collect::<Vec<_>>(),
        "formation" => rows.iter().map(|(c, _)| c.case.formation.name()).collect::<Vec<_>>(),
        "strategy" => rows.iter().map(|(c, _)| c.case.strategy.name()).collect::<Vec<_>>(),
        "xi" => rows.iter().map(|(c, _)| c.case.xi).collect::<Vec<_>>(),
        "d_m" => rows.iter().map(|(_, o)| o.0).collect::<Vec<_>>(),
        "attack_succeeded" => rows.iter().map(|(_, o)| o.1).collect::<Vec<_>>(),
    )?)
}

/// How the max distance of a cell is read off its trials.
pub const DEFINITIONS: [&str; 3] = ["search", "grid-last-success", "grid-initial-run"];

fn max_by(c: &GridCell, definition: &str) -> f64 {
    match definition {
        "search" => c.search_max,
        "grid-last-success" => c.last_success().unwrap_or(0.0),
        _ => c.initial_run_end(),
    }
}

/// (setting, definition, claim, holds, detail) for every grid setting, with
/// the attack-sim claims judged on the grid xis only.
pub fn definition_verdicts(
    p: &Params,
    cells: &[GridCell],
) -> Vec<(String, &'static str, &'static str, bool, String)> {
    let mut out = Vec::new();
    for setting in &p.monotonicity.settings {
        let mine: Vec<&GridCell> = cells.iter().filter(|c| &c.setting == setting).collect();
        for definition in DEFINITIONS {
            let results: Vec<SearchResult> = mine
                .iter()
                .map(|c| SearchResult {
                    case: c.case,
                    max_distance: max_by(c, definition),
                    trials: Vec::new(),
                })
                .collect();
            for (id, v) in claims::evaluate(&p.base, &results) {
                if let Reproduced::Holds { holds, detail } = v {
                    out.push((setting.clone(), definition, id, holds, detail));
                }
            }
        }
    }
    out
}

pub fn definition_table(
    rows: &[(String, &'static str, &'static str, bool, String)],
) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "setting" => rows.iter().map(|r| r.0.clone()).collect::<Vec<_>>(),
        "definition" => rows.iter().map(|r| r.1).collect::<Vec<_>>(),
        "claim" => rows.iter().map(|r| r.2).collect::<Vec<_>>(),
        "holds" => rows.iter().map(|r| r.3).collect::<Vec<_>>(),
        "detail" => rows.iter().map(|r| r.4.clone()).collect::<Vec<_>>(),
    )?)
}
