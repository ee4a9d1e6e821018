//! Params of `attack-sim-model-space`: the attack-sim base
//! (`pipelines/attack-sim.toml` itself, with the few changes of
//! `[params.base]`: a coarser quick sweep), the model space
//! (`[params.factors]`), the design's size and seed, the findings judged in
//! every setting (ids of attack-sim's Fig. 9 findings, judged by
//! attack-sim's own code and thresholds) and the analysis knobs.

use turret_pipeline::prelude::*;

use super::design::{self, Factor, Setting, Value};
use crate::attack_sim::base::Base;
use crate::attack_sim::claims::FINDINGS;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// Seeds the Latin hypercube and the level shuffles.
    pub seed: u64,
    /// Design settings (the default is run in addition, as setting 0).
    pub settings: usize,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Analysis {
    /// Bootstrap resamples of the settings for each share's 95 % interval.
    pub bootstrap_resamples: usize,
    pub bootstrap_seed: u64,
    /// A finding holds in more than a thin sliver of the model space when
    /// the lower end of its share's 95 % interval reaches this (the stage's
    /// claim criterion, declared before the first run).
    pub min_share: f64,
    /// Equal-width bins of a range factor for its main effect.
    pub bins: usize,
    /// Two-factor interactions reported per finding.
    pub top_interactions: usize,
    /// All-five settings reported nearest to the default.
    pub nearest: usize,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    pub base: Base,
    /// The attack-sim claims judged in every setting (the paper's Fig. 9 findings).
    pub findings: Vec<String>,
    /// `<factor> = { range = [lo, hi] (, scale = "log") }` or `{ levels = [...] }`.
    pub factors: toml::Table,
    pub design: Design,
    pub analysis: Analysis,
}

/// The largest design: beyond it a run is a typo, not a study.
pub const MAX_SETTINGS: usize = 100_000;

impl Params {
    pub fn factor_list(&self) -> Result<Vec<Factor>, Invalid> {
        design::factors(&self.base, &self.factors)
    }

    /// Each factor's value in each design setting.
    pub fn sample(&self, factors: &[Factor]) -> Vec<Vec<Value>> {
        design::sample(factors, self.design.settings, self.design.seed)
    }

    /// Every setting, the default first.
    pub fn settings(&self) -> Result<Vec<Setting>, Invalid> {
        let factors = self.factor_list()?;
        let values = self.sample(&factors);
        (0..=self.design.settings)
            .map(|i| design::setting(&self.base, &factors, &values, i))
            .collect()
    }

    /// Setting `index` alone (what one cell needs).
    pub fn setting(&self, index: usize) -> Result<Setting, Invalid> {
        let factors = self.factor_list()?;
        design::setting(&self.base, &factors, &self.sample(&factors), index)
    }
}

impl Validate for Params {
    fn validate(&self) -> Result<(), Invalid> {
        self.base
            .params()
            .validate()
            .map_err(|e| Invalid::new(format!("base.{}", e.field), e.rule))?;
        ensure_count("design.settings", self.design.settings, 1, MAX_SETTINGS)?;
        ensure_nonempty("findings", &self.findings)?;
        ensure_len("findings", &self.findings, 100)?;
        if let Some(bad) = self
            .findings
            .iter()
            .find(|f| !FINDINGS.contains(&f.as_str()))
        {
            return Err(Invalid::new(
                "findings",
                format!(
                    "{bad:?} is not one of attack-sim's Fig. 9 findings ({})",
                    FINDINGS.join(", ")
                ),
            ));
        }
        if self.factors.is_empty() {
            return Err(Invalid::new("factors", "must name at least one factor"));
        }
        ensure_len("factors", &self.factors.keys().collect::<Vec<_>>(), 100)?;
        let a = &self.analysis;
        ensure_count(
            "analysis.bootstrap_resamples",
            a.bootstrap_resamples,
            100,
            1_000_000,
        )?;
        ensure_range("analysis.min_share", a.min_share, 0.0, 1.0)?;
        ensure_count("analysis.bins", a.bins, 2, 20)?;
        ensure_count("analysis.top_interactions", a.top_interactions, 0, 1000)?;
        ensure_count("analysis.nearest", a.nearest, 1, 1000)?;
        // Every factor, then every setting of the design (a whole design is
        // a few hundred microseconds per setting to check).
        self.settings()?;
        Ok(())
    }
}
