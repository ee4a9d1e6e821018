//! `fig-nn-vs-shp` (like Fig. 8): NN and SHP length vs n with the sqrt(n)
//! fit and the hexagonal reference, and the NN excess against the paper's
//! band. Filled markers are proven optima (hollow: heuristic, within its
//! bound), and a line marks the largest n up to which every Fibonacci SHP is
//! proven optimal.

use plotters::coord::Shift;
use plotters::prelude::*;
use turret_pipeline::figure::plot_err;
use turret_pipeline::prelude::*;

use super::super::compute::{Row, hexagonal_constant};
use super::super::growth::Fit;
use super::super::params::{Params, PointSet};
use super::colour;

pub struct LengthsFigure<'a> {
    pub rows: &'a [Row],
    pub fits: &'a [Fit],
    /// Every Fibonacci SHP is proven optimal up to this n.
    pub proven_up_to: usize,
    pub p: &'a Params,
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
                let rows: Vec<&Row> = self.rows.iter().filter(|r| r.point_set == set).collect();
                let pts: Vec<(f64, f64)> = rows
                    .iter()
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
                    .draw_series(pts.iter().zip(&rows).map(|(&q, r)| marker(q, c, r.exact())))
                    .map_err(plot_err)?;
            }
        }
        let proven_to = self.proven_up_to;
        if proven_to > 0 {
            let x = proven_to as f64;
            chart
                .draw_series(DashedLineSeries::new(
                    [(x, 0.0), (x, l_max)],
                    6,
                    4,
                    RED.stroke_width(1),
                ))
                .map_err(plot_err)?
                .label(format!(
                    "Fibonacci SHP proven optimal for every n <= {proven_to} (filled markers)"
                ))
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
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
            let rows: Vec<&Row> = self.rows.iter().filter(|r| r.point_set == set).collect();
            let pts: Vec<(f64, f64)> = rows
                .iter()
                .map(|r| (r.n as f64, r.nn_excess_percent()))
                .collect();
            lower
                .draw_series(pts.iter().zip(&rows).map(|(&q, r)| marker(q, c, r.exact())))
                .map_err(plot_err)?;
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

/// A filled circle for a proven optimum, a hollow one otherwise.
fn marker(at: (f64, f64), c: RGBColor, proven: bool) -> Circle<(f64, f64), i32> {
    let style = if proven {
        c.filled()
    } else {
        c.stroke_width(1)
    };
    Circle::new(at, if proven { 2 } else { 3 }, style)
}
