//! Figure `fig-safety-regions-3d`: x-z cross-sections (the plane y = 0,
//! through the pan axis) of the four Fig. 6 regions, coloured pixel by pixel
//! from the membership tests themselves.

use super::compute::Regions;
use super::compute::Results;
use super::params::Params;
use nalgebra::Vector3;
use plotters::coord::Shift;
use plotters::prelude::*;
use turret_pipeline::figure::{FONT_FAMILY, Figure, plot_err};
use turret_pipeline::outputs::Outputs;

/// `fig-safety-regions-3d`.
pub(super) fn draw(p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    out.figure(
        "fig-safety-regions-3d",
        (1200, 1000),
        &CrossSections::new(p, r),
    )
}

const RED: RGBColor = RGBColor(235, 120, 110);
const BLUE: RGBColor = RGBColor(120, 150, 235);
const PURPLE: RGBColor = RGBColor(170, 120, 200);

/// Which Fig. 6 panel.
#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Sphere,
    Cylinder,
    Cones,
    Tilted,
}

struct Panel {
    kind: Kind,
    title: String,
    /// Pan axis direction in the section plane (x, z).
    axis: (f64, f64),
}

pub(super) struct CrossSections {
    panels: Vec<Panel>,
    regions: Regions,
    half_height: f64,
    pixels: usize,
    drones: Vec<(f64, f64, bool)>,
}

impl CrossSections {
    pub(super) fn new(p: &Params, res: &Results) -> Self {
        let (r, runs) = (&res.regions, &res.runs);
        let axis = r.mount.pan_axis();
        let panels = vec![
            Panel {
                kind: Kind::Sphere,
                title: format!("A: geodesic rate, sphere r = {:.2} m", r.sphere.radius),
                axis: (0.0, 1.0),
            },
            Panel {
                kind: Kind::Cylinder,
                title: format!(
                    "B: pan/tilt rates, cylinder r = {:.2} m",
                    r.cylinder.pan_radius
                ),
                axis: (0.0, 1.0),
            },
            Panel {
                kind: Kind::Cones,
                title: format!(
                    "C: tilt limits {:.0}..{:.0} deg, cones",
                    p.tilt_min_deg, p.tilt_max_deg
                ),
                axis: (0.0, 1.0),
            },
            Panel {
                kind: Kind::Tilted,
                title: format!("D: mount tilted {:.0} deg", p.mount_tilt_deg),
                axis: (axis.x, axis.z),
            },
        ];
        // the evasion drones, where their circles cross the section plane
        let drones = runs
            .iter()
            .filter(|nr| nr.name.ends_with("pan_tilt"))
            .map(|nr| {
                (
                    nr.cfg.drone_radius,
                    nr.cfg.drone_height,
                    nr.run.caught_at.is_none(),
                )
            })
            .collect();
        Self {
            panels,
            regions: *r,
            half_height: p.section_half_width_m,
            pixels: p.section_pixels,
            drones,
        }
    }

    /// Pixel class from the membership tests: 0 free, 1 red, 2 blue, 3 both.
    fn class(&self, kind: Kind, q: &Vector3<f64>) -> u8 {
        let r = &self.regions;
        let (red, blue) = match kind {
            Kind::Sphere => (r.sphere.contains(q), false),
            Kind::Cylinder => (r.cylinder.contains(q), false),
            Kind::Cones => (r.cylinder.contains(q), r.cones.contains(q)),
            Kind::Tilted => (
                r.mount.cylinder_contains(&r.cylinder, q),
                r.mount.cones_contain(&r.cones, q),
            ),
        };
        red as u8 + 2 * blue as u8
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
    fn draw_panel<DB: DrawingBackend>(
        &self,
        panel: &Panel,
        area: &DrawingArea<DB, Shift>,
    ) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let w = self.half_height;
        // equal scales on x and z: widen the x range to the plot's aspect
        // (margins, label areas and caption as set below)
        let (aw, ah) = area.dim_in_pixel();
        let aspect = (aw as f64 - 75.0).max(1.0) / (ah as f64 - 85.0).max(1.0);
        let wx = w * aspect.max(0.2);
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, (FONT_FAMILY, 18))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(45)
            .build_cartesian_2d(-wx..wx, -w..w)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc("x (m)")
            .y_desc("z (m)")
            .label_style((FONT_FAMILY, 13))
            .draw()
            .map_err(plot_err)?;
        // run-length rectangles per pixel row keep the SVG small
        let nz = self.pixels;
        let nx = ((nz as f64) * wx / w).round().max(1.0) as usize;
        let px = 2.0 * w / nz as f64;
        let pxx = 2.0 * wx / nx as f64;
        let mut rects = Vec::new();
        for j in 0..nz {
            let z1 = w - j as f64 * px;
            let zc = z1 - 0.5 * px;
            let row: Vec<u8> = (0..nx)
                .map(|i| {
                    self.class(
                        panel.kind,
                        &Vector3::new(-wx + (i as f64 + 0.5) * pxx, 0.0, zc),
                    )
                })
                .collect();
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
                let x0 = -wx + start as f64 * pxx;
                rects.push(Rectangle::new(
                    [(x0, z1), (x0 + (i - start) as f64 * pxx, z1 - px)],
                    color.filled(),
                ));
            }
        }
        chart.draw_series(rects).map_err(plot_err)?;
        // pan (= singular) axis and a schematic turret at the origin
        let (ax, az) = panel.axis;
        // stay inside the plot: plotters clamps, rather than clips, outside points
        let t = (w / az.abs().max(1e-12)).min(wx / ax.abs().max(1e-12));
        chart
            .draw_series(LineSeries::new(
                [(-t * ax, -t * az), (t * ax, t * az)],
                BLACK.stroke_width(1),
            ))
            .map_err(plot_err)?
            .label("pan axis")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 18, y)], BLACK));
        chart
            .draw_series([Circle::new((0.0, 0.0), 4, BLACK.filled())])
            .map_err(plot_err)?;
        if panel.kind == Kind::Cylinder {
            for &(rho, h, escaped) in &self.drones {
                let (color, label) = if escaped {
                    (GREEN, "drone: evades")
                } else {
                    (BLACK, "drone: caught")
                };
                chart
                    .draw_series([Cross::new((rho, h), 6, color.stroke_width(2))])
                    .map_err(plot_err)?
                    .label(format!("{label} (rho = {rho:.1} m)"))
                    .legend(move |(x, y)| Cross::new((x + 9, y), 5, color.stroke_width(2)));
            }
        }
        turret_pipeline::figure::draw_legend(&mut chart, SeriesLabelPosition::UpperLeft, 12)?;
        Ok(())
    }
}
