//! Tables `max_distance` (and `max_distance_alt_cone`), `engagements`,
//! `model`, `discontinuities` (with the grids in `distance_grid`) and
//! `repulsion_exposure` (with `repulsion_exposure_summary`), `scaling`, and
//! `thrust_policy` (the sweep and the drone-count searches under both
//! thrust policies, the evidence of the claims' policy readings), `herding`
//! (each formation's harm from high repulsion under both policies),
//! `turret_path` (the kill order from each formation's d(0) at every xi;
//! `turret_path_alt_cone` with the other cone), `spread` and
//! `spread_samples` (the live drones' spread from each d(0) at every xi;
//! `spread_alt_cone` with the other cone), `slowdown` and `slowdown_harm`
//! (the force-balance sweep without the repulsion force), `determinism` (the sweep
//! against its rerun in another thread pool), `safety_region_entry` and
//! `high_latitude` (Sec. III-D's two rows, under both policies).

use turret_pipeline::prelude::*;
use turret_sim::SearchResult;
use turret_sim::distance_grid::SuccessProfile;
use turret_sim::exposure::Exposure;
use turret_sim::search::FirstFailure;

use super::compute::{ExposureRun, ExposureSummary, Results, ScalingRun};
use super::high_latitude::HighLatitudeCell;
use super::params::Params;
use super::safety_entry::EntryCell;

pub fn write(p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    out.write_table("max_distance", &mut max_distance_table(&r.sweep)?)?;
    out.write_table("engagements", &mut engagements_table(&r.sweep)?)?;
    out.write_table(
        "model",
        &mut df!(
            "quantity" => r.model.iter().map(|m| m.0).collect::<Vec<_>>(),
            "value" => r.model.iter().map(|m| m.1).collect::<Vec<_>>(),
        )?,
    )?;
    out.write_table("discontinuities", &mut discontinuities_table(&r.profiles)?)?;
    out.write_table("distance_grid", &mut distance_grid_table(&r.profiles)?)?;
    out.write_table("repulsion_exposure", &mut exposure_table(&r.exposure)?)?;
    out.write_table(
        "repulsion_exposure_summary",
        &mut exposure_summary_table(&r.exposure)?,
    )?;
    out.write_table("scaling", &mut scaling_table(&r.scaling)?)?;
    out.write_table("thrust_policy", &mut thrust_policy_table(p, r)?)?;
    out.write_table("first_failure", &mut first_failure_table(p, r)?)?;
    out.write_table("herding", &mut super::herding::table(&r.herding)?)?;
    let paths = [
        (p.full_effort, r.paths.as_slice()),
        (
            r.other_policy.params.full_effort,
            r.other_policy.paths.as_slice(),
        ),
    ];
    out.write_table("turret_path", &mut super::turret_path::table(&paths)?)?;
    let spread = [
        (p.full_effort, r.spread.as_slice()),
        (
            r.other_policy.params.full_effort,
            r.other_policy.spread.as_slice(),
        ),
    ];
    out.write_table("spread", &mut super::spread::table(&spread)?)?;
    out.write_table(
        "spread_samples",
        &mut super::spread::samples_table(&spread)?,
    )?;
    out.write_table("slowdown", &mut super::slowdown::table(&r.slowdown)?)?;
    out.write_table(
        "slowdown_harm",
        &mut super::slowdown::harm_table(&r.slowdown)?,
    )?;
    out.write_table("safety_region_entry", &mut entry_table(p, r)?)?;
    out.write_table("high_latitude", &mut high_latitude_table(p, r)?)?;
    let reruns = [&r.rerun, &r.other_policy.rerun];
    out.write_table("determinism", &mut super::determinism::table(&reruns)?)?;
    if let Some(alt) = &r.alt_cone {
        out.write_table(
            "max_distance_alt_cone",
            &mut max_distance_table(&alt.sweep)?,
        )?;
        out.write_table(
            "turret_path_alt_cone",
            &mut super::turret_path::table(&[(p.full_effort, alt.paths.as_slice())])?,
        )?;
        out.write_table(
            "spread_alt_cone",
            &mut super::spread::table(&[(p.full_effort, alt.spread.as_slice())])?,
        )?;
    }
    Ok(())
}

/// Every sweep cell under both thrust policies (the stage's first): the
/// walk's largest succeeding distance beside the first failing distance of
/// the scan and the largest success below it, and the search resolution.
fn first_failure_table(p: &Params, r: &Results) -> anyhow::Result<DataFrame> {
    let other = &r.other_policy;
    let runs = [
        (p, &r.sweep, &r.first_failures),
        (&other.params, &other.sweep, &other.first_failures),
    ];
    let rows: Vec<(&Params, &SearchResult, &FirstFailure)> = runs
        .iter()
        .flat_map(|&(q, sweep, first)| sweep.iter().zip(first.iter()).map(move |(s, f)| (q, s, f)))
        .collect();
    Ok(df!(
        "full_effort" => rows.iter().map(|r| r.0.full_effort).collect::<Vec<_>>(),
        "formation" => rows.iter().map(|r| r.1.case.formation.name()).collect::<Vec<_>>(),
        "strategy" => rows.iter().map(|r| r.1.case.strategy.name()).collect::<Vec<_>>(),
        "xi" => rows.iter().map(|r| r.1.case.xi).collect::<Vec<_>>(),
        "largest_success_m" => rows.iter().map(|r| r.1.max_distance).collect::<Vec<_>>(),
        "first_failure_m" => rows.iter().map(|r| r.2.first_failure).collect::<Vec<_>>(),
        "success_below_first_failure_m" => rows.iter().map(|r| r.2.success_below).collect::<Vec<_>>(),
        "resolution_m" => rows.iter().map(|r| r.0.search_resolution()).collect::<Vec<_>>(),
    )?)
}

/// The indirect cells' engagements split by safety-region entry, under
/// both thrust policies (the stage's first).
fn entry_table(p: &Params, r: &Results) -> anyhow::Result<DataFrame> {
    let runs = [
        (p.full_effort, &r.entry),
        (r.other_policy.params.full_effort, &r.other_policy.entry),
    ];
    let rows: Vec<(bool, &EntryCell)> = runs
        .iter()
        .flat_map(|&(policy, cells)| cells.iter().map(move |c| (policy, c)))
        .collect();
    let count =
        |f: &dyn Fn(&EntryCell) -> usize| rows.iter().map(|r| f(r.1) as u32).collect::<Vec<_>>();
    Ok(df!(
        "full_effort" => rows.iter().map(|r| r.0).collect::<Vec<_>>(),
        "formation" => rows.iter().map(|r| r.1.formation).collect::<Vec<_>>(),
        "xi" => rows.iter().map(|r| r.1.xi).collect::<Vec<_>>(),
        "engagements" => count(&|c| c.engagements),
        "entered" => count(&|c| c.entered),
        "entered_succeeded" => count(&|c| c.entered_succeeded),
        "not_entered" => count(&|c| c.not_entered()),
        "not_entered_succeeded" => count(&|c| c.not_entered_succeeded),
        "hits_by_entered_drone" => count(&|c| c.hits_by_entered_drone),
    )?)
}

/// Every indirect cell under the stage's target rule and the high-latitude
/// rule, under both thrust policies (the stage's first), with the drone
/// that hit the turret at each max distance.
fn high_latitude_table(p: &Params, r: &Results) -> anyhow::Result<DataFrame> {
    let runs = [
        (p.full_effort, &r.high_latitude),
        (
            r.other_policy.params.full_effort,
            &r.other_policy.high_latitude,
        ),
    ];
    let rows: Vec<(bool, &HighLatitudeCell)> = runs
        .iter()
        .flat_map(|&(policy, cells)| cells.iter().map(move |c| (policy, c)))
        .collect();
    let col =
        |f: &dyn Fn(&HighLatitudeCell) -> f64| rows.iter().map(|r| f(r.1)).collect::<Vec<_>>();
    let flag = |f: &dyn Fn(&HighLatitudeCell) -> Option<bool>| {
        rows.iter().map(|r| f(r.1)).collect::<Vec<_>>()
    };
    Ok(df!(
        "full_effort" => rows.iter().map(|r| r.0).collect::<Vec<_>>(),
        "formation" => rows.iter().map(|r| r.1.formation.name()).collect::<Vec<_>>(),
        "xi" => col(&|c| c.xi),
        "stage_rule_max_distance_m" => col(&|c| c.stage_rule_max),
        "high_latitude_max_distance_m" => col(&|c| c.high_latitude_max),
        "stage_rule_hitter_start_elevation_deg" => col(&|c| c.stage_rule_hitter.start_elevation_deg),
        "stage_rule_hitter_entered" => flag(&|c| c.stage_rule_hitter.entered),
        "high_latitude_hitter_start_elevation_deg" => col(&|c| c.high_latitude_hitter.start_elevation_deg),
        "high_latitude_hitter_entered" => flag(&|c| c.high_latitude_hitter.entered),
    )?)
}

/// Every search the claims read, under both thrust policies (the stage's
/// first): formation, strategy, xi, drone count, `full_effort`, max distance.
fn thrust_policy_table(p: &Params, r: &Results) -> anyhow::Result<DataFrame> {
    let other = &r.other_policy;
    let runs = [
        (p.full_effort, &r.sweep, &r.scaling),
        (other.params.full_effort, &other.sweep, &other.scaling),
    ];
    let rows: Vec<(bool, &str, usize, &SearchResult)> = runs
        .iter()
        .flat_map(|&(policy, sweep, scaling)| {
            let sweep = sweep.iter().map(move |s| (policy, "sweep", p.n_drones, s));
            let scaling = scaling
                .iter()
                .map(move |s| (policy, "scaling", s.n, &s.search));
            sweep.chain(scaling)
        })
        .collect();
    Ok(df!(
        "full_effort" => rows.iter().map(|r| r.0).collect::<Vec<_>>(),
        "search" => rows.iter().map(|r| r.1).collect::<Vec<_>>(),
        "formation" => rows.iter().map(|r| r.3.case.formation.name()).collect::<Vec<_>>(),
        "strategy" => rows.iter().map(|r| r.3.case.strategy.name()).collect::<Vec<_>>(),
        "xi" => rows.iter().map(|r| r.3.case.xi).collect::<Vec<_>>(),
        "n_drones" => rows.iter().map(|r| r.2 as u32).collect::<Vec<_>>(),
        "max_distance_m" => rows.iter().map(|r| r.3.max_distance).collect::<Vec<_>>(),
    )?)
}

fn scaling_table(runs: &[ScalingRun]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "formation" => runs.iter().map(|r| r.search.case.formation.name()).collect::<Vec<_>>(),
        "strategy" => runs.iter().map(|r| r.search.case.strategy.name()).collect::<Vec<_>>(),
        "xi" => runs.iter().map(|r| r.search.case.xi).collect::<Vec<_>>(),
        "n_drones" => runs.iter().map(|r| r.n as u32).collect::<Vec<_>>(),
        "rows" => runs.iter().map(|r| r.rows as u32).collect::<Vec<_>>(),
        "max_distance_m" => runs.iter().map(|r| r.search.max_distance).collect::<Vec<_>>(),
        "trials" => runs.iter().map(|r| r.search.trials.len() as u32).collect::<Vec<_>>(),
        "static_tour_s" => runs.iter().map(|r| r.tour_s).collect::<Vec<_>>(),
        "clear_time_s" => runs.iter().map(|r| r.clear_s).collect::<Vec<_>>(),
    )?)
}

fn max_distance_table(results: &[SearchResult]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "formation" => results.iter().map(|r| r.case.formation.name()).collect::<Vec<_>>(),
        "strategy" => results.iter().map(|r| r.case.strategy.name()).collect::<Vec<_>>(),
        "xi" => results.iter().map(|r| r.case.xi).collect::<Vec<_>>(),
        "max_distance_m" => results.iter().map(|r| r.max_distance).collect::<Vec<_>>(),
        "trials" => results.iter().map(|r| r.trials.len() as u32).collect::<Vec<_>>(),
    )?)
}

fn engagements_table(results: &[SearchResult]) -> anyhow::Result<DataFrame> {
    let rows: Vec<(usize, &turret_sim::EngagementResult)> = results
        .iter()
        .flat_map(|r| r.trials.iter().enumerate())
        .collect();
    Ok(df!(
        "formation" => rows.iter().map(|(_, t)| t.setup.formation.name()).collect::<Vec<_>>(),
        "strategy" => rows.iter().map(|(_, t)| t.setup.strategy.name()).collect::<Vec<_>>(),
        "xi" => rows.iter().map(|(_, t)| t.setup.xi).collect::<Vec<_>>(),
        "trial" => rows.iter().map(|(k, _)| *k as u32).collect::<Vec<_>>(),
        "d_m" => rows.iter().map(|(_, t)| t.setup.distance).collect::<Vec<_>>(),
        "outcome" => rows.iter().map(|(_, t)| t.outcome.name()).collect::<Vec<_>>(),
        "attack_succeeded" => rows.iter().map(|(_, t)| t.outcome.attack_succeeded()).collect::<Vec<_>>(),
        "time_s" => rows.iter().map(|(_, t)| t.time).collect::<Vec<_>>(),
        "kills" => rows.iter().map(|(_, t)| t.kills as u32).collect::<Vec<_>>(),
        "turret_aim_path_rad" => rows.iter().map(|(_, t)| t.aim_path).collect::<Vec<_>>(),
        "turret_pan_travel_rad" => rows.iter().map(|(_, t)| t.pan_travel).collect::<Vec<_>>(),
    )?)
}

fn discontinuities_table(profiles: &[SuccessProfile]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "formation" => profiles.iter().map(|g| g.case.formation.name()).collect::<Vec<_>>(),
        "strategy" => profiles.iter().map(|g| g.case.strategy.name()).collect::<Vec<_>>(),
        "xi" => profiles.iter().map(|g| g.case.xi).collect::<Vec<_>>(),
        "grid_points" => profiles.iter().map(|g| g.outcomes.len() as u32).collect::<Vec<_>>(),
        "grid_end_m" => profiles.iter().map(|g| g.outcomes.last().map_or(f64::NAN, |o| o.0)).collect::<Vec<_>>(),
        "flips" => profiles.iter().map(|g| g.flips() as u32).collect::<Vec<_>>(),
        "extra_flips" => profiles.iter().map(|g| g.extra_flips() as u32).collect::<Vec<_>>(),
    )?)
}

fn distance_grid_table(profiles: &[SuccessProfile]) -> anyhow::Result<DataFrame> {
    let rows: Vec<(&SuccessProfile, &(f64, bool))> = profiles
        .iter()
        .flat_map(|g| g.outcomes.iter().map(move |o| (g, o)))
        .collect();
    Ok(df!(
        "formation" => rows.iter().map(|(g, _)| g.case.formation.name()).collect::<Vec<_>>(),
        "strategy" => rows.iter().map(|(g, _)| g.case.strategy.name()).collect::<Vec<_>>(),
        "xi" => rows.iter().map(|(g, _)| g.case.xi).collect::<Vec<_>>(),
        "d_m" => rows.iter().map(|(_, o)| o.0).collect::<Vec<_>>(),
        "attack_succeeded" => rows.iter().map(|(_, o)| o.1).collect::<Vec<_>>(),
    )?)
}

/// One row per drone of every exposure engagement.
fn exposure_table(runs: &[ExposureRun]) -> anyhow::Result<DataFrame> {
    let rows: Vec<(&ExposureRun, &Exposure)> = runs
        .iter()
        .flat_map(|e| e.drones.iter().map(move |x| (e, x)))
        .collect();
    let col = |f: fn(&Exposure) -> Option<f64>| rows.iter().map(|(_, x)| f(x)).collect::<Vec<_>>();
    Ok(df!(
        "formation" => rows.iter().map(|(e, _)| e.setup.formation.name()).collect::<Vec<_>>(),
        "strategy" => rows.iter().map(|(e, _)| e.setup.strategy.name()).collect::<Vec<_>>(),
        "xi" => rows.iter().map(|(e, _)| e.setup.xi).collect::<Vec<_>>(),
        "d_m" => rows.iter().map(|(e, _)| e.setup.distance).collect::<Vec<_>>(),
        "outcome" => rows.iter().map(|(e, _)| e.outcome.name()).collect::<Vec<_>>(),
        "drone" => rows.iter().map(|(_, x)| x.drone as u32).collect::<Vec<_>>(),
        "first_in_cone_s" => col(|x| x.first_in_cone.map(|c| c.0)),
        "first_in_cone_range_m" => col(|x| x.first_in_cone.map(|c| c.1)),
        "time_in_cone_s" => rows.iter().map(|(_, x)| x.time_in_cone).collect::<Vec<_>>(),
        "shot_s" => col(|x| x.shot.map(|c| c.0)),
        "shot_range_m" => col(|x| x.shot.map(|c| c.1)),
        "warning_s" => col(Exposure::warning_time),
    )?)
}

/// Per engagement: its [`super::compute::ExposureSummary`].
fn exposure_summary_table(runs: &[ExposureRun]) -> anyhow::Result<DataFrame> {
    let stat =
        |f: fn(&ExposureSummary) -> f64| runs.iter().map(|e| f(&e.summary)).collect::<Vec<_>>();
    Ok(df!(
        "formation" => runs.iter().map(|e| e.setup.formation.name()).collect::<Vec<_>>(),
        "strategy" => runs.iter().map(|e| e.setup.strategy.name()).collect::<Vec<_>>(),
        "xi" => runs.iter().map(|e| e.setup.xi).collect::<Vec<_>>(),
        "d_m" => runs.iter().map(|e| e.setup.distance).collect::<Vec<_>>(),
        "outcome" => runs.iter().map(|e| e.outcome.name()).collect::<Vec<_>>(),
        "drones" => runs.iter().map(|e| e.drones.len() as u32).collect::<Vec<_>>(),
        "shot" => runs.iter().map(|e| e.summary.shot as u32).collect::<Vec<_>>(),
        "in_cone_at_start" => runs.iter().map(|e| e.summary.in_cone_at_start as u32).collect::<Vec<_>>(),
        "median_time_in_cone_s" => stat(|s| s.median_time_in_cone_s),
        "max_time_in_cone_s" => stat(|s| s.max_time_in_cone_s),
        "median_warning_s" => stat(|s| s.median_warning_s),
        "max_warning_s" => stat(|s| s.max_warning_s),
        "median_entry_over_kill_range" => stat(|s| s.median_entry_over_kill_range),
    )?)
}
