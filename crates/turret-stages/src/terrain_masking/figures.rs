//! `fig-terrain-masking`: the Fig. 2 inset rebuilt, a shaded-relief map of
//! the DEM around the radar with the cells a drone is visible at, coloured
//! by the lowest drone height that sees them, and the first-detection
//! outline of the claim height.

use plotters::coord::Shift;
use plotters::prelude::*;
use turret_pipeline::figure::{FONT_FAMILY, Figure, draw_legend, plot_err};
use turret_terrain::{Dem, GridPoint, LocalFrame};

use super::compute::Results;
use super::params::Params;
use turret_pipeline::outputs::Outputs;

/// `fig-terrain-masking`, `figure_pixels` square.
pub(super) fn draw(p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    let px = p.figure_pixels as u32;
    out.figure("fig-terrain-masking", (px, px), &Inset::new(p, r)?)
}

/// Layout of the chart inside the figure (pixels).
const CAPTION_PX: u32 = 40;
const MARGIN_PX: u32 = 15;
const X_LABELS_PX: u32 = 40;
const Y_LABELS_PX: u32 = 50;

/// Colour of "visible from the lowest height up", strongest for the lowest
/// drone, then paler: what hides a low drone shows best.
pub(super) fn height_colour(i: usize, n: usize) -> (u8, u8, u8) {
    const RAMP: [(f64, f64, f64); 2] = [(0.0, 90.0, 40.0), (200.0, 235.0, 120.0)];
    let t = if n <= 1 {
        0.0
    } else {
        i as f64 / (n - 1) as f64
    };
    let mix = |a: f64, b: f64| (a + t * (b - a)).round() as u8;
    (
        mix(RAMP[0].0, RAMP[1].0),
        mix(RAMP[0].1, RAMP[1].1),
        mix(RAMP[0].2, RAMP[1].2),
    )
}

/// Index of the lowest height (ascending list) at which a cell whose
/// threshold is `min_h` is visible, if any.
pub(super) fn lowest_visible(sorted_heights: &[f64], min_h: f64) -> Option<usize> {
    sorted_heights.iter().position(|&h| h >= min_h)
}

pub(super) struct Inset {
    /// Map extent in km east and north of the site.
    x: (f64, f64),
    y: (f64, f64),
    /// The map raster (RGB), one pixel per plotting-area pixel.
    raster: Vec<u8>,
    raster_dim: (u32, u32),
    heights: Vec<f64>,
    claim_height_m: f64,
    outline_km: Vec<(f64, f64)>,
    antenna_height_m: f64,
}

impl Inset {
    pub(super) fn new(p: &Params, r: &Results) -> anyhow::Result<Self> {
        let dem = p.grid()?;
        let frame = LocalFrame::new(r.site.site.position);
        let size = p.figure_pixels as u32;
        let dim = (
            size - 2 * MARGIN_PX - Y_LABELS_PX,
            size - CAPTION_PX - 2 * MARGIN_PX - X_LABELS_PX,
        );
        let (x, y) = equal_aspect_extent(dem, &frame, dim);
        let mut heights = p.drone_heights_m.clone();
        heights.sort_by(f64::total_cmp);
        let raster = map_raster(dem, &frame, r, &heights, (x, y), dim);
        let claim = r.heights.iter().find(|h| h.height_m == p.claim_height_m);
        let outline_km = claim.map_or(Vec::new(), |h| {
            h.ranges
                .iter()
                .map(|d| {
                    let (az, km) = (d.azimuth_deg.to_radians(), d.first_detection_m / 1000.0);
                    (km * az.sin(), km * az.cos())
                })
                .collect()
        });
        Ok(Inset {
            x,
            y,
            raster,
            raster_dim: dim,
            heights,
            claim_height_m: p.claim_height_m,
            outline_km,
            antenna_height_m: p.antenna_height_m,
        })
    }
}

/// The DEM's extent in km around the site, padded so one km spans as many
/// pixels across as up (`dim` is the plotting area in pixels).
fn equal_aspect_extent(dem: &Dem, frame: &LocalFrame, dim: (u32, u32)) -> ((f64, f64), (f64, f64)) {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (r, c) in [
        (0, 0),
        (0, dem.ncols() - 1),
        (dem.nrows() - 1, 0),
        (dem.nrows() - 1, dem.ncols() - 1),
    ] {
        let [e, n] = frame.to_local(dem.cell_centre(r, c));
        (x0, x1, y0, y1) = (x0.min(e), x1.max(e), y0.min(n), y1.max(n));
    }
    let (x0, x1, y0, y1) = (x0 / 1e3, x1 / 1e3, y0 / 1e3, y1 / 1e3);
    let km_per_px = ((x1 - x0) / dim.0 as f64).max((y1 - y0) / dim.1 as f64) * 1.02;
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let (hw, hh) = (
        0.5 * km_per_px * dim.0 as f64,
        0.5 * km_per_px * dim.1 as f64,
    );
    ((cx - hw, cx + hw), (cy - hh, cy + hh))
}

/// Hillshade grey, tinted by the lowest visible height, sampled at the
/// nearest cell of each pixel centre; white off the DEM.
fn map_raster(
    dem: &Dem,
    frame: &LocalFrame,
    r: &Results,
    heights: &[f64],
    (x, y): ((f64, f64), (f64, f64)),
    (w, h): (u32, u32),
) -> Vec<u8> {
    let mut buf = Vec::with_capacity((w * h * 3) as usize);
    for j in 0..h {
        let north = 1e3 * (y.1 - (j as f64 + 0.5) / h as f64 * (y.1 - y.0));
        for i in 0..w {
            let east = 1e3 * (x.0 + (i as f64 + 0.5) / w as f64 * (x.1 - x.0));
            let g = dem.to_grid(frame.to_lonlat([east, north]));
            buf.extend_from_slice(&pixel(dem, r, heights, g));
        }
    }
    buf
}

fn pixel(dem: &Dem, r: &Results, heights: &[f64], g: GridPoint) -> [u8; 3] {
    let (row, col) = (g.row.round(), g.col.round());
    if row < 0.0 || col < 0.0 || row >= dem.nrows() as f64 || col >= dem.ncols() as f64 {
        return [255, 255, 255];
    }
    let (row, col) = (row as usize, col as usize);
    let shade = 0.35 + 0.65 * r.hillshade[row * dem.ncols() + col];
    let base = match lowest_visible(heights, r.viewshed.min_height_m(row, col)) {
        Some(k) => height_colour(k, heights.len()),
        None => (235, 235, 235),
    };
    let tint = |c: u8| (c as f64 * shade).round().clamp(0.0, 255.0) as u8;
    [tint(base.0), tint(base.1), tint(base.2)]
}

impl Figure for Inset {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let area = root.titled(
            &format!(
                "Terrain masking: where a radar on a {} m tower sees a drone",
                self.antenna_height_m
            ),
            (FONT_FAMILY, 20),
        );
        let area = area.map_err(plot_err)?;
        let mut chart = ChartBuilder::on(&area)
            .margin(MARGIN_PX)
            .x_label_area_size(X_LABELS_PX)
            .y_label_area_size(Y_LABELS_PX)
            .build_cartesian_2d(self.x.0..self.x.1, self.y.0..self.y.1)
            .map_err(plot_err)?;
        chart
            .draw_series(std::iter::once(
                BitMapElement::with_owned_buffer(
                    (self.x.0, self.y.1),
                    self.raster_dim,
                    self.raster.clone(),
                )
                .expect("raster is w x h x 3"),
            ))
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("east of the radar (km)")
            .y_desc("north of the radar (km)")
            .label_style((FONT_FAMILY, 13))
            .draw()
            .map_err(plot_err)?;
        self.draw_legend_entries(&mut chart)?;
        draw_legend(&mut chart, SeriesLabelPosition::LowerRight, 13)?;
        Ok(())
    }
}

impl Inset {
    fn draw_legend_entries<DB: DrawingBackend>(
        &self,
        chart: &mut turret_pipeline::figure::XyChart<'_, DB>,
    ) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let n = self.heights.len();
        for (k, h) in self.heights.iter().enumerate() {
            let c = height_colour(k, n);
            let col = RGBColor(c.0, c.1, c.2);
            let label = if k == 0 {
                format!("drone visible at {h} m")
            } else {
                format!("visible from {h} m up")
            };
            chart
                .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                .map_err(plot_err)?
                .label(label)
                .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 14, y + 6)], col.filled()));
        }
        let grey = RGBColor(200, 200, 200);
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(plot_err)?
            .label(format!(
                "hidden at {} m (shaded relief)",
                self.heights[n - 1]
            ))
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 14, y + 6)], grey.filled()));
        let mut ring = self.outline_km.clone();
        ring.extend(self.outline_km.first().copied());
        chart
            .draw_series(LineSeries::new(ring, BLACK.stroke_width(2)))
            .map_err(plot_err)?
            .label(format!(
                "seen for good from here in ({} m drone)",
                self.claim_height_m
            ))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], BLACK.stroke_width(2)));
        chart
            .draw_series(std::iter::once(TriangleMarker::new(
                (0.0, 0.0),
                8,
                RED.filled(),
            )))
            .map_err(plot_err)?
            .label("radar")
            .legend(|(x, y)| TriangleMarker::new((x + 7, y), 6, RED.filled()));
        Ok(())
    }
}
