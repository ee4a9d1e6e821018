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

use turret_pipeline::prelude::*;
use turret_sim::distance_grid::{SuccessProfile, success_profile};
use turret_sim::{Case, SearchResult};

use super::params::Params;
use super::settings::{Setting, SettingRun};
use crate::attack_sim::claims;
use crate::attack_sim::sweep::SearchSummary;

/// One cell's grid: its success profile (flips and monotonicity come from
/// `turret_sim::distance_grid`, as in attack-sim's discontinuity count) and
/// the readings of its maximum.
pub struct GridCell {
    pub setting: String,
    pub search_max: f64,
    pub profile: SuccessProfile,
}

impl GridCell {
    pub fn case(&self) -> Case {
        self.profile.case
    }

    fn outcomes(&self) -> &[(f64, bool)] {
        &self.profile.outcomes
    }

    pub fn first_failure(&self) -> Option<f64> {
        self.outcomes().iter().find(|o| !o.1).map(|o| o.0)
    }

    /// The end of the run of successes that starts at the grid's first point.
    pub fn initial_run_end(&self) -> f64 {
        self.outcomes()
            .iter()
            .take_while(|o| o.1)
            .last()
            .map_or(0.0, |o| o.0)
    }

    pub fn last_success(&self) -> Option<f64> {
        self.outcomes().iter().rev().find(|o| o.1).map(|o| o.0)
    }

    /// Distances where the outcome changes, as "d1->d2: S/F".
    pub fn flip_points(&self) -> String {
        let s = |b: bool| if b { "S" } else { "F" };
        self.outcomes()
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
    let d_min = p.base.params().d_min_m;
    let end = (m.extent * search_max).max(d_min + m.min_span_m);
    let n = ((end - d_min) / m.step_m).floor() as usize;
    (0..=n).map(|k| d_min + k as f64 * m.step_m).collect()
}

/// Whether the setting labelled `label` has a monotonicity grid.
pub fn has_grid(p: &Params, label: &str) -> bool {
    p.monotonicity.settings.iter().any(|s| s == label)
}

/// The searches of a grid setting that get a grid: those at a grid xi, in
/// sweep order.
pub fn grid_searches<'a>(p: &Params, searches: &'a [SearchSummary]) -> Vec<&'a SearchSummary> {
    searches
        .iter()
        .filter(|r| {
            p.monotonicity
                .xis
                .iter()
                .any(|&x| (x - r.case.xi).abs() < 1e-9)
        })
        .collect()
}

/// The grid outcomes of each of `setting`'s grid searches: (d, attack
/// succeeded) at every distance of [`distances`], increasing d.
pub fn grid_outcomes(
    p: &Params,
    setting: &Setting,
    searches: &[SearchSummary],
    seed: u64,
) -> Vec<Vec<(f64, bool)>> {
    if !has_grid(p, &setting.label()) {
        return Vec::new();
    }
    let cfg = setting.params.sim_config(seed);
    grid_searches(p, searches)
        .into_iter()
        .map(|s| success_profile(&cfg, s.case, &distances(p, s.max_distance)).outcomes)
        .collect()
}

/// The grid cells of one setting's run from its grid outcomes (in
/// [`grid_searches`] order).
pub fn grid_cells(p: &Params, run: &SettingRun, outcomes: Vec<Vec<(f64, bool)>>) -> Vec<GridCell> {
    grid_searches(p, &run.results)
        .into_iter()
        .zip(outcomes)
        .map(|(s, outcomes)| GridCell {
            setting: run.setting.label(),
            search_max: s.max_distance,
            profile: SuccessProfile {
                case: s.case,
                outcomes,
            },
        })
        .collect()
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

/// (setting, definition, claim, holds, detail).
pub type DefinitionVerdict = (String, &'static str, &'static str, bool, String);

/// The verdicts for every grid setting, with the attack-sim claims judged on
/// the grid xis only.
pub fn definition_verdicts(p: &Params, cells: &[GridCell]) -> Vec<DefinitionVerdict> {
    let mut out = Vec::new();
    for setting in &p.monotonicity.settings {
        let mine: Vec<&GridCell> = cells.iter().filter(|c| &c.setting == setting).collect();
        for definition in DEFINITIONS {
            let results: Vec<SearchResult> = mine
                .iter()
                .map(|c| SearchResult {
                    case: c.case(),
                    max_distance: max_by(c, definition),
                    trials: Vec::new(),
                })
                .collect();
            for (id, v) in claims::evaluate(p.base.params(), &results) {
                if let Reproduced::Holds { holds, detail } = v {
                    out.push((setting.clone(), definition, id, holds, detail));
                }
            }
        }
    }
    out
}
