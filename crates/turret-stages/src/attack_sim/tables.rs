//! Tables `max_distance` (and `max_distance_alt_cone`), `engagements` and
//! `model`.

use turret_pipeline::prelude::*;
use turret_sim::SearchResult;

use super::compute::Results;

pub fn write(r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    out.write_table("max_distance", &mut max_distance_table(&r.sweep)?)?;
    out.write_table("engagements", &mut engagements_table(&r.sweep)?)?;
    out.write_table(
        "model",
        &mut df!(
            "quantity" => r.model.iter().map(|m| m.0).collect::<Vec<_>>(),
            "value" => r.model.iter().map(|m| m.1).collect::<Vec<_>>(),
        )?,
    )?;
    if let Some(alt) = &r.alt_cone {
        out.write_table("max_distance_alt_cone", &mut max_distance_table(alt)?)?;
    }
    Ok(())
}

fn max_distance_table(results: &[SearchResult]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "formation" => results.iter().map(|r| r.case.formation.name()).collect::<Vec<_>>(),
        "strategy" => results.iter().map(|r| r.case.strategy.name()).collect::<Vec<_>>(),
        "xi" => results.iter().map(|r| r.case.xi).collect::<Vec<_>>(),
        "max_distance_m" => results.iter().map(|r| r.max_distance).collect::<Vec<_>>(),
        "trials" => results.iter().map(|r| r.trials.len() as u32).collect::<Vec<_>>(),
    )?)
}

fn engagements_table(results: &[SearchResult]) -> anyhow::Result<DataFrame> {
    let rows: Vec<(usize, &turret_sim::EngagementResult)> = results
        .iter()
        .flat_map(|r| r.trials.iter().enumerate())
        .collect();
    Ok(df!(
        "formation" => rows.iter().map(|(_, t)| t.setup.formation.name()).collect::<Vec<_>>(),
        "strategy" => rows.iter().map(|(_, t)| t.setup.strategy.name()).collect::<Vec<_>>(),
        "xi" => rows.iter().map(|(_, t)| t.setup.xi).collect::<Vec<_>>(),
        "trial" => rows.iter().map(|(k, _)| *k as u32).collect::<Vec<_>>(),
        "d_m" => rows.iter().map(|(_, t)| t.setup.distance).collect::<Vec<_>>(),
        "outcome" => rows.iter().map(|(_, t)| t.outcome.name()).collect::<Vec<_>>(),
        "attack_succeeded" => rows.iter().map(|(_, t)| t.outcome.attack_succeeded()).collect::<Vec<_>>(),
        "time_s" => rows.iter().map(|(_, t)| t.time).collect::<Vec<_>>(),
        "kills" => rows.iter().map(|(_, t)| t.kills as u32).collect::<Vec<_>>(),
        "turret_aim_path_rad" => rows.iter().map(|(_, t)| t.aim_path).collect::<Vec<_>>(),
        "turret_pan_travel_rad" => rows.iter().map(|(_, t)| t.pan_travel).collect::<Vec<_>>(),
    )?)
}
