//! Fig. 9 a/b analogues: max start distance against the repulsion weight xi;
//! and `fig-scaling` (drawn by [`super::scaling_figure`]).

use plotters::coord::Shift;
use plotters::prelude::*;
use turret_pipeline::figure::{FONT_FAMILY, Figure, plot_err};
use turret_pipeline::prelude::*;
use turret_sim::{Formation, Strategy};

use super::claims::curve;
use super::compute::Results;
use super::palette::formation_colour;
use super::params::Params;
use super::scaling_figure::ScalingFigure;

/// `fig-direct-attack` and `fig-indirect-attack`.
pub fn draw(p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    for (strategy, name, title) in [
        (
            Strategy::Direct,
            "fig-direct-attack",
            "Direct attack: max start distance vs repulsion",
        ),
        (
            Strategy::Indirect,
            "fig-indirect-attack",
            "Indirect attack: max start distance vs repulsion",
        ),
    ] {
        let curves = p
            .formation_list()
            .into_iter()
            .map(|f| (f, curve(&r.sweep, f, strategy)))
            .collect();
        out.figure(
            name,
            (900, 600),
            &SweepFigure {
                title: title.to_string(),
                curves,
            },
        )?;
    }
    if !r.scaling.is_empty() {
        let fig = ScalingFigure::new(&r.scaling, &p.formation_list(), p.top_speed_m_s);
        out.figure("fig-scaling", (900, 650), &fig)?;
    }
    Ok(())
}

pub struct SweepFigure {
    pub title: String,
    /// (formation, (xi, max distance) points).
    pub curves: Vec<(Formation, Vec<(f64, f64)>)>,
}

/// Colour and whether the line is drawn heavy (the cylinder, as the paper's
/// solid black line).
fn style(f: Formation) -> (RGBColor, bool) {
    (formation_colour(f), f == Formation::Cylinder)
}

impl Figure for SweepFigure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let y_max = self
            .curves
            .iter()
            .flat_map(|(_, c)| c.iter().map(|p| p.1))
            .fold(1.0, f64::max)
            * 1.3; // headroom for the legend
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, (FONT_FAMILY, 22).into_font())
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..1.0, 0.0..y_max)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc("repulsion weight xi")
            .y_desc("max start distance d (m)")
            .label_style((FONT_FAMILY, 15).into_font())
            .draw()
            .map_err(plot_err)?;
        for &(f, ref pts) in &self.curves {
            let (color, solid) = style(f);
            let width = if solid { 3 } else { 2 };
            chart
                .draw_series(LineSeries::new(
                    pts.iter().copied(),
                    color.stroke_width(width),
                ))
                .map_err(plot_err)?
                .label(f.name())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(width))
                });
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 4, color.filled())))
                .map_err(plot_err)?;
        }
        turret_pipeline::figure::draw_legend(&mut chart, SeriesLabelPosition::UpperRight, 15)?;
        Ok(())
    }
}
