//! The claims of `attack-sim-sensitivity`: for each attack-sim claim, does it
//! hold under the default and every one-at-a-time setting? A claim that
//! attack-sim judges under readings is robust as its chosen reading is; the
//! robustness under each other reading is kept next to it.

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
        .map(|v| (v.0, with_readings(runs, v.0, robustness_verdict(runs, v.0))))
        .collect()
}

/// Robust (holds everywhere), not reproduced (nowhere) or conditional.
pub fn robustness_verdict(runs: &[SettingRun], claim: &str) -> Reproduced {
    robustness(runs, |r| {
        r.verdicts
            .iter()
            .find(|v| v.0 == claim)
            .is_some_and(|v| v.1)
    })
}

/// `chosen` (the robustness of the chosen reading) with the robustness of
/// every other reading of `claim`, if attack-sim judges it under readings.
fn with_readings(runs: &[SettingRun], claim: &str, chosen: Reproduced) -> Reproduced {
    let names: Vec<&String> = runs[0]
        .readings
        .iter()
        .filter(|x| x.0 == claim)
        .map(|x| &x.1)
        .collect();
    let Some((first, others)) = names.split_first() else {
        return chosen;
    };
    let under = |name: &String| {
        robustness(runs, |r| {
            r.readings
                .iter()
                .any(|x| x.0 == claim && &x.1 == name && x.2)
        })
    };
    chosen.under_reading(
        first.as_str(),
        others.iter().map(|n| (n.as_str(), under(n))),
    )
}

/// The robustness wording for a per-setting verdict `verdict`.
fn robustness(runs: &[SettingRun], verdict: impl Fn(&SettingRun) -> bool) -> Reproduced {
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
    let at_default = runs.first().is_some_and(&verdict);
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
