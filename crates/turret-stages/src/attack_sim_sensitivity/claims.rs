//! The claims of `attack-sim-sensitivity`: for each attack-sim claim, does it
//! hold under the default and every one-at-a-time setting?

use turret_pipeline::prelude::*;

use super::compute::Results;
use super::settings::SettingRun;

pub fn claims(r: &Results) -> Claims {
    robustness_verdicts(&r.runs)
        .into_iter()
        .map(|(id, v)| (format!("{id}-robust"), v))
        .collect()
}

/// The robustness verdict of every attack-sim claim, in attack-sim's order.
pub fn robustness_verdicts(runs: &[SettingRun]) -> Vec<(&'static str, Reproduced)> {
    runs[0]
        .verdicts
        .iter()
        .map(|v| (v.0, robustness_verdict(runs, v.0)))
        .collect()
}

/// Robust (holds everywhere), not reproduced (nowhere) or conditional.
pub fn robustness_verdict(runs: &[SettingRun], claim: &str) -> Reproduced {
    let verdict = |r: &SettingRun| {
        r.verdicts
            .iter()
            .find(|v| v.0 == claim)
            .is_some_and(|v| v.1)
    };
    let n = runs.len();
    let held: Vec<String> = runs
        .iter()
        .filter(|r| verdict(r))
        .map(|r| r.setting.label())
        .collect();
    let failed: Vec<String> = runs
        .iter()
        .filter(|r| !verdict(r))
        .map(|r| r.setting.label())
        .collect();
    let at_default = runs.first().is_some_and(verdict);
    let default = if at_default { "holds" } else { "fails" };
    let detail = match held.len() {
        k if k == n => format!("robust: holds in all {n} settings"),
        0 => format!("not reproduced: fails in all {n} settings"),
        k if k * 2 <= n => format!(
            "conditional: holds in {k} of {n} settings (default {default}), only under {}",
            held.join(", ")
        ),
        k => format!(
            "conditional: holds in {k} of {n} settings (default {default}), fails under {}",
            failed.join(", ")
        ),
    };
    Reproduced::holds(held.len() == n, detail)
}
