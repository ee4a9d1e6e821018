//! The claims of `sphere-shp`: the log-log slope of the Fibonacci SHP
//! lengths (the sqrt(n) law) and the NN excess band.

use turret_numeric::stats::Quartiles;
use turret_pipeline::prelude::*;

use super::compute::Results;
use super::compute::Row;
use super::params::{Params, PointSet};

pub fn claims(p: &Params, r: &Results) -> Claims {
    let fib_shp = r
        .fits
        .iter()
        .find(|f| f.point_set == PointSet::Fibonacci && f.path == "shp")
        .expect("Fibonacci is always swept");
    claims_from([
        ("sqrt-fit", Reproduced::Value(fib_shp.loglog_slope)),
        ("nn-excess", nn_excess(p, &r.rows)),
    ])
}

/// The NN excess over the SHP on Fibonacci sets lies in the paper's band
/// (its interquartile range does, above `nn_excess_min_n`).
fn nn_excess(p: &Params, rows: &[Row]) -> Reproduced {
    let band = p.nn_excess_band;
    let summary = |set: PointSet| {
        let mut x: Vec<f64> = rows
            .iter()
            .filter(|r| r.point_set == set && r.n >= p.nn_excess_min_n)
            .map(Row::nn_excess_percent)
            .collect();
        x.sort_by(f64::total_cmp);
        (!x.is_empty()).then(|| Quartiles::of(&x))
    };
    let fib = summary(PointSet::Fibonacci).expect("validated: enough n above nn_excess_min_n");
    let holds = fib.q1 >= band[0] && fib.q3 <= band[1];
    let mut detail = format!(
        "Fibonacci, n >= {}: NN excess median {:.2} %, interquartile range [{:.2}, {:.2}] %, full range [{:.2}, {:.2}] % (band [{}, {}] %)",
        p.nn_excess_min_n, fib.median, fib.q1, fib.q3, fib.min, fib.max, band[0], band[1]
    );
    if let Some(l) = summary(PointSet::Lloyd) {
        detail += &format!(
            "; Lloyd: median {:.2} %, IQR [{:.2}, {:.2}] %, range [{:.2}, {:.2}] %",
            l.median, l.q1, l.q3, l.min, l.max
        );
    }
    Reproduced::holds(holds, detail)
}
