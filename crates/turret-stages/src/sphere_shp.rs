//! Stage `sphere-shp` (paper Sec. III-A, Figs. 7-8): drones flying radially
//! at the turret are fixed points on its sphere of directions, so the time to
//! defeat them is a shortest Hamiltonian path (SHP) with a fixed start (point
//! 0, the first target) and a free end. Sweeps n on Fibonacci and Lloyd point
//! sets, compares the nearest-neighbour (NN) path with the SHP (exact DP for
//! small n, iterated local search with a certified Held-Karp gap above),
//! fits L = a sqrt(n) + b and the log-log slope, and checks the paper's
//! sqrt(n) law and its "NN is 7-10 % longer" finding. The math lives in
//! `turret-shp`; this file is parameters, sweep and claims.

mod figures;
mod recording;
mod sweep;

use turret_pipeline::prelude::*;
use sweep::{Fit, Row};

/// Which point construction (paper Fig. 7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PointSet {
    /// Golden-angle spiral.
    Fibonacci,
    /// Uniform random, relaxed by Lloyd's algorithm with exact spherical Voronoi cells.
    Lloyd,
}

impl PointSet {
    pub fn as_str(self) -> &'static str {
        match self {
            PointSet::Fibonacci => "fibonacci",
            PointSet::Lloyd => "lloyd",
        }
    }
}

/// Turret metric (the paper's is geodesic).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MetricName {
    Geodesic,
    PanTilt,
}

impl MetricName {
    fn metric(self) -> turret_shp::Metric {
        match self {
            MetricName::Geodesic => turret_shp::Metric::Geodesic,
            MetricName::PanTilt => turret_shp::Metric::PanTilt,
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    pub point_sets: Vec<PointSet>,
    pub metric: MetricName,
    pub n_min: usize,
    pub n_dense_max: usize,
    pub n_max: usize,
    pub n_log_count: usize,
    pub lloyd_tolerance: f64,
    pub lloyd_max_iterations: usize,
    pub exact_max_n: usize,
    pub heuristic_neighbours: usize,
    pub heuristic_kicks_per_point: usize,
    pub heuristic_min_kicks: usize,
    pub kick_window: usize,
    pub bound_neighbours: usize,
    pub bound_max_iterations: usize,
    pub bound_patience: usize,
    pub fit_min_n: usize,
    pub nn_excess_min_n: usize,
    pub nn_excess_band: [f64; 2],
    pub figure_n: usize,
    pub record_max_n: usize,
    /// Fibonacci sizes at which NN excess is re-measured from several starts.
    pub start_sensitivity_n: Vec<usize>,
    /// Number of evenly spread start points per size.
    pub start_sensitivity_count: usize,
}

impl Validate for Params {
    fn validate(&self) -> Result<(), Invalid> {
        ensure_nonempty("point_sets", &self.point_sets)?;
        if !self.point_sets.contains(&PointSet::Fibonacci) {
            return Err(Invalid::new(
                "point_sets",
                "must include \"fibonacci\" (the claims are about Fig. 8's Fibonacci sets)",
            ));
        }
        ensure_at_least("n_min", self.n_min, 2)?;
        ensure_at_least("n_dense_max", self.n_dense_max, self.n_min)?;
        ensure_at_least("n_max", self.n_max, self.n_dense_max)?;
        ensure_positive("lloyd_tolerance", self.lloyd_tolerance)?;
        ensure_at_least("lloyd_max_iterations", self.lloyd_max_iterations, 1)?;
        if self.exact_max_n > turret_shp::exact::MAX_EXACT {
            return Err(Invalid::new(
                "exact_max_n",
                format!("must be at most {}", turret_shp::exact::MAX_EXACT),
            ));
        }
        ensure_at_least("heuristic_neighbours", self.heuristic_neighbours, 3)?;
        ensure_at_least("kick_window", self.kick_window, 3)?;
        ensure_at_least("bound_neighbours", self.bound_neighbours, 3)?;
        ensure_at_least("bound_max_iterations", self.bound_max_iterations, 1)?;
        ensure_at_least("bound_patience", self.bound_patience, 1)?;
        ensure_at_least("fit_min_n", self.fit_min_n, self.n_min.max(3))?;
        let fit_points = sweep::n_grid(self)
            .iter()
            .filter(|&&n| n >= self.fit_min_n)
            .count();
        if fit_points < 3 {
            return Err(Invalid::new(
                "fit_min_n",
                format!("leaves {fit_points} n values to fit; need at least 3"),
            ));
        }
        let excess_points = sweep::n_grid(self)
            .iter()
            .filter(|&&n| n >= self.nn_excess_min_n)
            .count();
        if excess_points < 4 {
            return Err(Invalid::new(
                "nn_excess_min_n",
                format!("leaves {excess_points} n values; need at least 4"),
            ));
        }
        let [lo, hi] = self.nn_excess_band;
        ensure_finite("nn_excess_band", lo)?;
        ensure_finite("nn_excess_band", hi)?;
        if lo >= hi {
            return Err(Invalid::new(
                "nn_excess_band",
                format!("must be [low, high] with low < high, got [{lo}, {hi}]"),
            ));
        }
        ensure_at_least("figure_n", self.figure_n, 4)?;
        for &n in &self.start_sensitivity_n {
            ensure_at_least("start_sensitivity_n", n, 2)?;
        }
        if !self.start_sensitivity_n.is_empty() {
            ensure_at_least("start_sensitivity_count", self.start_sensitivity_count, 1)?;
        }
        Ok(())
    }
}

#[derive(Default)]
pub struct SphereShp;

impl Stage for SphereShp {
    type Params = Params;
    const NAME: &'static str = "sphere-shp";
    const TITLE: &'static str =
        "Drones on the sphere: nearest neighbour vs shortest Hamiltonian path, the sqrt(n) law";

    fn run(&self, p: &Params, ctx: &mut StageContext) -> anyhow::Result<()> {
        let rows = sweep::run_sweep(p, ctx)?;
        let fits = sweep::fits(p, &rows);
        write_tables(ctx, &rows, &fits)?;
        write_start_sensitivity(p, ctx)?;
        report_claims(p, ctx, &rows, &fits);
        figures::draw(p, ctx, &rows, &fits)?;
        recording::record(p, ctx, &rows)?;
        Ok(())
    }
}

fn write_tables(ctx: &mut StageContext, rows: &[Row], fits: &[Fit]) -> anyhow::Result<()> {
    let mut sweep = sweep::sweep_table(rows)?;
    ctx.write_table("sweep", &mut sweep)?;
    // Wall-clock times differ between runs and machines, so they are kept out
    // of the deterministic sweep table.
    let mut timings = sweep::timings_table(rows)?;
    ctx.write_table("timings", &mut timings)?;
    let mut fit = sweep::fit_table(fits)?;
    ctx.write_table("fit", &mut fit)?;
    let mut lloyd = sweep::lloyd_table(rows)?;
    ctx.write_table("lloyd_energy", &mut lloyd)?;
    Ok(())
}

/// NN excess from several start points (the paper does not say where its
/// paths start), to show how much of the scatter the start explains.
fn write_start_sensitivity(p: &Params, ctx: &mut StageContext) -> anyhow::Result<()> {
    let rows = sweep::start_sensitivity(p);
    let mut df = sweep::start_sensitivity_table(&rows)?;
    ctx.write_table("nn_start_sensitivity", &mut df)?;
    Ok(())
}

fn report_claims(p: &Params, ctx: &mut StageContext, rows: &[Row], fits: &[Fit]) {
    let fib_shp = fits
        .iter()
        .find(|f| f.point_set == PointSet::Fibonacci && f.path == "shp")
        .expect("Fibonacci is always swept");
    ctx.report("sqrt-fit", Reproduced::Value(fib_shp.loglog_slope));

    let band = p.nn_excess_band;
    let summary = |set: PointSet| {
        let mut x: Vec<f64> = rows
            .iter()
            .filter(|r| r.point_set == set && r.n >= p.nn_excess_min_n)
            .map(Row::nn_excess_percent)
            .collect();
        x.sort_by(f64::total_cmp);
        (!x.is_empty()).then(|| sweep::Quartiles::of(&x))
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
    ctx.report("nn-excess", Reproduced::holds(holds, detail));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quick() -> Params {
        Params {
            point_sets: vec![PointSet::Fibonacci, PointSet::Lloyd],
            metric: MetricName::Geodesic,
            n_min: 2,
            n_dense_max: 20,
            n_max: 200,
            n_log_count: 10,
            lloyd_tolerance: 1e-4,
            lloyd_max_iterations: 1000,
            exact_max_n: 12,
            heuristic_neighbours: 10,
            heuristic_kicks_per_point: 5,
            heuristic_min_kicks: 200,
            kick_window: 50,
            bound_neighbours: 10,
            bound_max_iterations: 1000,
            bound_patience: 10,
            fit_min_n: 50,
            nn_excess_min_n: 50,
            nn_excess_band: [7.0, 10.0],
            figure_n: 200,
            record_max_n: 200,
            start_sensitivity_n: vec![100],
            start_sensitivity_count: 4,
        }
    }

    #[test]
    fn bad_params_name_their_field() {
        assert!(quick().validate().is_ok());
        let cases: &[turret_pipeline::testing::BrokenRule<Params>] = &[
            ("point_sets", |p| p.point_sets = vec![PointSet::Lloyd]),
            ("n_min", |p| p.n_min = 1),
            ("n_max", |p| p.n_max = 10),
            ("lloyd_tolerance", |p| p.lloyd_tolerance = f64::NAN),
            ("exact_max_n", |p| p.exact_max_n = 20),
            ("fit_min_n", |p| p.fit_min_n = 190),
            ("nn_excess_band", |p| p.nn_excess_band = [10.0, 7.0]),
        ];
        turret_pipeline::testing::assert_rejects_each(&quick(), cases);
    }

    #[test]
    fn n_grid_is_dense_then_log_spaced() {
        let g = sweep::n_grid(&quick());
        assert_eq!(&g[..19], &(2..=20).collect::<Vec<_>>()[..]);
        assert_eq!(*g.last().unwrap(), 200);
        assert!(g.windows(2).all(|w| w[0] < w[1]));
    }
}
