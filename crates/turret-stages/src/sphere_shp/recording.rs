//! Rerun recording: both point sets on a 3D sphere with their Voronoi cells,
//! the NN and SHP paths as 3D line strips, and the lengths as scalars, all on
//! an `n` sequence timeline (scrub n to watch the paths densify).

use nalgebra::Vector3;
use rerun::blueprint::{Grid, Spatial3DView, Tabs, TimeSeriesView};
use turret_pipeline::prelude::*;

use super::compute::Results;
use super::figures::arc;
use super::params::{Params, PointSet};

fn f32s(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// One line strip following the great-circle arcs between consecutive points.
fn path_strip(points: &[Vector3<f64>], order: &[usize]) -> Vec<[f32; 3]> {
    let mut strip = vec![];
    for w in order.windows(2) {
        let seg = arc(&points[w[0]], &points[w[1]], 6);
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
    let grey = rerun::Color::from_rgb(190, 190, 190);
    for &set in &p.point_sets {
        for root in ["fig7_point_sets", "fig8_paths"] {
            rec.log_static(
                format!("{root}/{}/sphere", set.as_str()),
                &rerun::LineStrips3D::new(graticule())
                    .with_colors([grey])
                    .with_radii([0.002f32]),
            )?;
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
        let pts: Vec<[f32; 3]> = r.points.iter().map(f32s).collect();
        let red = rerun::Color::from_rgb(210, 40, 40);
        let points = rerun::Points3D::new(pts)
            .with_radii([0.012f32])
            .with_colors([red]);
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
            &rerun::LineStrips3D::new([path_strip(&r.points, &r.nn.order)])
                .with_colors([green])
                .with_radii([0.004f32]),
        )?;
        rec.log(
            format!("fig8_paths/{set}/shp"),
            &rerun::LineStrips3D::new([path_strip(&r.points, &r.shp.order)])
                .with_colors([blue])
                .with_radii([0.004f32]),
        )?;
    }
    blueprint(p, out)
}

/// One 3D view per point set for Fig. 7 (cells) and Fig. 8 (paths), and the
/// lengths against n.
fn blueprint(p: &Params, out: &mut Outputs) -> anyhow::Result<()> {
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
    out.blueprint(Tabs::new([fig7.into(), fig8.into(), lengths.into()]))
}
