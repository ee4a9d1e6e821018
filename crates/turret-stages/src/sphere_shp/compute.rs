//! Everything `sphere-shp` computes: for each point set and n, the points
//! (Lloyd-relaxed where asked), the NN path, the SHP (exact DP for small n;
//! above, iterated local search with a Held-Karp lower bound, proven optimal
//! by branch and cut up to `branch_cut_max_n`), the growth-law fits, the NN
//! excess from several start points, the phantom-point reading of the
//! optima, and the Voronoi cells the figure and the recording draw.

use nalgebra::Vector3;
use rand::RngExt;
use std::time::Instant;
use turret_pipeline::prelude::*;
use turret_shp::bound::{BoundOptions, held_karp_bound};
use turret_shp::exact::exact_shp;
use turret_shp::heuristic::{HeuristicOptions, heuristic_shp};
use turret_shp::lloyd::{LloydOptions, lloyd_relax};
use turret_shp::nn::nearest_neighbour;
use turret_shp::points::{fibonacci_sphere, uniform_sphere};
use turret_shp::state_space::fibonacci_cap;
use turret_shp::voronoi::spherical_voronoi;
use turret_shp::{Instance, Metric};

use super::growth::{self, Fit};
use super::params::{Params, PointSet};
use super::proof::{self, PhantomRow, Proof};
use super::row::{LloydTrace, Row, START};
use super::state_space::{self, CapFit, CapRow, OffSphereRow};

pub struct Results {
    /// One solved instance per (point set, n), point sets in params order.
    pub rows: Vec<Row>,
    /// Fibonacci sets under the pan-tilt metric at the fit sizes.
    pub pan_tilt_rows: Vec<Row>,
    /// The sweep's fits, per point set and path.
    pub fits: Vec<Fit>,
    /// The SHP fit of the pan-tilt sweep.
    pub pan_tilt_fit: Fit,
    /// Paths through drones moved off the sphere, per swept Fibonacci set.
    pub off_sphere: Vec<OffSphereRow>,
    /// SHP through a cap of the sphere vs the whole sphere (table `state_space`).
    pub caps: Vec<CapRow>,
    /// The finite-size fits of the caps' excess over sqrt(f) (table `confined_fit`).
    pub cap_fits: Vec<CapFit>,
    /// The solves behind `caps`, in cell order, each with its cap fraction
    /// (1 = the whole sphere): the tours the recording shows.
    pub cap_rows: Vec<(f64, Row)>,
    pub start_sensitivity: Vec<StartRow>,
    /// The Voronoi cells of each row the recording shows (n <= record_max_n), by row.
    pub cells: Vec<Option<Cells>>,
    /// The `figure_n`-point sets of Fig. 7 with their cells, in params order.
    pub figure_sets: Vec<FigureSet>,
    /// The phantom-point rule on every proven Fibonacci optimum.
    pub phantom_rule: Vec<PhantomRow>,
    /// Every Fibonacci SHP of the sweep is proven optimal up to this n (0: none).
    pub proven_up_to: usize,
}

/// One point set of Fig. 7: `figure_n` points and their Voronoi cells.
pub struct FigureSet {
    pub set: PointSet,
    pub points: Vec<Vector3<f64>>,
    pub cells: Cells,
}

/// The vertices of each Voronoi cell, one cell per point.
pub type Cells = Vec<Vec<Vector3<f64>>>;

/// What one cell solves. The sweep's instances come first (point sets in
/// params order, n ascending), then the extra solves of the claims.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Job {
    /// A sweep instance (Figs. 7-8) under the stage's metric.
    Sweep(PointSet, usize),
    /// n Fibonacci points under the pan-tilt metric (the Conclusions' 3D claim).
    PanTilt(usize),
    /// n Fibonacci points on the cap holding `fraction` of the sphere of
    /// directions (1 = the whole sphere), under the stage's metric.
    Cap { fraction: f64, n: usize },
}

impl Job {
    pub fn n(self) -> usize {
        match self {
            Job::Sweep(_, n) | Job::PanTilt(n) | Job::Cap { n, .. } => n,
        }
    }

    /// The point construction the row is labelled with.
    pub fn point_set(self) -> PointSet {
        match self {
            Job::Sweep(set, _) => set,
            Job::PanTilt(_) | Job::Cap { .. } => PointSet::Fibonacci,
        }
    }
}

/// The stage's cells: every (point set, n) of the sweep, point sets in
/// params order, n ascending; then the pan-tilt sweep at the fit sizes; then
/// the caps (the whole sphere first, then `cap_fractions`) at every
/// `upper_limit_n`. Cell `i` is job `i`.
pub fn instances(p: &Params) -> Vec<Job> {
    let mut jobs = vec![];
    for &set in &p.point_sets {
        for n in p.n_grid() {
            if set == PointSet::Lloyd && n < LLOYD_MIN_N {
                continue;
            }
            jobs.push(Job::Sweep(set, n));
        }
    }
    jobs.extend(p.fit_sizes().into_iter().map(Job::PanTilt));
    for &n in &p.upper_limit_n {
        for &fraction in std::iter::once(&1.0).chain(&p.cap_fractions) {
            jobs.push(Job::Cap { fraction, n });
        }
    }
    jobs
}

/// Cell `index`: its job solved.
pub fn solve_instance(p: &Params, index: usize, ctx: &ComputeContext) -> anyhow::Result<Row> {
    let job = *instances(p)
        .get(index)
        .ok_or_else(|| anyhow::anyhow!("no instance {index}"))?;
    match job {
        Job::Sweep(set, n) => {
            let mut rng = ctx.rng(lloyd_stream(n));
            let (points, lloyd) = point_set(p, set, n, &mut rng)?;
            let prove_up_to = match set {
                PointSet::Fibonacci => p.branch_cut_max_n,
                PointSet::Lloyd => p.lloyd_branch_cut_max_n,
            };
            Ok(solve(
                p,
                set,
                points,
                lloyd,
                p.metric.metric(),
                rng,
                prove_up_to,
            ))
        }
        Job::PanTilt(n) => {
            let rng = ctx.rng(PAN_TILT_STREAMS + n as u64);
            let points = fibonacci_sphere(n);
            Ok(solve(
                p,
                job.point_set(),
                points,
                None,
                Metric::PanTilt,
                rng,
                0,
            ))
        }
        Job::Cap { fraction, n } => {
            let rng = ctx.rng(CAP_STREAMS + index as u64);
            let points = fibonacci_cap(n, 1.0 - 2.0 * fraction);
            Ok(solve(
                p,
                job.point_set(),
                points,
                None,
                p.metric.metric(),
                rng,
                0,
            ))
        }
    }
}

/// Random stream ids of the extra solves, far from the sweep's (which are n).
const PAN_TILT_STREAMS: u64 = 1 << 40;
const CAP_STREAMS: u64 = 2 << 40;

/// The solved jobs, in cell order, into the results (fits, the Voronoi
/// cells, the Fig. 7 sets, the start sensitivity and the state-space checks
/// are computed here).
pub fn reduce(
    p: &Params,
    solved: Vec<(Job, Row)>,
    ctx: &ComputeContext,
) -> anyhow::Result<Results> {
    let (mut rows, mut pan_tilt_rows, mut cap_rows) = (vec![], vec![], vec![]);
    for (job, row) in solved {
        match job {
            Job::Sweep(..) => rows.push(row),
            Job::PanTilt(_) => pan_tilt_rows.push(row),
            Job::Cap { fraction, .. } => cap_rows.push((fraction, row)),
        }
    }
    let seed = ctx.seed();
    let fits = growth::fits(p, &rows, p.metric.metric(), seed);
    let pan_tilt_fit = growth::fit(
        p,
        &pan_tilt_rows,
        PointSet::Fibonacci,
        "shp",
        Metric::PanTilt,
        seed,
    )
    .ok_or_else(|| anyhow::anyhow!("pan-tilt sweep: fewer than 3 fit sizes"))?;
    let off_sphere = state_space::off_sphere(p, &rows, &mut ctx.rng(OFF_SPHERE_STREAM));
    let caps = state_space::caps(&cap_rows)?;
    let cap_fits = state_space::cap_fits(&caps);
    let cells = rows
        .iter()
        .map(|r| {
            (r.n <= p.record_max_n && r.n >= LLOYD_MIN_N)
                .then(|| voronoi_cells(&r.points))
                .transpose()
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let figure_sets = figure_sets(p, ctx, &rows, &cells)?;
    Ok(Results {
        phantom_rule: proof::phantom_rule(&rows, p.metric.metric()),
        proven_up_to: proof::proven_up_to(&rows),
        start_sensitivity: start_sensitivity(p, ctx),
        rows,
        pan_tilt_rows,
        fits,
        pan_tilt_fit,
        off_sphere,
        caps,
        cap_fits,
        cap_rows,
        cells,
        figure_sets,
    })
}

/// Random stream of the off-sphere distances.
const OFF_SPHERE_STREAM: u64 = 3 << 40;

fn voronoi_cells(points: &[Vector3<f64>]) -> anyhow::Result<Cells> {
    Ok(spherical_voronoi(points)?
        .into_iter()
        .map(|c| c.vertices)
        .collect())
}

/// The Fig. 7 sets: the sweep's own instance when `figure_n` was swept, else
/// the same construction (same random stream) built here.
fn figure_sets(
    p: &Params,
    ctx: &ComputeContext,
    rows: &[Row],
    cells: &[Option<Cells>],
) -> anyhow::Result<Vec<FigureSet>> {
    p.point_sets
        .iter()
        .map(|&set| {
            let swept = rows
                .iter()
                .zip(cells)
                .find(|(r, _)| r.point_set == set && r.n == p.figure_n);
            if let Some((r, Some(c))) = swept {
                return Ok(FigureSet {
                    set,
                    points: r.points.clone(),
                    cells: c.clone(),
                });
            }
            let mut rng = ctx.rng(lloyd_stream(p.figure_n));
            let (pts, _) = point_set(p, set, p.figure_n, &mut rng)?;
            let cells = voronoi_cells(&pts)?;
            Ok(FigureSet {
                set,
                points: pts,
                cells,
            })
        })
        .collect()
}

/// Smallest n for a Lloyd set: the hull (Voronoi) needs 4 points.
pub const LLOYD_MIN_N: usize = 4;
/// The points of set `set` with `n` points, and Lloyd's trace when relaxed.
/// `rng` must be the stage stream for this n, so the figure and the sweep agree.
fn point_set(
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
fn lloyd_stream(n: usize) -> u64 {
    n as u64
}

/// NN, SHP and the bound (or the exact optimum) of one point set; the
/// heuristic seed is the next draw of `rng`. Sizes above the DP's up to
/// `prove_up_to` are proven by branch and cut.
fn solve(
    p: &Params,
    set: PointSet,
    points: Vec<Vector3<f64>>,
    lloyd: Option<LloydTrace>,
    metric: Metric,
    mut rng: rand_chacha::ChaCha8Rng,
    prove_up_to: usize,
) -> Row {
    let n = points.len();
    let heuristic_seed: u64 = rng.random();
    let inst = Instance::new(points, metric);
    let t = Instant::now();
    let nn = nearest_neighbour(&inst, START);
    let t_nn = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let heuristic = heuristic_shp(
        &inst,
        START,
        &heuristic_options(p, n, set, metric, heuristic_seed),
    );
    let t_shp = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let b = BoundOptions {
        neighbours: p.bound_neighbours,
        max_iterations: p.bound_max_iterations,
        patience: p.bound_patience,
    };
    let held_karp = held_karp_bound(&inst, START, heuristic.length, &b);
    let dp = (n <= p.exact_max_n).then(|| exact_shp(&inst, START));
    let t_lb = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let proved = match dp {
        Some(x) => proof::Proved {
            proven_bound: x.length,
            shp: x,
            proof: Proof::Dp,
        },
        None => proof::branch_cut(p, &inst, &heuristic, &held_karp, prove_up_to),
    };
    let t_bc = t.elapsed().as_secs_f64();
    // The bound is valid: where it tops the optimum, by a few ulps of
    // rounding in its 1-tree sums, it is the optimum.
    let lower_bound = held_karp.value.min(proved.shp.length);
    Row {
        point_set: set,
        n,
        points: inst.points.clone(),
        nn,
        heuristic_length: heuristic.length,
        shp: proved.shp,
        lower_bound,
        proven_bound: proved.proven_bound,
        proof: proved.proof,
        lloyd,
        seconds: [t_nn, t_shp, t_lb, t_bc],
    }
}

/// The heuristic's knobs for an instance of `n` points of `set` under
/// `metric`: geodesic searches through Fibonacci points add Or-opt moves
/// and take their own kick budget (paper/sphere-shp.md, "Solvers").
fn heuristic_options(
    p: &Params,
    n: usize,
    set: PointSet,
    metric: Metric,
    seed: u64,
) -> HeuristicOptions {
    let fibonacci_geodesic = set == PointSet::Fibonacci && metric == Metric::Geodesic;
    let kicks = if fibonacci_geodesic && p.fibonacci_or_opt {
        let per_point = (p.fibonacci_kicks_per_point * n as f64).round() as usize;
        p.fibonacci_min_kicks.max(per_point)
    } else {
        p.heuristic_min_kicks.max(p.heuristic_kicks_per_point * n)
    };
    HeuristicOptions {
        neighbours: p.heuristic_neighbours,
        kicks,
        kick_window: p.kick_window,
        lk_depth: p.heuristic_lk_depth,
        quadrant_neighbours: p.heuristic_quadrant_neighbours,
        or_opt: fibonacci_geodesic && p.fibonacci_or_opt,
        seed,
    }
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
fn start_sensitivity(p: &Params, ctx: &ComputeContext) -> Vec<StartRow> {
    let jobs: Vec<(usize, usize)> = p
        .start_sensitivity_n
        .iter()
        .flat_map(|&n| {
            let count = p.start_sensitivity_count.min(n);
            (0..count).map(move |k| (n, k * n / count))
        })
        .collect();
    ctx.par_map(&jobs, "start sensitivity", |&(n, start)| {
        let inst = Instance::new(fibonacci_sphere(n), p.metric.metric());
        let nn = nearest_neighbour(&inst, start).length;
        let shp = if n <= p.exact_max_n {
            exact_shp(&inst, start).length
        } else {
            let opts =
                heuristic_options(p, n, PointSet::Fibonacci, p.metric.metric(), start as u64);
            heuristic_shp(&inst, start, &opts).length
        };
        StartRow { n, start, nn, shp }
    })
}

/// Path-length constant of an ideal hexagonal lattice on the unit sphere:
/// n cells of area (sqrt 3 / 2) s^2 tile 4 pi, a path steps s per point, so
/// L ~ n s = sqrt(8 pi / sqrt 3) sqrt(n) (derived in paper/sphere-shp.md).
pub fn hexagonal_constant() -> f64 {
    (8.0 * std::f64::consts::PI / 3f64.sqrt()).sqrt()
}
