//! `fig-point-sets` (like Fig. 7): each point set with its Voronoi cells, in
//! an orthographic view of the front hemisphere.

use nalgebra::Vector3;
use plotters::coord::Shift;
use plotters::prelude::*;
use turret_pipeline::figure::plot_err;
use turret_pipeline::prelude::*;

use super::super::moves::arc;

pub struct SpherePanel<'a> {
    pub title: String,
    pub points: &'a [Vector3<f64>],
    pub cells: &'a [Vec<Vector3<f64>>],
}

pub struct PointSetsFigure<'a> {
    pub panels: Vec<SpherePanel<'a>>,
}

/// Orthographic view from a direction above the equator, so both a pole
/// region and the equator are visible.
fn view_basis() -> [Vector3<f64>; 3] {
    let view = Vector3::new(1.0, 0.6, 0.7).normalize();
    let right = Vector3::z().cross(&view).normalize();
    let up = view.cross(&right);
    [right, up, view]
}

impl Figure for PointSetsFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let areas = root.split_evenly((1, self.panels.len()));
        let [right, up, view] = view_basis();
        let project = |v: &Vector3<f64>| (v.dot(&right), v.dot(&up));
        for (panel, area) in self.panels.iter().zip(areas) {
            let mut chart = ChartBuilder::on(&area)
                .caption(&panel.title, ("sans-serif", 26).into_font())
                .margin(15)
                .build_cartesian_2d(-1.08f64..1.08, -1.08f64..1.08)
                .map_err(plot_err)?;
            let outline = (0..=200).map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 200.0;
                (a.cos(), a.sin())
            });
            chart
                .draw_series(LineSeries::new(outline, BLACK.stroke_width(2)))
                .map_err(plot_err)?;
            let cell_style = RGBColor(90, 120, 200).stroke_width(1);
            for cell in panel.cells {
                for k in 0..cell.len() {
                    let samples = arc(&cell[k], &cell[(k + 1) % cell.len()], 8);
                    // Draw only the visible (front) hemisphere, piece by piece.
                    for run in samples
                        .split(|v| v.dot(&view) < 0.0)
                        .filter(|r| r.len() > 1)
                    {
                        chart
                            .draw_series(LineSeries::new(run.iter().map(project), cell_style))
                            .map_err(plot_err)?;
                    }
                }
            }
            let front = panel.points.iter().filter(|v| v.dot(&view) >= 0.0);
            chart
                .draw_series(
                    front.map(|v| Circle::new(project(v), 4, RGBColor(200, 40, 40).filled())),
                )
                .map_err(plot_err)?;
        }
        Ok(())
    }
}
