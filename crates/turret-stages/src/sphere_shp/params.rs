//! Params of `pipelines/sphere-shp.toml` and the rules they must satisfy.

use turret_pipeline::prelude::*;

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
    pub fn metric(self) -> turret_shp::Metric {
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
    /// Geodesic searches through Fibonacci points (the sweep's, the caps'
    /// and the start sensitivity's): Or-opt moves, and these kicks instead.
    pub fibonacci_or_opt: bool,
    pub fibonacci_kicks_per_point: f64,
    pub fibonacci_min_kicks: usize,
    pub kick_window: usize,
    /// Most moves in one Lin-Kernighan chain of the heuristic.
    pub heuristic_lk_depth: usize,
    /// Pan-tilt: candidates per quadrant of (d pan, d tilt) in the second
    /// of two half-budget searches; 0 for one search on the nearest lists.
    pub heuristic_quadrant_neighbours: usize,
    pub bound_neighbours: usize,
    pub bound_max_iterations: usize,
    pub bound_patience: usize,
    /// Fibonacci sweep sizes above `exact_max_n` up to this are solved by branch and cut.
    pub branch_cut_max_n: usize,
    /// The same for the Lloyd sets (near-hexagonal, so the LP branches more).
    pub lloyd_branch_cut_max_n: usize,
    /// LP relaxations per size before branch and cut gives up.
    pub branch_cut_node_limit: usize,
    /// Relative gap within which branch and cut closes a node (the proof's tolerance).
    pub branch_cut_tolerance: f64,
    /// Claim `shp-proven-optimal`: every Fibonacci sweep size up to this is proven.
    pub proven_up_to: usize,
    pub fit_min_n: usize,
    pub nn_excess_min_n: usize,
    pub nn_excess_band: [f64; 2],
    pub figure_n: usize,
    pub record_max_n: usize,
    /// Fibonacci sizes at which NN excess is re-measured from several starts.
    pub start_sensitivity_n: Vec<usize>,
    /// Number of evenly spread start points per size.
    pub start_sensitivity_count: usize,
    /// Case resamples of the bootstrap interval of each log-log slope.
    pub bootstrap_resamples: usize,
    /// Confidence level of that interval, in (0, 1).
    pub bootstrap_level: f64,
    /// Drones moved off the sphere get distances drawn uniformly from
    /// [low, high) (in units of the sphere's radius).
    pub off_sphere_radii: [f64; 2],
    /// Solid-angle fractions of the caps the drones are confined to.
    pub cap_fractions: Vec<f64>,
    /// Sizes at which the caps are compared with the whole sphere.
    pub upper_limit_n: Vec<usize>,
    /// Band of (cap / sphere SHP ratio) / sqrt(f) - 1 (claim `confined-shorter`).
    pub confined_excess_band: [f64; 2],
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
        ensure_count("n_min", self.n_min, 2, 1_000)?;
        ensure_count("n_dense_max", self.n_dense_max, self.n_min, 10_000)?;
        ensure_count("n_max", self.n_max, self.n_dense_max, 100_000)?;
        ensure_count("n_log_count", self.n_log_count, 0, 10_000)?;
        ensure_count(
            "heuristic_kicks_per_point",
            self.heuristic_kicks_per_point,
            0,
            10_000,
        )?;
        ensure_count(
            "heuristic_min_kicks",
            self.heuristic_min_kicks,
            0,
            10_000_000,
        )?;
        ensure_range(
            "fibonacci_kicks_per_point",
            self.fibonacci_kicks_per_point,
            0.0,
            10_000.0,
        )?;
        ensure_count(
            "fibonacci_min_kicks",
            self.fibonacci_min_kicks,
            0,
            10_000_000,
        )?;
        ensure_count("record_max_n", self.record_max_n, 0, 100_000)?;
        ensure_positive("lloyd_tolerance", self.lloyd_tolerance)?;
        ensure_count(
            "lloyd_max_iterations",
            self.lloyd_max_iterations,
            1,
            1_000_000,
        )?;
        if self.exact_max_n > turret_shp::exact::MAX_EXACT {
            return Err(Invalid::new(
                "exact_max_n",
                format!("must be at most {}", turret_shp::exact::MAX_EXACT),
            ));
        }
        ensure_count("heuristic_neighbours", self.heuristic_neighbours, 3, 100)?;
        ensure_count("kick_window", self.kick_window, 3, 10_000)?;
        ensure_count("heuristic_lk_depth", self.heuristic_lk_depth, 1, 1_000)?;
        // Four quadrants must fit in the candidate list.
        ensure_count(
            "heuristic_quadrant_neighbours",
            self.heuristic_quadrant_neighbours,
            0,
            self.heuristic_neighbours / 4,
        )?;
        ensure_count("bound_neighbours", self.bound_neighbours, 3, 100)?;
        ensure_count(
            "bound_max_iterations",
            self.bound_max_iterations,
            1,
            1_000_000,
        )?;
        ensure_count("bound_patience", self.bound_patience, 1, 1_000_000)?;
        self.validate_branch_cut()?;
        ensure_count("fit_min_n", self.fit_min_n, self.n_min.max(3), 100_000)?;
        let fit_points = self.fit_sizes().len();
        if fit_points < 3 {
            return Err(Invalid::new(
                "fit_min_n",
                format!("leaves {fit_points} n values to fit; need at least 3"),
            ));
        }
        let excess_points = self
            .n_grid()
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
        ensure_ordered("nn_excess_band", lo, hi)?;
        ensure_count("figure_n", self.figure_n, 4, 100_000)?;
        for &n in &self.start_sensitivity_n {
            ensure_count("start_sensitivity_n", n, 2, 100_000)?;
        }
        if !self.start_sensitivity_n.is_empty() {
            ensure_count(
                "start_sensitivity_count",
                self.start_sensitivity_count,
                1,
                10_000,
            )?;
        }
        self.validate_claim_params()
    }
}

/// A `[low, high]` pair with `low < high`.
fn ensure_ordered(field: &str, lo: f64, hi: f64) -> Result<(), Invalid> {
    if lo < hi {
        Ok(())
    } else {
        Err(Invalid::new(
            field,
            format!("must be [low, high] with low < high, got [{lo}, {hi}]"),
        ))
    }
}

/// Strictly between 0 and 1 (a level, a proper part of the sphere), finite.
fn ensure_open_unit(field: &str, x: f64) -> Result<(), Invalid> {
    ensure_finite(field, x)?;
    if x > 0.0 && x < 1.0 {
        Ok(())
    } else {
        Err(Invalid::new(field, format!("must lie in (0, 1), got {x}")))
    }
}

impl Params {
    /// The rules of the branch-and-cut params and of the claim resting on them.
    fn validate_branch_cut(&self) -> Result<(), Invalid> {
        ensure_count("branch_cut_max_n", self.branch_cut_max_n, 0, 5_000)?;
        ensure_count(
            "lloyd_branch_cut_max_n",
            self.lloyd_branch_cut_max_n,
            0,
            5_000,
        )?;
        ensure_count(
            "branch_cut_node_limit",
            self.branch_cut_node_limit,
            1,
            1_000_000,
        )?;
        ensure_positive("branch_cut_tolerance", self.branch_cut_tolerance)?;
        if self.branch_cut_tolerance > 1e-3 {
            return Err(Invalid::new(
                "branch_cut_tolerance",
                format!(
                    "must be at most 1e-3 (a relative gap called exact), got {}",
                    self.branch_cut_tolerance
                ),
            ));
        }
        let provable = self.branch_cut_max_n.max(self.exact_max_n);
        if self.proven_up_to > provable {
            return Err(Invalid::new(
                "proven_up_to",
                format!(
                    "must be at most branch_cut_max_n (or exact_max_n), {provable}: larger sizes are never proven, got {}",
                    self.proven_up_to
                ),
            ));
        }
        ensure_count("proven_up_to", self.proven_up_to, 2, 100_000)
    }

    /// The rules of the params the state-space and slope-interval claims add.
    fn validate_claim_params(&self) -> Result<(), Invalid> {
        ensure_count(
            "bootstrap_resamples",
            self.bootstrap_resamples,
            100,
            1_000_000,
        )?;
        ensure_open_unit("bootstrap_level", self.bootstrap_level)?;
        let [lo, hi] = self.off_sphere_radii;
        ensure_positive("off_sphere_radii", lo)?;
        ensure_finite("off_sphere_radii", hi)?;
        ensure_ordered("off_sphere_radii", lo, hi)?;
        ensure_nonempty("cap_fractions", &self.cap_fractions)?;
        ensure_len("cap_fractions", &self.cap_fractions, 10)?;
        for &f in &self.cap_fractions {
            // The whole sphere (1) is the comparison, always solved.
            ensure_open_unit("cap_fractions", f)?;
        }
        ensure_nonempty("upper_limit_n", &self.upper_limit_n)?;
        ensure_len("upper_limit_n", &self.upper_limit_n, 20)?;
        for &n in &self.upper_limit_n {
            ensure_count("upper_limit_n", n, 2, 100_000)?;
        }
        let [lo, hi] = self.confined_excess_band;
        ensure_finite("confined_excess_band", lo)?;
        ensure_finite("confined_excess_band", hi)?;
        ensure_ordered("confined_excess_band", lo, hi)?;
        Ok(())
    }

    /// The swept n the growth laws are fitted on (n >= `fit_min_n`).
    pub fn fit_sizes(&self) -> Vec<usize> {
        self.n_grid()
            .into_iter()
            .filter(|&n| n >= self.fit_min_n)
            .collect()
    }

    /// The n values: every n up to `n_dense_max`, then log-spaced to `n_max`.
    pub fn n_grid(&self) -> Vec<usize> {
        let mut ns: Vec<usize> = (self.n_min..=self.n_dense_max).collect();
        let (lo, hi) = (self.n_dense_max as f64, self.n_max as f64);
        for k in 1..=self.n_log_count {
            let n = (lo * (hi / lo).powf(k as f64 / self.n_log_count as f64)).round() as usize;
            ns.push(n.min(self.n_max));
        }
        ns.sort_unstable();
        ns.dedup();
        ns
    }
}
