//! Stage `n-drones-radial` (paper Sec. II-B, Figs. 3-4): n drones flying
//! radially at the turret are fixed bearings on its circle of directions.
//! Compares the greedy and the optimal turret on uniform random placements
//! (Monte Carlo with 95% ellipses), runs both turrets on the paper's
//! greedy-exploit and doubling spacings against the printed length formulas,
//! and finds the drones' best spacing independently with an LP. The math is in
//! `turret_theory::n_drones`; this file is parameters, tables and claims.

mod analysis;
mod figures;
mod recording;

use turret_pipeline::prelude::*;
use analysis::{LpRow, SpacingRow, Summary, Trial};
use std::f64::consts::{PI, TAU};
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
        ensure_at_least("mc_n_max", self.mc_n_max, 1)?;
        ensure_at_least("mc_trials", self.mc_trials, 2)?;
        ensure_positive("confidence_level", self.confidence_level)?;
        if self.confidence_level >= 1.0 {
            return Err(Invalid::new(
                "confidence_level",
                format!("must lie in (0, 1), got {}", self.confidence_level),
            ));
        }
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
        ensure_positive("record_frames_per_rad", self.record_frames_per_rad)?;
        Ok(())
    }
}

#[derive(Default)]
pub struct NDronesRadial;

impl Stage for NDronesRadial {
    type Params = Params;
    const NAME: &'static str = "n-drones-radial";
    const TITLE: &'static str =
        "n radial drones on a circle: greedy vs optimal turret, spacings, best spacing by LP";

    fn run(&self, p: &Params, ctx: &mut StageContext) -> anyhow::Result<()> {
        let trials = analysis::monte_carlo(p, ctx);
        let summary = analysis::summarise(p, &trials);
        let lp = analysis::lp_spacings(p)?;
        let spacings = analysis::spacing_runs(p, &lp);
        write_tables(ctx, &trials, &summary, &spacings, &lp)?;
        report_claims(p, ctx, &trials, &spacings, &lp);
        figures::draw(ctx, &trials, &summary, &spacings, &lp)?;
        recording::record(p, ctx, &trials, &summary, &lp)?;
        Ok(())
    }
}

fn write_tables(
    ctx: &mut StageContext,
    trials: &[Trial],
    summary: &[Summary],
    spacings: &[SpacingRow],
    lp: &[LpRow],
) -> anyhow::Result<()> {
    ctx.write_table("trials", &mut analysis::trials_table(trials)?)?;
    ctx.write_table("summary", &mut analysis::summary_table(summary)?)?;
    ctx.write_table("spacings", &mut analysis::spacings_table(spacings)?)?;
    ctx.write_table("lp_spacing", &mut analysis::lp_table(lp)?)?;
    Ok(())
}

/// The smallest power of ten at or above `x` (for x > 0).
fn decade_bound(x: f64) -> f64 {
    if x > 0.0 {
        10f64.powf(x.log10().ceil())
    } else {
        0.0
    }
}

/// Largest |formula - run| over the rows of one spacing and (optionally) turret.
fn max_error(rows: &[SpacingRow], spacing: &str, turret: Option<&str>) -> f64 {
    rows.iter()
        .filter(|r| r.spacing == spacing && turret.is_none_or(|t| r.turret == t))
        .map(|r| (r.formula_length - r.simulated_length).abs())
        .fold(0.0, f64::max)
}

fn report_claims(
    p: &Params,
    ctx: &mut StageContext,
    trials: &[Trial],
    spacings: &[SpacingRow],
    lp: &[LpRow],
) {
    ctx.report(
        "greedy-exploit-greedy-length",
        Reproduced::Value(max_error(spacings, "greedy-exploit", Some("greedy"))),
    );
    ctx.report(
        "greedy-exploit-optimal-length",
        Reproduced::Value(max_error(spacings, "greedy-exploit", Some("optimal"))),
    );
    ctx.report(
        "doubling-length",
        Reproduced::Value(max_error(spacings, "doubling", None)),
    );

    let max_opt = trials.iter().map(|t| t.optimal).fold(0.0, f64::max);
    let max_greedy = trials.iter().map(|t| t.greedy).fold(0.0, f64::max);
    let worst = spacings
        .iter()
        .max_by(|a, b| a.simulated_length.total_cmp(&b.simulated_length));
    let worst_len = worst.map_or(0.0, |w| w.simulated_length);
    let holds = max_opt <= TAU && max_greedy <= TAU && worst_len <= TAU;
    let mut detail = format!(
        "{} random trials (n = 1..{}): max optimal {max_opt:.6}, max greedy {max_greedy:.6} rad",
        trials.len(),
        p.mc_n_max
    );
    if let Some(w) = worst {
        detail += &format!(
            "; spacings: max {:.9} rad ({} turret, {} spacing, n = {}); 2 pi = {TAU:.9}",
            w.simulated_length, w.turret, w.spacing, w.n
        );
    }
    ctx.report("bounded-by-two-pi", Reproduced::holds(holds, detail));

    let lp_err = lp
        .iter()
        .map(|r| (r.lp_optimum - r.doubling_length).abs())
        .fold(0.0, f64::max);
    ctx.report("lp-optimum", Reproduced::Value(lp_err));

    let max_dev = lp.iter().map(|r| r.max_angle_deviation).fold(0.0, f64::max);
    let max_face = lp.iter().map(|r| r.face_width).fold(0.0, f64::max);
    // Unique: the near-optimal set is narrow and shrinks with the slack
    // (by 10x for a 10x smaller slack around a vertex; allow down to 5x).
    let is_doubling = |r: &LpRow| {
        r.max_angle_deviation <= p.lp_angle_match
            && r.face_width <= p.lp_unique_width
            && r.face_width_tenth_slack <= 0.2 * r.face_width
    };
    let best = lp.iter().all(is_doubling);
    let failing: Vec<String> = lp
        .iter()
        .filter(|r| !is_doubling(r))
        .map(|r| r.n.to_string())
        .collect();
    // Solver-accuracy numbers are shown as a power-of-ten bound, so the
    // ledger does not churn on last-digit noise.
    let mut detail = format!(
        "n = 1..{}: LP angles within {:e} rad of the doubling spacing (match if <= {:e}); widest near-optimal face below {:e} rad at slack {:e} (unique if <= {:e} and shrinking with the slack)",
        p.lp_n_max,
        decade_bound(max_dev),
        p.lp_angle_match,
        decade_bound(max_face),
        p.lp_face_slack,
        p.lp_unique_width
    );
    if !failing.is_empty() {
        detail += &format!("; not the doubling spacing for n = {}", failing.join(", "));
    }
    ctx.report("doubling-is-best", Reproduced::holds(best, detail));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> Params {
        Params {
            mc_n_max: 6,
            mc_trials: 20,
            confidence_level: 0.95,
            spacing_n_max: 15,
            epsilon: 1e-6,
            greedy_tie_rule: TieRuleName::KeepDirection,
            tie_tolerance: 1e-12,
            lp_n_max: 8,
            lp_face_slack: 1e-7,
            lp_unique_width: 1e-3,
            lp_angle_match: 1e-6,
            record_n: vec![4],
            record_frames_per_rad: 10.0,
        }
    }

    #[test]
    fn n_drones_radial_validate_names_the_field() {
        assert!(params().validate().is_ok());
        let bad = |f: &dyn Fn(&mut Params), field: &str| {
            let mut p = params();
            f(&mut p);
            assert_eq!(p.validate().unwrap_err().field, field);
        };
        bad(&|p| p.epsilon = 1e-3, "epsilon");
        bad(&|p| p.epsilon = f64::NAN, "epsilon");
        bad(&|p| p.tie_tolerance = 1e-5, "tie_tolerance");
        bad(&|p| p.mc_trials = 1, "mc_trials");
        bad(&|p| p.confidence_level = 1.0, "confidence_level");
        bad(&|p| p.record_n = vec![0], "record_n");
        bad(&|p| p.record_n = vec![9], "record_n");
        bad(&|p| p.lp_face_slack = 0.0, "lp_face_slack");
    }

    #[test]
    fn n_drones_radial_spacing_rows_meet_their_formulas() {
        let p = params();
        let lp = analysis::lp_spacings(&p).unwrap();
        let rows = analysis::spacing_runs(&p, &lp);
        assert!(max_error(&rows, "greedy-exploit", Some("greedy")) < 1e-9);
        assert!(max_error(&rows, "doubling", None) < 1e-9);
        assert!(max_error(&rows, "lp", Some("optimal")) < 1e-7);
        // The printed optimal-turret formula is off by pi at n = 1.
        assert!((max_error(&rows, "greedy-exploit", Some("optimal")) - PI).abs() < 1e-9);
        assert!(rows.iter().all(|r| r.simulated_length <= TAU));
    }
}
