//! Everything `attack-sim` computes: the max-start-distance search of every
//! formation x strategy x xi cell (and, optionally, the same sweep under the
//! text's repulsion cone), the model constants the write-up argues from, and
//! the engagements at the max distance that the MCAP logs and the recording
//! replay with frames.

use turret_pipeline::prelude::*;
use turret_sim::search::Job;
use turret_sim::{Case, Engagement, EngagementResult, SearchResult, Setup, SimConfig};

use super::params::Params;

pub struct Results {
    pub sweep: Vec<SearchResult>,
    /// The sweep with `alt_repulsion_cone_deg`, when it is on.
    pub alt_cone: Option<Vec<SearchResult>>,
    /// Derived model constants, (quantity, value).
    pub model: Vec<(&'static str, f64)>,
    /// The engagement at the max distance of each formation and strategy at
    /// `record_xi`, with frames.
    pub recorded: Vec<EngagementResult>,
    pub safety_radius: f64,
}

/// Every formation x strategy x xi cell (shared with `attack-sim-sensitivity`).
pub fn cases(p: &Params) -> Vec<Case> {
    turret_sim::grid(&p.formation_list(), &p.xis)
}

pub fn compute(p: &Params, ctx: &ComputeContext) -> anyhow::Result<Results> {
    let cfg = p.sim_config(ctx.seed());
    let cases = cases(p);
    let sweep = run_sweep(ctx, &cfg, &cases, "max distance");
    // The text's cone reading, as a sensitivity table (no claims use it).
    let alt_cone = (p.alt_repulsion_cone_deg > 0.0).then(|| {
        let mut alt = cfg.clone();
        alt.repulsion.cone = p.alt_repulsion_cone_deg.to_radians();
        run_sweep(ctx, &alt, &cases, "alt cone")
    });
    let recorded = record_engagements(p, &cfg, &sweep, ctx);
    Ok(Results {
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
    let jobs: Vec<Job> = cases.iter().map(|&c| (cfg, c)).collect();
    ctx.with_progress(jobs.len(), what, |tick| {
        turret_sim::sweep(&jobs, true, tick)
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

/// Re-runs, with frames, the engagement at the max distance of each
/// formation and strategy at `record_xi`.
fn record_engagements(
    p: &Params,
    cfg: &SimConfig,
    results: &[SearchResult],
    ctx: &ComputeContext,
) -> Vec<EngagementResult> {
    let chosen: Vec<&SearchResult> = results
        .iter()
        .filter(|r| (r.case.xi - p.record_xi).abs() < 1e-9)
        .collect();
    ctx.par_map(&chosen, "recorded engagements", |r| {
        let d = if r.max_distance > 0.0 {
            r.max_distance
        } else {
            cfg.search.d_min
        };
        let setup = Setup {
            formation: r.case.formation,
            strategy: r.case.strategy,
            xi: r.case.xi,
            distance: d,
        };
        Engagement::new(cfg, setup).run(Some(p.record_stride))
    })
}
