//! Everything `attack-sim` computes: the max-start-distance search of every
//! formation x strategy x xi cell (and, optionally, the same sweep under the
//! text's repulsion cone), the model constants the write-up argues from, and
//! the engagements at the max distance that the MCAP logs and the recording
//! replay with frames; the success grids behind the discontinuity count;
//! and the repulsion exposure of every drone in the engagements at the max
//! distance (the measurement behind the write-up's explanation); and the
//! claims' inputs (sweep, grids, drone counts) again under the other thrust
//! policy, the reading of Sec. III-B the default does not take.

use turret_numeric::stats::median;
use turret_pipeline::prelude::*;
use turret_sim::distance_grid::{SuccessProfile, distances, success_profile};
use turret_sim::exposure::{Exposure, repulsion_exposure};
use turret_sim::search::{FirstFailure, Job, first_failure};
use turret_sim::{Case, Engagement, EngagementResult, Outcome, SearchResult, Setup, SimConfig};

use super::cone::ConeRun;
use super::determinism::{self, Rerun};
use super::herding::{self, PolicyHarms};
use super::high_latitude::{HighLatitudeCell, high_latitude_cells};
use super::params::Params;
use super::safety_entry::{EntryCell, entry_cells};
use super::slowdown::Slowdown;
use super::spread::{self, SpreadRun};
use super::sweep::cases;
use super::turret_path::{self, PathRun};

pub struct Results {
    pub sweep: Vec<SearchResult>,
    /// The sweep and the turret-path engagements with
    /// `alt_repulsion_cone_deg`, when it is on (the claims' cone reading).
    pub alt_cone: Option<ConeRun>,
    /// Derived model constants, (quantity, value).
    pub model: Vec<(&'static str, f64)>,
    /// The engagement at the max distance of each formation and strategy at
    /// `record_xi`, with frames.
    pub recorded: Vec<EngagementResult>,
    pub safety_radius: f64,
    /// Success on a grid of start distances: for each `discontinuity_xis`
    /// in turn, every formation x strategy in sweep order.
    pub profiles: Vec<SuccessProfile>,
    /// The repulsion exposure of each drone in the engagement at the max
    /// distance of every formation and strategy at `record_xi`.
    pub exposure: Vec<ExposureRun>,
    /// The searches at `scaling_xi` for every size of `scaling_drones`.
    pub scaling: Vec<ScalingRun>,
    /// The first failing start distance of every sweep cell, in sweep order.
    pub first_failures: Vec<FirstFailure>,
    /// The claims' inputs under the other thrust policy (`full_effort`
    /// negated): every claim is judged under both readings of Sec. III-B.
    pub other_policy: PolicyRun,
    /// Every formation's harm from high repulsion, under each policy (the
    /// stage's first).
    pub herding: Vec<PolicyHarms>,
    /// The turret's path from each formation's d(0) at every swept xi.
    pub paths: Vec<PathRun>,
    /// The drones' spread from each formation and strategy's d(0) at every
    /// swept xi.
    pub spread: Vec<SpreadRun>,
    /// The sweep's indirect engagements split by safety-region entry.
    pub entry: Vec<EntryCell>,
    /// The indirect sweep under the high-latitude target rule.
    pub high_latitude: Vec<HighLatitudeCell>,
    /// The sweep rerun in a thread pool of another size.
    pub rerun: Rerun,
    /// The force-balance sweep with the repulsion force removed.
    pub slowdown: Slowdown,
}

/// What the claims read, under one thrust policy: the sweep, the
/// discontinuity grids and the drone-count searches (no recordings).
pub struct PolicyRun {
    /// The params the run used: the stage's with `full_effort` set.
    pub params: Params,
    pub sweep: Vec<SearchResult>,
    pub profiles: Vec<SuccessProfile>,
    pub scaling: Vec<ScalingRun>,
    pub first_failures: Vec<FirstFailure>,
    pub paths: Vec<PathRun>,
    pub spread: Vec<SpreadRun>,
    pub entry: Vec<EntryCell>,
    pub high_latitude: Vec<HighLatitudeCell>,
    pub rerun: Rerun,
}

/// One formation and strategy's max start distance at one drone count.
pub struct ScalingRun {
    pub n: usize,
    pub rows: usize,
    pub search: SearchResult,
    /// The gun's static tour through the formation's start bearings (the
    /// target rule's order, full slews at the rate limits), s: the part of
    /// survivability that the turret's path alone explains.
    pub tour_s: f64,
    /// The time the turret took to shoot every drone in the search's
    /// closest all-killed trial beyond the max distance, s (None if it has
    /// none): how long clearing the formation took where the attack just
    /// failed.
    pub clear_s: Option<f64>,
}

/// One engagement's repulsion exposure, drone by drone, and its summary.
pub struct ExposureRun {
    pub setup: Setup,
    pub outcome: Outcome,
    pub drones: Vec<Exposure>,
    pub summary: ExposureSummary,
}

/// One engagement's exposure in a few numbers: how many drones were shot
/// and, over the shot ones, the median and largest time in the cone, the
/// median and largest warning time and the median ratio of the range at
/// first entry to the range at the kill (NaN when none was shot).
pub struct ExposureSummary {
    pub shot: usize,
    /// Drones already in the cone at t = 0.
    pub in_cone_at_start: usize,
    pub median_time_in_cone_s: f64,
    pub max_time_in_cone_s: f64,
    pub median_warning_s: f64,
    pub max_warning_s: f64,
    pub median_entry_over_kill_range: f64,
}

impl ExposureSummary {
    pub fn of(drones: &[Exposure]) -> Self {
        let shot: Vec<&Exposure> = drones.iter().filter(|x| x.shot.is_some()).collect();
        let over_shot = |f: &dyn Fn(&Exposure) -> Option<f64>| -> Vec<f64> {
            shot.iter().filter_map(|x| f(x)).collect()
        };
        let in_cone = over_shot(&|x| Some(x.time_in_cone));
        let warning = over_shot(&Exposure::warning_time);
        let range_ratio = over_shot(&|x| Some(x.first_in_cone?.1 / x.shot?.1));
        Self {
            shot: shot.len(),
            in_cone_at_start: drones
                .iter()
                .filter(|x| x.first_in_cone.is_some_and(|c| c.0 == 0.0))
                .count(),
            median_time_in_cone_s: median(&in_cone),
            max_time_in_cone_s: max_or_nan(&in_cone),
            median_warning_s: median(&warning),
            max_warning_s: max_or_nan(&warning),
            median_entry_over_kill_range: median(&range_ratio),
        }
    }
}

/// The largest of `xs`, NaN for none.
fn max_or_nan(xs: &[f64]) -> f64 {
    if xs.is_empty() {
        f64::NAN
    } else {
        xs.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }
}

pub fn compute(p: &Params, ctx: &ComputeContext) -> anyhow::Result<Results> {
    let cfg = p.sim_config(ctx.seed());
    let cases = cases(p);
    let sweep = run_sweep(ctx, &cfg, &cases, "max distance");
    // The text's cone, a reading of the claims it can move.
    let alt_cone = (p.alt_repulsion_cone_deg > 0.0).then(|| {
        let params = Params {
            repulsion_cone_deg: p.alt_repulsion_cone_deg,
            ..p.clone()
        };
        let alt = params.sim_config(ctx.seed());
        let sweep = run_sweep(ctx, &alt, &cases, "alt cone");
        let paths = turret_paths(&params, &alt, &sweep, ctx);
        let spread = spread_runs(&params, &alt, &sweep, ctx);
        ConeRun {
            params,
            sweep,
            paths,
            spread,
        }
    });
    let recorded = record_engagements(p, &cfg, &sweep, ctx);
    let profiles = success_profiles(p, &cfg, &sweep, ctx);
    let exposure = exposures(p, &cfg, &sweep, ctx);
    let scaling = scaling_runs(p, &cfg, ctx);
    let first_failures = first_failures(p, &cfg, ctx);
    let paths = turret_paths(p, &cfg, &sweep, ctx);
    let spread = spread_runs(p, &cfg, &sweep, ctx);
    let rerun = determinism::rerun(p, ctx.seed(), &sweep)?;
    let other_policy = policy_run(p, !p.full_effort, ctx)?;
    let slowdown = slowdown(p, &sweep, &other_policy, ctx);
    let herding = [(p, &sweep), (&other_policy.params, &other_policy.sweep)]
        .map(|(q, s)| PolicyHarms {
            full_effort: q.full_effort,
            step: q.search_resolution(),
            harms: herding::harms(q, s),
        })
        .into();
    let entry = entry_cells(p, &sweep);
    let high_latitude = high_latitude_cells(p, &sweep, ctx);
    Ok(Results {
        slowdown,
        herding,
        paths,
        spread,
        entry,
        high_latitude,
        rerun,
        first_failures,
        other_policy,
        scaling,
        profiles,
        exposure,
        model: model_constants(&cfg),
        safety_radius: cfg.safety_radius(),
        sweep,
        alt_cone,
        recorded,
    })
}

/// The sweep, in parallel; results are in `cases` order for any thread count.
fn run_sweep(
    ctx: &ComputeContext,
    cfg: &SimConfig,
    cases: &[Case],
    what: &str,
) -> Vec<SearchResult> {
    sweep_keeping(ctx, cfg, cases, what, true)
}

/// [`run_sweep`], keeping the engagements' event lists or not.
fn sweep_keeping(
    ctx: &ComputeContext,
    cfg: &SimConfig,
    cases: &[Case],
    what: &str,
    keep_events: bool,
) -> Vec<SearchResult> {
    let jobs: Vec<Job> = cases.iter().map(|&c| (cfg, c)).collect();
    ctx.with_progress(jobs.len(), what, |tick| {
        turret_sim::sweep(&jobs, keep_events, tick)
    })
}

/// The claims' inputs with `full_effort` set to `full_effort`: the same
/// sweep, grids and drone counts as the stage's own, nothing recorded.
fn policy_run(p: &Params, full_effort: bool, ctx: &ComputeContext) -> anyhow::Result<PolicyRun> {
    let params = Params {
        full_effort,
        ..p.clone()
    };
    let cfg = params.sim_config(ctx.seed());
    let sweep = sweep_keeping(ctx, &cfg, &cases(&params), "other thrust policy", false);
    let profiles = success_profiles(&params, &cfg, &sweep, ctx);
    let scaling = scaling_runs(&params, &cfg, ctx);
    let first_failures = first_failures(&params, &cfg, ctx);
    let paths = turret_paths(&params, &cfg, &sweep, ctx);
    let spread = spread_runs(&params, &cfg, &sweep, ctx);
    let rerun = determinism::rerun(&params, ctx.seed(), &sweep)?;
    Ok(PolicyRun {
        rerun,
        paths,
        spread,
        entry: entry_cells(&params, &sweep),
        high_latitude: high_latitude_cells(&params, &sweep, ctx),
        first_failures,
        params,
        sweep,
        profiles,
        scaling,
    })
}

/// See [`turret_path::path_runs`]; the engagements run in parallel.
fn turret_paths(
    p: &Params,
    cfg: &SimConfig,
    sweep: &[SearchResult],
    ctx: &ComputeContext,
) -> Vec<PathRun> {
    turret_path::path_runs(p, cfg, sweep, |setups| {
        ctx.par_map(setups, "turret path", |&s| turret_path::engage(cfg, s))
    })
}

/// The force-balance sweep (the stage's or the other policy's) again with
/// the repulsion force removed (see [`super::slowdown`]).
fn slowdown(
    p: &Params,
    sweep: &[SearchResult],
    other: &PolicyRun,
    ctx: &ComputeContext,
) -> Slowdown {
    let (params, with) = if p.full_effort {
        (&other.params, &other.sweep)
    } else {
        (p, &sweep.to_vec())
    };
    let mut cfg = params.sim_config(ctx.seed());
    cfg.repulsion.cone = 0.0;
    let without = sweep_keeping(ctx, &cfg, &cases(params), "slowdown alone", false);
    Slowdown {
        params: params.clone(),
        with_repulsion: with.clone(),
        without_repulsion: without,
    }
}

/// See [`spread::spread_runs`]; the engagements run in parallel.
fn spread_runs(
    p: &Params,
    cfg: &SimConfig,
    sweep: &[SearchResult],
    ctx: &ComputeContext,
) -> Vec<SpreadRun> {
    spread::spread_runs(p, cfg, sweep, |setups| {
        ctx.par_map(setups, "spread", |&s| spread::engage(cfg, s))
    })
}

/// The first failing start distance of every sweep cell (scan at
/// `first_failure_scan_m`, refined to the search's resolution).
fn first_failures(p: &Params, cfg: &SimConfig, ctx: &ComputeContext) -> Vec<FirstFailure> {
    let resolution = p.search_resolution();
    ctx.par_map(&cases(p), "first failures", |&case| {
        first_failure(cfg, case, p.first_failure_scan_m, resolution)
    })
}

/// Derived model constants that the write-up argues from.
fn model_constants(cfg: &SimConfig) -> Vec<(&'static str, f64)> {
    let model = turret_sim::drone::DroneModel::new(&cfg.drone);
    let level_accel = model.max_net_force(&nalgebra::Vector3::x()) / cfg.drone.mass;
    let omega = cfg.turret.pan_rate;
    vec![
        ("safety_radius_m", cfg.safety_radius()),
        ("omega_times_k1_m_s", omega * cfg.indirect.k1),
        ("max_level_accel_m_s2", level_accel),
        ("omega_sq_times_k1_m_s2", omega * omega * cfg.indirect.k1),
        ("max_orbit_radius_at_omega_m", level_accel / (omega * omega)),
    ]
}

/// The searches at `xi` (one per formation and strategy), in sweep order.
fn at_xi(results: &[SearchResult], xi: f64) -> Vec<&SearchResult> {
    results
        .iter()
        .filter(|r| (r.case.xi - xi).abs() < 1e-9)
        .collect()
}

/// The engagement at a search's max distance (at d_min if none succeeded).
fn at_max_distance(cfg: &SimConfig, r: &SearchResult) -> Setup {
    Setup {
        formation: r.case.formation,
        strategy: r.case.strategy,
        xi: r.case.xi,
        distance: if r.max_distance > 0.0 {
            r.max_distance
        } else {
            cfg.search.d_min
        },
    }
}

/// Re-runs, with frames, the engagement at the max distance of each
/// formation and strategy at `record_xi`.
fn record_engagements(
    p: &Params,
    cfg: &SimConfig,
    results: &[SearchResult],
    ctx: &ComputeContext,
) -> Vec<EngagementResult> {
    ctx.par_map(&at_xi(results, p.record_xi), "recorded engagements", |r| {
        Engagement::new(cfg, at_max_distance(cfg, r)).run(Some(p.record_stride))
    })
}

/// Success of every formation x strategy at each `discontinuity_xis` on its
/// distance grid (see [`discontinuity_grids`]).
fn success_profiles(
    p: &Params,
    cfg: &SimConfig,
    results: &[SearchResult],
    ctx: &ComputeContext,
) -> Vec<SuccessProfile> {
    ctx.par_map(
        &discontinuity_grids(p, results),
        "discontinuity grids",
        |(case, grid)| success_profile(cfg, *case, grid),
    )
}

/// The cells of the discontinuity count and their grids of start distances:
/// every formation x strategy at each `discontinuity_xis` in turn (sweep
/// order within one xi), on the grid d_min_m, d_min_m + step, ... up to
/// `discontinuity_extent` times that cell's search max (the grid of a cell
/// that never succeeded is d_min alone). Shared with
/// `attack-sim-sensitivity`, which counts the same flips per setting.
pub fn discontinuity_grids(p: &Params, results: &[SearchResult]) -> Vec<(Case, Vec<f64>)> {
    p.discontinuity_xis
        .iter()
        .flat_map(|&xi| at_xi(results, xi))
        .map(|r| {
            let end = (p.discontinuity_extent * r.max_distance).max(p.d_min_m);
            (r.case, distances(p.d_min_m, end, p.discontinuity_step_m))
        })
        .collect()
}

/// The repulsion exposure in the engagement at the max distance of each
/// formation and strategy at `record_xi`.
fn exposures(
    p: &Params,
    cfg: &SimConfig,
    results: &[SearchResult],
    ctx: &ComputeContext,
) -> Vec<ExposureRun> {
    ctx.par_map(&at_xi(results, p.record_xi), "repulsion exposure", |r| {
        let setup = at_max_distance(cfg, r);
        let (outcome, drones) = repulsion_exposure(cfg, setup);
        ExposureRun {
            setup,
            outcome,
            summary: ExposureSummary::of(&drones),
            drones,
        }
    })
}

/// The max start distance of every formation and strategy at `scaling_xi`,
/// with the formation rebuilt at each `[n, rows]` of `scaling_drones` (size
/// by size, sweep order within a size).
fn scaling_runs(p: &Params, cfg: &SimConfig, ctx: &ComputeContext) -> Vec<ScalingRun> {
    let configs: Vec<SimConfig> = p
        .scaling_drones
        .iter()
        .map(|&[n, rows]| {
            let mut c = cfg.clone();
            c.formation.n = n;
            c.formation.rows = rows;
            c
        })
        .collect();
    let cases = turret_sim::grid(&p.formation_list(), &[p.scaling_xi]);
    let jobs: Vec<Job> = configs
        .iter()
        .flat_map(|c| cases.iter().map(move |&case| (c, case)))
        .collect();
    let searches = ctx.with_progress(jobs.len(), "drone counts", |tick| {
        turret_sim::sweep(&jobs, false, tick)
    });
    jobs.iter()
        .zip(searches)
        .map(|((c, case), search)| ScalingRun {
            n: c.formation.n,
            rows: c.formation.rows,
            tour_s: static_tour(c, case.formation),
            clear_s: clear_time(&search),
            search,
        })
        .collect()
}

/// See [`ScalingRun::clear_s`].
pub(super) fn clear_time(search: &SearchResult) -> Option<f64> {
    search
        .trials
        .iter()
        .filter(|t| t.outcome == Outcome::AllKilled && t.setup.distance > search.max_distance)
        .min_by(|a, b| a.setup.distance.total_cmp(&b.setup.distance))
        .map(|t| t.time)
}

/// [`turret_sim::turret::Turret::tour_time`] through `formation`'s start
/// positions under `cfg` (bearings do not depend on the start distance).
fn static_tour(cfg: &SimConfig, formation: turret_sim::Formation) -> f64 {
    let turret = turret_sim::turret::Turret::new(&cfg.turret);
    let drones = turret_sim::formation::start_positions(formation, 50.0, &cfg.formation);
    turret.tour_time(&turret.initial_state(), &drones)
}
