//! Stage `attack-sim` (paper Sec. III-B..III-D, Figs. 9-11): the 3D dynamic
//! simulation of drone swarms attacking a pan-tilt turret, swept over
//! formation x strategy x repulsion weight xi, with the max start distance of
//! each cell found by the paper's out-after-success / in-after-failure search.
//! The model lives in `turret-sim`; this is glue to tables, figures, MCAP logs
//! and the rerun recording. See `paper/attack-sim.md`.

pub(crate) mod claims;
mod figures;
mod mcap_log;
pub(crate) mod params;
mod recording;

use rayon::prelude::*;
use rerun::blueprint::{Grid, Spatial3DView, Tabs, TimeSeriesView};
use turret_sim::{Case, Engagement, SearchResult, Setup, SimConfig, Strategy, max_start_distance};

pub use params::Params;

use turret_pipeline::prelude::*;

#[derive(Default)]
pub struct AttackSim;

/// Every formation x strategy x xi cell (shared with `attack-sim-sensitivity`).
pub(crate) fn cases(p: &Params) -> Vec<Case> {
    let mut out = Vec::new();
    for formation in p.formation_list() {
        for strategy in Strategy::ALL {
            for &xi in &p.xis {
                out.push(Case {
                    formation,
                    strategy,
                    xi,
                });
            }
        }
    }
    out
}

/// The sweep, in parallel; results are in `cases` order for any thread count.
fn run_sweep(cfg: &SimConfig, cases: &[Case], ctx: &StageContext, what: &str) -> Vec<SearchResult> {
    let pb = ctx.progress(cases.len() as u64, what);
    let results = cases
        .par_iter()
        .map(|&c| {
            let r = max_start_distance(cfg, c);
            pb.inc(1);
            r
        })
        .collect();
    pb.finish_and_clear();
    results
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

/// Derived model constants that the write-up argues from.
fn model_table(cfg: &SimConfig) -> anyhow::Result<DataFrame> {
    let model = turret_sim::drone::DroneModel::new(&cfg.drone);
    let level_accel = model.max_net_force(&nalgebra::Vector3::x()) / cfg.drone.mass;
    let omega = cfg.turret.pan_rate;
    Ok(df!(
        "quantity" => ["safety_radius_m", "omega_times_k1_m_s", "max_level_accel_m_s2", "omega_sq_times_k1_m_s2", "max_orbit_radius_at_omega_m"],
        "value" => [cfg.safety_radius(), omega * cfg.indirect.k1, level_accel, omega * omega * cfg.indirect.k1, level_accel / (omega * omega)],
    )?)
}

fn draw_figures(
    p: &Params,
    results: &[SearchResult],
    ctx: &mut StageContext,
) -> anyhow::Result<()> {
    for (strategy, name, title) in [
        (
            Strategy::Direct,
            "fig-direct-attack",
            "Direct attack: max start distance vs repulsion",
        ),
        (
            Strategy::Indirect,
            "fig-indirect-attack",
            "Indirect attack: max start distance vs repulsion",
        ),
    ] {
        let curves = p
            .formation_list()
            .into_iter()
            .map(|f| (f.name().to_string(), claims::curve(results, f, strategy)))
            .collect();
        ctx.figure(
            name,
            (900, 600),
            &figures::SweepFigure {
                title: title.to_string(),
                curves,
            },
        )?;
    }
    Ok(())
}

/// Re-runs, with frames, the engagement at the max distance of each
/// formation and strategy at `record_xi`, and writes MCAP and rerun logs.
fn record(
    p: &Params,
    cfg: &SimConfig,
    results: &[SearchResult],
    ctx: &mut StageContext,
) -> anyhow::Result<()> {
    let safety_radius = cfg.safety_radius();
    let chosen: Vec<&SearchResult> = results
        .iter()
        .filter(|r| (r.case.xi - p.record_xi).abs() < 1e-9)
        .collect();
    let recorded: Vec<_> = chosen
        .par_iter()
        .map(|r| {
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
        .collect();
    for e in &recorded {
        let stem = format!("{}-{}", e.setup.formation.name(), e.setup.strategy.name());
        mcap_log::write(
            &ctx.artifact_path(&format!("{stem}.mcap")),
            e,
            safety_radius,
        )?;
    }
    let rec = ctx.recording()?;
    let mut views = Vec::new();
    for e in &recorded {
        let root = format!(
            "engagement_{}_{}",
            e.setup.formation.name().replace('-', "_"),
            e.setup.strategy.name()
        );
        recording::log_engagement(rec, &root, e, safety_radius)?;
        let title = format!(
            "{} {} (d = {:.1} m, xi = {})",
            e.setup.formation.name(),
            e.setup.strategy.name(),
            e.setup.distance,
            e.setup.xi
        );
        views.push(Spatial3DView::new(title).with_origin(root).into());
    }
    recording::log_sweep(rec, results)?;
    // One tab with the six engagements, one with the Fig. 10 a/b curves.
    let engagements = Grid::new(views)
        .with_grid_columns(2)
        .with_name("Engagements at max distance");
    let sweep = Grid::new([
        TimeSeriesView::new("Fig. 10a: direct, max d vs xi (%)")
            .with_origin("fig10a_direct")
            .into(),
        TimeSeriesView::new("Fig. 10b: indirect, max d vs xi (%)")
            .with_origin("fig10b_indirect")
            .into(),
    ])
    .with_name("Fig. 10 sweep");
    ctx.blueprint(Tabs::new([engagements.into(), sweep.into()]))?;
    Ok(())
}

impl Stage for AttackSim {
    type Params = Params;
    const NAME: &'static str = "attack-sim";
    const TITLE: &'static str =
        "3D dynamic attack simulation: direct vs indirect attack, formations, repulsion sweep";

    fn run(&self, p: &Params, ctx: &mut StageContext) -> anyhow::Result<()> {
        let cfg = p.sim_config(ctx.seed());
        let cases = cases(p);
        let results = run_sweep(&cfg, &cases, ctx, "max distance");
        ctx.write_table("max_distance", &mut max_distance_table(&results)?)?;
        ctx.write_table("engagements", &mut engagements_table(&results)?)?;
        ctx.write_table("model", &mut model_table(&cfg)?)?;
        if p.alt_repulsion_cone_deg > 0.0 {
            let cone = p.alt_repulsion_cone_deg;
            // The text's cone reading, as a sensitivity table (no claims use it).
            let mut alt = cfg.clone();
            alt.repulsion.cone = cone.to_radians();
            let alt_results = run_sweep(&alt, &cases, ctx, "alt cone");
            ctx.write_table(
                "max_distance_alt_cone",
                &mut max_distance_table(&alt_results)?,
            )?;
        }
        draw_figures(p, &results, ctx)?;
        record(p, &cfg, &results, ctx)?;
        for (id, verdict) in claims::evaluate(p, &results) {
            ctx.report(id, verdict);
        }
        Ok(())
    }
}
