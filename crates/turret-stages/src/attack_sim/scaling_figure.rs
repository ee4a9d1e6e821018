//! `fig-scaling`: the survivability-against-n claim's data on log-log axes,
//! the max start distance of every formation and strategy at each drone
//! count beside top speed times the gun's static tour through the same
//! formation, with a sqrt(n) slope for reference.

use plotters::coord::Shift;
use plotters::prelude::*;
use turret_pipeline::figure::{FONT_FAMILY, Figure, plot_err};
use turret_sim::{Formation, Strategy};

use super::compute::ScalingRun;
use super::palette::formation_colour;

pub struct ScalingFigure {
    pub series: Vec<Series>,
}

/// One curve: label, colour, dashed, line width and its (n, metres) points.
pub struct Series {
    pub label: String,
    pub color: RGBColor,
    pub dashed: bool,
    pub width: u32,
    pub points: Vec<(f64, f64)>,
}

/// `c` mixed half-way to white (the reference curves).
fn pale(c: RGBColor) -> RGBColor {
    let mix = |v: u8| v + (255 - v) / 2;
    RGBColor(mix(c.0), mix(c.1), mix(c.2))
}

impl ScalingFigure {
    /// Solid: max start distance, direct; dashed: indirect; thin and pale:
    /// top speed times the static tour time.
    pub fn new(runs: &[ScalingRun], formations: &[Formation], top_speed: f64) -> Self {
        let points = |f: Formation, s: Strategy, y: &dyn Fn(&ScalingRun) -> f64| {
            runs.iter()
                .filter(|r| r.search.case.formation == f && r.search.case.strategy == s)
                .map(|r| (r.n as f64, y(r)))
                .filter(|p| p.1 > 0.0)
                .collect::<Vec<_>>()
        };
        let mut series = Vec::new();
        for &f in formations {
            for s in Strategy::ALL {
                let label = format!("{} {}: max start distance", f.name(), s.name());
                let pts = points(f, s, &|r| r.search.max_distance);
                series.push(Series {
                    label,
                    color: formation_colour(f),
                    dashed: s == Strategy::Indirect,
                    width: 2,
                    points: pts,
                });
            }
            let label = format!("{}: top speed x static tour", f.name());
            let pts = points(f, Strategy::Direct, &|r| top_speed * r.tour_s);
            series.push(Series {
                label,
                color: pale(formation_colour(f)),
                dashed: false,
                width: 1,
                points: pts,
            });
        }
        Self { series }
    }

    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let all = self.series.iter().flat_map(|s| s.points.iter().copied());
        let (mut n, mut y) = ((f64::MAX, f64::MIN), (f64::MAX, f64::MIN));
        for (a, b) in all {
            n = (n.0.min(a), n.1.max(a));
            y = (y.0.min(b), y.1.max(b));
        }
        ((n.0 * 0.9, n.1 * 1.1), (y.0 * 0.8, y.1 * 2.0))
    }
}

impl Figure for ScalingFigure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let (n, y) = self.ranges();
        let mut chart = ChartBuilder::on(root)
            .caption(
                "Survivability vs drone count at xi = 0 (log-log)",
                (FONT_FAMILY, 22).into_font(),
            )
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d((n.0..n.1).log_scale(), (y.0..y.1).log_scale())
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc("n (drones)")
            .y_desc("distance (m)")
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .label_style((FONT_FAMILY, 15).into_font())
            .draw()
            .map_err(plot_err)?;
        for Series {
            label,
            color,
            dashed,
            width,
            points: pts,
        } in &self.series
        {
            let (style, dashed) = (color.stroke_width(*width), *dashed);
            if dashed {
                chart
                    .draw_series(DashedLineSeries::new(pts.iter().copied(), 7, 4, style))
                    .map_err(plot_err)?
            } else {
                chart
                    .draw_series(LineSeries::new(pts.iter().copied(), style))
                    .map_err(plot_err)?
            }
            .label(label.clone())
            .legend(move |(x, y)| {
                // Two strokes, with a gap for a dashed series.
                let gap = if dashed { 3 } else { 0 };
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (10 - gap, 0)], style)
                    + PathElement::new(vec![(10 + gap, 0), (20, 0)], style)
            });
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))
                .map_err(plot_err)?;
        }
        // A sqrt(n) line through the lowest series' first point, for the slope.
        let start = (n.0 / 0.9, y.0 / 0.8);
        let grey = RGBColor(120, 120, 120);
        chart
            .draw_series(LineSeries::new(
                (0..=20).map(|k| {
                    let x = start.0 * (n.1 / 1.1 / start.0).powf(f64::from(k) / 20.0);
                    (x, start.1 * (x / start.0).sqrt())
                }),
                grey.stroke_width(1),
            ))
            .map_err(plot_err)?
            .label("slope 1/2 (sqrt n)")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey));
        turret_pipeline::figure::draw_legend(&mut chart, SeriesLabelPosition::UpperLeft, 13)?;
        Ok(())
    }
}
