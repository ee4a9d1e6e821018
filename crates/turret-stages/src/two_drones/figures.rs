//! Figures of Fig. 5: `fig-r-max` (r_max / v against alpha1, one curve per
//! family, the general optimum as points) and `fig-optimal-paths` (the four
//! replayed engagements, one panel each).

use std::f64::consts::PI;

use plotters::coord::Shift;
use plotters::prelude::*;
use turret_theory::two_drones::strategies::{Family, Optimum, TangentSide};

use super::compute::{Engagement, RMaxRow, Results};
use super::params::Params;
use turret_pipeline::figure::{FONT_FAMILY, Figure, plot_err};
use turret_pipeline::outputs::Outputs;

/// `fig-r-max` and `fig-optimal-paths`.
pub(super) fn draw(p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    out.figure(
        "fig-r-max",
        (1000, 650),
        &RMaxFigure::new(p, &r.rows, r.hybrid_limit, &r.transition_peak),
    )?;
    out.figure(
        "fig-optimal-paths",
        (1000, 1000),
        &PathsFigure::new(p, &r.engagements),
    )
}

/// Colours per family (hybrid, transition and tangent as in the paper).
pub(super) fn family_color(f: Family) -> RGBColor {
    match f {
        Family::Radial => RGBColor(128, 128, 128),
        Family::Tangent(TangentSide::OwnBearing) => RGBColor(190, 215, 140),
        Family::Tangent(TangentSide::TurretTurn) | Family::TangentFreeLeg => RGBColor(147, 181, 70),
        Family::Hybrid => RGBColor(217, 142, 32),
        Family::Transition => RGBColor(86, 116, 170),
    }
}

pub(super) struct RMaxFigure {
    curves: Vec<(Family, Vec<(f64, f64)>)>,
    general: Vec<(f64, f64)>,
    limit: f64,
    peak: (f64, f64),
    caption: String,
}

impl RMaxFigure {
    pub(super) fn new(p: &Params, rows: &[RMaxRow], limit: f64, peak: &Optimum) -> Self {
        let curves = Family::ALL
            .iter()
            .enumerate()
            .map(|(k, f)| (*f, rows.iter().map(|r| (r.alpha1, r.family[k])).collect()))
            .collect();
        let general = rows
            .iter()
            .filter_map(|r| r.general.as_ref().map(|g| (r.alpha1, g.0)))
            .collect();
        RMaxFigure {
            curves,
            general,
            limit,
            peak: (peak.alpha1, peak.r_max / p.v),
            caption: format!(
                "Two drones: r_max / v against alpha1 (first target: {:?})",
                p.first_target
            ),
        }
    }
}

impl Figure for RMaxFigure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let mut chart = ChartBuilder::on(root)
            .caption(&self.caption, (FONT_FAMILY, 22))
            .margin(20)
            .x_label_area_size(45)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..PI, 1.0..7.0)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc("alpha1 (rad, CCW from the initial aim)")
            .y_desc("r_max / v")
            .label_style((FONT_FAMILY, 14))
            .draw()
            .map_err(plot_err)?;
        for (f, pts) in &self.curves {
            let c = family_color(*f);
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(2)))
                .map_err(plot_err)?
                .label(f.name())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
        }
        chart
            .draw_series(
                self.general
                    .iter()
                    .map(|&(a, r)| Circle::new((a, r), 2, BLACK.stroke_width(1))),
            )
            .map_err(plot_err)?
            .label("general optimiser")
            .legend(|(x, y)| Circle::new((x + 10, y), 2, BLACK.stroke_width(1)));
        chart
            .draw_series(DashedLineSeries::new(
                [(self.limit, 1.0), (self.limit, 7.0)],
                6,
                5,
                RED.stroke_width(1),
            ))
            .map_err(plot_err)?
            .label(format!("hybrid limit {:.4}", self.limit))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        chart
            .draw_series(std::iter::once(TriangleMarker::new(
                self.peak,
                7,
                BLUE.filled(),
            )))
            .map_err(plot_err)?
            .label(format!(
                "transition max {:.4} at {:.4}",
                self.peak.1, self.peak.0
            ))
            .legend(|(x, y)| TriangleMarker::new((x + 10, y), 5, BLUE.filled()));
        turret_pipeline::figure::draw_legend(&mut chart, SeriesLabelPosition::LowerMiddle, 14)?;
        Ok(())
    }
}

pub(super) struct PathsFigure {
    panels: Vec<Panel>,
}

struct Panel {
    title: String,
    color: RGBColor,
    v: f64,
    paths: [Vec<(f64, f64)>; 2],
    deaths: Vec<(f64, f64)>,
    /// Drone 1's reachable disc at its death (the stay-alive circle).
    stay_alive: Option<((f64, f64), f64)>,
    extent: f64,
}

impl PathsFigure {
    pub(super) fn new(p: &Params, es: &[Engagement]) -> Self {
        let panels = es
            .iter()
            .map(|e| {
                let mut paths = [vec![], vec![]];
                let mut last: [Option<(f64, f64)>; 2] = [None, None];
                let mut deaths = vec![];
                for f in &e.at.frames {
                    for i in 0..2 {
                        match f.drones[i] {
                            Some(q) => {
                                paths[i].push((q.x, q.y));
                                last[i] = Some((q.x, q.y));
                            }
                            None => {
                                if let Some(d) = last[i].take() {
                                    deaths.push(d);
                                }
                            }
                        }
                    }
                }
                let t1 = e.at.deaths.iter().find(|d| d.0 == 0).map(|d| d.1);
                let s = e.legs[0].start;
                Panel {
                    title: format!(
                        "alpha1 = {}: {} (r_max = {:.4} v)",
                        e.alpha1,
                        e.family.name(),
                        e.r_max / p.v
                    ),
                    color: family_color(e.family),
                    v: p.v,
                    paths,
                    deaths,
                    stay_alive: t1.map(|t| ((s.x, s.y), p.v * t)),
                    extent: 1.1 * e.r_max,
                }
            })
            .collect();
        PathsFigure { panels }
    }
}

impl Figure for PathsFigure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let n = self.panels.len().max(1);
        let cols = if n > 1 { 2 } else { 1 };
        let areas = root.split_evenly((n.div_ceil(cols), cols));
        for (panel, area) in self.panels.iter().zip(areas.iter()) {
            let e = panel.extent;
            let mut chart = ChartBuilder::on(area)
                .caption(&panel.title, (FONT_FAMILY, 16))
                .margin(10)
                .x_label_area_size(25)
                .y_label_area_size(30)
                .build_cartesian_2d(-e..e, -e..e)
                .map_err(plot_err)?;
            chart
                .configure_mesh()
                .label_style((FONT_FAMILY, 11))
                .light_line_style(WHITE)
                .draw()
                .map_err(plot_err)?;
            let circle = |c: (f64, f64), r: f64| {
                (0..=180).map(move |k| {
                    let a = 2.0 * PI * k as f64 / 180.0;
                    (c.0 + r * a.cos(), c.1 + r * a.sin())
                })
            };
            chart
                .draw_series(LineSeries::new(
                    circle((0.0, 0.0), panel.v),
                    BLACK.stroke_width(2),
                ))
                .map_err(plot_err)?;
            if let Some((c, r)) = panel.stay_alive {
                chart
                    .draw_series(LineSeries::new(
                        circle(c, r),
                        RGBColor(180, 180, 180).stroke_width(1),
                    ))
                    .map_err(plot_err)?;
            }
            chart
                .draw_series(DashedLineSeries::new(
                    [(0.0, 0.0), (e, 0.0)],
                    6,
                    5,
                    BLACK.stroke_width(1),
                ))
                .map_err(plot_err)?;
            for (i, path) in panel.paths.iter().enumerate() {
                let c = if i == 0 {
                    panel.color
                } else {
                    RGBColor(60, 60, 60)
                };
                chart
                    .draw_series(LineSeries::new(path.iter().copied(), c.stroke_width(2)))
                    .map_err(plot_err)?;
                if let Some(&s) = path.first() {
                    chart
                        .draw_series(std::iter::once(Text::new(
                            format!("{}", i + 1),
                            s,
                            (FONT_FAMILY, 14).into_font().color(&c),
                        )))
                        .map_err(plot_err)?;
                }
            }
            chart
                .draw_series(
                    panel
                        .deaths
                        .iter()
                        .map(|&d| Cross::new(d, 6, RED.stroke_width(2))),
                )
                .map_err(plot_err)?;
        }
        Ok(())
    }
}
