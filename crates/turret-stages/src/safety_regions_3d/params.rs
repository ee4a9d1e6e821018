//! Params of `pipelines/safety-regions-3d.toml` and the rules they must satisfy.

use turret_pipeline::prelude::*;

/// Parameters of `pipelines/safety-regions-3d.toml` (see the comments there).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    pub drone_speed_m_s: f64,
    /// Fibonacci velocity directions of the Fig. 6 A/B radius searches.
    pub n_search_directions: usize,
    pub traverse_rate_deg_s: f64,
    pub pan_rate_deg_s: f64,
    pub tilt_rate_deg_s: f64,
    pub tilt_min_deg: f64,
    pub tilt_max_deg: f64,
    pub mount_tilt_deg: f64,
    pub display_half_length_m: f64,
    pub n_pan: usize,
    pub n_tilt: usize,
    pub n_extension: usize,
    pub max_extension_m: f64,
    pub drone_height_m: f64,
    pub inside_radius_m: f64,
    pub outside_radius_m: f64,
    pub lead_deg: f64,
    pub catch_distance_m: f64,
    pub dt_s: f64,
    pub horizon_s: f64,
    pub record_every: usize,
    pub sweep_radius_factors: Vec<f64>,
    pub sweep_heights_m: Vec<f64>,
    pub sweep_horizon_s: f64,
    /// Heights (x v / omega_pan, above and below) of the axial-extent claim.
    pub axial_height_factors: Vec<f64>,
    pub axial_radius_tolerance: f64,
    pub axial_cone_tolerance_deg: f64,
    /// Chase radii (x the searched radius) of the axial-extent claim.
    pub axial_chase_radius_factors: Vec<f64>,
    pub section_half_width_m: f64,
    pub section_pixels: usize,
}

impl Validate for Params {
    fn validate(&self) -> Result<(), Invalid> {
        ensure_positive("drone_speed_m_s", self.drone_speed_m_s)?;
        // Each search point costs a root over this many directions.
        ensure_range(
            "n_search_directions",
            self.n_search_directions as f64,
            100.0,
            100_000.0,
        )?;
        ensure_positive("traverse_rate_deg_s", self.traverse_rate_deg_s)?;
        ensure_positive("pan_rate_deg_s", self.pan_rate_deg_s)?;
        ensure_positive("tilt_rate_deg_s", self.tilt_rate_deg_s)?;
        ensure_range("tilt_min_deg", self.tilt_min_deg, -90.0, 90.0)?;
        ensure_range("tilt_max_deg", self.tilt_max_deg, -90.0, 90.0)?;
        if self.tilt_min_deg >= self.tilt_max_deg {
            return Err(Invalid::new("tilt_min_deg", "must be below tilt_max_deg"));
        }
        ensure_range("mount_tilt_deg", self.mount_tilt_deg, -180.0, 180.0)?;
        ensure_positive("display_half_length_m", self.display_half_length_m)?;
        ensure_count("n_pan", self.n_pan, 1, 3_600)?;
        // the tilt grid is periodic: local minima need two neighbours
        ensure_count("n_tilt", self.n_tilt, 4, 3_600)?;
        ensure_count("n_extension", self.n_extension, 2, 1_000)?;
        ensure_positive("max_extension_m", self.max_extension_m)?;
        ensure_finite("drone_height_m", self.drone_height_m)?;
        ensure_positive("inside_radius_m", self.inside_radius_m)?;
        ensure_positive("outside_radius_m", self.outside_radius_m)?;
        ensure_range("lead_deg", self.lead_deg, -180.0, 180.0)?;
        ensure_positive("catch_distance_m", self.catch_distance_m)?;
        ensure_positive("dt_s", self.dt_s)?;
        ensure_positive("horizon_s", self.horizon_s)?;
        if self.dt_s > self.horizon_s {
            return Err(Invalid::new("dt_s", "must not exceed horizon_s"));
        }
        ensure_count("record_every", self.record_every, 1, 1_000_000)?;
        ensure_nonempty("sweep_radius_factors", &self.sweep_radius_factors)?;
        for &f in &self.sweep_radius_factors {
            ensure_positive("sweep_radius_factors", f)?;
        }
        ensure_nonempty("sweep_heights_m", &self.sweep_heights_m)?;
        for &h in &self.sweep_heights_m {
            ensure_finite("sweep_heights_m", h)?;
        }
        ensure_positive("sweep_horizon_s", self.sweep_horizon_s)?;
        ensure_nonempty("axial_height_factors", &self.axial_height_factors)?;
        for &f in &self.axial_height_factors {
            // beyond 1e4 radii the finite-difference step is lost in the height
            ensure_range("axial_height_factors", f, 1e-3, 1e4)?;
        }
        ensure_range(
            "axial_radius_tolerance",
            self.axial_radius_tolerance,
            1e-12,
            0.5,
        )?;
        ensure_range(
            "axial_cone_tolerance_deg",
            self.axial_cone_tolerance_deg,
            1e-9,
            10.0,
        )?;
        ensure_nonempty(
            "axial_chase_radius_factors",
            &self.axial_chase_radius_factors,
        )?;
        for &f in &self.axial_chase_radius_factors {
            ensure_range("axial_chase_radius_factors", f, 0.01, 100.0)?;
        }
        ensure_positive("section_half_width_m", self.section_half_width_m)?;
        ensure_count("section_pixels", self.section_pixels, 8, 4_096)?;
        Ok(())
    }
}
