//! Rerun recording. `fig4_paths/*`: for each recorded n, spacing and turret,
//! the turret's aim and the path it has traced, animated on the `time`
//! timeline (seconds = radians at 1 rad/s), with the drones as points that
//! are cleared at the moment they are killed. The traced path spirals inward
//! with time so that reversals stay visible. `fig3_monte_carlo/*`: the
//! (optimal, greedy) pairs and their ellipse, and `fig3_means/*` the mean
//! lengths, on an `n` sequence timeline; `lp_spacing/*` the LP's placement
//! beside the doubling spacing, and `lp_optimum/*` its value, also on `n`.

use rerun::blueprint::{Grid, Spatial2DView, Tabs, TimeSeriesView};
use std::f64::consts::TAU;
use turret_pipeline::prelude::*;
use turret_theory::n_drones::TurretPath;

use super::compute::Results;
use super::params::Params;

/// A bearing on a circle of radius r, in the viewer's 2D frame. Rerun's 2D
/// views draw y downward, so y is negated to keep CCW counter-clockwise on
/// screen.
fn on_circle(angle: f64, r: f64) -> [f32; 2] {
    [(r * angle.cos()) as f32, -(r * angle.sin()) as f32]
}

/// A data point (x right, y up) in the viewer's y-down 2D frame.
fn xy(x: f64, y: f64) -> [f32; 2] {
    [x as f32, -y as f32]
}

fn circle(r: f64) -> Vec<[f32; 2]> {
    (0..=180)
        .map(|k| on_circle(TAU * k as f64 / 180.0, r))
        .collect()
}

/// Radius of the traced path at time t: shrinks from 0.95 so legs that
/// retrace an arc are drawn inside the earlier ones.
fn trace_radius(t: f64) -> f64 {
    0.95 - 0.45 * t / TAU
}

fn record_case(
    rec: &rerun::RecordingStream,
    base: &str,
    angles: &[f64],
    path: &TurretPath,
    frames_per_rad: f64,
) -> anyhow::Result<()> {
    rec.log_static(
        format!("{base}/circle"),
        &rerun::LineStrips2D::new([circle(1.0)])
            .with_colors([rerun::Color::from_rgb(180, 180, 180)]),
    )?;
    rec.reset_time();
    rec.set_duration_secs("time", 0.0);
    let red = rerun::Color::from_rgb(210, 40, 40);
    for (i, &a) in angles.iter().enumerate() {
        rec.log(
            format!("{base}/drones/{i}"),
            &rerun::Points2D::new([on_circle(a, 1.0)])
                .with_radii([0.04f32])
                .with_colors([red])
                .with_labels([format!("{i}")]),
        )?;
    }
    for k in &path.kills {
        rec.set_duration_secs("time", k.time);
        rec.log(format!("{base}/drones/{}", k.drone), &rerun::Clear::flat())?;
    }
    let length = path.length();
    let frames = ((length * frames_per_rad).ceil() as usize).max(1);
    let blue = rerun::Color::from_rgb(30, 80, 220);
    let mut trace: Vec<[f32; 2]> = vec![];
    for f in 0..=frames {
        let t = length * f as f64 / frames as f64;
        let aim = path.aim_at(t);
        trace.push(on_circle(aim, trace_radius(t)));
        rec.set_duration_secs("time", t);
        rec.log(
            format!("{base}/aim"),
            &rerun::Arrows2D::from_vectors([on_circle(aim, 1.1)]).with_colors([blue]),
        )?;
        rec.log(
            format!("{base}/trace"),
            &rerun::LineStrips2D::new([trace.clone()]).with_colors([blue]),
        )?;
        rec.log(
            format!("{base}/turned"),
            &rerun::TextDocument::new(format!("turned {t:.4} rad of {length:.4}")),
        )?;
    }
    Ok(())
}

pub fn record(p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    let (trials, summary, lp) = (&r.trials, &r.summary, &r.lp);
    let mut case_views = vec![];
    {
        let rec = out.recording()?;
        for c in &r.recorded {
            let (n, spacing, turret) = (c.n, c.spacing, c.turret);
            let base = format!("fig4_paths/n{n}_{spacing}_{turret}");
            record_case(rec, &base, &c.angles, &c.path, p.record_frames_per_rad)?;
            case_views.push(
                Spatial2DView::new(format!("n = {n}, {spacing}, {turret}")).with_origin(base),
            );
        }

        rec.reset_time();
        let grey = rerun::Color::from_rgb(150, 150, 150);
        let box_2pi = vec![xy(TAU, 0.0), xy(TAU, TAU), xy(0.0, TAU)];
        rec.log_static(
            "fig3_monte_carlo/bound",
            &rerun::LineStrips2D::new([box_2pi]).with_colors([grey]),
        )?;
        rec.log_static(
            "fig3_monte_carlo/diagonal",
            &rerun::LineStrips2D::new([vec![xy(0.0, 0.0), xy(6.6, 6.6)]]).with_colors([grey]),
        )?;
        for s in summary {
            rec.set_time_sequence("n", s.n as i64);
            let pts: Vec<[f32; 2]> = trials
                .iter()
                .filter(|t| t.n == s.n)
                .map(|t| xy(t.optimal, t.greedy))
                .collect();
            rec.log(
                "fig3_monte_carlo/trials",
                &rerun::Points2D::new(pts).with_radii([0.015f32]),
            )?;
            let outline: Vec<[f32; 2]> = s
                .ellipse
                .outline(120)
                .iter()
                .map(|q| xy(q[0], q[1]))
                .collect();
            rec.log(
                "fig3_monte_carlo/ellipse",
                &rerun::LineStrips2D::new([outline])
                    .with_colors([rerun::Color::from_rgb(210, 40, 40)]),
            )?;
            rec.log(
                "fig3_means/optimal",
                &rerun::Scalars::single(s.mean_optimal),
            )?;
            rec.log("fig3_means/greedy", &rerun::Scalars::single(s.mean_greedy))?;
        }
        rec.reset_time();
        rec.log_static(
            "lp_spacing/circle",
            &rerun::LineStrips2D::new([circle(1.0)]).with_colors([grey]),
        )?;
        for r in lp.iter() {
            rec.set_time_sequence("n", r.n as i64);
            let lp_pts: Vec<[f32; 2]> = r.angles.iter().map(|&a| on_circle(a, 1.0)).collect();
            let db_pts: Vec<[f32; 2]> = r
                .doubling_angles
                .iter()
                .map(|&a| on_circle(a, 0.9))
                .collect();
            rec.log(
                "lp_spacing/lp",
                &rerun::Points2D::new(lp_pts)
                    .with_radii([0.035f32])
                    .with_colors([rerun::Color::from_rgb(20, 20, 20)]),
            )?;
            rec.log(
                "lp_spacing/doubling",
                &rerun::Points2D::new(db_pts)
                    .with_radii([0.025f32])
                    .with_colors([rerun::Color::from_rgb(20, 150, 60)]),
            )?;
            rec.log("lp_optimum/lp", &rerun::Scalars::single(r.lp_optimum))?;
            rec.log(
                "lp_optimum/two_pi_minus_alpha_opt",
                &rerun::Scalars::single(r.doubling_length),
            )?;
        }
        rec.reset_time();
    }
    let n_cases = case_views.len() as u32;
    let grid =
        Grid::new(case_views.into_iter().map(Into::into)).with_grid_columns(n_cases.clamp(1, 6));
    out.blueprint(Tabs::new([
        grid.with_name("Fig. 4: turret paths").into(),
        Spatial2DView::new("Fig. 3: optimal vs greedy")
            .with_origin("fig3_monte_carlo")
            .into(),
        TimeSeriesView::new("Fig. 3: mean lengths")
            .with_origin("fig3_means")
            .into(),
        Spatial2DView::new("LP best spacing (black) vs doubling (green)")
            .with_origin("lp_spacing")
            .into(),
        TimeSeriesView::new("LP optimum vs 2 pi - alpha_opt")
            .with_origin("lp_optimum")
            .into(),
    ]))?;
    Ok(())
}
