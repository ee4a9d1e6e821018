//! The rerun recording: each recorded engagement in 3D on the `time`
//! timeline (drones with trails, barrel, safety cylinder, kills), and the
//! sweep curves on an `xi_percent` timeline.

use std::f64::consts::TAU;

use rerun::blueprint::{Grid, Spatial3DView, Tabs, TimeSeriesView};
use turret_pipeline::prelude::*;
use turret_sim::engagement::{EngagementResult, EventKind};
use turret_sim::strategy::Phase;
use turret_sim::{SearchResult, Strategy};

use super::compute::Results;
use super::mcap_log::{self, BARREL};
use super::params::Params;

/// The MCAP log of each recorded engagement, and the rerun recording: the
/// engagements in 3D and the sweep curves.
pub fn record(_p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    for e in &r.recorded {
        let stem = format!("{}-{}", e.setup.formation.name(), e.setup.strategy.name());
        mcap_log::write(
            &out.artifact_path(&format!("{stem}.mcap")),
            e,
            r.safety_radius,
        )?;
    }
    let rec = out.recording()?;
    let mut views = Vec::new();
    for e in &r.recorded {
        let root = format!(
            "engagement_{}_{}",
            e.setup.formation.name().replace('-', "_"),
            e.setup.strategy.name()
        );
        log_engagement(rec, &root, e, r.safety_radius)?;
        let title = format!(
            "{} {} (d = {:.1} m, xi = {})",
            e.setup.formation.name(),
            e.setup.strategy.name(),
            e.setup.distance,
            e.setup.xi
        );
        views.push(Spatial3DView::new(title).with_origin(root).into());
    }
    log_sweep(rec, &r.sweep)?;
    // One tab with the six engagements, one with the Fig. 9 a/b curves.
    let engagements = Grid::new(views)
        .with_grid_columns(2)
        .with_name("Engagements at max distance");
    let sweep = Grid::new([
        TimeSeriesView::new("Fig. 9a: direct, max d vs xi (%)")
            .with_origin("fig9a_direct")
            .into(),
        TimeSeriesView::new("Fig. 9b: indirect, max d vs xi (%)")
            .with_origin("fig9b_indirect")
            .into(),
    ])
    .with_name("Fig. 9 sweep");
    out.blueprint(Tabs::new([engagements.into(), sweep.into()]))
}

const TRAIL: usize = 40;

fn p3(v: &nalgebra::Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// Rings and struts of the safety cylinder of radius `r` up to height `top`.
fn cylinder_strips(r: f64, top: f64) -> Vec<Vec<[f32; 3]>> {
    let ring = |z: f64| {
        (0..=48)
            .map(|k| {
                let a = TAU * k as f64 / 48.0;
                [(r * a.cos()) as f32, (r * a.sin()) as f32, z as f32]
            })
            .collect::<Vec<_>>()
    };
    let mut strips: Vec<Vec<[f32; 3]>> = (0..=4).map(|k| ring(top * k as f64 / 4.0)).collect();
    for k in 0..8 {
        let a = TAU * k as f64 / 8.0;
        let (x, y) = ((r * a.cos()) as f32, (r * a.sin()) as f32);
        strips.push(vec![[x, y, 0.0], [x, y, top as f32]]);
    }
    strips
}

/// Logs one engagement under `root` (its own top-level entity, so the viewer
/// gives it its own 3D view).
fn log_engagement(
    rec: &rerun::RecordingStream,
    root: &str,
    result: &EngagementResult,
    safety_radius: f64,
) -> anyhow::Result<()> {
    let top = result.frames.first().map_or(10.0, |f| {
        f.drones.iter().map(|d| d.position.z).fold(10.0, f64::max)
    });
    rec.log_static(
        format!("{root}/safety_cylinder"),
        &rerun::LineStrips3D::new(cylinder_strips(safety_radius, top))
            .with_colors([rerun::Color::from_unmultiplied_rgba(40, 180, 40, 120)]),
    )?;
    rec.log_static(
        format!("{root}/turret"),
        &rerun::Points3D::new([[0.0f32, 0.0, 0.0]])
            .with_radii([0.6f32])
            .with_colors([rerun::Color::from_rgb(60, 60, 60)]),
    )?;
    let mut kills: Vec<[f32; 3]> = Vec::new();
    let mut events = result.events.iter().peekable();
    for (k, f) in result.frames.iter().enumerate() {
        rec.set_duration_secs("time", f.time);
        while let Some(e) = events.next_if(|e| e.time <= f.time + 1e-9) {
            if e.kind == EventKind::Kill {
                kills.push(p3(&e.position));
                rec.log(
                    format!("{root}/kills"),
                    &rerun::Points3D::new(kills.clone())
                        .with_radii([0.4f32])
                        .with_colors([rerun::Color::from_rgb(220, 0, 0)]),
                )?;
            } else {
                rec.log(
                    format!("{root}/hit"),
                    &rerun::Points3D::new([p3(&e.position)])
                        .with_radii([1.5f32])
                        .with_colors([rerun::Color::from_rgb(255, 160, 0)]),
                )?;
            }
        }
        let alive: Vec<usize> = (0..f.drones.len()).filter(|&i| f.alive[i]).collect();
        let colors = alive.iter().map(|&i| match f.phases[i] {
            Phase::Spiral => rerun::Color::from_rgb(30, 150, 30),
            Phase::Approach => rerun::Color::from_rgb(30, 80, 230),
            Phase::Dive => rerun::Color::from_rgb(230, 130, 0),
        });
        rec.log(
            format!("{root}/drones"),
            &rerun::Points3D::new(alive.iter().map(|&i| p3(&f.drones[i].position)))
                .with_radii([0.4f32])
                .with_colors(colors),
        )?;
        let from = k.saturating_sub(TRAIL);
        let trails = alive.iter().map(|&i| {
            result.frames[from..=k]
                .iter()
                .map(|g| p3(&g.drones[i].position))
                .collect::<Vec<_>>()
        });
        rec.log(
            format!("{root}/trails"),
            &rerun::LineStrips3D::new(trails)
                .with_colors([rerun::Color::from_unmultiplied_rgba(90, 90, 90, 160)]),
        )?;
        let aim = f.turret.aim() * BARREL;
        rec.log(
            format!("{root}/barrel"),
            &rerun::Arrows3D::from_vectors([p3(&aim)])
                .with_origins([[0.0f32, 0.0, 0.0]])
                .with_colors([rerun::Color::from_rgb(200, 0, 0)]),
        )?;
    }
    rec.reset_time();
    Ok(())
}

/// The sweep curves (Fig. 9 a/b) as scalar series over xi.
fn log_sweep(rec: &rerun::RecordingStream, results: &[SearchResult]) -> anyhow::Result<()> {
    for r in results {
        let sub = match r.case.strategy {
            Strategy::Direct => "fig9a_direct",
            Strategy::Indirect => "fig9b_indirect",
        };
        rec.set_time_sequence("xi_percent", (r.case.xi * 100.0).round() as i64);
        rec.log(
            format!("{sub}/{}", r.case.formation.name()),
            &rerun::Scalars::single(r.max_distance),
        )?;
    }
    rec.reset_time();
    Ok(())
}
