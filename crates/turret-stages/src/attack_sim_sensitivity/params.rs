//! Params of `attack-sim-sensitivity`: the `attack-sim` params as the base
//! (`[params.base]`, kept equal to `pipelines/attack-sim.toml` by a test), the
//! values each unstated choice takes, and the monotonicity check.

use super::settings::{Setting, settings};
use turret_pipeline::prelude::*;
use crate::attack_sim::Params as BaseParams;

/// The values of each choice, varied one at a time around the base.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Choices {
    pub top_speed_m_s: Vec<f64>,
    pub thrust_to_weight: Vec<f64>,
    pub max_tilt_deg: Vec<f64>,
    pub kill_tolerance_deg: Vec<f64>,
    pub target_rule: Vec<String>,
    pub height_ratio: Vec<f64>,
    pub dive_height_m: Vec<f64>,
    pub repulsion_cone_deg: Vec<f64>,
}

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
    pub base: BaseParams,
    pub choices: Choices,
    pub monotonicity: Monotonicity,
}

/// At least three distinct values, one of them the base value.
fn ensure_around<T: PartialEq + std::fmt::Debug>(
    field: &str,
    values: &[T],
    base: &T,
) -> Result<(), Invalid> {
    if values.len() < 3 {
        return Err(Invalid::new(field, "needs at least 3 values"));
    }
    if !values.contains(base) {
        return Err(Invalid::new(
            field,
            format!("must contain the base value {base:?}"),
        ));
    }
    for (i, v) in values.iter().enumerate() {
        if values[..i].contains(v) {
            return Err(Invalid::new(field, format!("duplicate value {v:?}")));
        }
    }
    Ok(())
}

impl Validate for Params {
    fn validate(&self) -> Result<(), Invalid> {
        self.base
            .validate()
            .map_err(|e| Invalid::new(format!("base.{}", e.field), e.rule))?;
        let (b, c) = (&self.base, &self.choices);
        ensure_around("choices.top_speed_m_s", &c.top_speed_m_s, &b.top_speed_m_s)?;
        ensure_around(
            "choices.thrust_to_weight",
            &c.thrust_to_weight,
            &b.thrust_to_weight,
        )?;
        ensure_around("choices.max_tilt_deg", &c.max_tilt_deg, &b.max_tilt_deg)?;
        ensure_around(
            "choices.kill_tolerance_deg",
            &c.kill_tolerance_deg,
            &b.kill_tolerance_deg,
        )?;
        ensure_around("choices.target_rule", &c.target_rule, &b.target_rule)?;
        ensure_around("choices.height_ratio", &c.height_ratio, &b.height_ratio)?;
        ensure_around("choices.dive_height_m", &c.dive_height_m, &b.dive_height_m)?;
        ensure_around(
            "choices.repulsion_cone_deg",
            &c.repulsion_cone_deg,
            &b.repulsion_cone_deg,
        )?;
        // Every setting must itself be a valid attack-sim run (e.g. the drone
        // must hold its height at full tilt).
        for s in settings(self) {
            if let Err(e) = s.params.validate() {
                return Err(Invalid::new(
                    format!("choices.{}", s.choice_name()),
                    format!("value {}: {} ({})", s.value, e.rule, e.field),
                ));
            }
        }
        let m = &self.monotonicity;
        ensure_nonempty("monotonicity.settings", &m.settings)?;
        let labels: Vec<String> = settings(self).iter().map(Setting::label).collect();
        if let Some(bad) = m.settings.iter().find(|s| !labels.contains(s)) {
            return Err(Invalid::new(
                "monotonicity.settings",
                format!(
                    "unknown setting {bad:?} (use \"default\" or <choice>=<value> from choices)"
                ),
            ));
        }
        ensure_nonempty("monotonicity.xis", &m.xis)?;
        for &xi in &m.xis {
            ensure_range("monotonicity.xis", xi, 0.0, 1.0)?;
        }
        if let Some(&bad) = m
            .xis
            .iter()
            .find(|&&x| !self.base.xis.iter().any(|&y| (x - y).abs() < 1e-9))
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
