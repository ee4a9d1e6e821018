//! Params of `attack-sim-sensitivity`: the `attack-sim` params as the base
//! (`pipelines/attack-sim.toml` itself, with the few changes of
//! `[params.base]`), the values each unstated choice takes
//! (`[params.choices]`, any attack-sim param), and the monotonicity check.

use turret_pipeline::prelude::*;

use super::settings::{Setting, settings};
use crate::attack_sim::base::Base;

/// Success on a grid of start distances, for a few settings.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Monotonicity {
    /// Setting labels (`default` or `<choice>=<value>`, as in the tables).
    pub settings: Vec<String>,
    pub xis: Vec<f64>,
    /// Grid spacing, m.
    pub step_m: f64,
    /// The grid runs from `base.d_min_m` to `extent` times the search's max
    /// distance of the cell (at least `min_span_m` beyond d_min).
    pub extent: f64,
    pub min_span_m: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    pub base: Base,
    /// `<attack-sim param> = [values]`, varied one at a time around the base,
    /// in this order.
    pub choices: toml::Table,
    pub monotonicity: Monotonicity,
}

impl Params {
    /// The base, then one setting per non-base value of each choice.
    pub fn settings(&self) -> Result<Vec<Setting>, Invalid> {
        settings(&self.base, &self.choices)
    }
}

impl Validate for Params {
    fn validate(&self) -> Result<(), Invalid> {
        self.base
            .params()
            .validate()
            .map_err(|e| Invalid::new(format!("base.{}", e.field), e.rule))?;
        let all = self.settings()?;
        ensure_len("choices", &all, 1000)?;
        // Every setting must itself be a valid attack-sim run (e.g. the drone
        // must hold its height at full tilt).
        for s in &all {
            if let Err(e) = s.params.validate() {
                return Err(Invalid::new(
                    format!("choices.{}", s.choice_name()),
                    format!("value {}: {} ({})", s.value_text(), e.rule, e.field),
                ));
            }
        }
        let m = &self.monotonicity;
        ensure_nonempty("monotonicity.settings", &m.settings)?;
        let labels: Vec<String> = all.iter().map(Setting::label).collect();
        if let Some(bad) = m.settings.iter().find(|s| !labels.contains(s)) {
            return Err(Invalid::new(
                "monotonicity.settings",
                format!(
                    "unknown setting {bad:?} (use \"default\" or <choice>=<value> from choices)"
                ),
            ));
        }
        ensure_nonempty("monotonicity.xis", &m.xis)?;
        ensure_len("monotonicity.xis", &m.xis, 1000)?;
        ensure_len("monotonicity.settings", &m.settings, 1000)?;
        for &xi in &m.xis {
            ensure_range("monotonicity.xis", xi, 0.0, 1.0)?;
        }
        if let Some(&bad) = m
            .xis
            .iter()
            .find(|&&x| !self.base.params().xis.iter().any(|&y| (x - y).abs() < 1e-9))
        {
            return Err(Invalid::new(
                "monotonicity.xis",
                format!("{bad} is not one of base.xis (the grid reuses the sweep's max distance)"),
            ));
        }
        ensure_positive("monotonicity.step_m", m.step_m)?;
        ensure_range("monotonicity.extent", m.extent, 1.0, 10.0)?;
        ensure_positive("monotonicity.min_span_m", m.min_span_m)?;
        Ok(())
    }
}
