//! Params of `pipelines/one-drone.toml` and the rules they must satisfy.

use std::f64::consts::PI;

use turret_pipeline::prelude::*;

/// Parameters of `pipelines/one-drone.toml` (see the comments there).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Drone speed over turret rate.
    pub v: f64,
    /// Bearings sampled on [-pi, pi] for the `boundaries` table.
    pub n_boundary: usize,
    /// Involute samples on [-gamma_max, gamma_max] for the recording/figure.
    pub n_involute: usize,
    /// Simpson panels per half for the areas.
    pub area_panels: usize,
    /// Random starts of the cross-check.
    pub n_starts: usize,
    /// Starts have |p0| uniform in (v, start_radius_max * v].
    pub start_radius_max: f64,
    /// Simulation step (s).
    pub dt: f64,
    /// Escape margins below this many `dt` count as "on the boundary".
    pub boundary_margin_steps: f64,
    /// Animated engagements, `[|p0| / v, alpha]`, aim along +x.
    pub recorded_starts: Vec<[f64; 2]>,
    /// Simulation steps between recorded frames.
    pub record_every: usize,
    /// The example escape of the figure, `[|p0| / v, alpha]`.
    pub figure_start: [f64; 2],
    /// Bearings +-k pi / n_heading_search (k = 1..n) of the direct searches.
    pub n_heading_search: usize,
    /// Bisection width on r0 (in v) of the simulated boundary.
    pub boundary_sim_tolerance: f64,
}

/// `[|p0| / v, alpha]` must be a real start: a positive radius and a bearing
/// in [-pi, pi].
fn ensure_start(field: &str, s: [f64; 2]) -> Result<(), Invalid> {
    ensure_positive(&format!("{field}[0]"), s[0])?;
    ensure_range(&format!("{field}[1]"), s[1], -PI, PI)
}

impl Validate for Params {
    fn validate(&self) -> Result<(), Invalid> {
        ensure_positive("v", self.v)?;
        ensure_count("n_boundary", self.n_boundary, 2, 1_000_000)?;
        ensure_count("n_involute", self.n_involute, 2, 1_000_000)?;
        ensure_count("area_panels", self.area_panels, 2, 1_000_000)?;
        ensure_count("n_starts", self.n_starts, 1, 1_000_000)?;
        ensure_positive("start_radius_max", self.start_radius_max)?;
        if self.start_radius_max <= 1.0 {
            return Err(Invalid::new(
                "start_radius_max",
                format!(
                    "must exceed 1 (starts lie outside the safety circle), got {}",
                    self.start_radius_max
                ),
            ));
        }
        ensure_positive("dt", self.dt)?;
        ensure_nonnegative("boundary_margin_steps", self.boundary_margin_steps)?;
        ensure_nonempty("recorded_starts", &self.recorded_starts)?;
        for (i, s) in self.recorded_starts.iter().enumerate() {
            ensure_start(&format!("recorded_starts[{i}]"), *s)?;
        }
        ensure_count("record_every", self.record_every, 1, 1_000_000)?;
        ensure_start("figure_start", self.figure_start)?;
        // Each bearing costs two root searches over a 1440-heading grid.
        ensure_range("n_heading_search", self.n_heading_search as f64, 1.0, 720.0)?;
        ensure_range(
            "boundary_sim_tolerance",
            self.boundary_sim_tolerance,
            1e-9,
            0.01,
        )?;
        if self.figure_start[0] <= 1.0 {
            return Err(Invalid::new(
                "figure_start[0]",
                format!(
                    "must exceed 1 (the example starts outside the safety circle), got {}",
                    self.figure_start[0]
                ),
            ));
        }
        Ok(())
    }
}
