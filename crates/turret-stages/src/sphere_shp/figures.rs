//! Figures: the two 200-point sets with their Voronoi cells (like Fig. 7) and
//! path length vs n with the sqrt(n) fit (like Fig. 8).

use nalgebra::Vector3;
use plotters::coord::Shift;
use plotters::prelude::*;
use turret_pipeline::figure::plot_err;
use turret_pipeline::prelude::*;

use super::compute::Results;
use super::compute::{Row, hexagonal_constant};
use super::growth::Fit;
use super::params::{Params, PointSet};

pub fn draw(p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    let panels: Vec<SpherePanel> = r
        .figure_sets
        .iter()
        .map(|f| SpherePanel {
            title: format!("{} points, {}", p.figure_n, set_label(f.set)),
            points: &f.points,
            cells: &f.cells,
        })
        .collect();
    out.figure(
        "fig-point-sets",
        (700 * panels.len() as u32, 720),
        &PointSetsFigure { panels },
    )?;
    out.figure(
        "fig-nn-vs-shp",
        (1000, 1000),
        &LengthsFigure {
            rows: &r.rows,
            fits: &r.fits,
            p,
        },
    )
}

fn set_label(set: PointSet) -> &'static str {
    match set {
        PointSet::Fibonacci => "Fibonacci spiral",
        PointSet::Lloyd => "random + Lloyd",
    }
}

/// Points along the minor great-circle arc from `a` to `b`.
pub fn arc(a: &Vector3<f64>, b: &Vector3<f64>, steps: usize) -> Vec<Vector3<f64>> {
    let theta = a.cross(b).norm().atan2(a.dot(b));
    if theta < 1e-12 {
        return vec![*a, *b];
    }
    (0..=steps)
        .map(|k| {
            let t = k as f64 / steps as f64;
            (a * ((1.0 - t) * theta).sin() + b * (t * theta).sin()) / theta.sin()
        })
        .collect()
}

struct SpherePanel<'a> {
    title: String,
    points: &'a [Vector3<f64>],
    cells: &'a [Vec<Vector3<f64>>],
}

struct PointSetsFigure<'a> {
    panels: Vec<SpherePanel<'a>>,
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

struct LengthsFigure<'a> {
    rows: &'a [Row],
    fits: &'a [Fit],
    p: &'a Params,
}

fn colour(set: PointSet, path: &str) -> RGBColor {
    match (set, path) {
        (PointSet::Fibonacci, "shp") => RGBColor(30, 80, 220),
        (PointSet::Fibonacci, _) => RGBColor(20, 160, 60),
        (PointSet::Lloyd, "shp") => RGBColor(140, 170, 240),
        (PointSet::Lloyd, _) => RGBColor(140, 210, 150),
    }
}

impl Figure for LengthsFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let (top, bottom) = root.split_vertically(620);
        let n_max = self.rows.iter().map(|r| r.n).max().unwrap_or(2) as f64;
        let l_max = self.rows.iter().map(|r| r.nn.length).fold(0.0, f64::max) * 1.05;
        let mut chart = ChartBuilder::on(&top)
            .caption(
                "Path length through n drones on the sphere",
                ("sans-serif", 26).into_font(),
            )
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(65)
            .build_cartesian_2d(0f64..n_max * 1.02, 0f64..l_max)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc("n (drones)")
            .y_desc("path length (rad)")
            .label_style(("sans-serif", 16).into_font())
            .draw()
            .map_err(plot_err)?;
        let sets: Vec<PointSet> = self.p.point_sets.iter().rev().copied().collect();
        for &set in &sets {
            for path in ["nn", "shp"] {
                let c = colour(set, path);
                let pts: Vec<(f64, f64)> = self
                    .rows
                    .iter()
                    .filter(|r| r.point_set == set)
                    .map(|r| {
                        (
                            r.n as f64,
                            if path == "nn" {
                                r.nn.length
                            } else {
                                r.shp.length
                            },
                        )
                    })
                    .collect();
                let name = format!(
                    "{} {}",
                    if path == "nn" { "NN" } else { "SHP" },
                    set.as_str()
                );
                chart
                    .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
                    .map_err(plot_err)?
                    .label(name)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                    });
                chart
                    .draw_series(pts.iter().map(|&q| Circle::new(q, 2, c.filled())))
                    .map_err(plot_err)?;
            }
        }
        let curve = |f: &dyn Fn(f64) -> f64| -> Vec<(f64, f64)> {
            (0..=200)
                .map(|k| n_max * k as f64 / 200.0)
                .map(|n| (n, f(n)))
                .collect()
        };
        if let Some(fit) = self
            .fits
            .iter()
            .find(|f| f.point_set == PointSet::Fibonacci && f.path == "shp")
        {
            let (a, b) = (fit.a, fit.b);
            chart
                .draw_series(DashedLineSeries::new(
                    curve(&|n: f64| a * n.sqrt() + b)
                        .into_iter()
                        .filter(|q| q.0 >= 1.0),
                    8,
                    5,
                    BLACK.stroke_width(1),
                ))
                .map_err(plot_err)?
                .label(format!("fit {a:.3} sqrt(n) {b:+.3} (Fibonacci SHP)"))
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        }
        let hex = hexagonal_constant();
        let grey = RGBColor(130, 130, 130);
        chart
            .draw_series(DashedLineSeries::new(
                curve(&|n: f64| hex * n.sqrt()),
                3,
                4,
                grey.stroke_width(1),
            ))
            .map_err(plot_err)?
            .label(format!("hexagonal lattice {hex:.3} sqrt(n)"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey));
        turret_pipeline::figure::draw_legend(&mut chart, SeriesLabelPosition::UpperLeft, 16)?;

        // Lower panel: NN excess over the SHP, with the paper's band.
        let ex_max = self
            .rows
            .iter()
            .map(Row::nn_excess_percent)
            .fold(12.0, f64::max)
            * 1.05;
        let mut lower = ChartBuilder::on(&bottom)
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(65)
            .build_cartesian_2d(0f64..n_max * 1.02, 0f64..ex_max)
            .map_err(plot_err)?;
        lower
            .configure_mesh()
            .x_desc("n (drones)")
            .y_desc("NN excess over SHP (%)")
            .label_style(("sans-serif", 16).into_font())
            .draw()
            .map_err(plot_err)?;
        let [lo, hi] = self.p.nn_excess_band;
        let x0 = self.p.nn_excess_min_n as f64;
        lower
            .draw_series(std::iter::once(Rectangle::new(
                [(x0, lo), (n_max * 1.02, hi)],
                RGBColor(250, 220, 120).mix(0.5).filled(),
            )))
            .map_err(plot_err)?
            .label(format!("paper: {lo}-{hi} % above small n (n >= {x0})"))
            .legend(|(x, y)| {
                Rectangle::new(
                    [(x, y - 5), (x + 20, y + 5)],
                    RGBColor(250, 220, 120).filled(),
                )
            });
        for &set in &sets {
            let c = colour(set, "nn");
            let pts: Vec<(f64, f64)> = self
                .rows
                .iter()
                .filter(|r| r.point_set == set)
                .map(|r| (r.n as f64, r.nn_excess_percent()))
                .collect();
            lower
                .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                .map_err(plot_err)?
                .label(set.as_str().to_string())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
        }
        turret_pipeline::figure::draw_legend(&mut lower, SeriesLabelPosition::UpperRight, 16)?;
        Ok(())
    }
}
