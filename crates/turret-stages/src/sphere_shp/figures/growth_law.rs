//! `fig-growth-law`: the sqrt(n) law as the claims judge it. Upper panel:
//! path length vs n on log-log axes for the Fibonacci SHP and NN paths under
//! the sweep's metric (`sqrt-fit`, `nn-sqrt-fit`) and the SHP under the
//! pan-tilt metric (`sqrt-3d-pan-tilt`), each with its log-log fit over the
//! fit sizes and, in the legend, the slope and its bootstrap interval; the
//! hexagonal lattice's `3.809 sqrt(n)` is the slope-1/2 reference. Lower
//! panel: the same lengths divided by sqrt(n), where a slope other than 1/2
//! shows as a tilt (on log-log axes 0.5 and 0.55 look alike).

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::prelude::*;
use turret_pipeline::figure::plot_err;
use turret_pipeline::prelude::*;
use turret_shp::Metric;

use super::super::compute::{Results, hexagonal_constant};
use super::super::growth::Fit;
use super::super::params::PointSet;
use super::super::row::Row;
use super::colour;

/// One path family: its lengths at every solved n, and its fit.
pub struct Family<'a> {
    pub claim: &'static str,
    pub name: String,
    pub colour: RGBColor,
    pub marker: Marker,
    /// (n, length), n ascending.
    pub lengths: Vec<(f64, f64)>,
    pub fit: &'a Fit,
}

#[derive(Clone, Copy)]
pub enum Marker {
    Circle,
    Triangle,
    Cross,
}

pub struct GrowthLawFigure<'a> {
    pub families: Vec<Family<'a>>,
}

fn metric_label(m: Metric) -> &'static str {
    match m {
        Metric::Geodesic => "geodesic",
        Metric::PanTilt => "pan-tilt",
    }
}

impl<'a> GrowthLawFigure<'a> {
    /// The three judged families, from the stage's rows and fits.
    pub fn of(r: &'a Results) -> Self {
        let fib = |path: &str| {
            r.fits
                .iter()
                .find(|f| f.point_set == PointSet::Fibonacci && f.path == path)
                .expect("Fibonacci is always swept")
        };
        let lengths = |rows: &[Row], path: &str| -> Vec<(f64, f64)> {
            rows.iter()
                .filter(|r| r.point_set == PointSet::Fibonacci)
                .map(|r| {
                    let l = if path == "nn" {
                        r.nn.length
                    } else {
                        r.shp.length
                    };
                    (r.n as f64, l)
                })
                .collect()
        };
        let (shp, nn) = (fib("shp"), fib("nn"));
        let pan_tilt_colour = RGBColor(210, 100, 20);
        GrowthLawFigure {
            families: vec![
                Family {
                    claim: "sqrt-fit",
                    name: format!("SHP, {}", metric_label(shp.metric)),
                    colour: colour(PointSet::Fibonacci, "shp"),
                    marker: Marker::Circle,
                    lengths: lengths(&r.rows, "shp"),
                    fit: shp,
                },
                Family {
                    claim: "nn-sqrt-fit",
                    name: format!("NN, {}", metric_label(nn.metric)),
                    colour: colour(PointSet::Fibonacci, "nn"),
                    marker: Marker::Triangle,
                    lengths: lengths(&r.rows, "nn"),
                    fit: nn,
                },
                Family {
                    claim: "sqrt-3d-pan-tilt",
                    name: format!("SHP, {}", metric_label(r.pan_tilt_fit.metric)),
                    colour: pan_tilt_colour,
                    marker: Marker::Cross,
                    lengths: lengths(&r.pan_tilt_rows, "shp"),
                    fit: &r.pan_tilt_fit,
                },
            ],
        }
    }

    fn n_range(&self) -> (f64, f64) {
        let ns = self
            .families
            .iter()
            .flat_map(|f| f.lengths.iter().map(|q| q.0));
        let (lo, hi) = ns.fold((f64::INFINITY, 0.0f64), |(lo, hi), n| {
            (lo.min(n), hi.max(n))
        });
        (lo / 1.2, hi * 1.2)
    }

    /// Range of `y(n, L)` over every point, padded by `pad` on a log scale.
    fn y_range(&self, y: impl Fn(f64, f64) -> f64, pad: f64) -> (f64, f64) {
        let ys = self
            .families
            .iter()
            .flat_map(|f| f.lengths.iter().map(|&(n, l)| y(n, l)));
        let (lo, hi) = ys.fold((f64::INFINITY, 0.0f64), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        (lo / pad, hi * pad)
    }
}

impl Family<'_> {
    /// The log-log fit's curve, `exp(c) n^slope`, over the fit sizes.
    fn fit_curve(&self) -> Vec<(f64, f64)> {
        let (a, b) = (self.fit.n_from as f64, self.fit.n_to as f64);
        (0..=60)
            .map(|k| a * (b / a).powf(k as f64 / 60.0))
            .map(|n| {
                (
                    n,
                    (self.fit.loglog_intercept + self.fit.loglog_slope * n.ln()).exp(),
                )
            })
            .collect()
    }

    fn legend(&self) -> String {
        let iv = self.fit.slope_interval;
        format!(
            "{}: {}, slope {:.3}, {:.0} % interval [{:.3}, {:.3}]",
            self.claim,
            self.name,
            self.fit.loglog_slope,
            100.0 * iv.level,
            iv.lo,
            iv.hi
        )
    }

    fn is_fitted(&self, n: f64) -> bool {
        n >= self.fit.n_from as f64 && n <= self.fit.n_to as f64
    }
}

/// Draws one family on `chart` with `y(n, L)` on the vertical axis: filled
/// markers at the fit sizes, hollow ones below them, the fit's curve, and
/// (when `labelled`) its legend entry.
fn draw_family<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    f: &Family,
    y: fn(f64, f64) -> f64,
    labelled: bool,
) -> anyhow::Result<()>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for &(n, l) in &f.lengths {
        // Sizes below the fit range are drawn faded: shown, not fitted.
        let c = if f.is_fitted(n) {
            f.colour.to_rgba()
        } else {
            f.colour.mix(0.35)
        };
        let at = (n, y(n, l));
        match f.marker {
            Marker::Circle => chart.draw_series([Circle::new(at, 4, c.filled())]),
            Marker::Triangle => chart.draw_series([TriangleMarker::new(at, 5, c.filled())]),
            Marker::Cross => chart.draw_series([Cross::new(at, 4, c.stroke_width(2))]),
        }
        .map_err(plot_err)?;
    }
    let c = f.colour;
    let curve = f.fit_curve().into_iter().map(|(n, l)| (n, y(n, l)));
    let series = chart
        .draw_series(LineSeries::new(curve, c.stroke_width(2)))
        .map_err(plot_err)?;
    if labelled {
        let anno = series.label(f.legend());
        let line = move || PathElement::new(vec![(0, 0), (24, 0)], c.stroke_width(2));
        match f.marker {
            Marker::Circle => anno.legend(move |at| {
                EmptyElement::at(at) + line() + Circle::new((12, 0), 4, c.filled())
            }),
            Marker::Triangle => anno.legend(move |at| {
                EmptyElement::at(at) + line() + TriangleMarker::new((12, 0), 5, c.filled())
            }),
            Marker::Cross => anno.legend(move |at| {
                EmptyElement::at(at) + line() + Cross::new((12, 0), 4, c.stroke_width(2))
            }),
        };
    }
    Ok(())
}

/// A chart with a log n axis.
type LogNChart<'a, DB, Y> = ChartContext<'a, DB, Cartesian2d<LogCoord<f64>, Y>>;

/// A chart on `area` with log x from `n` and y from `y`.
fn log_chart<'a, DB, YR>(
    area: &'a DrawingArea<DB, Shift>,
    caption: Option<&str>,
    n: (f64, f64),
    y: YR,
    y_desc: &str,
) -> anyhow::Result<LogNChart<'a, DB, YR::CoordDescType>>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
    YR: AsRangedCoord<Value = f64>,
    YR::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let mut b = ChartBuilder::on(area);
    if let Some(c) = caption {
        b.caption(c, ("sans-serif", 24).into_font());
    }
    let mut chart = b
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(65)
        .build_cartesian_2d((n.0..n.1).log_scale(), y)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc("n (drones)")
        .y_desc(y_desc)
        .x_label_formatter(&|n| format!("{n:.0}"))
        .y_label_formatter(&|v| format!("{v:.1}"))
        .label_style(("sans-serif", 16).into_font())
        .draw()
        .map_err(plot_err)?;
    Ok(chart)
}

impl Figure for GrowthLawFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let (top, bottom) = root.split_vertically(600);
        let n = self.n_range();
        let hex = hexagonal_constant();
        let grey = RGBColor(120, 120, 120);
        let reference = |chart_y: fn(f64, f64) -> f64| {
            (0..=60)
                .map(move |k| n.0 * (n.1 / n.0).powf(k as f64 / 60.0))
                .map(move |x| (x, chart_y(x, hex * x.sqrt())))
        };

        let length: fn(f64, f64) -> f64 = |_, l| l;
        let (lo, hi) = self.y_range(length, 1.3);
        let mut upper = log_chart(
            &top,
            Some("Growth law: path length vs n, log-log (slopes fitted over the filled points)"),
            n,
            (lo..hi).log_scale(),
            "path length (rad)",
        )?;
        for f in &self.families {
            draw_family(&mut upper, f, length, true)?;
        }
        upper
            .draw_series(DashedLineSeries::new(
                reference(length),
                8,
                5,
                grey.stroke_width(1),
            ))
            .map_err(plot_err)?
            .label(format!(
                "slope 1/2 reference: hexagonal lattice {hex:.3} sqrt(n)"
            ))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], grey));
        upper
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(plot_err)?
            .label("faded: below fit_min_n, not fitted")
            .legend(|(x, y)| Circle::new((x + 12, y), 4, BLACK.mix(0.35).filled()));
        turret_pipeline::figure::draw_legend(&mut upper, SeriesLabelPosition::UpperLeft, 15)?;

        let compensated: fn(f64, f64) -> f64 = |n, l| l / n.sqrt();
        let (lo, hi) = self.y_range(compensated, 1.0);
        let pad = 0.05 * (hi - lo).max(hex - lo).max(0.1);
        let mut lower = log_chart(
            &bottom,
            None,
            n,
            (lo - pad).min(hex - pad)..(hi + pad).max(hex + pad),
            "length / sqrt(n) (rad)",
        )?;
        for f in &self.families {
            draw_family(&mut lower, f, compensated, false)?;
        }
        lower
            .draw_series(DashedLineSeries::new(
                reference(compensated),
                8,
                5,
                grey.stroke_width(1),
            ))
            .map_err(plot_err)?;
        Ok(())
    }
}
