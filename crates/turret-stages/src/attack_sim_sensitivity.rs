//! Stage `attack-sim-sensitivity` (issue 8): how the `attack-sim` findings
//! depend on the modelling choices the paper leaves unstated. Each choice
//! (drone top speed, thrust-to-weight, tilt, kill tolerance, target rule,
//! formation height, indirect end phase, repulsion cone) is varied one at a
//! time around the `attack-sim` defaults; the whole max-start-distance sweep
//! is rerun per setting and every `attack-sim` claim is judged again with the
//! same code and thresholds (`attack_sim::claims::evaluate`). A grid of start
//! distances checks whether success is monotone in d. See
//! `paper/attack-sim-sensitivity.md`.

mod figure;
mod monotonicity;
mod params;
mod settings;
#[cfg(test)]
mod tests;

use rayon::prelude::*;
use rerun::blueprint::TextDocumentView;
use turret_sim::{SearchResult, SimConfig, max_start_distance};

pub use params::Params;
pub use settings::{Setting, settings};

use turret_pipeline::prelude::*;
use crate::attack_sim::{cases, claims};

#[derive(Default)]
pub struct AttackSimSensitivity;

/// The attack-sim sweep of one setting, with its claim verdicts.
pub struct SettingRun {
    pub setting: Setting,
    pub results: Vec<SearchResult>,
    pub verdicts: Vec<(&'static str, bool, String)>,
}

/// xi = 1 leaves no goal force: no attack can arrive, by construction.
pub fn degenerate(xi: f64) -> bool {
    xi >= 1.0 - 1e-9
}

/// Every setting's sweep as one flat parallel job list (better load balance
/// than setting by setting); `collect` keeps the order, so the numbers do not
/// depend on the thread count. `tick` is called once per finished search.
pub fn sweep_settings(all: Vec<Setting>, seed: u64, tick: &(dyn Fn() + Sync)) -> Vec<SettingRun> {
    let cfgs: Vec<SimConfig> = all.iter().map(|s| s.params.sim_config(seed)).collect();
    let jobs: Vec<(usize, turret_sim::Case)> = all
        .iter()
        .enumerate()
        .flat_map(|(i, s)| cases(&s.params).into_iter().map(move |c| (i, c)))
        .collect();
    let flat: Vec<(usize, SearchResult)> = jobs
        .par_iter()
        .map(|&(i, c)| {
            let mut r = max_start_distance(&cfgs[i], c);
            tick();
            // Only outcomes and distances are used; drop the event lists.
            r.trials.iter_mut().for_each(|t| t.events.clear());
            (i, r)
        })
        .collect();
    let mut per: Vec<Vec<SearchResult>> = vec![Vec::new(); all.len()];
    for (i, r) in flat {
        per[i].push(r);
    }
    all.into_iter()
        .zip(per)
        .map(|(setting, results)| {
            let verdicts = claims::evaluate(&setting.params, &results)
                .into_iter()
                .map(|(id, v)| match v {
                    Reproduced::Holds { holds, detail } => (id, holds, detail),
                    Reproduced::Value(x) => (id, false, format!("unexpected value {x}")),
                })
                .collect();
            SettingRun {
                setting,
                results,
                verdicts,
            }
        })
        .collect()
}

fn sensitivity_table(runs: &[SettingRun]) -> anyhow::Result<DataFrame> {
    let rows: Vec<(&SettingRun, &SearchResult)> = runs
        .iter()
        .flat_map(|r| r.results.iter().map(move |x| (r, x)))
        .collect();
    Ok(df!(
        "setting" => rows.iter().map(|(r, _)| r.setting.label()).collect::<Vec<_>>(),
        "choice" => rows.iter().map(|(r, _)| r.setting.choice_name()).collect::<Vec<_>>(),
        "value" => rows.iter().map(|(r, _)| r.setting.value.to_string()).collect::<Vec<_>>(),
        "formation" => rows.iter().map(|(_, x)| x.case.formation.name()).collect::<Vec<_>>(),
        "strategy" => rows.iter().map(|(_, x)| x.case.strategy.name()).collect::<Vec<_>>(),
        "xi" => rows.iter().map(|(_, x)| x.case.xi).collect::<Vec<_>>(),
        "max_distance_m" => rows.iter().map(|(_, x)| x.max_distance).collect::<Vec<_>>(),
        "trials" => rows.iter().map(|(_, x)| x.trials.len() as u32).collect::<Vec<_>>(),
        "degenerate" => rows.iter().map(|(_, x)| if degenerate(x.case.xi) { "xi = 1: no goal force" } else { "" }).collect::<Vec<_>>(),
    )?)
}

fn robustness_table(runs: &[SettingRun]) -> anyhow::Result<DataFrame> {
    let rows: Vec<(&SettingRun, &(&'static str, bool, String))> = runs
        .iter()
        .flat_map(|r| r.verdicts.iter().map(move |v| (r, v)))
        .collect();
    Ok(df!(
        "claim" => rows.iter().map(|(_, v)| v.0).collect::<Vec<_>>(),
        "choice" => rows.iter().map(|(r, _)| r.setting.choice_name()).collect::<Vec<_>>(),
        "value" => rows.iter().map(|(r, _)| r.setting.value.to_string()).collect::<Vec<_>>(),
        "holds" => rows.iter().map(|(_, v)| v.1).collect::<Vec<_>>(),
        "detail" => rows.iter().map(|(_, v)| v.2.clone()).collect::<Vec<_>>(),
    )?)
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

/// The recording: the claim x setting verdicts as a markdown table (the
/// stage has no 3D content of its own; the engagements are in attack-sim.rrd).
fn record(
    ctx: &mut StageContext,
    runs: &[SettingRun],
    verdicts: &[(&str, Reproduced)],
) -> anyhow::Result<()> {
    let mut md = String::from("# attack-sim claims under each setting\n\n| setting |");
    for (id, _) in verdicts {
        md.push_str(&format!(" {id} |"));
    }
    md.push_str(&format!("\n|---|{}\n", "---|".repeat(verdicts.len())));
    for r in runs {
        md.push_str(&format!("| {} |", r.setting.label()));
        for v in &r.verdicts {
            md.push_str(if v.1 { " holds |" } else { " fails |" });
        }
        md.push('\n');
    }
    md.push_str("\n## Robustness verdicts\n\n");
    for (id, v) in verdicts {
        if let Reproduced::Holds { detail, .. } = v {
            md.push_str(&format!("* **{id}**: {detail}\n"));
        }
    }
    let rec = ctx.recording()?;
    rec.log_static("robustness", &rerun::TextDocument::from_markdown(md))?;
    ctx.blueprint(rerun::blueprint::Horizontal::new([
        TextDocumentView::new("Claim robustness")
            .with_origin("robustness")
            .into(),
        TextDocumentView::new("About").with_origin("about").into(),
    ]))?;
    Ok(())
}

impl Stage for AttackSimSensitivity {
    type Params = Params;
    const NAME: &'static str = "attack-sim-sensitivity";
    const TITLE: &'static str = "Attack-sim robustness: one-at-a-time sweep of the unstated modelling choices, monotonicity in d";

    fn run(&self, p: &Params, ctx: &mut StageContext) -> anyhow::Result<()> {
        let all = settings(p);
        let searches: usize = all.iter().map(|s| cases(&s.params).len()).sum();
        let pb = ctx.progress(searches as u64, "settings x cells");
        let runs = sweep_settings(all, ctx.seed(), &|| pb.inc(1));
        pb.finish_and_clear();
        ctx.write_table("sensitivity", &mut sensitivity_table(&runs)?)?;
        ctx.write_table("claim_robustness", &mut robustness_table(&runs)?)?;
        let mono = monotonicity::check(p, &runs, ctx.seed(), ctx);
        ctx.write_table("monotonicity", &mut monotonicity::summary_table(&mono)?)?;
        ctx.write_table("monotonicity_grid", &mut monotonicity::grid_table(&mono)?)?;
        let by_definition = monotonicity::definition_verdicts(p, &mono);
        ctx.write_table(
            "monotonicity_claims",
            &mut monotonicity::definition_table(&by_definition)?,
        )?;
        ctx.figure(
            "fig-claim-robustness",
            (1400, 520),
            &figure::RobustnessMap::new(&runs),
        )?;
        let ids: Vec<&'static str> = runs[0].verdicts.iter().map(|v| v.0).collect();
        let verdicts: Vec<(&str, Reproduced)> = ids
            .iter()
            .map(|id| (*id, robustness_verdict(&runs, id)))
            .collect();
        record(ctx, &runs, &verdicts)?;
        for (id, v) in verdicts {
            ctx.report(&format!("{id}-robust"), v);
        }
        Ok(())
    }
}
