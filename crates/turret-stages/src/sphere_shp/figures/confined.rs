//! `fig-confined-shorter` (claim `confined-shorter`): the SHP through n
//! Fibonacci points on a cap holding a fraction f of the sphere of
//! directions, against n points on the whole sphere (table `state_space`).
//! Upper panel: the lengths vs n, with `sqrt(f)` times the whole sphere's as
//! the even-spacing expectation (dashed). Lower panel: the ratio cap / sphere
//! that the claim judges (every one below 1), against `sqrt(f)`.

use plotters::coord::Shift;
use plotters::coord::combinators::WithKeyPoints;
use plotters::prelude::*;
use turret_pipeline::figure::plot_err;
use turret_pipeline::prelude::*;

use super::super::state_space::CapRow;
use super::{SPHERE_RGB, cap_rgb};

pub struct ConfinedFigure<'a> {
    pub caps: &'a [CapRow],
}

const SPHERE: RGBColor = rgb(SPHERE_RGB);

const fn rgb([r, g, b]: [u8; 3]) -> RGBColor {
    RGBColor(r, g, b)
}

impl ConfinedFigure<'_> {
    /// The cap fractions in table order.
    fn fractions(&self) -> Vec<f64> {
        let mut out: Vec<f64> = vec![];
        for c in self.caps {
            if !out.contains(&c.fraction) {
                out.push(c.fraction);
            }
        }
        out
    }

    fn of_fraction(&self, f: f64) -> impl Iterator<Item = &CapRow> {
        self.caps.iter().filter(move |c| c.fraction == f)
    }

    /// The whole sphere's SHP per n (every cap row carries it).
    fn sphere(&self) -> Vec<(f64, f64)> {
        let mut out: Vec<(f64, f64)> = vec![];
        for c in self.caps {
            if !out.iter().any(|q| q.0 == c.n as f64) {
                out.push((c.n as f64, c.sphere_length));
            }
        }
        out
    }

    fn n_range(&self) -> (f64, f64) {
        let ns = self.caps.iter().map(|c| c.n as f64);
        let (lo, hi) = ns.fold((f64::INFINITY, 0.0f64), |(lo, hi), n| {
            (lo.min(n), hi.max(n))
        });
        (lo / 1.25, hi * 1.25)
    }

    /// A log n axis with its ticks at the solved sizes (too few for log ticks).
    fn n_axis(&self) -> WithKeyPoints<LogCoord<f64>> {
        let n = self.n_range();
        let ticks = self.sphere().into_iter().map(|q| q.0).collect();
        (n.0..n.1).log_scale().with_key_points(ticks)
    }
}

fn cap_label(f: f64) -> String {
    format!("cap holding {f} of the sphere (z >= {:.2})", 1.0 - 2.0 * f)
}

impl Figure for ConfinedFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let (top, bottom) = root.split_vertically(540);
        let n = self.n_range();
        let sphere = self.sphere();
        let l_max = sphere.iter().map(|q| q.1).fold(0.0, f64::max);
        let l_min = self
            .caps
            .iter()
            .map(|c| c.cap_length)
            .fold(f64::INFINITY, f64::min);
        let mut upper = ChartBuilder::on(&top)
            .caption(
                "Drones confined to a cap: SHP length vs n",
                ("sans-serif", 24).into_font(),
            )
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(65)
            .build_cartesian_2d(self.n_axis(), (l_min / 1.3..l_max * 1.3).log_scale())
            .map_err(plot_err)?;
        upper
            .configure_mesh()
            .x_desc("n (drones)")
            .y_desc("SHP length (rad)")
            .x_label_formatter(&|n| format!("{n:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .label_style(("sans-serif", 16).into_font())
            .draw()
            .map_err(plot_err)?;
        let solid = |c: RGBColor, pts: Vec<(f64, f64)>| {
            LineSeries::new(pts, c.stroke_width(2)).point_size(4)
        };
        upper
            .draw_series(solid(SPHERE, sphere.clone()))
            .map_err(plot_err)?
            .label("whole sphere")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], SPHERE.stroke_width(2)));
        for (k, f) in self.fractions().into_iter().enumerate() {
            let c = rgb(cap_rgb(k));
            let cap: Vec<(f64, f64)> = self
                .of_fraction(f)
                .map(|r| (r.n as f64, r.cap_length))
                .collect();
            upper
                .draw_series(solid(c, cap))
                .map_err(plot_err)?
                .label(cap_label(f))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(2))
                });
            let expected = self
                .of_fraction(f)
                .map(|r| (r.n as f64, r.spacing_ratio() * r.sphere_length))
                .collect::<Vec<_>>();
            upper
                .draw_series(DashedLineSeries::new(expected, 6, 4, c.stroke_width(1)))
                .map_err(plot_err)?
                .label(format!("sqrt({f}) x whole sphere"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 8, y)], c.stroke_width(1))
                });
        }
        turret_pipeline::figure::draw_legend(&mut upper, SeriesLabelPosition::UpperLeft, 15)?;

        let mut lower = ChartBuilder::on(&bottom)
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(65)
            .build_cartesian_2d(self.n_axis(), 0.0..1.1)
            .map_err(plot_err)?;
        lower
            .configure_mesh()
            .x_desc("n (drones)")
            .y_desc("SHP ratio cap / whole sphere")
            .x_label_formatter(&|n| format!("{n:.0}"))
            .label_style(("sans-serif", 16).into_font())
            .draw()
            .map_err(plot_err)?;
        let red = RGBColor(200, 30, 30);
        lower
            .draw_series(LineSeries::new(
                [(n.0, 1.0), (n.1, 1.0)],
                red.stroke_width(2),
            ))
            .map_err(plot_err)?
            .label("claim: every ratio below 1")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], red.stroke_width(2)));
        for (k, f) in self.fractions().into_iter().enumerate() {
            let c = rgb(cap_rgb(k));
            let ratio: Vec<(f64, f64)> = self
                .of_fraction(f)
                .map(|r| (r.n as f64, r.ratio()))
                .collect();
            lower
                .draw_series(solid(c, ratio))
                .map_err(plot_err)?
                .label(format!("f = {f}"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(2))
                });
            lower
                .draw_series(DashedLineSeries::new(
                    [(n.0, f.sqrt()), (n.1, f.sqrt())],
                    6,
                    4,
                    c.stroke_width(1),
                ))
                .map_err(plot_err)?
                .label(format!("sqrt({f}) = {:.3}", f.sqrt()))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 8, y)], c.stroke_width(1))
                });
        }
        turret_pipeline::figure::draw_legend(&mut lower, SeriesLabelPosition::LowerRight, 15)?;
        Ok(())
    }
}
