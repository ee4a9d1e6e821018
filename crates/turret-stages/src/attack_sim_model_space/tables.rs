//! Tables `settings` (one row per setting: its factor values, degeneracy,
//! distance to the default and verdicts), `verdicts` (setting x finding, with
//! attack-sim's detail), `effects` (main effects and the strongest
//! interactions per finding), `shares` (each finding's share with its
//! interval) and `sweeps` (every search of every setting: the Fig. 9 curves).

use turret_pipeline::prelude::*;

use super::compute::Results;
use super::design::{Factor, Value};
use super::params::Params;
use super::setting_run::SettingRun;
use crate::attack_sim::sweep::SearchSummary;

pub fn write(p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    out.write_table("settings", &mut settings_table(&p.findings, r)?)?;
    out.write_table("verdicts", &mut verdicts_table(&r.runs)?)?;
    out.write_table("effects", &mut effects_table(r)?)?;
    out.write_table("shares", &mut shares_table(r)?)?;
    out.write_table("sweeps", &mut sweeps_table(&r.runs)?)
}

fn role(run: &SettingRun) -> &'static str {
    if run.setting.is_default() {
        "default"
    } else {
        "design"
    }
}

fn factor_column(f: &Factor, j: usize, runs: &[SettingRun]) -> Column {
    let name = f.name().into();
    match f {
        Factor::Range { .. } => Column::new(
            name,
            runs.iter()
                .map(|r| match r.setting.values[j] {
                    Some(Value::Number(x)) => Some(x),
                    _ => None,
                })
                .collect::<Vec<_>>(),
        ),
        Factor::Levels { .. } => Column::new(
            name,
            runs.iter()
                .map(|r| r.setting.values[j].map(|v| f.text(v)))
                .collect::<Vec<_>>(),
        ),
    }
}

fn settings_table(findings: &[String], r: &Results) -> anyhow::Result<DataFrame> {
    let runs = &r.runs;
    let mut cols = vec![
        Column::new(
            "setting".into(),
            runs.iter()
                .map(|x| x.setting.index as u32)
                .collect::<Vec<_>>(),
        ),
        Column::new("role".into(), runs.iter().map(role).collect::<Vec<_>>()),
        Column::new(
            "degenerate".into(),
            runs.iter()
                .map(|x| x.setting.degenerate.clone().unwrap_or_default())
                .collect::<Vec<_>>(),
        ),
    ];
    cols.extend(
        r.factors
            .iter()
            .enumerate()
            .map(|(j, f)| factor_column(f, j, runs)),
    );
    cols.push(Column::new(
        "distance_to_default".into(),
        &r.distances_to_default,
    ));
    for (k, f) in findings.iter().enumerate() {
        cols.push(Column::new(
            f.as_str().into(),
            runs.iter()
                .map(|x| (!x.verdicts.is_empty()).then(|| x.holds(k)))
                .collect::<Vec<_>>(),
        ));
    }
    cols.push(Column::new(
        "all_hold".into(),
        runs.iter()
            .map(|x| (!x.verdicts.is_empty()).then(|| x.all_hold()))
            .collect::<Vec<_>>(),
    ));
    cols.push(Column::new(
        "indirect_ahead_share".into(),
        &r.indirect_ahead_shares,
    ));
    Ok(DataFrame::new_infer_height(cols)?)
}

fn verdicts_table(runs: &[SettingRun]) -> anyhow::Result<DataFrame> {
    let rows: Vec<(&SettingRun, &(String, bool, String))> = runs
        .iter()
        .flat_map(|r| r.verdicts.iter().map(move |v| (r, v)))
        .collect();
    Ok(df!(
        "setting" => rows.iter().map(|(r, _)| r.setting.index as u32).collect::<Vec<_>>(),
        "role" => rows.iter().map(|(r, _)| role(r)).collect::<Vec<_>>(),
        "finding" => rows.iter().map(|(_, v)| v.0.clone()).collect::<Vec<_>>(),
        "holds" => rows.iter().map(|(_, v)| v.1).collect::<Vec<_>>(),
        "detail" => rows.iter().map(|(_, v)| v.2.clone()).collect::<Vec<_>>(),
    )?)
}

fn effects_table(r: &Results) -> anyhow::Result<DataFrame> {
    let e = &r.effects;
    Ok(df!(
        "finding" => e.iter().map(|x| x.finding.clone()).collect::<Vec<_>>(),
        "kind" => e.iter().map(|x| if x.factor2.is_some() { "interaction" } else { "main" }).collect::<Vec<_>>(),
        "factor" => e.iter().map(|x| x.factor.clone()).collect::<Vec<_>>(),
        "factor2" => e.iter().map(|x| x.factor2.clone().unwrap_or_default()).collect::<Vec<_>>(),
        "strength" => e.iter().map(|x| x.strength).collect::<Vec<_>>(),
        "rank" => e.iter().map(|x| x.rank as u32).collect::<Vec<_>>(),
        "detail" => e.iter().map(|x| x.detail.clone()).collect::<Vec<_>>(),
    )?)
}

fn shares_table(r: &Results) -> anyhow::Result<DataFrame> {
    let s = &r.shares;
    let iv = |f: fn(&turret_numeric::bootstrap::Interval) -> f64| {
        s.iter()
            .map(|x| x.interval.as_ref().map_or(f64::NAN, f))
            .collect::<Vec<_>>()
    };
    Ok(df!(
        "finding" => s.iter().map(|x| x.finding.clone()).collect::<Vec<_>>(),
        "holds" => s.iter().map(|x| x.holds as u32).collect::<Vec<_>>(),
        "counted" => s.iter().map(|x| x.counted as u32).collect::<Vec<_>>(),
        "share" => s.iter().map(|x| x.fraction()).collect::<Vec<_>>(),
        "ci95_lo" => iv(|i| i.lo),
        "ci95_hi" => iv(|i| i.hi),
    )?)
}

fn sweeps_table(runs: &[SettingRun]) -> anyhow::Result<DataFrame> {
    let rows: Vec<(usize, &SearchSummary)> = runs
        .iter()
        .flat_map(|r| r.results.iter().map(move |x| (r.setting.index, x)))
        .collect();
    Ok(df!(
        "setting" => rows.iter().map(|(i, _)| *i as u32).collect::<Vec<_>>(),
        "formation" => rows.iter().map(|(_, x)| x.case.formation.name()).collect::<Vec<_>>(),
        "strategy" => rows.iter().map(|(_, x)| x.case.strategy.name()).collect::<Vec<_>>(),
        "xi" => rows.iter().map(|(_, x)| x.case.xi).collect::<Vec<_>>(),
        "max_distance_m" => rows.iter().map(|(_, x)| x.max_distance).collect::<Vec<_>>(),
        "trials" => rows.iter().map(|(_, x)| x.trials as u32).collect::<Vec<_>>(),
    )?)
}
