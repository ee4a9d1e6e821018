//! Tables `sweep`, `timings`, `fit`, `lloyd_energy` and `nn_start_sensitivity`.

use turret_pipeline::prelude::*;

use super::compute::Results;
use super::compute::{Fit, Row, StartRow, hexagonal_constant};

pub fn write(r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    out.write_table("sweep", &mut sweep_table(&r.rows)?)?;
    // Wall-clock times differ between runs and machines, so they are kept out
    // of the deterministic sweep table.
    out.write_table("timings", &mut timings_table(&r.rows)?)?;
    out.write_table("fit", &mut fit_table(&r.fits)?)?;
    out.write_table("lloyd_energy", &mut lloyd_table(&r.rows)?)?;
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
        "gap" => col(Row::gap),
        "nn_excess_pct" => col(Row::nn_excess_percent),
        "exact" => rows.iter().map(|r| r.exact).collect::<Vec<_>>(),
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
        "exact_or_bound_seconds" => rows.iter().map(|r| r.seconds[2]).collect::<Vec<_>>(),
    )?)
}

fn fit_table(fits: &[Fit]) -> anyhow::Result<DataFrame> {
    let col = |f: fn(&Fit) -> f64| fits.iter().map(f).collect::<Vec<f64>>();
    Ok(df!(
        "point_set" => fits.iter().map(|f| f.point_set.as_str()).collect::<Vec<_>>(),
        "path" => fits.iter().map(|f| f.path).collect::<Vec<_>>(),
        "n_from" => fits.iter().map(|f| f.n_from as u32).collect::<Vec<_>>(),
        "n_to" => fits.iter().map(|f| f.n_to as u32).collect::<Vec<_>>(),
        "count" => fits.iter().map(|f| f.count as u32).collect::<Vec<_>>(),
        "a" => col(|f| f.a),
        "b" => col(|f| f.b),
        "r2" => col(|f| f.r2),
        "loglog_slope" => col(|f| f.loglog_slope),
        "loglog_intercept" => col(|f| f.loglog_intercept),
        "loglog_r2" => col(|f| f.loglog_r2),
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
