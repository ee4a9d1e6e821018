//! The rerun recording of Fig. 2: region boundaries as static 2D line strips
//! and a few animated engagements on the `time` timeline, all under `fig2/`.

use nalgebra::Vector2;
use rerun::{Color, LineStrips2D, Points2D};
use turret_pipeline::prelude::*;

use super::compute::Engagement;
use super::compute::Results;
use super::params::Params;

pub(super) const BROWN: (u8, u8, u8) = (150, 75, 20);
pub(super) const PURPLE: (u8, u8, u8) = (128, 40, 160);
/// Colours of successive engagements.
const PALETTE: [(u8, u8, u8); 5] = [
    (31, 119, 180),
    (44, 160, 44),
    (214, 39, 40),
    (255, 127, 14),
    (23, 190, 207),
];

fn color(c: (u8, u8, u8)) -> Color {
    Color::from_rgb(c.0, c.1, c.2)
}

fn pt(p: Vector2<f64>) -> [f32; 2] {
    [p.x as f32, p.y as f32]
}

pub(super) fn record(p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    let v = p.v;
    // One view for Fig. 2, the stage description beside it.
    out.blueprint(rerun::blueprint::Horizontal::new([
        rerun::blueprint::Spatial2DView::new("Fig. 2: safety regions and tangent escapes")
            .with_origin("fig2")
            .into(),
        rerun::blueprint::TextDocumentView::new("About")
            .with_origin("about")
            .into(),
    ]))?;
    let rec = out.recording()?;
    let strip = |pts: &[Vector2<f64>]| pts.iter().map(|&q| pt(q)).collect::<Vec<_>>();
    rec.log_static(
        "fig2/safety_circle",
        &LineStrips2D::new([strip(&r.curves.circle)])
            .with_colors([Color::from_rgb(0, 0, 0)])
            .with_labels(["safety circle r = v"]),
    )?;
    rec.log_static(
        "fig2/radial_boundary",
        &LineStrips2D::new([strip(&r.curves.radial)])
            .with_colors([color(BROWN)])
            .with_labels(["radial v(1+|alpha|)"]),
    )?;
    rec.log_static(
        "fig2/involute_boundary",
        &LineStrips2D::new([strip(&r.curves.involute)])
            .with_colors([color(PURPLE)])
            .with_labels(["tangent (involute)"]),
    )?;
    rec.log_static(
        "fig2/turret",
        &Points2D::new([[0.0f32, 0.0]])
            .with_labels(["turret"])
            .with_radii([0.05 * v as f32]),
    )?;
    let ray = 1.2 * r.summary.behind_radius_tangent;
    for (k, e) in r.engagements.iter().enumerate() {
        record_engagement(rec, v, ray, k, e)?;
    }
    rec.reset_time();
    Ok(())
}

/// One engagement: static start and tangent point, then per frame the drone,
/// its path so far and the turret's aim ray (of length `ray`); the kill point
/// if it is shot.
fn record_engagement(
    rec: &rerun::RecordingStream,
    v: f64,
    ray: f64,
    k: usize,
    e: &Engagement,
) -> anyhow::Result<()> {
    let base = format!("fig2/engagements/e{k}");
    let c = color(PALETTE[k % PALETTE.len()]);
    let (p0, esc, out, frames) = (e.start.p0, &e.start.escape, &e.outcome, &e.frames);
    rec.log_static(
        format!("{base}/start"),
        &Points2D::new([pt(p0), pt(esc.tangent_point)])
            .with_labels([format!("p0 #{k}"), format!("p_perp #{k}")])
            .with_colors([c, c])
            .with_radii([0.04 * v as f32]),
    )?;
    let mut path: Vec<[f32; 2]> = Vec::with_capacity(frames.len());
    for f in frames {
        rec.set_duration_secs("time", f.t);
        path.push(pt(f.drone));
        rec.log(
            format!("{base}/drone"),
            &Points2D::new([pt(f.drone)])
                .with_colors([c])
                .with_radii([0.06 * v as f32]),
        )?;
        rec.log(
            format!("{base}/path"),
            &LineStrips2D::new([path.clone()]).with_colors([c]),
        )?;
        let aim = ray * Vector2::new(f.aim.cos(), f.aim.sin());
        rec.log(
            format!("{base}/aim"),
            &LineStrips2D::new([[[0.0f32, 0.0], pt(aim)]]).with_colors([c]),
        )?;
    }
    if let (Some(t), Some(pd)) = (out.kill_time, out.kill_point) {
        rec.set_duration_secs("time", t);
        rec.log(
            format!("{base}/kill"),
            &Points2D::new([pt(pd)])
                .with_labels([format!("p_d #{k}, t_d = {t:.3}")])
                .with_colors([c])
                .with_radii([0.08 * v as f32]),
        )?;
    }
    Ok(())
}
