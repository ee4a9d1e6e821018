//! The repulsion cone as a reading (Sec. III-C): the text says drones
//! "within a pi/4 cone" are repelled, the equation cuts the force off at
//! pi/8. The stage's own runs use the equation's cone
//! (`repulsion_cone_deg`); [`ConeRun`] is the sweep and the turret-path
//! engagements again with `alt_repulsion_cone_deg`, under the stage's
//! thrust policy, and [`claims`] judges on it every claim those decide.
//! The claims that need the discontinuity grids or the first-failure scans
//! get no cone reading (they are not rerun, for their cost), nor does the
//! drone-count claim, whose searches run at `scaling_xi` = 0 where no cone
//! acts.

use turret_pipeline::prelude::*;
use turret_sim::SearchResult;

use super::claims::{benefits_with_margins, evaluate_resolved, resolved};
use super::herding;
use super::params::Params;
use super::spread::{self, SpreadRun};
use super::turret_path::{self, PathRun};

/// The claims' inputs under the other cone.
pub struct ConeRun {
    /// The stage's params with `repulsion_cone_deg` set to the other cone.
    pub params: Params,
    pub sweep: Vec<SearchResult>,
    pub paths: Vec<PathRun>,
    pub spread: Vec<SpreadRun>,
}

/// A cone half-angle as the readings name it: `pi/4`, `pi/8` for those,
/// else in degrees.
pub fn cone_name(deg: f64) -> String {
    if deg == 45.0 {
        "pi/4".to_string()
    } else if deg == 22.5 {
        "pi/8".to_string()
    } else {
        format!("{deg} deg")
    }
}

/// The reading's name, after the thrust policy it runs under.
pub fn reading_name(run: &ConeRun, policy: &str) -> String {
    format!(
        "{policy}; cone {}",
        cone_name(run.params.repulsion_cone_deg)
    )
}

/// Every claim the cone can move, judged on `run` with the code and
/// thresholds of the stage's own verdicts, by id. The four comparisons are
/// resolved at the search's resolution; direct-low-xi-no-harm keeps the
/// name of its reading (the largest succeeding distance; its first-failing
/// reading needs the scans).
pub fn claims(run: &ConeRun) -> Vec<(&'static str, Reproduced)> {
    let p = &run.params;
    let mut all = evaluate_resolved(p, &run.sweep);
    let resolution = p.search_resolution();
    for (id, v, margin) in benefits_with_margins(p, &run.sweep) {
        let v = resolved(v, margin, resolution);
        let v = if id == "direct-low-xi-no-harm" {
            v.under_reading("largest succeeding distance", Vec::<(String, _)>::new())
        } else {
            v
        };
        all.push((id, v));
    }
    all.push((
        "direct-plane-suffers-most",
        herding::plane_suffers_most(p, &run.sweep),
    ));
    all.push((
        "turret-path-changes",
        turret_path::path_changes(p, &run.paths),
    ));
    all.push((
        "direct-performance-decreases",
        herding::performance_decreases(p, &run.sweep),
    ));
    all.push(("repulsion-spreads-drones", spread::spreads(p, &run.spread)));
    all
}

#[cfg(test)]
mod tests {
    use super::super::tests::{params, sweep};
    use super::*;

    #[test]
    fn cones_are_named_as_the_paper_writes_them() {
        assert_eq!(cone_name(45.0), "pi/4");
        assert_eq!(cone_name(22.5), "pi/8");
        assert_eq!(cone_name(30.0), "30 deg");
    }

    #[test]
    fn the_cone_reads_every_claim_its_runs_decide_and_no_other() {
        let run = ConeRun {
            params: params(),
            sweep: sweep(|_, _, xi| 40.0 - 10.0 * xi),
            paths: Vec::new(),
            spread: Vec::new(),
        };
        let ids: Vec<&str> = claims(&run).into_iter().map(|(id, _)| id).collect();
        let mut expected: Vec<&str> = super::super::claims::FINDINGS.to_vec();
        expected.extend([
            "direct-cylinder-initial-benefit",
            "direct-low-xi-no-harm",
            "direct-half-cylinder-benefits",
            "indirect-plane-half-cylinder-benefit",
            "direct-plane-suffers-most",
            "turret-path-changes",
            "direct-performance-decreases",
            "repulsion-spreads-drones",
        ]);
        assert_eq!(ids, expected);
        // Not the grids' claim, nor the drone counts' (no cone acts at xi = 0).
        assert!(!ids.contains(&"more-discontinuities-indirect"));
        assert!(!ids.contains(&"sqrt-n-survivability"));
    }
}
