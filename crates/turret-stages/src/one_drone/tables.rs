//! Tables `boundaries`, `escapes`, `summary`, `heading_search` (closed forms
//! against the direct searches) and `simulated_boundary`.

use std::f64::consts::PI;

use turret_pipeline::prelude::*;

use super::compute::EscapeRow;
use super::compute::Results;
use super::params::Params;

pub fn write(p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    let b = &r.boundaries;
    out.write_table(
        "boundaries",
        &mut df!("alpha" => &b.alpha, "rho_radial" => &b.rho_radial, "rho_involute" => &b.rho_involute)?,
    )?;
    out.write_table("escapes", &mut escapes_table(&r.escapes)?)?;
    out.write_table("summary", &mut summary_table(p, r)?)?;
    out.write_table("heading_search", &mut heading_search_table(r)?)?;
    let sb = &r.searches.sim_boundary;
    out.write_table(
        "simulated_boundary",
        &mut df!(
            "alpha" => sb.iter().map(|x| x.0).collect::<Vec<_>>(),
            "r_simulated" => sb.iter().map(|x| x.1).collect::<Vec<_>>(),
            "rho_involute" => sb.iter().map(|x| x.2).collect::<Vec<_>>(),
        )?,
    )
}

fn heading_search_table(r: &Results) -> anyhow::Result<DataFrame> {
    let h = &r.searches.headings;
    let col =
        |f: fn(&super::compute::HeadingRow) -> Option<f64>| h.iter().map(f).collect::<Vec<_>>();
    Ok(df!(
        "alpha" => h.iter().map(|x| x.alpha).collect::<Vec<_>>(),
        "rho_radial" => h.iter().map(|x| x.rho_radial).collect::<Vec<_>>(),
        "rho_radial_search" => col(|x| x.rho_radial_search),
        "rho_involute" => h.iter().map(|x| x.rho_involute).collect::<Vec<_>>(),
        "r_search" => col(|x| x.r_search),
        "heading_search" => col(|x| x.heading_search),
        "heading_tangent" => col(|x| x.heading_tangent),
        "meet_search" => col(|x| x.meet_search),
        "beta_formula" => col(|x| x.beta_formula),
    )?)
}

fn escapes_table(rows: &[EscapeRow]) -> anyhow::Result<DataFrame> {
    let col = |f: &dyn Fn(&EscapeRow) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    let opt =
        |f: &dyn Fn(&EscapeRow) -> Option<f64>| rows.iter().map(f).collect::<Vec<Option<f64>>>();
    let flag = |f: &dyn Fn(&EscapeRow) -> bool| rows.iter().map(f).collect::<Vec<bool>>();
    Ok(df!(
        "r0" => col(&|r| r.r0),
        "alpha" => col(&|r| r.alpha),
        "beta" => col(&|r| r.beta),
        "margin" => col(&|r| r.margin),
        "on_boundary" => flag(&|r| r.on_boundary),
        "survives" => flag(&|r| r.analytic.reaches_tangent),
        "survives_simulated" => flag(&|r| r.simulated.survived),
        "t_d_analytic" => opt(&|r| r.analytic.kill_time),
        "t_d_simulated" => opt(&|r| r.simulated.kill_time),
        "p_d_x" => opt(&|r| r.analytic.kill_point.map(|q| q.x)),
        "p_d_y" => opt(&|r| r.analytic.kill_point.map(|q| q.y)),
        "p_d_sim_x" => opt(&|r| r.simulated.kill_point.map(|q| q.x)),
        "p_d_sim_y" => opt(&|r| r.simulated.kill_point.map(|q| q.y)),
    )?)
}

/// The computed-but-unpublished numbers, one per row.
fn summary_table(p: &Params, r: &Results) -> anyhow::Result<DataFrame> {
    let (v, s, c) = (p.v, &r.summary, &r.check);
    let rows: Vec<(&str, f64, &str)> = vec![
        ("v", v, "length/rad"),
        ("gamma_max", r.gamma_max, "rad"),
        ("safety_radius", s.safety_radius, "length"),
        ("area_safety_circle", PI * v * v, "length^2"),
        ("area_radial_region", s.area_radial_region, "length^2"),
        ("area_tangent_region", s.area_tangent_region, "length^2"),
        ("behind_radius_radial", s.behind_radius_radial, "length"),
        ("behind_radius_tangent", s.behind_radius_tangent, "length"),
        ("crosscheck_dt", p.dt, "s"),
        ("crosscheck_starts_compared", c.compared as f64, "count"),
        (
            "crosscheck_starts_on_boundary",
            c.on_boundary as f64,
            "count",
        ),
        ("crosscheck_disagreements", c.disagreements as f64, "count"),
        (
            "crosscheck_kills_compared",
            c.kills_compared as f64,
            "count",
        ),
        ("crosscheck_max_kill_time_error", c.max_kill_time_error, "s"),
        (
            "crosscheck_max_kill_point_error",
            c.max_kill_point_error,
            "length",
        ),
    ];
    Ok(df!(
        "quantity" => rows.iter().map(|r| r.0).collect::<Vec<_>>(),
        "value" => rows.iter().map(|r| r.1).collect::<Vec<_>>(),
        "unit" => rows.iter().map(|r| r.2).collect::<Vec<_>>(),
    )?)
}
