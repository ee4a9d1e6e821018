//! Tables `sweep`, `timings`, `fit`, `lloyd_energy`, `nn_start_sensitivity`,
//! and those of the extra claims: `pan_tilt_sweep`, `off_sphere`,
//! `state_space`, and the proofs': `branch_cut`, `phantom_rule`.

use turret_pipeline::prelude::*;

use super::compute::Results;
use super::compute::{Row, StartRow, hexagonal_constant};
use super::growth::Fit;
use super::params::Params;
use super::proof::PhantomRow;
use super::state_space::{CapRow, OffSphereRow};

pub fn write(_p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    out.write_table("sweep", &mut sweep_table(&r.rows)?)?;
    // Wall-clock times differ between runs and machines, so they are kept out
    // of the deterministic sweep table.
    out.write_table("timings", &mut timings_table(&r.rows)?)?;
    let mut fits = r.fits.clone();
    fits.push(r.pan_tilt_fit.clone());
    out.write_table("fit", &mut fit_table(&fits)?)?;
    out.write_table("pan_tilt_sweep", &mut pan_tilt_table(&r.pan_tilt_rows)?)?;
    out.write_table("off_sphere", &mut off_sphere_table(&r.off_sphere)?)?;
    out.write_table("state_space", &mut state_space_table(&r.caps)?)?;
    out.write_table("lloyd_energy", &mut lloyd_table(&r.rows)?)?;
    out.write_table("branch_cut", &mut branch_cut_table(&r.rows)?)?;
    out.write_table("phantom_rule", &mut phantom_rule_table(&r.phantom_rule)?)?;
    // NN excess from several start points (the paper does not say where its
    // paths start), to show how much of the scatter the start explains.
    out.write_table(
        "nn_start_sensitivity",
        &mut start_sensitivity_table(&r.start_sensitivity)?,
    )
}

fn start_sensitivity_table(rows: &[StartRow]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "n" => rows.iter().map(|r| r.n as u32).collect::<Vec<_>>(),
        "start" => rows.iter().map(|r| r.start as u32).collect::<Vec<_>>(),
        "nn_length" => rows.iter().map(|r| r.nn).collect::<Vec<_>>(),
        "shp_length" => rows.iter().map(|r| r.shp).collect::<Vec<_>>(),
        "nn_excess_pct" => rows.iter().map(|r| 100.0 * (r.nn / r.shp - 1.0)).collect::<Vec<_>>(),
    )?)
}

fn sweep_table(rows: &[Row]) -> anyhow::Result<DataFrame> {
    let col = |f: fn(&Row) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    Ok(df!(
        "point_set" => rows.iter().map(|r| r.point_set.as_str()).collect::<Vec<_>>(),
        "n" => rows.iter().map(|r| r.n as u32).collect::<Vec<_>>(),
        "nn_length" => col(|r| r.nn.length),
        "shp_length" => col(|r| r.shp.length),
        "heuristic_length" => col(|r| r.heuristic_length),
        "lower_bound" => col(|r| r.lower_bound),
        "exact" => rows.iter().map(Row::exact).collect::<Vec<_>>(),
        "proof" => rows.iter().map(|r| r.proof.as_str()).collect::<Vec<_>>(),
        "optimum" => rows.iter().map(Row::optimum).collect::<Vec<_>>(),
        "heuristic_excess" => rows.iter().map(Row::heuristic_excess).collect::<Vec<_>>(),
        "bound_gap" => rows.iter().map(Row::bound_gap).collect::<Vec<_>>(),
        "optimality_gap" => col(Row::gap),
        "nn_excess_pct" => col(Row::nn_excess_percent),
        "lloyd_iterations" => rows.iter().map(|r| r.lloyd.as_ref().map(|l| l.max_move.len() as u32)).collect::<Vec<_>>(),
        "lloyd_converged" => rows.iter().map(|r| r.lloyd.as_ref().map(|l| l.converged)).collect::<Vec<_>>(),
        "lloyd_energy_non_increasing" => rows
            .iter()
            .map(|r| r.lloyd.as_ref().map(|l| l.energy.windows(2).all(|w| w[1] <= w[0] + 1e-12 * w[0].abs())))
            .collect::<Vec<_>>(),
    )?)
}

fn timings_table(rows: &[Row]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "point_set" => rows.iter().map(|r| r.point_set.as_str()).collect::<Vec<_>>(),
        "n" => rows.iter().map(|r| r.n as u32).collect::<Vec<_>>(),
        "nn_seconds" => rows.iter().map(|r| r.seconds[0]).collect::<Vec<_>>(),
        "heuristic_seconds" => rows.iter().map(|r| r.seconds[1]).collect::<Vec<_>>(),
        "bound_or_dp_seconds" => rows.iter().map(|r| r.seconds[2]).collect::<Vec<_>>(),
        "branch_cut_seconds" => rows.iter().map(|r| r.seconds[3]).collect::<Vec<_>>(),
    )?)
}

fn fit_table(fits: &[Fit]) -> anyhow::Result<DataFrame> {
    let col = |f: fn(&Fit) -> f64| fits.iter().map(f).collect::<Vec<f64>>();
    Ok(df!(
        "point_set" => fits.iter().map(|f| f.point_set.as_str()).collect::<Vec<_>>(),
        "path" => fits.iter().map(|f| f.path).collect::<Vec<_>>(),
        "metric" => fits.iter().map(|f| metric_name(f.metric)).collect::<Vec<_>>(),
        "n_from" => fits.iter().map(|f| f.n_from as u32).collect::<Vec<_>>(),
        "n_to" => fits.iter().map(|f| f.n_to as u32).collect::<Vec<_>>(),
        "count" => fits.iter().map(|f| f.count as u32).collect::<Vec<_>>(),
        "a" => col(|f| f.a),
        "b" => col(|f| f.b),
        "r2" => col(|f| f.r2),
        "loglog_slope" => col(|f| f.loglog_slope),
        "loglog_intercept" => col(|f| f.loglog_intercept),
        "loglog_r2" => col(|f| f.loglog_r2),
        "slope_lo" => col(|f| f.slope_interval.lo),
        "slope_hi" => col(|f| f.slope_interval.hi),
        "slope_level" => col(|f| f.slope_interval.level),
        "a_hexagonal" => col(|_| hexagonal_constant()),
        "a_over_hexagonal" => col(|f| f.a / hexagonal_constant()),
    )?)
}

fn lloyd_table(rows: &[Row]) -> anyhow::Result<DataFrame> {
    let (mut n, mut it, mut e, mut mv) = (vec![], vec![], vec![], vec![]);
    for r in rows {
        if let Some(l) = &r.lloyd {
            for (k, &energy) in l.energy.iter().enumerate() {
                n.push(r.n as u32);
                it.push(k as u32);
                e.push(energy);
                mv.push(l.max_move.get(k).copied());
            }
        }
    }
    Ok(df!("n" => n, "iteration" => it, "energy" => e, "max_move" => mv)?)
}

fn metric_name(m: turret_shp::Metric) -> &'static str {
    match m {
        turret_shp::Metric::Geodesic => "geodesic",
        turret_shp::Metric::PanTilt => "pan-tilt",
    }
}

/// The Fibonacci sets under the pan-tilt metric (claim `sqrt-3d-pan-tilt`).
fn pan_tilt_table(rows: &[Row]) -> anyhow::Result<DataFrame> {
    let col = |f: fn(&Row) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    Ok(df!(
        "n" => rows.iter().map(|r| r.n as u32).collect::<Vec<_>>(),
        "nn_length" => col(|r| r.nn.length),
        "shp_length" => col(|r| r.shp.length),
        "lower_bound" => col(|r| r.lower_bound),
        "gap" => col(Row::gap),
        "exact" => rows.iter().map(Row::exact).collect::<Vec<_>>(),
    )?)
}

/// What each sweep size's proof took (table `branch_cut`).
fn branch_cut_table(rows: &[Row]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "point_set" => rows.iter().map(|r| r.point_set.as_str()).collect::<Vec<_>>(),
        "n" => rows.iter().map(|r| r.n as u32).collect::<Vec<_>>(),
        "proof" => rows.iter().map(|r| r.proof.as_str()).collect::<Vec<_>>(),
        "nodes" => rows.iter().map(|r| r.proof.nodes() as u32).collect::<Vec<_>>(),
        "cuts" => rows.iter().map(|r| r.proof.size().0 as u32).collect::<Vec<_>>(),
        "columns" => rows.iter().map(|r| r.proof.size().1 as u32).collect::<Vec<_>>(),
        "held_karp_bound" => rows.iter().map(|r| r.lower_bound).collect::<Vec<_>>(),
        "proven_bound" => rows.iter().map(|r| r.proven_bound).collect::<Vec<_>>(),
        "shp_length" => rows.iter().map(|r| r.shp.length).collect::<Vec<_>>(),
    )?)
}

/// The phantom-point rule on the proven Fibonacci optima (claim `phantom-point-rule`).
fn phantom_rule_table(rows: &[PhantomRow]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "n" => rows.iter().map(|r| r.n as u32).collect::<Vec<_>>(),
        "first_move" => rows.iter().map(|r| r.first_move).collect::<Vec<_>>(),
        "other_first_move" => rows.iter().map(|r| r.other_first_move).collect::<Vec<_>>(),
        "rule_minus_optimum" => rows.iter().map(|r| r.difference).collect::<Vec<_>>(),
    )?)
}

fn off_sphere_table(rows: &[OffSphereRow]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "n" => rows.iter().map(|r| r.n as u32).collect::<Vec<_>>(),
        "path" => rows.iter().map(|r| r.path).collect::<Vec<_>>(),
        "on_sphere" => rows.iter().map(|r| r.on_sphere).collect::<Vec<_>>(),
        "off_sphere" => rows.iter().map(|r| r.off_sphere).collect::<Vec<_>>(),
        "difference" => rows.iter().map(OffSphereRow::difference).collect::<Vec<_>>(),
    )?)
}

fn state_space_table(rows: &[CapRow]) -> anyhow::Result<DataFrame> {
    let col = |f: fn(&CapRow) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    Ok(df!(
        "n" => rows.iter().map(|r| r.n as u32).collect::<Vec<_>>(),
        "fraction" => col(|r| r.fraction),
        "cap_length" => col(|r| r.cap_length),
        "cap_gap" => col(|r| r.cap_gap),
        "sphere_length" => col(|r| r.sphere_length),
        "sphere_gap" => col(|r| r.sphere_gap),
        "ratio" => col(CapRow::ratio),
        "sqrt_fraction" => col(CapRow::spacing_ratio),
    )?)
}
