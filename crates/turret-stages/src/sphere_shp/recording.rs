//! Rerun recording: both point sets on a 3D sphere with their Voronoi cells,
//! the NN and SHP paths as 3D line strips, and the lengths as scalars, all on
//! an `n` sequence timeline (scrub n to watch the paths densify); and the
//! tours behind the later claims on the same timeline: the SHP under the
//! pan-tilt metric (`sqrt-3d-pan-tilt`) and the SHPs through the caps and
//! the whole sphere (`confined-shorter`), each with its lengths.

use nalgebra::Vector3;
use rerun::blueprint::{Grid, Horizontal, Spatial3DView, Tabs, TimeSeriesView};
use turret_pipeline::prelude::*;
use turret_shp::Metric;

use super::compute::Results;
use super::figures::{SPHERE_RGB, cap_rgb};
use super::moves::{arc, turret_move};
use super::params::{Params, PointSet};
use super::row::Row;

fn f32s(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// One line strip following the turret's moves (under `metric`) between
/// consecutive points.
fn path_strip(metric: Metric, points: &[Vector3<f64>], order: &[usize]) -> Vec<[f32; 3]> {
    let mut strip = vec![];
    for w in order.windows(2) {
        let seg = turret_move(metric, &points[w[0]], &points[w[1]], 6);
        let skip = usize::from(!strip.is_empty());
        strip.extend(seg.iter().skip(skip).map(|v| f32s(&(v * 1.002))));
    }
    strip
}

/// Latitude and longitude circles, so the sphere reads as a sphere.
fn graticule() -> Vec<Vec<[f32; 3]>> {
    let mut strips = vec![];
    for k in 1..6 {
        let z = -1.0 + k as f64 / 3.0;
        let r = (1.0 - z * z).sqrt();
        strips.push(
            (0..=96)
                .map(|j| {
                    let a = std::f64::consts::TAU * j as f64 / 96.0;
                    [(r * a.cos()) as f32, (r * a.sin()) as f32, z as f32]
                })
                .collect(),
        );
    }
    for k in 0..6 {
        let a = std::f64::consts::PI * k as f64 / 6.0;
        strips.push(
            (0..=96)
                .map(|j| {
                    let t = std::f64::consts::TAU * j as f64 / 96.0;
                    [
                        (t.sin() * a.cos()) as f32,
                        (t.sin() * a.sin()) as f32,
                        t.cos() as f32,
                    ]
                })
                .collect(),
        );
    }
    strips
}

pub fn record(p: &Params, res: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    let rec = out.recording()?;
    let metric = p.metric.metric();
    for &set in &p.point_sets {
        for root in ["fig7_point_sets", "fig8_paths"] {
            log_sphere(rec, &format!("{root}/{}", set.as_str()))?;
        }
    }
    for (r, cells) in res.rows.iter().zip(&res.cells) {
        let set = r.point_set.as_str();
        rec.set_time_sequence("n", r.n as i64);
        rec.log(
            format!("fig8_lengths/{set}/nn"),
            &rerun::Scalars::single(r.nn.length),
        )?;
        rec.log(
            format!("fig8_lengths/{set}/shp"),
            &rerun::Scalars::single(r.shp.length),
        )?;
        rec.log(
            format!("fig8_lengths/{set}/lower_bound"),
            &rerun::Scalars::single(r.lower_bound),
        )?;
        if r.n > p.record_max_n {
            continue;
        }
        let points = drones(r);
        rec.log(format!("fig7_point_sets/{set}/points"), &points)?;
        rec.log(format!("fig8_paths/{set}/points"), &points)?;
        if let Some(cells) = cells {
            let cells: Vec<Vec<[f32; 3]>> = cells
                .iter()
                .map(|c| {
                    let m = c.len();
                    (0..m)
                        .flat_map(|k| arc(&c[k], &c[(k + 1) % m], 4))
                        .map(|v| f32s(&v))
                        .collect()
                })
                .collect();
            let blue = rerun::Color::from_rgb(70, 110, 210);
            rec.log(
                format!("fig7_point_sets/{set}/cells"),
                &rerun::LineStrips3D::new(cells)
                    .with_colors([blue])
                    .with_radii([0.003f32]),
            )?;
        }
        let green = rerun::Color::from_rgb(20, 160, 60);
        let blue = rerun::Color::from_rgb(30, 80, 220);
        rec.log(
            format!("fig8_paths/{set}/nn"),
            &rerun::LineStrips3D::new([path_strip(metric, &r.points, &r.nn.order)])
                .with_colors([green])
                .with_radii([0.004f32]),
        )?;
        rec.log(
            format!("fig8_paths/{set}/shp"),
            &rerun::LineStrips3D::new([path_strip(metric, &r.points, &r.shp.order)])
                .with_colors([blue])
                .with_radii([0.004f32]),
        )?;
    }
    record_pan_tilt(p, res, rec)?;
    record_caps(p, res, rec)?;
    blueprint(p, res, out)
}

/// The sphere's graticule under `root`, so every 3D view shows the sphere.
fn log_sphere(rec: &rerun::RecordingStream, root: &str) -> anyhow::Result<()> {
    let grey = rerun::Color::from_rgb(190, 190, 190);
    rec.log_static(
        format!("{root}/sphere"),
        &rerun::LineStrips3D::new(graticule())
            .with_colors([grey])
            .with_radii([0.002f32]),
    )?;
    Ok(())
}

/// The drones of a solved instance, as red points.
fn drones(r: &Row) -> rerun::Points3D {
    let red = rerun::Color::from_rgb(210, 40, 40);
    rerun::Points3D::new(r.points.iter().map(f32s))
        .with_radii([0.012f32])
        .with_colors([red])
}

/// One tour as a line strip, under `metric`.
fn tour(metric: Metric, r: &Row, colour: rerun::Color) -> rerun::LineStrips3D {
    rerun::LineStrips3D::new([path_strip(metric, &r.points, &r.shp.order)])
        .with_colors([colour])
        .with_radii([0.004f32])
}

/// Claim `sqrt-3d-pan-tilt`: the pan-tilt SHP through each Fibonacci set of
/// the fit sizes up to `record_max_n` (each move with pan and tilt arriving
/// together, see `moves`), and the pan-tilt lengths at every fit size.
fn record_pan_tilt(p: &Params, res: &Results, rec: &rerun::RecordingStream) -> anyhow::Result<()> {
    log_sphere(rec, PAN_TILT_ROOT)?;
    let orange = rerun::Color::from_rgb(210, 100, 20);
    let grey = rerun::Color::from_rgb(130, 130, 130);
    for (entity, colour, name) in [
        ("sqrt3d_lengths/shp", orange, "pan-tilt SHP"),
        ("sqrt3d_lengths/lower_bound", grey, "Held-Karp bound"),
    ] {
        rec.log_static(
            entity,
            &rerun::SeriesLines::new()
                .with_colors([colour])
                .with_names([name]),
        )?;
    }
    for r in &res.pan_tilt_rows {
        rec.set_time_sequence("n", r.n as i64);
        rec.log("sqrt3d_lengths/shp", &rerun::Scalars::single(r.shp.length))?;
        rec.log(
            "sqrt3d_lengths/lower_bound",
            &rerun::Scalars::single(r.lower_bound),
        )?;
        if r.n > p.record_max_n {
            continue;
        }
        rec.log(format!("{PAN_TILT_ROOT}/points"), &drones(r))?;
        rec.log(
            format!("{PAN_TILT_ROOT}/shp"),
            &tour(Metric::PanTilt, r, orange),
        )?;
    }
    Ok(())
}

const PAN_TILT_ROOT: &str = "sqrt3d_pan_tilt";
const CAPS_ROOT: &str = "confined_caps";

/// Entity name of a cap fraction: `sphere` for the whole sphere, else
/// `cap_0_5` for f = 0.5 (entity path parts are kept to letters, digits and `_`).
fn cap_name(fraction: f64) -> String {
    if fraction == 1.0 {
        "sphere".into()
    } else {
        format!("cap_{fraction}").replace('.', "_")
    }
}

/// Claim `confined-shorter`: the SHP through the caps and the whole sphere at
/// each n of `upper_limit_n` up to `record_max_n`, and every length.
fn record_caps(p: &Params, res: &Results, rec: &rerun::RecordingStream) -> anyhow::Result<()> {
    let fractions = cap_fractions(res);
    // The caps take the figure's colours: the k-th cap fraction, cap_rgb(k).
    let colour = |f: f64| {
        let mut caps = fractions.iter().filter(|&&x| x != 1.0);
        let [r, g, b] = match caps.position(|&x| x == f) {
            Some(k) => cap_rgb(k),
            None => SPHERE_RGB,
        };
        rerun::Color::from_rgb(r, g, b)
    };
    for &f in &fractions {
        let name = cap_name(f);
        log_sphere(rec, &format!("{CAPS_ROOT}/{name}"))?;
        rec.log_static(
            format!("confined_lengths/{name}"),
            &rerun::SeriesLines::new()
                .with_colors([colour(f)])
                .with_names([cap_label(f)]),
        )?;
    }
    for (fraction, r) in &res.cap_rows {
        let name = cap_name(*fraction);
        rec.set_time_sequence("n", r.n as i64);
        rec.log(
            format!("confined_lengths/{name}"),
            &rerun::Scalars::single(r.shp.length),
        )?;
        if r.n > p.record_max_n {
            continue;
        }
        rec.log(format!("{CAPS_ROOT}/{name}/points"), &drones(r))?;
        rec.log(
            format!("{CAPS_ROOT}/{name}/shp"),
            &tour(p.metric.metric(), r, colour(*fraction)),
        )?;
    }
    Ok(())
}

/// How a view or a series names a cap fraction.
fn cap_label(f: f64) -> String {
    if f == 1.0 {
        "whole sphere".into()
    } else {
        format!("cap holding {f} of the sphere")
    }
}

/// The cap fractions of the recording, in cell order (the whole sphere first).
fn cap_fractions(res: &Results) -> Vec<f64> {
    let mut out = vec![];
    for (f, _) in &res.cap_rows {
        if !out.contains(f) {
            out.push(*f);
        }
    }
    out
}

/// One 3D view per point set for Fig. 7 (cells) and Fig. 8 (paths), and the
/// lengths against n; then one tab per later claim: the pan-tilt tour with
/// its lengths, and one 3D view per cap (and the whole sphere) with theirs.
fn blueprint(p: &Params, res: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    let label = |set: PointSet| match set {
        PointSet::Fibonacci => "Fibonacci",
        PointSet::Lloyd => "Lloyd",
    };
    let mut sets = vec![];
    let mut paths = vec![];
    for &set in &p.point_sets {
        let name = set.as_str();
        sets.push(
            Spatial3DView::new(format!("Fig. 7: {} points and Voronoi cells", label(set)))
                .with_origin(format!("fig7_point_sets/{name}"))
                .into(),
        );
        paths.push(
            Spatial3DView::new(format!("Fig. 8: NN (green) and SHP (blue), {}", label(set)))
                .with_origin(format!("fig8_paths/{name}"))
                .into(),
        );
    }
    let fig7 = Grid::new(sets).with_name("Fig. 7 point sets");
    let fig8 = Grid::new(paths).with_name("Fig. 8 paths");
    let lengths = TimeSeriesView::new("Fig. 8: path length vs n").with_origin("fig8_lengths");
    let pan_tilt = Horizontal::new([
        Spatial3DView::new("Conclusions: pan-tilt SHP (pan and tilt arrive together)")
            .with_origin(PAN_TILT_ROOT)
            .into(),
        TimeSeriesView::new("Pan-tilt SHP length and bound vs n")
            .with_origin("sqrt3d_lengths")
            .into(),
    ])
    .with_name("Pan-tilt SHP (sqrt-3d-pan-tilt)");
    let caps: Vec<_> = cap_fractions(res)
        .into_iter()
        .map(|f| {
            Spatial3DView::new(format!("SHP, {}", cap_label(f)))
                .with_origin(format!("{CAPS_ROOT}/{}", cap_name(f)))
                .into()
        })
        .chain([
            TimeSeriesView::new("SHP length vs n, caps and whole sphere")
                .with_origin("confined_lengths")
                .into(),
        ])
        .collect();
    let caps = Grid::new(caps).with_name("Caps vs whole sphere (confined-shorter)");
    out.blueprint(Tabs::new([
        fig7.into(),
        fig8.into(),
        lengths.into(),
        pan_tilt.into(),
        caps.into(),
    ]))
}
