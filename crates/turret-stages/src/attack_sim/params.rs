//! The stage's TOML params and their mapping onto [`turret_sim::SimConfig`].

use turret_sim::config::{
    DroneConfig, EngagementConfig, FormationConfig, IndirectConfig, RepulsionConfig, SearchConfig,
    TurretConfig,
};
use turret_sim::turret::{KillRule, TargetRule};
use turret_sim::{Formation, SimConfig};

use turret_pipeline::prelude::*;

/// A formation, as the TOML names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FormationName {
    Plane,
    HalfCylinder,
    Cylinder,
}

impl FormationName {
    pub fn formation(self) -> Formation {
        match self {
            FormationName::Plane => Formation::Plane,
            FormationName::HalfCylinder => Formation::HalfCylinder,
            FormationName::Cylinder => Formation::Cylinder,
        }
    }
}

/// When the turret's shot kills, as the TOML names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum KillRuleName {
    /// The aim line within `kill_tolerance_deg` of the drone's direction.
    Angular,
    /// The drone within `miss_radius_m` of the aim line.
    MissDistance,
}

/// How the turret picks its next target, as the TOML names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TargetRuleName {
    PanTiltTime,
    Geodesic,
    Range,
    /// Highest elevation first, ties by pan-tilt time (Sec. III-D's counter).
    HighLatitude,
}

impl TargetRuleName {
    pub fn rule(self) -> TargetRule {
        match self {
            TargetRuleName::PanTiltTime => TargetRule::PanTiltTime,
            TargetRuleName::Geodesic => TargetRule::Geodesic,
            TargetRuleName::Range => TargetRule::Range,
            TargetRuleName::HighLatitude => TargetRule::HighLatitude,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    pub formations: Vec<FormationName>,
    pub xis: Vec<f64>,
    pub n_drones: usize,
    pub rows: usize,
    pub height_ratio: f64,
    pub plane_half_angle_deg: f64,
    pub jitter_m: f64,
    pub mass_kg: f64,
    pub thrust_to_weight: f64,
    pub max_tilt_deg: f64,
    pub max_tilt_rate_deg_s: f64,
    pub max_yaw_rate_deg_s: f64,
    pub top_speed_m_s: f64,
    pub drag_linear_share: f64,
    pub separation_radius_m: f64,
    pub separation_weight: f64,
    pub pan_rate_deg_s: f64,
    pub tilt_rate_deg_s: f64,
    /// Empty for none (elevation in [-90, 90]), else [min, max] elevation in
    /// degrees; a maximum above 90 lets the barrel swing over the top.
    pub tilt_limits_deg: Vec<f64>,
    /// Empty for rate limits only (the paper's turret), else the [pan, tilt]
    /// slew acceleration limit in deg/s^2. Absent from the TOMLs that keep
    /// the paper's turret, so their params (and outputs) stay as they were.
    #[serde(default)]
    pub slew_acceleration_deg_s2: Vec<f64>,
    pub kill_rule: KillRuleName,
    pub kill_tolerance_deg: f64,
    pub miss_radius_m: f64,
    pub target_rule: TargetRuleName,
    pub retarget_every_step: bool,
    pub repulsion_cone_deg: f64,
    pub full_effort: bool,
    pub k1_m: f64,
    pub k2_m: f64,
    pub entry_fraction: f64,
    pub dive_height_m: f64,
    pub horizontal_unit_offset: bool,
    pub dt_s: f64,
    pub hit_radius_m: f64,
    pub horizon_min_s: f64,
    pub horizon_transits: f64,
    pub d_start_m: f64,
    pub step_start_m: f64,
    pub step_min_m: f64,
    pub d_min_m: f64,
    pub d_max_m: f64,
    pub max_trials: usize,
    pub record_xi: f64,
    pub record_stride: usize,
    /// A second sweep with this repulsion cone (the text's pi/4), as a table
    /// only; 0 turns it off.
    pub alt_repulsion_cone_deg: f64,
    pub claim_flat_xi: Vec<f64>,
    pub claim_flat_max_spread: f64,
    pub claim_low_xi: Vec<f64>,
    pub claim_high_xi: Vec<f64>,
    pub claim_hurt_max_ratio: f64,
    pub claim_beats_xi_below: f64,
    pub claim_gain_xi: Vec<f64>,
    pub claim_gain_min_ratio: f64,
    /// The "small xi" of the direct cylinder's initial benefit.
    pub claim_small_xi: Vec<f64>,
    /// A difference of max start distances counts (a benefit, a harm) only
    /// beyond this share of the curve's d(0).
    pub claim_material_share: f64,
    /// Spacing of the scan up from `d_min_m` that finds each cell's first
    /// failing start distance (then refined by halving down to the search's
    /// resolution), m.
    pub first_failure_scan_m: f64,
    /// The xis whose success is simulated on a grid of start distances
    /// (the discontinuity count); each must be one of `xis`.
    pub discontinuity_xis: Vec<f64>,
    /// Spacing of that grid, m.
    pub discontinuity_step_m: f64,
    /// The grid runs from `d_min_m` to this multiple of the cell's search max.
    pub discontinuity_extent: f64,
    /// `[n, rows]` formation sizes of the survivability-against-n searches
    /// (the Conclusions' O(sqrt n)); empty skips them. The family's other
    /// stages do not run them.
    pub scaling_drones: Vec<[usize; 2]>,
    /// The repulsion weight of those searches.
    pub scaling_xi: f64,
    /// The largest ln(max distance)-on-ln(n) slope the claim allows.
    pub claim_scaling_max_slope: f64,
    /// How far the plane's harm from high repulsion must exceed every other
    /// formation's for "the plane suffers the most" (a share of d).
    pub claim_rank_margin: f64,
    /// The least mean change of the turret's path (a share) that counts as
    /// "a difference in path".
    pub claim_path_min_change: f64,
    /// Least difference of success shares, engagements with a drone in the
    /// safety region above the turret minus those without (Sec. III-D).
    pub claim_entry_min_difference: f64,
    /// Fewer engagements than this in either group leave that claim unresolved.
    pub claim_entry_min_count: usize,
    /// The least mean relative change of the live drones' angular spread
    /// (or of their largest empty gap) that counts as "repulsion spreads
    /// the drones".
    pub claim_spread_min_change: f64,
}

/// Bound on the discontinuity grid's size per cell (a typo in the step
/// must not start a million engagements).
const MAX_GRID_POINTS: f64 = 100_000.0;

fn ensure_interval(field: &str, xs: &[f64]) -> Result<(), Invalid> {
    if xs.len() != 2 || !(xs[0].is_finite() && xs[1].is_finite() && xs[0] <= xs[1]) {
        return Err(Invalid::new(field, "must be [lo, hi] with finite lo <= hi"));
    }
    Ok(())
}

impl Validate for Params {
    fn validate(&self) -> Result<(), Invalid> {
        ensure_nonempty("formations", &self.formations)?;
        ensure_nonempty("xis", &self.xis)?;
        ensure_len("xis", &self.xis, 1000)?;
        for &xi in &self.xis {
            ensure_range("xis", xi, 0.0, 1.0)?;
        }
        if !self.xis.windows(2).all(|w| w[0] < w[1]) {
            return Err(Invalid::new("xis", "must be strictly increasing"));
        }
        ensure_count("n_drones", self.n_drones, 1, 1_000)?;
        ensure_count("rows", self.rows, 1, 1_000)?;
        if self.rows > self.n_drones {
            return Err(Invalid::new("rows", "must not exceed n_drones"));
        }
        ensure_positive("height_ratio", self.height_ratio)?;
        ensure_range("plane_half_angle_deg", self.plane_half_angle_deg, 1.0, 80.0)?;
        ensure_nonnegative("jitter_m", self.jitter_m)?;
        ensure_positive("mass_kg", self.mass_kg)?;
        ensure_range("thrust_to_weight", self.thrust_to_weight, 1.0001, 100.0)?;
        ensure_range("max_tilt_deg", self.max_tilt_deg, 1.0, 89.0)?;
        // The level attitude must be able to hold the weight at full tilt.
        if self.thrust_to_weight * self.max_tilt_deg.to_radians().cos() < 1.0 {
            return Err(Invalid::new(
                "max_tilt_deg",
                "thrust_to_weight * cos(max_tilt) must be >= 1 (hold height at full tilt)",
            ));
        }
        ensure_positive("max_tilt_rate_deg_s", self.max_tilt_rate_deg_s)?;
        ensure_positive("max_yaw_rate_deg_s", self.max_yaw_rate_deg_s)?;
        ensure_positive("top_speed_m_s", self.top_speed_m_s)?;
        ensure_range("drag_linear_share", self.drag_linear_share, 0.0, 1.0)?;
        ensure_positive("separation_radius_m", self.separation_radius_m)?;
        ensure_nonnegative("separation_weight", self.separation_weight)?;
        ensure_positive("pan_rate_deg_s", self.pan_rate_deg_s)?;
        ensure_positive("tilt_rate_deg_s", self.tilt_rate_deg_s)?;
        if !self.tilt_limits_deg.is_empty() {
            ensure_interval("tilt_limits_deg", &self.tilt_limits_deg)?;
            ensure_range("tilt_limits_deg", self.tilt_limits_deg[0], -90.0, 90.0)?;
            // Up to 180: past 90 the barrel swings over the zenith.
            ensure_range("tilt_limits_deg", self.tilt_limits_deg[1], -90.0, 180.0)?;
        }
        if !self.slew_acceleration_deg_s2.is_empty() {
            if self.slew_acceleration_deg_s2.len() != 2 {
                return Err(Invalid::new(
                    "slew_acceleration_deg_s2",
                    "must be [] (none) or [pan, tilt]",
                ));
            }
            for &a in &self.slew_acceleration_deg_s2 {
                ensure_range("slew_acceleration_deg_s2", a, 1.0, 1e7)?;
            }
        }
        ensure_range("kill_tolerance_deg", self.kill_tolerance_deg, 1e-6, 45.0)?;
        ensure_positive("miss_radius_m", self.miss_radius_m)?;
        ensure_range("repulsion_cone_deg", self.repulsion_cone_deg, 0.1, 180.0)?;
        if self.alt_repulsion_cone_deg != 0.0 {
            ensure_range(
                "alt_repulsion_cone_deg",
                self.alt_repulsion_cone_deg,
                0.1,
                180.0,
            )?;
        }
        ensure_nonnegative("k1_m", self.k1_m)?;
        ensure_nonnegative("k2_m", self.k2_m)?;
        ensure_positive("entry_fraction", self.entry_fraction)?;
        ensure_finite("dive_height_m", self.dive_height_m)?;
        ensure_range("dt_s", self.dt_s, 1e-4, 0.1)?;
        ensure_positive("hit_radius_m", self.hit_radius_m)?;
        ensure_positive("horizon_min_s", self.horizon_min_s)?;
        ensure_nonnegative("horizon_transits", self.horizon_transits)?;
        ensure_positive("d_min_m", self.d_min_m)?;
        ensure_positive("d_max_m", self.d_max_m)?;
        if self.d_max_m <= self.d_min_m {
            return Err(Invalid::new("d_max_m", "must exceed d_min_m"));
        }
        ensure_range("d_start_m", self.d_start_m, self.d_min_m, self.d_max_m)?;
        ensure_positive("step_start_m", self.step_start_m)?;
        ensure_positive("step_min_m", self.step_min_m)?;
        ensure_count("max_trials", self.max_trials, 1, 10_000)?;
        if !self.xis.iter().any(|&x| (x - self.record_xi).abs() < 1e-9) {
            return Err(Invalid::new("record_xi", "must be one of xis"));
        }
        ensure_count("record_stride", self.record_stride, 1, 1_000_000)?;
        for (field, xs) in [
            ("claim_flat_xi", &self.claim_flat_xi),
            ("claim_low_xi", &self.claim_low_xi),
            ("claim_high_xi", &self.claim_high_xi),
            ("claim_gain_xi", &self.claim_gain_xi),
            ("claim_small_xi", &self.claim_small_xi),
        ] {
            ensure_interval(field, xs)?;
            if !self
                .xis
                .iter()
                .any(|&x| x >= xs[0] - 1e-9 && x <= xs[1] + 1e-9)
            {
                return Err(Invalid::new(field, "must contain at least one of xis"));
            }
        }
        ensure_positive("claim_flat_max_spread", self.claim_flat_max_spread)?;
        ensure_positive("claim_hurt_max_ratio", self.claim_hurt_max_ratio)?;
        ensure_range("claim_beats_xi_below", self.claim_beats_xi_below, 0.0, 1.0)?;
        ensure_positive("claim_gain_min_ratio", self.claim_gain_min_ratio)?;
        ensure_range("claim_material_share", self.claim_material_share, 1e-6, 1.0)?;
        ensure_positive("first_failure_scan_m", self.first_failure_scan_m)?;
        if (self.d_max_m - self.d_min_m) / self.first_failure_scan_m > MAX_GRID_POINTS {
            return Err(Invalid::new(
                "first_failure_scan_m",
                format!(
                    "too fine: more than {MAX_GRID_POINTS} scan distances from d_min_m to d_max_m"
                ),
            ));
        }
        ensure_range("claim_rank_margin", self.claim_rank_margin, 0.0, 1.0)?;
        ensure_range(
            "claim_path_min_change",
            self.claim_path_min_change,
            0.0,
            1.0,
        )?;
        ensure_range(
            "claim_entry_min_difference",
            self.claim_entry_min_difference,
            0.0,
            1.0,
        )?;
        ensure_range(
            "claim_spread_min_change",
            self.claim_spread_min_change,
            0.0,
            1.0,
        )?;
        ensure_count(
            "claim_entry_min_count",
            self.claim_entry_min_count,
            1,
            1_000_000,
        )?;
        self.validate_discontinuity_grid()?;
        self.validate_scaling()?;
        if !self.xis.contains(&0.0) {
            return Err(Invalid::new(
                "xis",
                "must contain 0 (the gain claim compares against xi = 0)",
            ));
        }
        if let Some(missing) = Formation::ALL
            .iter()
            .find(|f| !self.formation_list().contains(f))
        {
            return Err(Invalid::new(
                "formations",
                format!("the claims need {:?}", missing.name()),
            ));
        }
        Ok(())
    }
}

impl Params {
    /// The discontinuity grid: xis from the sweep, a positive step, and at
    /// most `MAX_GRID_POINTS` distances per cell even at `d_max_m`.
    fn validate_discontinuity_grid(&self) -> Result<(), Invalid> {
        ensure_nonempty("discontinuity_xis", &self.discontinuity_xis)?;
        ensure_len("discontinuity_xis", &self.discontinuity_xis, 1000)?;
        if let Some(bad) = self
            .discontinuity_xis
            .iter()
            .find(|&&x| !self.xis.iter().any(|&y| (x - y).abs() < 1e-9))
        {
            return Err(Invalid::new(
                "discontinuity_xis",
                format!(
                    "{bad} is not one of xis (the grid's extent comes from that cell's search)"
                ),
            ));
        }
        ensure_range("discontinuity_extent", self.discontinuity_extent, 1.0, 10.0)?;
        ensure_positive("discontinuity_step_m", self.discontinuity_step_m)?;
        let points =
            (self.discontinuity_extent * self.d_max_m - self.d_min_m) / self.discontinuity_step_m;
        if points > MAX_GRID_POINTS {
            return Err(Invalid::new(
                "discontinuity_step_m",
                format!(
                    "too fine: up to {points:.0} grid distances per cell (discontinuity_extent x d_max_m / step), at most {MAX_GRID_POINTS}"
                ),
            ));
        }
        Ok(())
    }

    /// The scaling sizes: none, or at least three (a slope needs a spread)
    /// with n strictly increasing and 1 <= rows <= n.
    fn validate_scaling(&self) -> Result<(), Invalid> {
        if self.scaling_drones.is_empty() {
            return Ok(());
        }
        if self.scaling_drones.len() < 3 {
            return Err(Invalid::new(
                "scaling_drones",
                "must be empty or list at least 3 [n, rows] sizes",
            ));
        }
        ensure_len("scaling_drones", &self.scaling_drones, 50)?;
        for &[n, rows] in &self.scaling_drones {
            ensure_count("scaling_drones", n, 1, 1_000)?;
            if rows == 0 || rows > n {
                return Err(Invalid::new(
                    "scaling_drones",
                    format!("[{n}, {rows}]: rows must be 1..=n"),
                ));
            }
        }
        if !self.scaling_drones.windows(2).all(|w| w[0][0] < w[1][0]) {
            return Err(Invalid::new(
                "scaling_drones",
                "n must be strictly increasing",
            ));
        }
        ensure_range("scaling_xi", self.scaling_xi, 0.0, 1.0)?;
        ensure_range(
            "claim_scaling_max_slope",
            self.claim_scaling_max_slope,
            1e-6,
            10.0,
        )
    }

    pub fn formation_list(&self) -> Vec<Formation> {
        self.formations.iter().map(|f| f.formation()).collect()
    }

    /// The simulator config (degrees to radians; enums from their names).
    /// The search's resolution: its last step, `step_start_m` halved until
    /// the next halving would go below `step_min_m` (a max start distance
    /// lies within one such step of the edge it brackets).
    pub fn search_resolution(&self) -> f64 {
        let mut step = self.step_start_m;
        while step * 0.5 >= self.step_min_m {
            step *= 0.5;
        }
        step
    }

    pub fn sim_config(&self, seed: u64) -> SimConfig {
        let kill_rule = match self.kill_rule {
            KillRuleName::MissDistance => KillRule::MissDistance {
                radius: self.miss_radius_m,
            },
            KillRuleName::Angular => KillRule::Angular {
                tolerance: self.kill_tolerance_deg.to_radians(),
            },
        };
        let target_rule = self.target_rule.rule();
        SimConfig {
            drone: DroneConfig {
                mass: self.mass_kg,
                thrust_to_weight: self.thrust_to_weight,
                max_tilt: self.max_tilt_deg.to_radians(),
                max_tilt_rate: self.max_tilt_rate_deg_s.to_radians(),
                max_yaw_rate: self.max_yaw_rate_deg_s.to_radians(),
                top_speed: self.top_speed_m_s,
                drag_linear_share: self.drag_linear_share,
                separation_radius: self.separation_radius_m,
                separation_weight: self.separation_weight,
            },
            turret: TurretConfig {
                pan_rate: self.pan_rate_deg_s.to_radians(),
                tilt_rate: self.tilt_rate_deg_s.to_radians(),
                tilt_limits: (self.tilt_limits_deg.len() == 2).then(|| {
                    (
                        self.tilt_limits_deg[0].to_radians(),
                        self.tilt_limits_deg[1].to_radians(),
                    )
                }),
                initial_pan: 0.0,
                initial_tilt: 0.0,
                kill_rule,
                target_rule,
                slew_acceleration: (self.slew_acceleration_deg_s2.len() == 2).then(|| {
                    (
                        self.slew_acceleration_deg_s2[0].to_radians(),
                        self.slew_acceleration_deg_s2[1].to_radians(),
                    )
                }),
                retarget_every_step: self.retarget_every_step,
            },
            repulsion: RepulsionConfig {
                cone: self.repulsion_cone_deg.to_radians(),
                full_effort: self.full_effort,
            },
            indirect: IndirectConfig {
                k1: self.k1_m,
                k2: self.k2_m,
                entry_fraction: self.entry_fraction,
                dive_height: self.dive_height_m,
                horizontal_unit_offset: self.horizontal_unit_offset,
            },
            formation: FormationConfig {
                n: self.n_drones,
                rows: self.rows,
                height_ratio: self.height_ratio,
                plane_half_angle: self.plane_half_angle_deg.to_radians(),
                jitter: self.jitter_m,
                seed,
            },
            engagement: EngagementConfig {
                dt: self.dt_s,
                hit_radius: self.hit_radius_m,
                horizon_min: self.horizon_min_s,
                horizon_transits: self.horizon_transits,
            },
            search: SearchConfig {
                d_start: self.d_start_m,
                step_start: self.step_start_m,
                step_min: self.step_min_m,
                d_min: self.d_min_m,
                d_max: self.d_max_m,
                max_trials: self.max_trials,
            },
        }
    }
}
