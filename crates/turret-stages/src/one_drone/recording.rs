//! The rerun recording of Fig. 2: region boundaries as static 2D line strips
//! and a few animated engagements on the `time` timeline, all under `fig2/`.

use std::f64::consts::PI;

use nalgebra::Vector2;
use rerun::{Color, LineStrips2D, Points2D};
use turret_theory::one_drone as od;

use super::{Params, linspace, start_point};
use turret_pipeline::prelude::*;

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

/// Polar curve `r(alpha)` on [-pi, pi], aim along +x.
pub(super) fn polar_curve(n: usize, r: impl Fn(f64) -> f64) -> Vec<Vector2<f64>> {
    linspace(-PI, PI, n)
        .into_iter()
        .map(|a| r(a) * Vector2::new(a.cos(), a.sin()))
        .collect()
}

pub(super) fn record_fig2(p: &Params, ctx: &mut StageContext) -> anyhow::Result<()> {
    let v = p.v;
    // One view for Fig. 2, the stage description beside it.
    ctx.blueprint(rerun::blueprint::Horizontal::new([
        rerun::blueprint::Spatial2DView::new("Fig. 2: safety regions and tangent escapes")
            .with_origin("fig2")
            .into(),
        rerun::blueprint::TextDocumentView::new("About")
            .with_origin("about")
            .into(),
    ]))?;
    let rec = ctx.recording()?;
    let strip = |pts: &[Vector2<f64>]| pts.iter().map(|&q| pt(q)).collect::<Vec<_>>();
    let circle = polar_curve(361, |_| od::safety_radius(v));
    rec.log_static(
        "fig2/safety_circle",
        &LineStrips2D::new([strip(&circle)])
            .with_colors([Color::from_rgb(0, 0, 0)])
            .with_labels(["safety circle r = v"]),
    )?;
    let radial = polar_curve(p.n_boundary, |a| od::radial_boundary(v, a));
    rec.log_static(
        "fig2/radial_boundary",
        &LineStrips2D::new([strip(&radial)])
            .with_colors([color(BROWN)])
            .with_labels(["radial v(1+|alpha|)"]),
    )?;
    let involute = od::involute_boundary(v, 0.0, p.n_involute);
    rec.log_static(
        "fig2/involute_boundary",
        &LineStrips2D::new([strip(&involute)])
            .with_colors([color(PURPLE)])
            .with_labels(["tangent (involute)"]),
    )?;
    rec.log_static(
        "fig2/turret",
        &Points2D::new([[0.0f32, 0.0]])
            .with_labels(["turret"])
            .with_radii([0.05 * v as f32]),
    )?;
    for (k, s) in p.recorded_starts.iter().enumerate() {
        record_engagement(rec, p, k, start_point(v, *s))?;
    }
    rec.reset_time();
    Ok(())
}

/// One engagement: static start and tangent point, then per frame the drone,
/// its path so far and the turret's aim ray; the kill point if it is shot.
fn record_engagement(
    rec: &rerun::RecordingStream,
    p: &Params,
    k: usize,
    p0: Vector2<f64>,
) -> anyhow::Result<()> {
    let v = p.v;
    let base = format!("fig2/engagements/e{k}");
    let c = color(PALETTE[k % PALETTE.len()]);
    let esc = od::tangent_escape(v, p0, 0.0);
    rec.log_static(
        format!("{base}/start"),
        &Points2D::new([pt(p0), pt(esc.tangent_point)])
            .with_labels([format!("p0 #{k}"), format!("p_perp #{k}")])
            .with_colors([c, c])
            .with_radii([0.04 * v as f32]),
    )?;
    let (out, frames) = od::simulate_tangent_escape_traced(v, p0, 0.0, p.dt, p.record_every);
    let ray = 1.2 * od::tangent_behind_radius(v);
    let mut path: Vec<[f32; 2]> = Vec::with_capacity(frames.len());
    for f in &frames {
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
