//! The max-start-distance sweep as the family runs it: every formation x
//! strategy x xi case of one setting of the params searched ([`sweep`]),
//! and what the family's tables and claims read of each search
//! ([`SearchSummary`], which a shard stores as plain numbers).

use anyhow::ensure;
use turret_sim::search::Job;
use turret_sim::{Case, SearchResult};

use super::params::Params;

/// Every formation x strategy x xi case, in sweep order.
pub fn cases(p: &Params) -> Vec<Case> {
    turret_sim::grid(&p.formation_list(), &p.xis)
}

/// The sweep under `p` (searches in parallel, results in case order),
/// without progress and without the engagements' event lists.
pub fn sweep(p: &Params, seed: u64) -> Vec<SearchResult> {
    let cfg = p.sim_config(seed);
    let jobs: Vec<Job> = cases(p).into_iter().map(|c| (&cfg, c)).collect();
    turret_sim::sweep(&jobs, false, &|| ())
}

/// One max-start-distance search, as the tables and claims read it (the
/// engagements themselves are not kept).
#[derive(Debug, Clone, PartialEq)]
pub struct SearchSummary {
    pub case: Case,
    pub max_distance: f64,
    /// How many engagements the search ran.
    pub trials: usize,
}

impl SearchSummary {
    /// The search as attack-sim's claims take it; they read only the case
    /// and the max distance, so the engagement list stays empty.
    pub fn for_claims(&self) -> SearchResult {
        SearchResult {
            case: self.case,
            max_distance: self.max_distance,
            trials: Vec::new(),
        }
    }
}

pub fn summarise(results: &[SearchResult]) -> Vec<SearchSummary> {
    results
        .iter()
        .map(|r| SearchSummary {
            case: r.case,
            max_distance: r.max_distance,
            trials: r.trials.len(),
        })
        .collect()
}

/// Stored (max distance, trials) pairs back into the summaries of the sweep
/// under `p`, in case order; `label` names the setting in the error.
pub fn summaries_of(
    p: &Params,
    label: &str,
    stored: Vec<(f64, usize)>,
) -> anyhow::Result<Vec<SearchSummary>> {
    let cases = cases(p);
    ensure!(
        cases.len() == stored.len(),
        "setting {label}: {} searches for {} cases",
        stored.len(),
        cases.len()
    );
    Ok(cases
        .into_iter()
        .zip(stored)
        .map(|(case, (max_distance, trials))| SearchSummary {
            case,
            max_distance,
            trials,
        })
        .collect())
}
