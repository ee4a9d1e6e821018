//! Figure `fig-safety-regions-3d`: x-z cross-sections (the plane y = 0,
//! through the pan axis) of the four Fig. 6 regions, coloured pixel by pixel
//! from the membership tests themselves.

use super::analysis::NamedRun;
use super::{Params, Regions};
use crate::figure::{FONT_FAMILY, Figure, plot_err};
use nalgebra::Vector3;
use plotters::coord::Shift;
use plotters::prelude::*;

const RED: RGBColor = RGBColor(235, 120, 110);
const BLUE: RGBColor = RGBColor(120, 150, 235);
const PURPLE: RGBColor = RGBColor(170, 120, 200);

/// One panel: a title, a class per pixel (0 free, 1 red region, 2 blue
/// cones, 3 both) and the pan axis direction in the section plane.
struct Panel {
    title: String,
    classes: Vec<Vec<u8>>,
    axis: (f64, f64),
}

pub(super) struct CrossSections {
    panels: Vec<Panel>,
    half_width: f64,
    drones: Vec<(f64, f64, bool)>,
}

impl CrossSections {
    pub(super) fn new(p: &Params, r: &Regions, runs: &[NamedRun]) -> Self {
        let n = p.section_pixels;
        let w = p.section_half_width_m;
        let section = |f: &dyn Fn(&Vector3<f64>) -> u8| -> Vec<Vec<u8>> {
            (0..n)
                .map(|j| {
                    let z = w - 2.0 * w * (j as f64 + 0.5) / n as f64;
                    (0..n).map(|i| f(&Vector3::new(-w + 2.0 * w * (i as f64 + 0.5) / n as f64, 0.0, z))).collect()
                })
                .collect()
        };
        let cls = |red: bool, blue: bool| red as u8 + 2 * blue as u8;
        let axis = r.mount.pan_axis();
        let panels = vec![
            Panel {
                title: format!("A: geodesic rate, sphere r = {:.2} m", r.sphere.radius),
                classes: section(&|q| cls(r.sphere.contains(q), false)),
                axis: (0.0, 1.0),
            },
            Panel {
                title: format!("B: pan/tilt rates, cylinder r = {:.2} m", r.cylinder.pan_radius),
                classes: section(&|q| cls(r.cylinder.contains(q), false)),
                axis: (0.0, 1.0),
            },
            Panel {
                title: format!("C: tilt limits {:.0}..{:.0} deg, cones", p.tilt_min_deg, p.tilt_max_deg),
                classes: section(&|q| cls(r.cylinder.contains(q), r.cones.contains(q))),
                axis: (0.0, 1.0),
            },
            Panel {
                title: format!("D: mount tilted {:.0} deg", p.mount_tilt_deg),
                classes: section(&|q| cls(r.mount.cylinder_contains(&r.cylinder, q), r.mount.cones_contain(&r.cones, q))),
                axis: (axis.x, axis.z),
            },
        ];
        // the evasion drones, at the azimuth where they cross the section plane
        let drones = runs
            .iter()
            .filter(|nr| nr.name.ends_with("pan_tilt"))
            .map(|nr| (nr.cfg.drone_radius, nr.cfg.drone_height, nr.run.caught_at.is_none()))
            .collect();
        Self { panels, half_width: w, drones }
    }
}

impl Figure for CrossSections {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let (title, body) = root.split_vertically(50);
        title
            .draw_text(
                "Safety regions, cross-section y = 0 (red: turret too slow; blue: unreachable by tilt)",
                &(FONT_FAMILY, 20).into_font().color(&BLACK),
                (20, 15),
            )
            .map_err(plot_err)?;
        for (panel, area) in self.panels.iter().zip(body.split_evenly((2, 2))) {
            self.draw_panel(panel, &area)?;
        }
        Ok(())
    }
}

impl CrossSections {
    fn draw_panel<DB: DrawingBackend>(&self, panel: &Panel, area: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let w = self.half_width;
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, (FONT_FAMILY, 18))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(45)
            .build_cartesian_2d(-w..w, -w..w)
            .map_err(plot_err)?;
        chart.configure_mesh().x_desc("x (m)").y_desc("z (m)").label_style((FONT_FAMILY, 13)).draw().map_err(plot_err)?;
        // run-length rectangles per pixel row keep the SVG small
        let n = panel.classes.len();
        let px = 2.0 * w / n as f64;
        let mut rects = Vec::new();
        for (j, row) in panel.classes.iter().enumerate() {
            let z1 = w - j as f64 * px;
            let mut i = 0;
            while i < row.len() {
                let c = row[i];
                let start = i;
                while i < row.len() && row[i] == c {
                    i += 1;
                }
                let color = match c {
                    1 => RED,
                    2 => BLUE,
                    3 => PURPLE,
                    _ => continue,
                };
                let x0 = -w + start as f64 * px;
                rects.push(Rectangle::new([(x0, z1), (x0 + (i - start) as f64 * px, z1 - px)], color.filled()));
            }
        }
        chart.draw_series(rects).map_err(plot_err)?;
        // pan (= singular) axis and a schematic turret at the origin
        let (ax, az) = panel.axis;
        chart
            .draw_series(LineSeries::new([(-w * ax, -w * az), (w * ax, w * az)], BLACK.stroke_width(1)))
            .map_err(plot_err)?
            .label("pan axis")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 18, y)], BLACK));
        chart.draw_series([Circle::new((0.0, 0.0), 4, BLACK.filled())]).map_err(plot_err)?;
        if panel.title.starts_with('B') {
            for &(rho, h, escaped) in &self.drones {
                let color = if escaped { GREEN } else { BLACK };
                chart
                    .draw_series([Cross::new((rho, h), 6, color.stroke_width(2))])
                    .map_err(plot_err)?;
            }
        }
        chart
            .configure_series_labels()
            .label_font((FONT_FAMILY, 12))
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(plot_err)?;
        Ok(())
    }
}
