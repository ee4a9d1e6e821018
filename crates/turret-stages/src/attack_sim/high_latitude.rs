//! Sec. III-D's counter, "if the turret selects targets in high latitudes,
//! it can counter this threat": the indirect sweep again with the
//! `high-latitude` target rule (highest elevation first, ties by pan-tilt
//! time; `turret_sim::config::TargetRule::HighLatitude`), beside the stage's
//! rule, and, at each max distance, where the drone that hit the turret
//! started and whether it came through the safety region (the Conclusions'
//! "the attackers near the horizon move in quickly").

use turret_pipeline::prelude::*;
use turret_sim::formation::start_positions;
use turret_sim::search::Job;
use turret_sim::{Formation, Outcome, SearchResult, SimConfig, Strategy};

use super::claims::{Margin, resolved};
use super::params::{Params, TargetRuleName};
use super::sweep::cases;

/// The drone that destroyed the turret in the engagement at a max distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hitter {
    /// Its elevation at the start, seen from the turret, deg (NaN: no success).
    pub start_elevation_deg: f64,
    /// Whether it had entered the safety region above the turret.
    pub entered: Option<bool>,
}

/// One indirect cell under both target rules.
#[derive(Debug, Clone, PartialEq)]
pub struct HighLatitudeCell {
    pub formation: Formation,
    pub xi: f64,
    /// Max start distance under the stage's `target_rule`, m.
    pub stage_rule_max: f64,
    pub high_latitude_max: f64,
    pub stage_rule_hitter: Hitter,
    pub high_latitude_hitter: Hitter,
}

/// The indirect searches of the sweep under the high-latitude rule, and
/// each cell beside the stage's own search of it (`sweep`, same params).
pub fn high_latitude_cells(
    p: &Params,
    sweep: &[SearchResult],
    ctx: &ComputeContext,
) -> Vec<HighLatitudeCell> {
    let params = Params {
        target_rule: TargetRuleName::HighLatitude,
        ..p.clone()
    };
    let (cfg, high_cfg) = (p.sim_config(ctx.seed()), params.sim_config(ctx.seed()));
    let jobs: Vec<Job> = cases(p)
        .into_iter()
        .filter(|c| c.strategy == Strategy::Indirect)
        .map(|c| (&high_cfg, c))
        .collect();
    let high = ctx.with_progress(jobs.len(), "high-latitude targets", |tick| {
        turret_sim::sweep(&jobs, false, tick)
    });
    high.iter()
        .map(|h| {
            let own = sweep
                .iter()
                .find(|r| r.case == h.case)
                .expect("the sweep has every indirect cell");
            HighLatitudeCell {
                formation: h.case.formation,
                xi: h.case.xi,
                stage_rule_max: own.max_distance,
                high_latitude_max: h.max_distance,
                stage_rule_hitter: hitter(&cfg, own),
                high_latitude_hitter: hitter(&high_cfg, h),
            }
        })
        .collect()
}

/// See [`Hitter`]: the hit at the search's max distance (none if it never
/// succeeded).
fn hitter(cfg: &SimConfig, r: &SearchResult) -> Hitter {
    let at_max = r.trials.iter().find_map(|t| match t.outcome {
        Outcome::TurretHit { drone } if t.setup.distance == r.max_distance => Some((t, drone)),
        _ => None,
    });
    match at_max {
        Some((t, drone)) => {
            let start = start_positions(t.setup.formation, t.setup.distance, &cfg.formation)[drone];
            Hitter {
                start_elevation_deg: start.z.atan2(start.x.hypot(start.y)).to_degrees(),
                entered: t.entered_safety_region.get(drone).copied(),
            }
        }
        None => Hitter {
            start_elevation_deg: f64::NAN,
            entered: None,
        },
    }
}

/// The claim on one policy's cells: for every formation, the mean max
/// distance over the swept xi < `claim_beats_xi_below` under the stage's
/// rule minus that under the high-latitude rule must exceed
/// `claim_material_share` of the former; the value is the shortening of the
/// formation with the least margin, as this search resolves it.
pub fn counters(p: &Params, cells: &[HighLatitudeCell]) -> Reproduced {
    let mut parts = Vec::new();
    let mut least: Option<Margin> = None;
    for f in Formation::ALL {
        let kept: Vec<&HighLatitudeCell> = cells
            .iter()
            .filter(|c| c.formation == f && c.xi < p.claim_beats_xi_below)
            .collect();
        let mean = |g: &dyn Fn(&HighLatitudeCell) -> f64| {
            kept.iter().map(|c| g(c)).sum::<f64>() / kept.len() as f64
        };
        let (own, high) = (mean(&|c| c.stage_rule_max), mean(&|c| c.high_latitude_max));
        let margin = Margin {
            difference: own - high,
            threshold: p.claim_material_share * own,
        };
        parts.push(format!(
            "{} {own:.1} -> {high:.1} m (shorter by {:.1} m, needs > {:.2} m)",
            f.name(),
            margin.difference,
            margin.threshold
        ));
        if least.is_none_or(|m| margin.difference - margin.threshold < m.difference - m.threshold) {
            least = Some(margin);
        }
    }
    let least = least.expect("three formations");
    let v = Reproduced::holds_at(
        least.difference > least.threshold,
        least.difference,
        format!(
            "indirect, mean max distance over xi < {} under target_rule {:?} -> high-latitude: {}",
            p.claim_beats_xi_below,
            p.target_rule,
            parts.join("; ")
        ),
    );
    resolved(v, least, p.search_resolution())
}
