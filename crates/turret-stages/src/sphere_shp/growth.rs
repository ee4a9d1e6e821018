//! The growth law of the path lengths: least-squares fits of
//! `L = a sqrt(n) + b` and of `ln L = slope ln n + c` over the fit sizes
//! (n >= `fit_min_n`), and the bootstrap interval of the slope, by which the
//! sqrt(n) claims are judged (a point estimate cannot tell 0.5 from 0.55
//! without its uncertainty).

use turret_numeric::bootstrap::{Interval, percentile_interval};
use turret_numeric::stats;
use turret_shp::Metric;

use super::params::{Params, PointSet};
use super::row::Row;

/// Least-squares fits of one path family.
#[derive(Debug, Clone)]
pub struct Fit {
    pub point_set: PointSet,
    pub path: &'static str,
    pub metric: Metric,
    pub n_from: usize,
    pub n_to: usize,
    pub count: usize,
    /// L = a sqrt(n) + b.
    pub a: f64,
    pub b: f64,
    pub r2: f64,
    /// ln L = slope ln n + c.
    pub loglog_slope: f64,
    pub loglog_intercept: f64,
    pub loglog_r2: f64,
    /// Percentile interval of the slope, (ln n, ln L) pairs resampled.
    pub slope_interval: Interval,
}

/// The NN and SHP fits of every swept point set (all under `metric`).
pub fn fits(p: &Params, rows: &[Row], metric: Metric, seed: u64) -> Vec<Fit> {
    let mut out = vec![];
    for &set in &p.point_sets {
        for path in ["nn", "shp"] {
            out.extend(fit(p, rows, set, path, metric, seed));
        }
    }
    out
}

/// The fits of `path` ("nn" or "shp") over the rows of `set` with
/// n >= `fit_min_n`; `None` with fewer than 3 sizes.
pub fn fit(
    p: &Params,
    rows: &[Row],
    set: PointSet,
    path: &'static str,
    metric: Metric,
    seed: u64,
) -> Option<Fit> {
    let sel: Vec<&Row> = rows
        .iter()
        .filter(|r| r.point_set == set && r.n >= p.fit_min_n)
        .collect();
    if sel.len() < 3 {
        return None;
    }
    let len = |r: &Row| {
        if path == "nn" {
            r.nn.length
        } else {
            r.shp.length
        }
    };
    let n: Vec<usize> = sel.iter().map(|r| r.n).collect();
    let l: Vec<f64> = sel.iter().map(|r| len(r)).collect();
    let sqrt_n: Vec<f64> = n.iter().map(|&n| (n as f64).sqrt()).collect();
    let (a, b, r2) = stats::least_squares(&sqrt_n, &l);
    let n_f: Vec<f64> = n.iter().map(|&n| n as f64).collect();
    let (s, c, r2_log) = stats::log_log_least_squares(&n_f, &l);
    Some(Fit {
        point_set: set,
        path,
        metric,
        n_from: n[0],
        n_to: n[n.len() - 1],
        count: n.len(),
        a,
        b,
        r2,
        loglog_slope: s,
        loglog_intercept: c,
        loglog_r2: r2_log,
        slope_interval: slope_interval(&n, &l, p.bootstrap_resamples, p.bootstrap_level, seed)?,
    })
}

/// The bootstrap percentile interval of the log-log slope of lengths `l`
/// at sizes `n` (distinct): the cases are the (n, L) pairs.
pub fn slope_interval(
    n: &[usize],
    l: &[f64],
    resamples: usize,
    level: f64,
    seed: u64,
) -> Option<Interval> {
    let ln_n: Vec<f64> = n.iter().map(|&n| (n as f64).ln()).collect();
    let ln_l: Vec<f64> = l.iter().map(|x| x.ln()).collect();
    let slope = |idx: &[usize]| {
        // A resample of one repeated size has no slope (the sizes are distinct).
        if idx.iter().all(|&i| i == idx[0]) {
            return None;
        }
        let x: Vec<f64> = idx.iter().map(|&i| ln_n[i]).collect();
        let y: Vec<f64> = idx.iter().map(|&i| ln_l[i]).collect();
        Some(stats::least_squares(&x, &y).0)
    };
    percentile_interval(n.len(), slope, resamples, level, seed)
}
