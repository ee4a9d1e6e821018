//! The n sweep: build each point set, solve NN / SHP / bound, fit the growth law.

use super::{Params, PointSet};
use turret_pipeline::prelude::*;
use nalgebra::Vector3;
use rand::RngExt;
use rayon::prelude::*;
use std::time::Instant;
use turret_shp::bound::{BoundOptions, held_karp_bound};
use turret_shp::exact::exact_shp;
use turret_shp::heuristic::{HeuristicOptions, heuristic_shp};
use turret_shp::lloyd::{LloydOptions, lloyd_relax};
use turret_shp::nn::nearest_neighbour;
use turret_shp::points::{fibonacci_sphere, uniform_sphere};
use turret_shp::{Instance, ShpPath};

/// Smallest n for a Lloyd set: the hull (Voronoi) needs 4 points.
pub const LLOYD_MIN_N: usize = 4;
/// Every path starts at point 0 of its set (the turret is already on it).
pub const START: usize = 0;

/// The n values: every n up to `n_dense_max`, then log-spaced to `n_max`.
pub fn n_grid(p: &Params) -> Vec<usize> {
    let mut ns: Vec<usize> = (p.n_min..=p.n_dense_max).collect();
    let (lo, hi) = (p.n_dense_max as f64, p.n_max as f64);
    for k in 1..=p.n_log_count {
        let n = (lo * (hi / lo).powf(k as f64 / p.n_log_count as f64)).round() as usize;
        ns.push(n.min(p.n_max));
    }
    ns.sort_unstable();
    ns.dedup();
    ns
}

/// Convergence history of one Lloyd relaxation.
#[derive(Debug, Clone, Default)]
pub struct LloydTrace {
    pub energy: Vec<f64>,
    pub max_move: Vec<f64>,
    pub converged: bool,
}

/// One solved instance.
#[derive(Debug, Clone)]
pub struct Row {
    pub point_set: PointSet,
    pub n: usize,
    pub points: Vec<Vector3<f64>>,
    pub nn: ShpPath,
    pub shp: ShpPath,
    pub heuristic_length: f64,
    pub lower_bound: f64,
    pub exact: bool,
    pub lloyd: Option<LloydTrace>,
    pub seconds: [f64; 3],
}

impl Row {
    pub fn gap(&self) -> f64 {
        (self.shp.length - self.lower_bound) / self.lower_bound
    }
    pub fn nn_excess_percent(&self) -> f64 {
        100.0 * (self.nn.length / self.shp.length - 1.0)
    }
}

/// The points of set `set` with `n` points, and Lloyd's trace when relaxed.
/// `rng` must be the stage stream for this n, so the figure and the sweep agree.
pub fn point_set(
    p: &Params,
    set: PointSet,
    n: usize,
    rng: &mut rand_chacha::ChaCha8Rng,
) -> anyhow::Result<(Vec<Vector3<f64>>, Option<LloydTrace>)> {
    Ok(match set {
        PointSet::Fibonacci => (fibonacci_sphere(n), None),
        PointSet::Lloyd => {
            let start = uniform_sphere(n, rng);
            let opts = LloydOptions {
                tolerance: p.lloyd_tolerance,
                max_iterations: p.lloyd_max_iterations,
            };
            let r =
                lloyd_relax(start, opts).with_context(|| format!("Lloyd relaxation, n = {n}"))?;
            (
                r.points,
                Some(LloydTrace {
                    energy: r.energy,
                    max_move: r.max_move,
                    converged: r.converged,
                }),
            )
        }
    })
}

/// RNG stream of the random start for `n` points (stream ids are per n).
pub fn lloyd_stream(n: usize) -> u64 {
    n as u64
}

fn solve(
    p: &Params,
    set: PointSet,
    n: usize,
    mut rng: rand_chacha::ChaCha8Rng,
) -> anyhow::Result<Row> {
    let (points, lloyd) = point_set(p, set, n, &mut rng)?;
    let heuristic_seed: u64 = rng.random();
    let inst = Instance::new(points, p.metric.metric());
    let t = Instant::now();
    let nn = nearest_neighbour(&inst, START);
    let t_nn = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let opts = HeuristicOptions {
        neighbours: p.heuristic_neighbours,
        kicks: p.heuristic_min_kicks.max(p.heuristic_kicks_per_point * n),
        kick_window: p.kick_window,
        seed: heuristic_seed,
    };
    let heuristic = heuristic_shp(&inst, START, &opts);
    let t_shp = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let (shp, lower_bound, exact) = if n <= p.exact_max_n {
        let x = exact_shp(&inst, START);
        let len = x.length;
        (x, len, true)
    } else {
        let b = BoundOptions {
            neighbours: p.bound_neighbours,
            max_iterations: p.bound_max_iterations,
            patience: p.bound_patience,
        };
        let lb = held_karp_bound(&inst, START, heuristic.length, &b).value;
        (heuristic.clone(), lb.min(heuristic.length), false)
    };
    let t_lb = t.elapsed().as_secs_f64();
    Ok(Row {
        point_set: set,
        n,
        points: inst.points.clone(),
        nn,
        heuristic_length: heuristic.length,
        shp,
        lower_bound,
        exact,
        lloyd,
        seconds: [t_nn, t_shp, t_lb],
    })
}

/// Solves every (point set, n) in parallel; the order of the result (and
/// every number in it) does not depend on the thread count.
pub fn run_sweep(p: &Params, ctx: &mut StageContext) -> anyhow::Result<Vec<Row>> {
    let mut jobs = vec![];
    for &set in &p.point_sets {
        for n in n_grid(p) {
            if set == PointSet::Lloyd && n < LLOYD_MIN_N {
                continue;
            }
            jobs.push((set, n, ctx.rng(lloyd_stream(n))));
        }
    }
    let pb = ctx.progress(jobs.len() as u64, "instances");
    // Largest first keeps the two cores busy to the end.
    let mut order: Vec<usize> = (0..jobs.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(jobs[i].1));
    let mut solved: Vec<(usize, Row)> = order
        .into_par_iter()
        .map(|i| {
            let (set, n, rng) = jobs[i].clone();
            let row = solve(p, set, n, rng);
            pb.inc(1);
            row.map(|r| (i, r))
        })
        .collect::<anyhow::Result<_>>()?;
    pb.finish_and_clear();
    solved.sort_by_key(|(i, _)| *i);
    Ok(solved.into_iter().map(|(_, r)| r).collect())
}

/// NN and SHP from one start point of a Fibonacci set.
pub struct StartRow {
    pub n: usize,
    pub start: usize,
    pub nn: f64,
    pub shp: f64,
}

/// For each size, NN and heuristic SHP from evenly spread start points of the
/// Fibonacci set (index k n / count); the heuristic seed is fixed per job.
pub fn start_sensitivity(p: &Params) -> Vec<StartRow> {
    let jobs: Vec<(usize, usize)> = p
        .start_sensitivity_n
        .iter()
        .flat_map(|&n| {
            let count = p.start_sensitivity_count.min(n);
            (0..count).map(move |k| (n, k * n / count))
        })
        .collect();
    jobs.into_par_iter()
        .map(|(n, start)| {
            let inst = Instance::new(fibonacci_sphere(n), p.metric.metric());
            let nn = nearest_neighbour(&inst, start).length;
            let shp = if n <= p.exact_max_n {
                exact_shp(&inst, start).length
            } else {
                let opts = HeuristicOptions {
                    neighbours: p.heuristic_neighbours,
                    kicks: p.heuristic_min_kicks.max(p.heuristic_kicks_per_point * n),
                    kick_window: p.kick_window,
                    seed: start as u64,
                };
                heuristic_shp(&inst, start, &opts).length
            };
            StartRow { n, start, nn, shp }
        })
        .collect()
}

pub fn start_sensitivity_table(rows: &[StartRow]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "n" => rows.iter().map(|r| r.n as u32).collect::<Vec<_>>(),
        "start" => rows.iter().map(|r| r.start as u32).collect::<Vec<_>>(),
        "nn_length" => rows.iter().map(|r| r.nn).collect::<Vec<_>>(),
        "shp_length" => rows.iter().map(|r| r.shp).collect::<Vec<_>>(),
        "nn_excess_pct" => rows.iter().map(|r| 100.0 * (r.nn / r.shp - 1.0)).collect::<Vec<_>>(),
    )?)
}

/// Least-squares fits of one path family.
#[derive(Debug, Clone)]
pub struct Fit {
    pub point_set: PointSet,
    pub path: &'static str,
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
}

/// Ordinary least squares y = m x + c; returns (m, c, R^2).
pub fn least_squares(x: &[f64], y: &[f64]) -> (f64, f64, f64) {
    let k = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / k, y.iter().sum::<f64>() / k);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let m = sxy / sxx;
    let c = my - m * mx;
    let ss_res: f64 = x
        .iter()
        .zip(y)
        .map(|(a, b)| (b - (m * a + c)).powi(2))
        .sum();
    let ss_tot: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
    (m, c, 1.0 - ss_res / ss_tot)
}

pub fn fits(p: &Params, rows: &[Row]) -> Vec<Fit> {
    let mut out = vec![];
    for &set in &p.point_sets {
        for path in ["nn", "shp"] {
            let sel: Vec<&Row> = rows
                .iter()
                .filter(|r| r.point_set == set && r.n >= p.fit_min_n)
                .collect();
            if sel.len() < 3 {
                continue;
            }
            let len = |r: &Row| {
                if path == "nn" {
                    r.nn.length
                } else {
                    r.shp.length
                }
            };
            let sqrt_n: Vec<f64> = sel.iter().map(|r| (r.n as f64).sqrt()).collect();
            let ln_n: Vec<f64> = sel.iter().map(|r| (r.n as f64).ln()).collect();
            let l: Vec<f64> = sel.iter().map(|r| len(r)).collect();
            let ln_l: Vec<f64> = l.iter().map(|x| x.ln()).collect();
            let (a, b, r2) = least_squares(&sqrt_n, &l);
            let (s, c, r2_log) = least_squares(&ln_n, &ln_l);
            out.push(Fit {
                point_set: set,
                path,
                n_from: sel.first().unwrap().n,
                n_to: sel.last().unwrap().n,
                count: sel.len(),
                a,
                b,
                r2,
                loglog_slope: s,
                loglog_intercept: c,
                loglog_r2: r2_log,
            });
        }
    }
    out
}

/// Path-length constant of an ideal hexagonal lattice on the unit sphere:
/// n cells of area (sqrt 3 / 2) s^2 tile 4 pi, a path steps s per point, so
/// L ~ n s = sqrt(8 pi / sqrt 3) sqrt(n) (derived in paper/sphere-shp.md).
pub fn hexagonal_constant() -> f64 {
    (8.0 * std::f64::consts::PI / 3f64.sqrt()).sqrt()
}

/// Five-number summary of sorted data (linear interpolation between ranks).
pub struct Quartiles {
    pub min: f64,
    pub q1: f64,
    pub median: f64,
    pub q3: f64,
    pub max: f64,
}

impl Quartiles {
    pub fn of(sorted: &[f64]) -> Quartiles {
        let q = |f: f64| {
            let x = f * (sorted.len() - 1) as f64;
            let (i, t) = (x.floor() as usize, x - x.floor());
            if i + 1 < sorted.len() {
                sorted[i] * (1.0 - t) + sorted[i + 1] * t
            } else {
                sorted[i]
            }
        };
        Quartiles {
            min: sorted[0],
            q1: q(0.25),
            median: q(0.5),
            q3: q(0.75),
            max: sorted[sorted.len() - 1],
        }
    }
}

pub fn sweep_table(rows: &[Row]) -> anyhow::Result<DataFrame> {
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

pub fn timings_table(rows: &[Row]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "point_set" => rows.iter().map(|r| r.point_set.as_str()).collect::<Vec<_>>(),
        "n" => rows.iter().map(|r| r.n as u32).collect::<Vec<_>>(),
        "nn_seconds" => rows.iter().map(|r| r.seconds[0]).collect::<Vec<_>>(),
        "heuristic_seconds" => rows.iter().map(|r| r.seconds[1]).collect::<Vec<_>>(),
        "exact_or_bound_seconds" => rows.iter().map(|r| r.seconds[2]).collect::<Vec<_>>(),
    )?)
}

pub fn fit_table(fits: &[Fit]) -> anyhow::Result<DataFrame> {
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

pub fn lloyd_table(rows: &[Row]) -> anyhow::Result<DataFrame> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn least_squares_recovers_a_line() {
        let x: Vec<f64> = (1..20).map(|i| i as f64).collect();
        let y: Vec<f64> = x.iter().map(|v| 3.0 * v - 2.0).collect();
        let (m, c, r2) = least_squares(&x, &y);
        assert!((m - 3.0).abs() < 1e-12 && (c + 2.0).abs() < 1e-12 && (r2 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn quartiles_of_a_small_sample() {
        let q = Quartiles::of(&[1.0, 2.0, 3.0, 4.0, 5.0]);
        assert_eq!(
            (q.min, q.q1, q.median, q.q3, q.max),
            (1.0, 2.0, 3.0, 4.0, 5.0)
        );
    }

    #[test]
    fn hexagonal_constant_matches_its_definition() {
        // n hexagons of side-to-side width s tile 4 pi: s = sqrt(8 pi / (sqrt 3 n)).
        let n = 1234.0;
        let s = (4.0 * std::f64::consts::PI / (n * 3f64.sqrt() / 2.0)).sqrt();
        assert!((n * s - hexagonal_constant() * n.sqrt()).abs() < 1e-9);
    }
}
