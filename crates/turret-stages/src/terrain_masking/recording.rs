//! The rerun recording of the inset: the terrain around the radar as a 3D
//! mesh coloured by the lowest drone height that sees each post (the
//! figure's colours), the radar on its tower, and the first-detection
//! outline of every drone height draped over the terrain, all under `inset/`.

use rerun::{Color, LineStrips3D, Mesh3D, Points3D};
use turret_pipeline::prelude::*;
use turret_terrain::LocalFrame;

use super::compute::Results;
use super::figures::{height_colour, lowest_visible};
use super::params::Params;

/// Relief is exaggerated so 30 km of terrain with 800 m of relief does not
/// look flat; the view's name says so.
const VERTICAL_EXAGGERATION: f32 = 3.0;

pub(super) fn record(p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    // The 3D terrain takes most of the width; the About text and the colour
    // key share a narrow column beside it.
    out.blueprint(
        rerun::blueprint::Horizontal::new([
            rerun::blueprint::Spatial3DView::new(format!(
                "Fig. 2 inset: terrain masking (metres, heights x{VERTICAL_EXAGGERATION})"
            ))
            .with_origin("inset")
            .into(),
            rerun::blueprint::Vertical::new([
                rerun::blueprint::TextDocumentView::new("About")
                    .with_origin("about")
                    .into(),
                rerun::blueprint::TextDocumentView::new("Colour key")
                    .with_origin("key")
                    .into(),
            ])
            .into(),
        ])
        .with_column_shares([3.0, 1.0]),
    )?;
    let rec = out.recording()?;
    let mut heights = p.drone_heights_m.clone();
    heights.sort_by(f64::total_cmp);
    rec.log_static("inset", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
    rec.log_static(
        "key",
        &rerun::TextDocument::from_markdown(colour_key(p, &heights)),
    )?;
    let ncols = r.viewshed.ncols();
    let z0 = r.site.ground_m as f32;
    let up = |z: f64| (z as f32 - z0) * VERTICAL_EXAGGERATION;
    let m = &r.mesh;
    let colours: Vec<Color> = m
        .cells
        .iter()
        .map(|&(row, col)| {
            let shade = 0.35 + 0.65 * r.hillshade[row * ncols + col];
            let c = lowest_visible(&heights, r.viewshed.min_height_m(row, col))
                .map_or((235, 235, 235), |k| height_colour(k, heights.len()));
            let t = |x: u8| (x as f64 * shade) as u8;
            Color::from_rgb(t(c.0), t(c.1), t(c.2))
        })
        .collect();
    rec.log_static(
        "inset/terrain",
        &Mesh3D::new(m.vertices.iter().map(|v| [v[0], v[1], up(v[2] as f64)]))
            .with_triangle_indices(m.triangles.iter().copied())
            .with_vertex_colors(colours),
    )?;
    let top = up(r.site.antenna_m);
    rec.log_static(
        "inset/radar",
        &Points3D::new([[0.0f32, 0.0, top]])
            .with_colors([Color::from_rgb(220, 0, 0)])
            .with_radii([150.0f32])
            .with_labels([format!("radar, {} m tower", p.antenna_height_m)]),
    )?;
    rec.log_static(
        "inset/tower",
        &LineStrips3D::new([[[0.0f32, 0.0, 0.0], [0.0, 0.0, top]]])
            .with_colors([Color::from_rgb(220, 0, 0)])
            .with_radii([30.0f32]),
    )?;
    record_outlines(p, r, &heights, rec)
}

/// Where each drone height is seen for good (first detection along each
/// azimuth), draped at that height over the terrain.
fn record_outlines(
    p: &Params,
    r: &Results,
    heights: &[f64],
    rec: &rerun::RecordingStream,
) -> anyhow::Result<()> {
    let dem = p.grid()?;
    let frame = LocalFrame::new(r.site.site.position);
    let z0 = r.site.ground_m;
    for hr in &r.heights {
        let k = heights.iter().position(|&h| h == hr.height_m).unwrap_or(0);
        let c = height_colour(k, heights.len());
        let mut ring: Vec<[f32; 3]> = hr
            .ranges
            .iter()
            .map(|d| {
                let az = d.azimuth_deg.to_radians();
                let en = [
                    d.first_detection_m * az.sin(),
                    d.first_detection_m * az.cos(),
                ];
                let ground = dem.bilinear(dem.to_grid(frame.to_lonlat(en))).unwrap_or(z0);
                let z = (ground + hr.height_m - z0) as f32 * VERTICAL_EXAGGERATION;
                [en[0] as f32, en[1] as f32, z]
            })
            .collect();
        ring.extend(ring.first().copied());
        rec.log_static(
            format!("inset/first_detection/h{}m", hr.height_m),
            &LineStrips3D::new([ring])
                .with_colors([Color::from_rgb(c.0 / 2, c.1 / 2, c.2 / 2)])
                .with_radii([25.0f32]),
        )?;
    }
    Ok(())
}

/// What the colours and lines of the 3D view mean.
fn colour_key(p: &Params, heights: &[f64]) -> String {
    let mut md = String::from(
        "Terrain around the radar, x = east, y = north (m), relief exaggerated \
         so the valleys show. Green: where a drone is visible from the radar's \
         antenna, darkest for the lowest drone height:\n\n",
    );
    let n = heights.len();
    for (k, h) in heights.iter().enumerate() {
        let shade = match k {
            0 => "darkest green".to_string(),
            k if k + 1 == n => "palest green".to_string(),
            k => format!("green, shade {} of {n} from dark", k + 1),
        };
        let lower = if k == 0 { "" } else { " (not lower)" };
        md.push_str(&format!("* {shade}: visible at {h} m{lower}\n"));
    }
    md.push_str(&format!(
        "* grey: hidden even at {} m\n\nRed: the radar on its {} m tower. \
         Lines `first_detection/h<height>`: along each azimuth, the distance \
         from which a drone at that height stays visible all the way in, drawn \
         at that height above the ground.",
        heights[heights.len() - 1],
        p.antenna_height_m
    ));
    md
}
