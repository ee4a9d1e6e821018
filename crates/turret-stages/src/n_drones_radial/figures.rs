//! Figures: the Monte Carlo scatter of (optimal, greedy) lengths with the 95%
//! ellipses (like Fig. 3) and path length vs n on the paper's spacings (like
//! Fig. 4), each with the printed formula beside the run turrets.

use plotters::coord::Shift;
use plotters::prelude::*;
use std::f64::consts::{PI, TAU};
use turret_pipeline::figure::plot_err;
use turret_pipeline::prelude::*;

use super::compute::Results;
use super::compute::{LpRow, SpacingRow, Summary, Trial};
use super::params::Params;

pub fn draw(_p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    let mc = MonteCarloFigure {
        trials: &r.trials,
        summary: &r.summary,
    };
    out.figure("fig-monte-carlo", (1000, 900), &mc)?;
    let sp = SpacingFigure {
        rows: &r.spacings,
        lp: &r.lp,
    };
    out.figure("fig-spacing-paths", (1100, 800), &sp)
}

/// A colour per n along a hue ramp (blue for small n to red for large).
pub fn n_colour(n: usize, n_max: usize) -> HSLColor {
    let t = if n_max > 1 {
        (n - 1) as f64 / (n_max - 1) as f64
    } else {
        0.0
    };
    HSLColor(0.66 * (1.0 - t), 0.85, 0.45)
}

struct MonteCarloFigure<'a> {
    trials: &'a [Trial],
    summary: &'a [Summary],
}

impl Figure for MonteCarloFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let n_max = self.summary.iter().map(|s| s.n).max().unwrap_or(1);
        let mut chart = ChartBuilder::on(root)
            .caption(
                format!("Random bearings, n = 1..{n_max}: optimal vs greedy turret (95% ellipses)"),
                ("sans-serif", 24).into_font(),
            )
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(0f64..6.6, 0f64..6.6)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc("optimal turret path length (rad)")
            .y_desc("greedy turret path length (rad)")
            .label_style(("sans-serif", 16).into_font())
            .draw()
            .map_err(plot_err)?;
        let grey = RGBColor(120, 120, 120);
        chart
            .draw_series(LineSeries::new(
                vec![(0.0, 0.0), (6.6, 6.6)],
                grey.stroke_width(1),
            ))
            .map_err(plot_err)?
            .label("greedy = optimal")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey));
        let bound = vec![(TAU, 0.0), (TAU, TAU), (0.0, TAU)];
        chart
            .draw_series(DashedLineSeries::new(bound, 6, 4, BLACK.stroke_width(1)))
            .map_err(plot_err)?
            .label("2 pi")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        chart
            .draw_series(self.trials.iter().map(|t| {
                Circle::new(
                    (t.optimal, t.greedy),
                    2,
                    n_colour(t.n, n_max).mix(0.35).filled(),
                )
            }))
            .map_err(plot_err)?;
        let labelled = [1, 2, 5, 10, 15, 20];
        for s in self.summary {
            let c = n_colour(s.n, n_max);
            let outline: Vec<(f64, f64)> = s
                .ellipse
                .outline(120)
                .iter()
                .map(|q| (q[0], q[1]))
                .collect();
            let series = chart
                .draw_series(LineSeries::new(outline, c.stroke_width(2)))
                .map_err(plot_err)?;
            if labelled.contains(&s.n) || s.n == n_max {
                series.label(format!("n = {}", s.n)).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
            }
        }
        turret_pipeline::figure::draw_legend(&mut chart, SeriesLabelPosition::UpperLeft, 16)?;
        Ok(())
    }
}

struct SpacingFigure<'a> {
    rows: &'a [SpacingRow],
    lp: &'a [LpRow],
}

impl SpacingFigure<'_> {
    fn series(&self, spacing: &str, turret: &str, formula: bool) -> Vec<(f64, f64)> {
        self.rows
            .iter()
            .filter(|r| r.spacing == spacing && r.turret == turret)
            .map(|r| {
                (
                    r.n as f64,
                    if formula {
                        r.formula_length
                    } else {
                        r.simulated_length
                    },
                )
            })
            .collect()
    }
}

impl Figure for SpacingFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let n_max = self.rows.iter().map(|r| r.n).max().unwrap_or(1) as f64;
        let mut chart = ChartBuilder::on(root)
            .caption(
                "Turret path length on the paper's spacings",
                ("sans-serif", 24).into_font(),
            )
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(0.5f64..n_max + 0.5, 2.5f64..6.6)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc("n (drones)")
            .y_desc("turret path length (rad)")
            .x_labels(n_max as usize + 1)
            .x_label_formatter(&|x| format!("{x:.0}"))
            .label_style(("sans-serif", 16).into_font())
            .draw()
            .map_err(plot_err)?;
        for (level, name) in [(TAU, "2 pi"), (PI, "pi")] {
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(0.5, level), (n_max + 0.5, level)],
                    6,
                    4,
                    RGBColor(150, 150, 150).stroke_width(1),
                ))
                .map_err(plot_err)?
                .label(name)
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], RGBColor(150, 150, 150))
                });
        }
        let cases: [(&str, &str, &str, RGBColor); 4] = [
            (
                "greedy-exploit",
                "greedy",
                "greedy turret, spacing (8)",
                RGBColor(220, 120, 20),
            ),
            (
                "greedy-exploit",
                "optimal",
                "optimal turret, spacing (8)",
                RGBColor(30, 90, 200),
            ),
            (
                "doubling",
                "optimal",
                "optimal turret, doubling (10)",
                RGBColor(20, 150, 60),
            ),
            (
                "doubling",
                "greedy",
                "greedy turret, doubling (10)",
                RGBColor(150, 40, 160),
            ),
        ];
        for (spacing, turret, label, c) in cases {
            let run = self.series(spacing, turret, false);
            chart
                .draw_series(run.iter().map(|&q| Circle::new(q, 5, c.filled())))
                .map_err(plot_err)?
                .label(format!("{label}: run"))
                .legend(move |(x, y)| Circle::new((x + 10, y), 5, c.filled()));
            if turret == "greedy" && spacing == "doubling" {
                continue; // same printed formula as the optimal turret
            }
            let formula = self.series(spacing, turret, true);
            chart
                .draw_series(LineSeries::new(formula, c.stroke_width(2)))
                .map_err(plot_err)?
                .label(format!("{label}: printed formula"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
        }
        let lp: Vec<(f64, f64)> = self.lp.iter().map(|r| (r.n as f64, r.lp_optimum)).collect();
        chart
            .draw_series(lp.iter().map(|&q| Cross::new(q, 7, BLACK.stroke_width(2))))
            .map_err(plot_err)?
            .label("LP best spacing vs optimal turret")
            .legend(|(x, y)| Cross::new((x + 10, y), 6, BLACK.stroke_width(2)));
        turret_pipeline::figure::draw_legend(&mut chart, SeriesLabelPosition::MiddleRight, 15)?;
        Ok(())
    }
}
