//! What the stage's figure and recording draw from a DEM: a hillshade
//! (the shaded-relief base map of the Fig. 2 inset) and a triangle mesh of
//! the terrain in local metres (the rerun recording's 3D terrain).

use crate::dem::Dem;
use crate::geodesy::{EARTH_RADIUS_M, LocalFrame};

/// Lambertian hillshade in [0, 1] for every cell (row-major), lit from
/// compass `azimuth_deg` at `altitude_deg` above the horizon. Slopes are
/// central differences in metres (one-sided at the border).
pub fn hillshade(dem: &Dem, azimuth_deg: f64, altitude_deg: f64) -> Vec<f64> {
    let cell_m = EARTH_RADIUS_M * dem.cellsize_deg().to_radians();
    let (az, alt) = (azimuth_deg.to_radians(), altitude_deg.to_radians());
    // Unit vector towards the light: east, north, up.
    let light = [az.sin() * alt.cos(), az.cos() * alt.cos(), alt.sin()];
    let (nr, nc) = (dem.nrows(), dem.ncols());
    let mut out = Vec::with_capacity(nr * nc);
    for r in 0..nr {
        let lat = dem.cell_centre(r, 0).lat_deg.to_radians();
        let (dx, dy) = (cell_m * lat.cos(), cell_m);
        for c in 0..nc {
            let (c0, c1) = (c.saturating_sub(1), (c + 1).min(nc - 1));
            let (r0, r1) = (r.saturating_sub(1), (r + 1).min(nr - 1));
            let dzdx = (dem.at(r, c1) - dem.at(r, c0)) / (dx * (c1 - c0) as f64);
            // Rows grow south, so north is towards r0.
            let dzdy = (dem.at(r0, c) - dem.at(r1, c)) / (dy * (r1 - r0) as f64);
            let n = [-dzdx, -dzdy, 1.0];
            let norm = (n[0] * n[0] + n[1] * n[1] + 1.0).sqrt();
            let lit = (n[0] * light[0] + n[1] * light[1] + n[2] * light[2]) / norm;
            out.push(lit.max(0.0));
        }
    }
    out
}

/// A triangle mesh of the terrain: every `stride`-th post as a vertex at
/// `[east, north, elevation]` metres in `frame`, two triangles per quad
/// (counter-clockwise seen from above).
#[derive(Debug, Clone, PartialEq)]
pub struct TerrainMesh {
    pub vertices: Vec<[f32; 3]>,
    pub triangles: Vec<[u32; 3]>,
    /// DEM `(row, col)` of each vertex, to colour it from a cell mask.
    pub cells: Vec<(usize, usize)>,
}

pub fn terrain_mesh(dem: &Dem, frame: &LocalFrame, stride: usize) -> TerrainMesh {
    assert!(stride >= 1, "stride must be at least 1");
    let rows: Vec<usize> = (0..dem.nrows()).step_by(stride).collect();
    let cols: Vec<usize> = (0..dem.ncols()).step_by(stride).collect();
    let mut m = TerrainMesh {
        vertices: Vec::with_capacity(rows.len() * cols.len()),
        triangles: Vec::new(),
        cells: Vec::with_capacity(rows.len() * cols.len()),
    };
    for &r in &rows {
        for &c in &cols {
            let [e, n] = frame.to_local(dem.cell_centre(r, c));
            m.vertices.push([e as f32, n as f32, dem.at(r, c) as f32]);
            m.cells.push((r, c));
        }
    }
    let w = cols.len() as u32;
    for i in 0..rows.len() as u32 - 1 {
        for j in 0..w - 1 {
            // Row i is north of row i + 1: (i, j) -> (i+1, j) -> (i+1, j+1)
            // runs south, then east, then north: counter-clockwise from above.
            let (a, b, c, d) = (
                i * w + j,
                (i + 1) * w + j,
                (i + 1) * w + j + 1,
                i * w + j + 1,
            );
            m.triangles.push([a, b, c]);
            m.triangles.push([a, c, d]);
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_slope_facing_the_light_is_lit_by_the_cosine() {
        // A plane rising to the west at 45 degrees faces east: lit from the
        // east at 45 the light falls straight onto it (1.0); from the west it
        // grazes (0).
        let cell = 1.0 / 1200.0;
        let dem0 = Dem::from_fn(5, 5, -84.0, 0.0, cell, |_, _| 0.0);
        let dx =
            EARTH_RADIUS_M * cell.to_radians() * dem0.cell_centre(2, 0).lat_deg.to_radians().cos();
        let dem = Dem::from_fn(5, 5, -84.0, 0.0, cell, |_, c| 1000.0 - c as f64 * dx);
        let h = hillshade(&dem, 90.0, 45.0);
        assert!((h[2 * 5 + 2] - 1.0).abs() < 1e-3, "{}", h[12]);
        let h = hillshade(&dem, 270.0, 45.0);
        assert!(h[12] < 1e-3, "{}", h[12]);
        // Flat ground: sin(altitude).
        let h = hillshade(&dem0, 123.0, 30.0);
        assert!(h.iter().all(|v| (v - 0.5).abs() < 1e-12));
    }

    #[test]
    fn mesh_has_two_upward_triangles_per_quad() {
        let dem = Dem::from_fn(5, 7, -84.0, 36.0, 1.0 / 1200.0, |r, c| (r + c) as f64);
        let frame = LocalFrame::new(dem.cell_centre(2, 3));
        let m = terrain_mesh(&dem, &frame, 2);
        assert_eq!(m.vertices.len(), 3 * 4);
        assert_eq!(m.triangles.len(), 2 * 2 * 3);
        for t in &m.triangles {
            let [a, b, c] = t.map(|i| m.vertices[i as usize]);
            let cross_z = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
            assert!(cross_z > 0.0, "counter-clockwise from above");
        }
        assert_eq!(m.cells[1], (0, 2));
    }
}
