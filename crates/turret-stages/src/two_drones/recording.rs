//! The rerun recording of Fig. 5: the r_max curves as series over alpha1
//! (`fig5_r_max/`), and the four replayed engagements on the `time` timeline
//! (`fig5_paths/`): drones, their paths, the aim ray, the safety circle,
//! drone 1's stay-alive circle and the deaths.

use std::f64::consts::PI;

use rerun::{Color, LineStrips2D, Points2D, Scalars, TextLog};
use turret_theory::two_drones::strategies::Family;

use super::compute::Results;
use super::figures::family_color;
use super::params::Params;
use turret_pipeline::prelude::*;

fn color(c: plotters::style::RGBColor) -> Color {
    Color::from_rgb(c.0, c.1, c.2)
}

fn circle(cx: f64, cy: f64, r: f64) -> Vec<[f32; 2]> {
    (0..=180)
        .map(|k| {
            let a = 2.0 * PI * k as f64 / 180.0;
            [(cx + r * a.cos()) as f32, (cy + r * a.sin()) as f32]
        })
        .collect()
}

pub(super) fn record(p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    let (rows, es) = (&r.rows, &r.engagements);
    use rerun::blueprint::{Grid, Spatial2DView, Vertical};
    // Fig. 5: the r_max curves on top, the four optimal engagements below.
    let panels = es.iter().enumerate().map(|(k, e)| {
        Spatial2DView::new(format!(
            "Fig. 5{}: alpha1 = {:.2}, {}",
            (b'A' + k as u8) as char,
            e.alpha1,
            e.family.name()
        ))
        .with_origin(format!("fig5_paths/p{k}_alpha1_{:.2}", e.alpha1))
        .into()
    });
    out.blueprint(Vertical::new([
        // (the same curves are also scalars on the `alpha1_mrad` timeline, under fig5_r_max/)
        Spatial2DView::new("Fig. 5 (top): r_max / v against alpha1 (up = larger r)")
            .with_origin("fig5_r_max_curves")
            .into(),
        Grid::new(panels).into(),
    ]))?;
    let rec = out.recording()?;
    // The curves as 2D strips too, so they show whatever timeline is active;
    // rerun's 2D y axis points down, hence -r.
    for (k, f) in Family::ALL.iter().enumerate() {
        let strips: Vec<Vec<[f32; 2]>> = rows
            .split(|r| !r.family[k].is_finite())
            .filter(|run| run.len() > 1)
            .map(|run| {
                run.iter()
                    .map(|r| [r.alpha1 as f32, -r.family[k] as f32])
                    .collect()
            })
            .collect();
        rec.log_static(
            format!("fig5_r_max_curves/{}", f.name()),
            &LineStrips2D::new(strips)
                .with_colors([color(family_color(*f))])
                .with_labels([f.name()]),
        )?;
    }
    for r in rows {
        rec.set_time_sequence("alpha1_mrad", (r.alpha1 * 1000.0).round() as i64);
        for (k, f) in Family::ALL.iter().enumerate() {
            rec.log(
                format!("fig5_r_max/{}", f.name()),
                &Scalars::single(r.family[k]),
            )?;
        }
        if let Some((g, _)) = &r.general {
            rec.log("fig5_r_max/general", &Scalars::single(*g))?;
        }
    }
    rec.reset_time();
    for (k, e) in es.iter().enumerate() {
        let base = format!("fig5_paths/p{k}_alpha1_{:.2}", e.alpha1);
        let c = color(family_color(e.family));
        rec.log_static(
            format!("{base}/safety_circle"),
            &LineStrips2D::new([circle(0.0, 0.0, p.v)]).with_colors([Color::from_rgb(0, 0, 0)]),
        )?;
        rec.log_static(
            format!("{base}/strategy"),
            &TextLog::new(format!(
                "{} at alpha1 = {}, r = r_max (1 - {}) = {:.4}",
                e.family.name(),
                e.alpha1,
                p.replay_rel,
                e.r_max * (1.0 - p.replay_rel)
            )),
        )?;
        let s = e.legs[0].start;
        if let Some(&(_, t1)) = e.at.deaths.iter().find(|d| d.0 == 0) {
            rec.log_static(
                format!("{base}/stay_alive_circle"),
                &LineStrips2D::new([circle(s.x, s.y, p.v * t1)])
                    .with_colors([Color::from_rgb(180, 180, 180)]),
            )?;
        }
        let ray = 1.1 * e.r_max;
        let mut paths: [Vec<[f32; 2]>; 2] = [vec![], vec![]];
        for f in &e.at.frames {
            rec.set_duration_secs("time", f.t);
            rec.log(
                format!("{base}/aim"),
                &LineStrips2D::new([[
                    [0.0f32, 0.0],
                    [(ray * f.aim.cos()) as f32, (ray * f.aim.sin()) as f32],
                ]])
                .with_colors([Color::from_rgb(200, 30, 30)]),
            )?;
            for (i, (path, d)) in paths.iter_mut().zip(f.drones.iter()).enumerate() {
                if let Some(q) = d {
                    path.push([q.x as f32, q.y as f32]);
                    let col = if i == 0 {
                        c
                    } else {
                        Color::from_rgb(60, 60, 60)
                    };
                    rec.log(
                        format!("{base}/drone{}", i + 1),
                        &Points2D::new([[q.x as f32, q.y as f32]])
                            .with_colors([col])
                            .with_radii([0.08 * p.v as f32]),
                    )?;
                    rec.log(
                        format!("{base}/path{}", i + 1),
                        &LineStrips2D::new([path.clone()]).with_colors([col]),
                    )?;
                }
            }
        }
        for &(i, t) in &e.at.deaths {
            rec.set_duration_secs("time", t);
            rec.log(
                format!("{base}/events"),
                &TextLog::new(format!("drone {} destroyed at t = {t:.3}", i + 1)),
            )?;
            rec.log(format!("{base}/drone{}", i + 1), &rerun::Clear::flat())?;
        }
        rec.reset_time();
    }
    Ok(())
}
