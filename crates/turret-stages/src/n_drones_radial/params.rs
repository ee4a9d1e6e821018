//! Params of `pipelines/n-drones-radial.toml` and the rules they must satisfy.

use std::f64::consts::PI;

use turret_pipeline::prelude::*;
use turret_theory::n_drones::TieRule;

/// The greedy turret's tie rule, as written in the TOML.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TieRuleName {
    KeepDirection,
    PreferCcw,
    PreferCw,
}

impl TieRuleName {
    pub const ALL: [TieRuleName; 3] = [
        TieRuleName::KeepDirection,
        TieRuleName::PreferCcw,
        TieRuleName::PreferCw,
    ];
    /// The TOML spelling.
    pub fn name(self) -> &'static str {
        match self {
            TieRuleName::KeepDirection => "keep-direction",
            TieRuleName::PreferCcw => "prefer-ccw",
            TieRuleName::PreferCw => "prefer-cw",
        }
    }
    pub fn rule(self) -> TieRule {
        match self {
            TieRuleName::KeepDirection => TieRule::KeepDirection,
            TieRuleName::PreferCcw => TieRule::PreferCcw,
            TieRuleName::PreferCw => TieRule::PreferCw,
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Monte Carlo over n = 1..=mc_n_max.
    pub mc_n_max: usize,
    /// Random placements per n.
    pub mc_trials: usize,
    /// Confidence level of the (optimal, greedy) ellipses.
    pub confidence_level: f64,
    /// Fig. 3 coverage band: |coverage - confidence_level| within this many
    /// binomial standard errors.
    pub ellipse_coverage_sigmas: f64,
    /// A covariance whose smaller eigenvalue is at most this fraction of the
    /// larger has rank 1 (the trials lie on a line): its region is a 1-dof
    /// segment and the Fig. 3 check does not judge it.
    pub ellipse_rank_tolerance: f64,
    /// Spacings are run for n = 1..=spacing_n_max.
    pub spacing_n_max: usize,
    /// eq. (8)'s offset.
    pub epsilon: f64,
    pub greedy_tie_rule: TieRuleName,
    /// Distances this close count as a tie for the greedy turret.
    pub tie_tolerance: f64,
    /// Best-spacing LP for n = 1..=lp_n_max.
    pub lp_n_max: usize,
    pub lp_face_slack: f64,
    pub lp_unique_width: f64,
    pub lp_angle_match: f64,
    /// n values animated in the recording.
    pub record_n: Vec<usize>,
    pub record_frames_per_rad: f64,
}

impl Validate for Params {
    fn validate(&self) -> Result<(), Invalid> {
        ensure_count("mc_n_max", self.mc_n_max, 1, 1_000)?;
        ensure_count("mc_trials", self.mc_trials, 2, 1_000_000)?;
        // Every trial of every n is kept for the Fig. 3 ellipses.
        if self.mc_n_max * self.mc_trials > 50_000_000 {
            return Err(Invalid::new(
                "mc_trials",
                format!(
                    "mc_n_max * mc_trials must be at most 50000000 (every trial is kept in memory), got {} * {}",
                    self.mc_n_max, self.mc_trials
                ),
            ));
        }
        ensure_len("record_n", &self.record_n, 100)?;
        ensure_range(
            "record_frames_per_rad",
            self.record_frames_per_rad,
            1e-3,
            10_000.0,
        )?;
        ensure_positive("confidence_level", self.confidence_level)?;
        if self.confidence_level >= 1.0 {
            return Err(Invalid::new(
                "confidence_level",
                format!("must lie in (0, 1), got {}", self.confidence_level),
            ));
        }
        ensure_range(
            "ellipse_coverage_sigmas",
            self.ellipse_coverage_sigmas,
            0.5,
            10.0,
        )?;
        // Above 1e-3 a genuine (if thin) spread of two turrets would count as a line.
        ensure_range(
            "ellipse_rank_tolerance",
            self.ellipse_rank_tolerance,
            0.0,
            1e-3,
        )?;
        ensure_at_least("spacing_n_max", self.spacing_n_max, 1)?;
        if self.spacing_n_max > 40 {
            return Err(Invalid::new(
                "spacing_n_max",
                "must be at most 40 (eq. 8's smallest gap 2^(1-n) pi must stay far above rounding)",
            ));
        }
        ensure_positive("epsilon", self.epsilon)?;
        let eps_max = PI * 0.5_f64.powi(self.spacing_n_max as i32);
        if self.epsilon >= eps_max {
            return Err(Invalid::new(
                "epsilon",
                format!(
                    "must be below 2^-spacing_n_max pi = {eps_max:e} so eq. (8) keeps its drones in order, got {}",
                    self.epsilon
                ),
            ));
        }
        ensure_nonnegative("tie_tolerance", self.tie_tolerance)?;
        if self.tie_tolerance >= self.epsilon {
            return Err(Invalid::new(
                "tie_tolerance",
                "must be below epsilon (epsilon is what breaks eq. (8)'s first tie)",
            ));
        }
        ensure_at_least("lp_n_max", self.lp_n_max, 1)?;
        if self.lp_n_max > 40 {
            return Err(Invalid::new("lp_n_max", "must be at most 40"));
        }
        ensure_positive("lp_face_slack", self.lp_face_slack)?;
        ensure_positive("lp_unique_width", self.lp_unique_width)?;
        ensure_positive("lp_angle_match", self.lp_angle_match)?;
        for &n in &self.record_n {
            if n == 0 || n > self.spacing_n_max.min(self.lp_n_max) {
                return Err(Invalid::new(
                    "record_n",
                    format!("entries must lie in 1..=min(spacing_n_max, lp_n_max), got {n}"),
                ));
            }
        }
        Ok(())
    }
}
