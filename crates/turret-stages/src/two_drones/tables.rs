//! Tables `r_max`, `stay_alive`, `paths`, `replays`, `drone2_placement` and
//! `drone2_further`.

use turret_numeric::angle::wrap_angle_atan2 as wrap;
use turret_pipeline::prelude::*;
use turret_theory::two_drones::strategies::{Family, TangentSide};

use super::compute::Results;
use super::compute::{Engagement, Further, FurtherPoint, Placement, RMaxRow, StayAliveRow};
use super::params::Params;
use super::structure::{Behind, BruteCheck, HeadingBetween};
use turret_theory::two_drones::comparison::StartScan;

pub fn write(p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    out.write_table("r_max", &mut r_max_table(&r.rows)?)?;
    out.write_table("stay_alive", &mut stay_alive_table(&r.stay_alive)?)?;
    out.write_table("paths", &mut paths_table(&r.engagements)?)?;
    out.write_table("replays", &mut replays_table(&r.engagements)?)?;
    out.write_table("drone2_placement", &mut placement_table(&r.placements)?)?;
    out.write_table("drone2_further", &mut further_table(&r.further)?)?;
    out.write_table("transition_heading", &mut transition_heading_table(p, r)?)?;
    out.write_table("transition_between", &mut between_table(p, r)?)?;
    out.write_table(
        "transition_brute",
        &mut brute_table(&r.transition_check.brute)?,
    )?;
    out.write_table("hybrid_behind", &mut behind_table(&r.behind)?)
}

/// Per radius in eq. (betaToStayAlive): drone 1's heading offsets at the
/// transition maximum (stay-alive, optimum, tangent) and the r_max (in v)
/// with drone 1 held at each end.
fn between_table(p: &Params, r: &Results) -> anyhow::Result<DataFrame> {
    let h = &r.heading_between;
    let col = |f: fn(&HeadingBetween) -> f64| h.iter().map(f).collect::<Vec<_>>();
    let peak = &r.transition_peak;
    Ok(df!(
        "radius_candidate" => h.iter().map(|x| x.reading).collect::<Vec<_>>(),
        "radius" => h.iter().map(|x| x.radius / p.v).collect::<Vec<_>>(),
        "alpha1" => vec![r.transition_peak.alpha1; h.len()],
        "stay_offset" => col(|x| x.stay_offset),
        "optimum_offset" => col(|x| x.optimum_offset),
        "tangent_offset" => col(|x| x.tangent_offset),
        "between" => h.iter().map(|x| x.ordered()).collect::<Vec<_>>(),
        "r_max_optimum" => vec![r.transition_peak.r_max / p.v; h.len()],
        "r_max_at_stay" => h.iter().map(|x| x.at_stay.r_max / p.v).collect::<Vec<_>>(),
        "r_max_at_tangent" => h.iter().map(|x| x.at_tangent.r_max / p.v).collect::<Vec<_>>(),
        "drop_at_stay" => h.iter().map(|x| x.drops(peak).0 / p.v).collect::<Vec<_>>(),
        "drop_at_tangent" => h.iter().map(|x| x.drops(peak).1 / p.v).collect::<Vec<_>>(),
    )?)
}

/// Per alpha1: the transition's Nelder-Mead optimum and the best of the
/// brute-force heading grid (r_max in v).
fn brute_table(rows: &[BruteCheck]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "alpha1" => rows.iter().map(|x| x.alpha1).collect::<Vec<_>>(),
        "nelder_mead" => rows.iter().map(|x| x.nelder_mead).collect::<Vec<_>>(),
        "grid_best" => rows.iter().map(|x| x.grid_best).collect::<Vec<_>>(),
        "grid_excess" => rows.iter().map(|x| x.excess()).collect::<Vec<_>>(),
        "grid_drone1_offset" => rows.iter().map(|x| x.grid_x[0]).collect::<Vec<_>>(),
        "grid_drone2_offset" => rows.iter().map(|x| x.grid_x[1]).collect::<Vec<_>>(),
    )?)
}

/// Per alpha1: the hybrid replayed at r_max, the instant of the first kill.
fn behind_table(rows: &[Behind]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "alpha1" => rows.iter().map(|x| x.alpha1).collect::<Vec<_>>(),
        "r_max" => rows.iter().map(|x| x.r_max).collect::<Vec<_>>(),
        "first_dead" => rows.iter().map(|x| x.first_dead as u32).collect::<Vec<_>>(),
        "death_time" => rows.iter().map(|x| x.death_time).collect::<Vec<_>>(),
        "aim" => rows.iter().map(|x| x.aim).collect::<Vec<_>>(),
        "drone2_bearing" => rows.iter().map(|x| x.drone2_bearing).collect::<Vec<_>>(),
        "off_pi" => rows.iter().map(|x| x.off_pi).collect::<Vec<_>>(),
    )?)
}

/// The transition maximum and the plan with drone 1 held at the printed
/// heading, at the same alpha1 (r_max in v).
fn transition_heading_table(p: &Params, r: &Results) -> anyhow::Result<DataFrame> {
    let rows = [
        ("optimum", &r.transition_peak),
        ("printed", &r.printed_heading),
    ];
    Ok(df!(
        "plan" => rows.iter().map(|x| x.0).collect::<Vec<_>>(),
        "alpha1" => rows.iter().map(|x| x.1.alpha1).collect::<Vec<_>>(),
        "drone1_heading" => rows.iter().map(|x| x.1.drone1_heading).collect::<Vec<_>>(),
        "drone2_heading" => rows.iter().map(|x| x.1.drone2_heading).collect::<Vec<_>>(),
        "r_max" => rows.iter().map(|x| x.1.r_max / p.v).collect::<Vec<_>>(),
        "drop_from_optimum" => rows.iter().map(|x| (r.transition_peak.r_max - x.1.r_max) / p.v).collect::<Vec<_>>(),
    )?)
}

/// Per (family, alpha1): the paper's start for drone 2 and the best one
/// scanned, with their r_max (in v; v = the TOML's v, r in its units).
fn placement_table(rows: &[Placement]) -> anyhow::Result<DataFrame> {
    let s = |f: fn(&StartScan) -> f64| rows.iter().map(|x| f(&x.scan)).collect::<Vec<_>>();
    Ok(df!(
        "family" => rows.iter().map(|x| x.family.name()).collect::<Vec<_>>(),
        "alpha1" => s(|x| x.alpha1),
        "paper_start" => s(|x| x.paper_start),
        "paper_r_max" => s(|x| x.paper_r_max),
        "best_start" => s(|x| x.best_start),
        "best_r_max" => s(|x| x.best_r_max),
        "shortfall" => s(|x| x.best_r_max - x.paper_r_max),
        "optimal_width_rad" => s(|x| x.optimal_width(1e-6)),
        "replay_win_below_best" => rows.iter().map(|x| x.best_replay.map(|b| b.0)).collect::<Vec<_>>(),
        "replay_win_above_best" => rows.iter().map(|x| x.best_replay.map(|b| b.1)).collect::<Vec<_>>(),
    )?)
}

/// Per (alpha1, k): the general optimum with drone 2 starting k r out, and
/// its decoy (the drone killed first).
fn further_table(rows: &[Further]) -> anyhow::Result<DataFrame> {
    let flat: Vec<(f64, &FurtherPoint, f64)> = rows
        .iter()
        .flat_map(|x| {
            std::iter::once(&x.same_radius)
                .chain(&x.by_factor)
                .map(move |pt| (x.alpha1, pt, pt.r_max - x.same_radius.r_max))
        })
        .collect();
    Ok(df!(
        "alpha1" => flat.iter().map(|x| x.0).collect::<Vec<_>>(),
        "k" => flat.iter().map(|x| x.1.k).collect::<Vec<_>>(),
        "r_max" => flat.iter().map(|x| x.1.r_max).collect::<Vec<_>>(),
        "change_from_k1" => flat.iter().map(|x| x.2).collect::<Vec<_>>(),
        "decoy" => flat.iter().map(|x| x.1.decoy.map(|d| d as u32)).collect::<Vec<_>>(),
    )?)
}

fn r_max_table(rows: &[RMaxRow]) -> anyhow::Result<DataFrame> {
    let mut cols = vec![Column::new(
        "alpha1".into(),
        rows.iter().map(|r| r.alpha1).collect::<Vec<_>>(),
    )];
    for (k, f) in Family::ALL.iter().enumerate() {
        cols.push(Column::new(
            f.name().into(),
            rows.iter().map(|r| r.family[k]).collect::<Vec<_>>(),
        ));
        if *f == Family::Tangent(TangentSide::TurretTurn) {
            cols.push(Column::new(
                Family::TangentFreeLeg.name().into(),
                rows.iter().map(|r| r.free_leg).collect::<Vec<_>>(),
            ));
        }
    }
    let best: Vec<f64> = rows
        .iter()
        .map(|r| r.family.iter().copied().fold(f64::MIN, f64::max))
        .collect();
    cols.push(Column::new("best_family".into(), best));
    cols.push(Column::new(
        "transition_drone1_heading".into(),
        rows.iter()
            .map(|r| r.transition_heading)
            .collect::<Vec<_>>(),
    ));
    let g = |k: Option<usize>| -> Vec<Option<f64>> {
        rows.iter()
            .map(|r| r.general.as_ref().map(|(v, x)| k.map_or(*v, |i| x[i])))
            .collect()
    };
    cols.push(Column::new("general".into(), g(None)));
    cols.push(Column::new(
        "general_drone1_heading_offset".into(),
        g(Some(0)),
    ));
    cols.push(Column::new("general_drone2_start".into(), g(Some(1))));
    cols.push(Column::new(
        "general_drone2_heading_offset".into(),
        g(Some(2)),
    ));
    Ok(DataFrame::new_infer_height(cols)?)
}

fn stay_alive_table(rows: &[StayAliveRow]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "radius_candidate" => rows.iter().map(|r| r.candidate).collect::<Vec<_>>(),
        "radius" => rows.iter().map(|r| r.radius).collect::<Vec<_>>(),
        "hybrid_limit" => rows.iter().map(|r| r.hybrid_limit).collect::<Vec<_>>(),
    )?)
}

fn paths_table(es: &[Engagement]) -> anyhow::Result<DataFrame> {
    let (mut a, mut fam, mut t, mut aim, mut drone, mut x, mut y) =
        (vec![], vec![], vec![], vec![], vec![], vec![], vec![]);
    for e in es {
        for f in &e.at.frames {
            for (i, d) in f.drones.iter().enumerate() {
                if let Some(q) = d {
                    a.push(e.alpha1);
                    fam.push(e.family.name());
                    t.push(f.t);
                    aim.push(f.aim);
                    drone.push(i as u32 + 1);
                    x.push(q.x);
                    y.push(q.y);
                }
            }
        }
    }
    Ok(
        df!("alpha1" => a, "strategy" => fam, "t" => t, "aim" => aim, "drone" => drone, "x" => x, "y" => y)?,
    )
}

fn replays_table(es: &[Engagement]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "alpha1" => es.iter().map(|e| e.alpha1).collect::<Vec<_>>(),
        "strategy" => es.iter().map(|e| e.family.name()).collect::<Vec<_>>(),
        "r_max" => es.iter().map(|e| e.r_max).collect::<Vec<_>>(),
        "drone1_heading" => es.iter().map(|e| wrap(e.legs[0].heading)).collect::<Vec<_>>(),
        "drone2_start" => es.iter().map(|e| e.legs[1].start.y.atan2(e.legs[1].start.x)).collect::<Vec<_>>(),
        "drone2_heading" => es.iter().map(|e| wrap(e.legs[1].heading)).collect::<Vec<_>>(),
        "win_below" => es.iter().map(|e| e.below).collect::<Vec<_>>(),
        "win_above" => es.iter().map(|e| e.above).collect::<Vec<_>>(),
        "flips" => es.iter().map(|e| e.flips()).collect::<Vec<_>>()
    )?)
}
