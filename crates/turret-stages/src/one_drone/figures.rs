//! `fig-safety-regions`: the paper's Fig. 2 (safety circle, radial region in
//! brown, tangent/involute region in purple, one tangent escape with p0,
//! p_perp and p_d).

use nalgebra::Vector2;
use plotters::coord::Shift;
use plotters::prelude::*;
use turret_theory::one_drone as od;

use super::compute::Results;
use super::params::Params;
use super::recording::{BROWN, PURPLE};
use turret_pipeline::figure::{FONT_FAMILY, Figure, plot_err};
use turret_pipeline::outputs::Outputs;

/// `fig-safety-regions`.
pub(super) fn draw(p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    out.figure("fig-safety-regions", (800, 800), &SafetyRegions::new(p, r))
}

pub(super) struct SafetyRegions {
    v: f64,
    circle: Vec<(f64, f64)>,
    radial: Vec<(f64, f64)>,
    involute: Vec<(f64, f64)>,
    p0: Vector2<f64>,
    escape: od::TangentEscape,
    extent: f64,
}

fn xy(p: Vector2<f64>) -> (f64, f64) {
    (p.x, p.y)
}

impl SafetyRegions {
    pub(super) fn new(p: &Params, r: &Results) -> Self {
        let to_xy = |pts: &[Vector2<f64>]| pts.iter().copied().map(xy).collect::<Vec<_>>();
        let start = &r.figure_escape;
        SafetyRegions {
            v: p.v,
            circle: to_xy(&r.curves.circle),
            radial: to_xy(&r.curves.radial),
            involute: to_xy(&r.curves.involute),
            p0: start.p0,
            escape: start.escape,
            extent: 1.1 * r.summary.behind_radius_tangent.max(start.p0.norm()),
        }
    }
}

impl Figure for SafetyRegions {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let (brown, purple) = (
            RGBColor(BROWN.0, BROWN.1, BROWN.2),
            RGBColor(PURPLE.0, PURPLE.1, PURPLE.2),
        );
        let e = self.extent;
        let mut chart = ChartBuilder::on(root)
            .caption(
                format!("Safety regions of one drone, v = {}", self.v),
                (FONT_FAMILY, 22),
            )
            .margin(20)
            .x_label_area_size(40)
            .y_label_area_size(40)
            .build_cartesian_2d(-e..e, -e..e)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc("x")
            .y_desc("y")
            .label_style((FONT_FAMILY, 14))
            .light_line_style(WHITE)
            .draw()
            .map_err(plot_err)?;

        // Regions, largest first so the smaller ones stay visible.
        for (pts, col, alpha) in [
            (&self.involute, purple, 0.15),
            (&self.radial, brown, 0.2),
            (&self.circle, BLACK, 0.12),
        ] {
            chart
                .draw_series(std::iter::once(Polygon::new(
                    pts.clone(),
                    col.mix(alpha).filled(),
                )))
                .map_err(plot_err)?;
        }
        let outlines = [
            (
                &self.involute,
                purple,
                "tangent region (involute), |gamma| <= gamma_max",
            ),
            (&self.radial, brown, "radial region v(1 + |alpha|)"),
            (&self.circle, BLACK, "safety circle, radius v"),
        ];
        for (pts, col, label) in outlines {
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), col.stroke_width(2)))
                .map_err(plot_err)?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2))
                });
        }
        self.draw_escape(&mut chart)?;
        turret_pipeline::figure::draw_legend(&mut chart, SeriesLabelPosition::LowerRight, 14)?;
        Ok(())
    }
}

impl SafetyRegions {
    fn draw_escape<DB: DrawingBackend>(
        &self,
        chart: &mut turret_pipeline::figure::XyChart<'_, DB>,
    ) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let e = &self.escape;
        let (p0, tp) = (self.p0, e.tangent_point);
        let grey = RGBColor(110, 110, 110);
        let blue = RGBColor(20, 90, 200);
        // Initial aim (along +x) and the radius to the tangent point.
        chart
            .draw_series(DashedLineSeries::new(
                [(0.0, 0.0), (self.extent, 0.0)],
                8,
                6,
                BLACK.stroke_width(1),
            ))
            .map_err(plot_err)?;
        chart
            .draw_series(LineSeries::new([(0.0, 0.0), xy(tp)], grey.stroke_width(1)))
            .map_err(plot_err)?;
        // Planned tangent leg, and the part flown before the kill.
        chart
            .draw_series(DashedLineSeries::new(
                [xy(p0), xy(tp)],
                6,
                5,
                blue.stroke_width(2),
            ))
            .map_err(plot_err)?;
        let end = e.kill_point.unwrap_or(tp);
        chart
            .draw_series(LineSeries::new([xy(p0), xy(end)], blue.stroke_width(3)))
            .map_err(plot_err)?
            .label("tangent escape (flown)")
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], blue.stroke_width(3))
            });
        if let (Some(pd), Some(t)) = (e.kill_point, e.kill_time) {
            // The aim ray at the kill time passes through p_d.
            let ray = pd * (self.extent / pd.norm());
            chart
                .draw_series(DashedLineSeries::new(
                    [(0.0, 0.0), xy(ray)],
                    8,
                    6,
                    RED.stroke_width(1),
                ))
                .map_err(plot_err)?;
            self.label(chart, pd, &format!("p_d (t_d = {t:.2})"), RED, true)?;
        }
        self.label(chart, p0, "p0", blue, true)?;
        self.label(chart, tp, "p_perp", blue, true)?;
        self.label(chart, 0.5 * tp, "v", grey, false)?;
        self.label(chart, Vector2::new(0.0, 0.0), "turret", BLACK, true)?;
        Ok(())
    }

    fn label<DB: DrawingBackend>(
        &self,
        chart: &mut turret_pipeline::figure::XyChart<'_, DB>,
        at: Vector2<f64>,
        text: &str,
        col: RGBColor,
        marker: bool,
    ) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let off = 0.03 * self.extent;
        if marker {
            chart
                .draw_series(std::iter::once(Circle::new(xy(at), 4, col.filled())))
                .map_err(plot_err)?;
        }
        chart
            .draw_series(std::iter::once(Text::new(
                text.to_string(),
                (at.x + off, at.y + off),
                (FONT_FAMILY, 16).into_font().color(&col),
            )))
            .map_err(plot_err)?;
        Ok(())
    }
}
