//! Params of `pipelines/two-drones.toml`, the rules they must satisfy, and
//! their mapping onto the strategy readings of `turret_theory::two_drones`.

use std::f64::consts::{FRAC_PI_2, PI};

use turret_pipeline::prelude::*;
use turret_theory::two_drones::{
    engagement::FirstTarget, escape::SurvivorTest, optimiser::Reaction, strategies::Readings,
};

/// The turret's rule for its first turn (see paper/two-drones.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FirstTargetParam {
    Nearest,
    Drone1,
    BestResponse,
}

impl FirstTargetParam {
    /// The TOML spelling.
    pub fn name(self) -> &'static str {
        match self {
            FirstTargetParam::Nearest => "nearest",
            FirstTargetParam::Drone1 => "drone1",
            FirstTargetParam::BestResponse => "best-response",
        }
    }
    fn rule(self) -> FirstTarget {
        match self {
            FirstTargetParam::Nearest => FirstTarget::Nearest,
            FirstTargetParam::Drone1 => FirstTarget::Drone1,
            FirstTargetParam::BestResponse => FirstTarget::BestResponse,
        }
    }
}

/// The test for the survivor of the first kill.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SurvivorParam {
    Involute,
    InvoluteOneWay,
}

/// Whether the general optimiser's drones pick their legs after the first turn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ReactionParam {
    Fixed,
    SeeTurn,
}

/// Parameters of `pipelines/two-drones.toml` (see the comments there).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    pub v: f64,
    pub first_target: FirstTargetParam,
    pub survivor: SurvivorParam,
    pub general_reaction: ReactionParam,
    /// Upper end of the bracket for r, in units of v.
    pub r_hi: f64,
    /// Drone 2 headings on the free-leg search's grid over [-pi/2, pi/2].
    pub free_leg_headings: usize,
    /// alpha1 grid step on [0, pi].
    pub alpha_step: f64,
    /// Extra `[from, to, step]` alpha1 samples.
    pub refine: Vec<[f64; 3]>,
    /// General optimiser on every k-th grid point.
    pub general_every: usize,
    /// alpha1 of the replayed engagements (Fig. 5 bottom).
    pub path_alphas: Vec<f64>,
    pub replay_dt: f64,
    pub replay_rel: f64,
    pub record_every: usize,
    /// The strategy each Fig. 5 panel shows, one per `path_alphas` entry:
    /// "radial", "tangent", "hybrid" or "transition" (the paper's labels).
    pub panel_families: Vec<String>,
    /// The other first-target rules whose claims are computed as readings.
    pub reading_first_targets: Vec<FirstTargetParam>,
    /// alpha1 at which drone 2's start bearing is scanned (radial and
    /// literal tangent families) against the paper's placement.
    pub placement_alphas: Vec<f64>,
    /// Start bearings on the scan grid over (-pi, pi].
    pub placement_scan_points: usize,
    /// Drone 2 starts this many times as far out as drone 1 (each > 1); the
    /// general optimiser is rerun at every `path_alphas` entry.
    pub further_factors: Vec<f64>,
    /// Drone 1's heading (rad, CCW from the initial aim) that Sec. II-C
    /// prints for the transition maximum: the stage evaluates the plan with
    /// drone 1 held at it (drone 2 re-optimised) to show what it costs. An
    /// input to evaluate, not a target.
    pub printed_transition_heading: f64,
    /// alpha1 of the brute-force grid over both transition headings.
    pub transition_check_alphas: Vec<f64>,
    /// Offsets per heading on that grid, over (-pi, pi].
    pub transition_check_headings: usize,
    /// alpha1 (below the hybrid limit) at which the hybrid is replayed at
    /// its r_max to see where drone 2 is when drone 1 dies.
    pub behind_alphas: Vec<f64>,
}

impl Validate for Params {
    fn validate(&self) -> Result<(), Invalid> {
        ensure_positive("v", self.v)?;
        ensure_positive("r_hi", self.r_hi)?;
        if self.r_hi <= 2.0 {
            return Err(Invalid::new(
                "r_hi",
                format!("must exceed 2 (in units of v), got {}", self.r_hi),
            ));
        }
        ensure_count("free_leg_headings", self.free_leg_headings, 8, 100_000)?;
        ensure_range("alpha_step", self.alpha_step, 1e-6, PI)?;
        for (i, w) in self.refine.iter().enumerate() {
            ensure_range(&format!("refine[{i}][0]"), w[0], 0.0, PI)?;
            ensure_range(&format!("refine[{i}][1]"), w[1], w[0], PI)?;
            ensure_range(&format!("refine[{i}][2]"), w[2], 1e-6, PI)?;
        }
        ensure_count("general_every", self.general_every, 1, 1_000_000)?;
        ensure_nonempty("path_alphas", &self.path_alphas)?;
        for (i, a) in self.path_alphas.iter().enumerate() {
            ensure_range(&format!("path_alphas[{i}]"), *a, -PI, PI)?;
        }
        ensure_range("replay_dt", self.replay_dt, 1e-6, 0.01)?;
        ensure_range("replay_rel", self.replay_rel, 1e-5, 0.1)?;
        ensure_count("record_every", self.record_every, 1, 1_000_000)?;
        if self.panel_families.len() != self.path_alphas.len() {
            return Err(Invalid::new(
                "panel_families",
                format!(
                    "must name one strategy per path_alphas entry ({}), got {}",
                    self.path_alphas.len(),
                    self.panel_families.len()
                ),
            ));
        }
        for (i, f) in self.panel_families.iter().enumerate() {
            if !["radial", "tangent", "hybrid", "transition"].contains(&f.as_str()) {
                return Err(Invalid::new(
                    format!("panel_families[{i}]"),
                    format!("must be radial, tangent, hybrid or transition, got `{f}`"),
                ));
            }
        }
        for (i, t) in self.reading_first_targets.iter().enumerate() {
            if *t == self.first_target || self.reading_first_targets[..i].contains(t) {
                return Err(Invalid::new(
                    format!("reading_first_targets[{i}]"),
                    format!(
                        "`{}` repeats first_target or an earlier entry: list each other rule once",
                        t.name()
                    ),
                ));
            }
        }
        ensure_range(
            "printed_transition_heading",
            self.printed_transition_heading,
            -PI,
            PI,
        )?;
        self.validate_drone2_checks()?;
        self.validate_structure_checks()
    }
}

impl Params {
    fn validate_drone2_checks(&self) -> Result<(), Invalid> {
        ensure_nonempty("placement_alphas", &self.placement_alphas)?;
        ensure_len("placement_alphas", &self.placement_alphas, 1000)?;
        for (i, a) in self.placement_alphas.iter().enumerate() {
            // alpha1 = 0 puts drone 1 on the aim ray (it dies at once).
            ensure_range(&format!("placement_alphas[{i}]"), *a, 1e-6, PI)?;
        }
        ensure_count(
            "placement_scan_points",
            self.placement_scan_points,
            8,
            100_000,
        )?;
        ensure_nonempty("further_factors", &self.further_factors)?;
        ensure_len("further_factors", &self.further_factors, 100)?;
        for (i, k) in self.further_factors.iter().enumerate() {
            let field = format!("further_factors[{i}]");
            ensure_range(&field, *k, 1.0, 10.0)?;
            if *k <= 1.0 {
                return Err(Invalid::new(
                    field,
                    "must exceed 1 (k = 1, the same radius, is the baseline it is compared with)",
                ));
            }
        }
        Ok(())
    }

    fn validate_structure_checks(&self) -> Result<(), Invalid> {
        ensure_nonempty("transition_check_alphas", &self.transition_check_alphas)?;
        ensure_len(
            "transition_check_alphas",
            &self.transition_check_alphas,
            100,
        )?;
        for (i, a) in self.transition_check_alphas.iter().enumerate() {
            ensure_range(&format!("transition_check_alphas[{i}]"), *a, 1e-6, PI)?;
        }
        ensure_count(
            "transition_check_headings",
            self.transition_check_headings,
            4,
            1000,
        )?;
        ensure_nonempty("behind_alphas", &self.behind_alphas)?;
        ensure_len("behind_alphas", &self.behind_alphas, 1000)?;
        for (i, a) in self.behind_alphas.iter().enumerate() {
            // The hybrid's drone 1 dies at once on the aim ray (alpha1 = 0);
            // past pi/2 there is no hybrid plan.
            ensure_range(&format!("behind_alphas[{i}]"), *a, 1e-6, FRAC_PI_2)?;
        }
        Ok(())
    }

    /// The strategy readings with another first-target rule.
    pub fn readings_with(&self, first_target: FirstTargetParam) -> Readings {
        Readings {
            first_target: first_target.rule(),
            ..self.readings()
        }
    }
    pub fn readings(&self) -> Readings {
        Readings {
            v: self.v,
            first_target: self.first_target.rule(),
            survivor: match self.survivor {
                SurvivorParam::Involute => SurvivorTest::Involute,
                SurvivorParam::InvoluteOneWay => SurvivorTest::InvoluteOneWay,
            },
            r_hi: self.r_hi * self.v,
            free_leg_headings: self.free_leg_headings,
        }
    }
    pub fn reaction(&self) -> Reaction {
        match self.general_reaction {
            ReactionParam::Fixed => Reaction::Fixed,
            ReactionParam::SeeTurn => Reaction::SeeTurn,
        }
    }
}
