//! Viewsheds on the DEM grid: for every cell, the lowest height above its
//! ground at which a drone is visible from the site; a viewshed for a drone
//! height is then the set of cells whose lowest visible height is at most it.
//!
//! Algorithm (per cell, exact for the model below, O(n^1.5) for n cells):
//! the path from the site to a cell centre is the straight segment between
//! them in grid space. It is cut at every crossing with a row or column line
//! of posts; on each piece the bilinear terrain is a quadratic in the path
//! parameter and its steepest slope ([`Earth::slope`]) has a closed form
//! ([`Segment`]). The horizon is the steepest slope over all pieces, and the
//! cell's lowest visible height follows from it.
//! Distance along the segment is `t` times the great-circle distance of its
//! end; over the 30 km of the Jacksboro DEM the segment departs from the
//! great circle by less than 15 m and the distance by less than 5 m, both
//! well under a cell. [`crate::los::line_of_sight`] is the independent
//! brute-force check.

use crate::dem::{Dem, GridPoint};
use crate::geodesy::{Earth, great_circle_distance_m};
use crate::los::{PlacedSite, min_visible_height};

/// Terrain at one crossing of a segment with a grid line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// Fraction of the way along the segment, in (0, 1).
    pub t: f64,
    pub point: GridPoint,
    pub ground_m: f64,
}

/// Crossings of the segment `a -> b` with the row and column lines of posts,
/// in order of `t` (the end points themselves excluded). Crossings outside
/// the posts are skipped.
pub fn crossings(dem: &Dem, a: GridPoint, b: GridPoint) -> Vec<Crossing> {
    breaks_between(a, b)
        .filter_map(|t| {
            let point = at(a, b, t);
            let ground_m = dem.bilinear(snap(point))?;
            Some(Crossing { t, point, ground_m })
        })
        .collect()
}

fn at(a: GridPoint, b: GridPoint, t: f64) -> GridPoint {
    GridPoint {
        row: a.row + t * (b.row - a.row),
        col: a.col + t * (b.col - a.col),
    }
}

/// Rounds a coordinate that is a whole number up to rounding error onto it,
/// so the bilinear lookup on a grid line uses exactly two posts.
pub(crate) fn snap(p: GridPoint) -> GridPoint {
    let s = |x: f64| {
        if (x - x.round()).abs() < 1e-9 {
            x.round()
        } else {
            x
        }
    };
    GridPoint {
        row: s(p.row),
        col: s(p.col),
    }
}

/// Increasing parameters `t` in (0, 1) where `x0 + t (x1 - x0)` is a whole
/// number (a site or target on a grid line up to rounding is not a crossing).
fn line_params(x0: f64, x1: f64) -> impl Iterator<Item = f64> {
    let span = x1 - x0;
    let (first, last) = if span > 0.0 {
        (x0.floor() as i64 + 1, x1.ceil() as i64 - 1)
    } else {
        (x0.ceil() as i64 - 1, x1.floor() as i64 + 1)
    };
    let n = if span == 0.0 {
        0
    } else {
        (last - first).abs() + 1
    };
    let step = if span > 0.0 { 1 } else { -1 };
    (0..n.max(0))
        .map(move |i| ((first + i * step) as f64 - x0) / span)
        .filter(|t| *t > 1e-9 && *t < 1.0 - 1e-9)
}

/// The crossing parameters of both line families, merged in increasing order
/// without allocating.
fn breaks_between(a: GridPoint, b: GridPoint) -> impl Iterator<Item = f64> {
    let mut cols = line_params(a.col, b.col).peekable();
    let mut rows = line_params(a.row, b.row).peekable();
    std::iter::from_fn(move || match (cols.peek(), rows.peek()) {
        (Some(&c), Some(&r)) => {
            if c <= r {
                cols.next()
            } else {
                rows.next()
            }
        }
        (Some(_), None) => cols.next(),
        (None, _) => rows.next(),
    })
}

/// The terrain under the straight grid segment from a site to a point, seen
/// from the site's antenna.
///
/// Between two successive crossings the segment stays inside one cell,
/// where the bilinear surface along it is a quadratic `z(t) = a + b t + q t^2`.
/// The slope `S(t) = (z(t) - z_A) / (t d) - t d / (2 k R)` then has at most
/// one interior critical point, `t*^2 = (a - z_A) / (q - d^2 / (2 k R))`
/// (from `S'(t) = 0`), so the steepest slope on the piece is the largest of
/// its two ends and `t*`: exact for the bilinear model, with no sampling.
pub struct Segment<'a> {
    dem: &'a Dem,
    earth: &'a Earth,
    a: GridPoint,
    b: GridPoint,
    /// Length (m), the great-circle distance of the end from the site.
    d: f64,
    antenna_m: f64,
}

/// The steepest terrain slopes on one piece of a [`Segment`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// Where the piece ends: a crossing, or 1 for the segment's end.
    pub t_end: f64,
    /// Steepest slope short of the far end (a target standing there).
    pub inner: f64,
    /// Slope of the terrain at the far end (`-inf` at the segment's end).
    pub far_end: f64,
}

impl<'a> Segment<'a> {
    pub fn new(dem: &'a Dem, earth: &'a Earth, site: &PlacedSite, b: GridPoint, d: f64) -> Self {
        Self {
            dem,
            earth,
            a: site.grid,
            b,
            d,
            antenna_m: site.antenna_m,
        }
    }

    /// Slope of the terrain at `t` (cell polynomial `z = a + b t + q t^2`).
    fn slope_at(&self, (a, b, q): (f64, f64, f64), t: f64) -> f64 {
        self.earth
            .slope(t * self.d, a + b * t + q * t * t - self.antenna_m)
    }

    /// Coefficients of the bilinear surface along the segment in the cell
    /// holding the piece `(t0, t1)`.
    fn poly(&self, t0: f64, t1: f64) -> (f64, f64, f64) {
        let (dr, dc) = (self.b.row - self.a.row, self.b.col - self.a.col);
        let tm = 0.5 * (t0 + t1);
        let i = ((self.a.row + tm * dr).floor().max(0.0) as usize).min(self.dem.nrows() - 2);
        let j = ((self.a.col + tm * dc).floor().max(0.0) as usize).min(self.dem.ncols() - 2);
        let (z00, z10) = (self.dem.at(i, j), self.dem.at(i + 1, j));
        let (z01, z11) = (self.dem.at(i, j + 1), self.dem.at(i + 1, j + 1));
        let (bu, cv, dd) = (z10 - z00, z01 - z00, z00 - z10 - z01 + z11);
        let (u0, v0) = (self.a.row - i as f64, self.a.col - j as f64);
        (
            z00 + bu * u0 + cv * v0 + dd * u0 * v0,
            bu * dr + cv * dc + dd * (u0 * dc + v0 * dr),
            dd * dr * dc,
        )
    }

    /// Steepest slopes on the piece `(t0, t1)`, leaving out the site
    /// (`t = 0`) and the segment's end (`t = 1`).
    fn piece(&self, t0: f64, t1: f64) -> Piece {
        let poly = self.poly(t0, t1);
        let mut inner = if t0 > 0.0 {
            self.slope_at(poly, t0)
        } else {
            f64::NEG_INFINITY
        };
        let (a, _, q) = poly;
        let denom = q - self.earth.curvature_drop_m(self.d);
        let t2 = (a - self.antenna_m) / denom;
        if denom != 0.0 && t2 > 0.0 {
            let t = t2.sqrt();
            if t > t0 && t < t1 {
                inner = inner.max(self.slope_at(poly, t));
            }
        }
        let far_end = if t1 < 1.0 {
            self.slope_at(poly, t1)
        } else {
            f64::NEG_INFINITY
        };
        Piece {
            t_end: t1,
            inner,
            far_end,
        }
    }

    /// The pieces in order: one per crossing, and the last to the end.
    pub fn pieces(&self) -> impl Iterator<Item = Piece> + '_ {
        let mut t0 = 0.0;
        breaks_between(self.a, self.b)
            .chain(std::iter::once(1.0))
            .map(move |t1| {
                let p = self.piece(t0, t1);
                t0 = t1;
                p
            })
    }

    /// Steepest terrain slope strictly between the site and the end.
    pub fn horizon(&self) -> f64 {
        self.pieces()
            .map(|p| p.inner.max(p.far_end))
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// Steepest terrain slope between the site and `target` (`-inf` when the
/// segment meets no terrain, e.g. the site itself).
pub fn horizon_slope(
    dem: &Dem,
    earth: &Earth,
    site: &PlacedSite,
    target: GridPoint,
    d: f64,
) -> f64 {
    if d <= 0.0 {
        return f64::NEG_INFINITY;
    }
    Segment::new(dem, earth, site, target, d).horizon()
}

/// Lowest visible height above ground for every DEM cell, seen from one site.
#[derive(Debug, Clone, PartialEq)]
pub struct Viewshed {
    nrows: usize,
    ncols: usize,
    /// Row-major; `-inf` where no terrain lies between (the site's own cell
    /// and its neighbours), negative where even the ground is visible.
    min_height_m: Vec<f64>,
    /// Great-circle distance from the site to each cell centre.
    distance_m: Vec<f64>,
    cell_area_km2: Vec<f64>,
}

/// Visibility statistics for one drone height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewshedSummary {
    pub height_m: f64,
    pub cells: usize,
    pub visible_cells: usize,
    pub visible_fraction: f64,
    pub visible_area_km2: f64,
    pub farthest_visible_m: f64,
}

impl Viewshed {
    /// Computes the lowest visible height of every cell.
    pub fn compute(dem: &Dem, earth: &Earth, site: &PlacedSite) -> Self {
        let (nrows, ncols) = (dem.nrows(), dem.ncols());
        let mut min_height_m = Vec::with_capacity(nrows * ncols);
        let mut distance_m = Vec::with_capacity(nrows * ncols);
        let mut cell_area_km2 = Vec::with_capacity(nrows * ncols);
        let cell_rad = dem.cellsize_deg().to_radians();
        let r_km = crate::geodesy::EARTH_RADIUS_M / 1000.0;
        for row in 0..nrows {
            for col in 0..ncols {
                let centre = dem.cell_centre(row, col);
                let d = great_circle_distance_m(site.site.position, centre);
                let target = GridPoint {
                    row: row as f64,
                    col: col as f64,
                };
                let horizon = horizon_slope(dem, earth, site, target, d);
                min_height_m.push(if horizon == f64::NEG_INFINITY {
                    f64::NEG_INFINITY
                } else {
                    min_visible_height(earth, site.antenna_m, dem.at(row, col), d, horizon)
                });
                distance_m.push(d);
                cell_area_km2.push((r_km * cell_rad).powi(2) * centre.lat_deg.to_radians().cos());
            }
        }
        Self {
            nrows,
            ncols,
            min_height_m,
            distance_m,
            cell_area_km2,
        }
    }

    pub fn nrows(&self) -> usize {
        self.nrows
    }
    pub fn ncols(&self) -> usize {
        self.ncols
    }

    /// Lowest visible height of cell `(row, col)`.
    pub fn min_height_m(&self, row: usize, col: usize) -> f64 {
        self.min_height_m[row * self.ncols + col]
    }

    /// Distance from the site to the centre of cell `(row, col)`.
    pub fn distance_m(&self, row: usize, col: usize) -> f64 {
        self.distance_m[row * self.ncols + col]
    }

    /// Whether a drone `height_m` above the ground of cell `(row, col)` is visible.
    pub fn visible(&self, row: usize, col: usize, height_m: f64) -> bool {
        height_m >= self.min_height_m(row, col)
    }

    /// Row-major visibility mask for one drone height.
    pub fn mask(&self, height_m: f64) -> Vec<bool> {
        self.min_height_m.iter().map(|&h| height_m >= h).collect()
    }

    /// Visible cells, their area and the farthest of them, for one height.
    pub fn summary(&self, height_m: f64) -> ViewshedSummary {
        let mut s = ViewshedSummary {
            height_m,
            cells: self.min_height_m.len(),
            visible_cells: 0,
            visible_fraction: 0.0,
            visible_area_km2: 0.0,
            farthest_visible_m: 0.0,
        };
        for (i, &h) in self.min_height_m.iter().enumerate() {
            if height_m >= h {
                s.visible_cells += 1;
                s.visible_area_km2 += self.cell_area_km2[i];
                s.farthest_visible_m = s.farthest_visible_m.max(self.distance_m[i]);
            }
        }
        s.visible_fraction = s.visible_cells as f64 / s.cells as f64;
        s
    }
}

/// Whether cell `(row, col)` of a row-major mask has an 8-neighbour of the
/// other value: it lies on a visibility edge.
pub fn on_edge(mask: &[bool], nrows: usize, ncols: usize, row: usize, col: usize) -> bool {
    let v = mask[row * ncols + col];
    (row.saturating_sub(1)..=(row + 1).min(nrows - 1))
        .flat_map(|r| (col.saturating_sub(1)..=(col + 1).min(ncols - 1)).map(move |c| (r, c)))
        .any(|(r, c)| mask[r * ncols + c] != v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::los::{Site, line_of_sight};
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use crate::testing::{ARCSEC3, earth};

    #[test]
    fn crossings_are_ordered_and_on_grid_lines() {
        let dem = Dem::from_fn(10, 10, 0.0, 0.0, 0.01, |r, c| (r * 10 + c) as f64);
        let a = GridPoint { row: 1.0, col: 1.0 };
        let b = GridPoint { row: 4.0, col: 8.0 };
        let xs = crossings(&dem, a, b);
        // 6 column lines (2..=7) and 2 row lines (2, 3), no shared point.
        assert_eq!(xs.len(), 8);
        assert!(xs.windows(2).all(|w| w[0].t < w[1].t));
        for x in &xs {
            let on_line = (x.point.col - x.point.col.round()).abs() < 1e-9
                || (x.point.row - x.point.row.round()).abs() < 1e-9;
            assert!(on_line && x.t > 0.0 && x.t < 1.0);
            // The posts form a plane, so bilinear = the plane itself.
            assert!((x.ground_m - (x.point.row * 10.0 + x.point.col)).abs() < 1e-9);
        }
        // Walked backwards: the same points, in reverse order, at 1 - t.
        let back = crossings(&dem, b, a);
        assert_eq!(back.len(), xs.len());
        for (x, y) in xs.iter().zip(back.iter().rev()) {
            assert!((x.t - (1.0 - y.t)).abs() < 1e-12 && (x.ground_m - y.ground_m).abs() < 1e-9);
        }
    }

    #[test]
    fn flat_ground_viewshed_ends_at_the_radar_horizon() {
        // 30" cells (about 900 m), 141 x 141: +-63 km, past the 57.5 km
        // horizon of a 120 m drone.
        let dem = Dem::from_fn(141, 141, -85.0, 36.0, 1.0 / 120.0, |_, _| 250.0);
        let e = earth();
        let site = PlacedSite::new(&dem, Site::new(dem.cell_centre(70, 70), 9.0)).unwrap();
        let vs = Viewshed::compute(&dem, &e, &site);
        for h in [10.0, 30.0, 60.0, 120.0] {
            let horizon = e.radar_horizon_m(9.0, h);
            for r in 0..141 {
                for c in 0..141 {
                    let d = vs.distance_m(r, c);
                    // One cell of slack: the terrain is only seen at crossings.
                    if d < horizon - 1000.0 {
                        assert!(vs.visible(r, c, h), "h {h} d {d} should be visible");
                    } else if d > horizon + 1000.0 {
                        assert!(!vs.visible(r, c, h), "h {h} d {d} should be hidden");
                    }
                }
            }
        }
    }

    #[test]
    fn ridge_shadow_matches_the_hand_computation() {
        // Flat ground at 300 m with a north-south wall of posts 100 m high in
        // column 40; site at column 10 (on a 3" grid that is 30 cells = 2.23
        // km west of the crest at 36.5 N). Along the site's row the crest is
        // crossed exactly at the wall's posts, so the shadow edge is
        // (h - 9)/d - d/2kR = (91)/a - a/2kR, solved for d.
        let e = earth();
        let dem = Dem::from_fn(41, 120, -84.5, 36.48, ARCSEC3, |_, c| {
            if c == 40 { 400.0 } else { 300.0 }
        });
        let site = PlacedSite::new(&dem, Site::new(dem.cell_centre(20, 10), 9.0)).unwrap();
        let vs = Viewshed::compute(&dem, &e, &site);
        let a = vs.distance_m(20, 40);
        let re = e.effective_radius_m();
        let crest = 91.0 / a - a / (2.0 * re);
        for h in [120.0, 200.0] {
            // (h - 9)/d - d/(2 re) = crest  <=>  d^2 + 2 re crest d - 2 re (h - 9) = 0
            let b = 2.0 * re * crest;
            let edge = (-b + (b * b + 8.0 * re * (h - 9.0)).sqrt()) / 2.0;
            for c in 41..120 {
                let d = vs.distance_m(20, c);
                let want = d <= edge;
                if (d - edge).abs() > 1.0 {
                    assert_eq!(
                        vs.visible(20, c, h),
                        want,
                        "h {h} col {c} d {d} edge {edge}"
                    );
                }
            }
            // The edge is inside the grid for these heights: both sides occur.
            assert!(vs.visible(20, 41, h) && !vs.visible(20, 119, h));
        }
        // A 10 m drone (below the 100 m wall) is hidden everywhere behind it
        // beyond the wall's back slope.
        assert!((42..120).all(|c| !vs.visible(20, c, 10.0)));
        // In front of the wall everything is visible.
        assert!((0..40).all(|c| vs.visible(20, c, 10.0)));
    }

    /// Random smooth terrain: a sum of Gaussian hills on a 3" grid.
    fn hills(seed: u64, n: usize) -> Dem {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let bumps: Vec<(f64, f64, f64, f64)> = (0..12)
            .map(|_| {
                (
                    rng.random_range(0.0..n as f64),
                    rng.random_range(0.0..n as f64),
                    rng.random_range(2.0..8.0),
                    rng.random_range(-40.0..120.0),
                )
            })
            .collect();
        Dem::from_fn(n, n, -84.3, 36.5, ARCSEC3, |r, c| {
            300.0
                + bumps
                    .iter()
                    .map(|&(br, bc, w, h)| {
                        h * (-((r as f64 - br).powi(2) + (c as f64 - bc).powi(2)) / (2.0 * w * w))
                            .exp()
                    })
                    .sum::<f64>()
        })
    }

    #[test]
    fn viewshed_agrees_with_brute_force_rays() {
        // Criterion, declared before the first run: for every height, at
        // least 99 % of cells agree with brute force (great circle sampled
        // every 5 m), and every disagreeing cell lies on a visibility edge of
        // the brute-force viewshed (an 8-neighbour differs).
        //
        // The first run, with terrain taken at the grid-line crossings only,
        // failed at h = 0 (97.9 % for seed 1): on a convex slope facing the
        // site the chord to a ground target dips under the bilinear surface
        // inside the target's own cell, which crossings cannot see (all 48
        // disagreements had brute-force thresholds of 0.0001-0.15 m, ours up
        // to 1.9 m below 0). That was a defect of the algorithm against its
        // own stated model, fixed by the exact in-cell maximum of
        // [`Segment`]; since then every height passes (h = 0: 99.9 %,
        // 10-60 m: 100 %).
        let e = earth();
        for seed in [1, 2, 3] {
            let n = 48;
            let dem = hills(seed, n);
            let site = PlacedSite::new(&dem, Site::new(dem.cell_centre(20, 27), 9.0)).unwrap();
            let vs = Viewshed::compute(&dem, &e, &site);
            for h in [0.0, 10.0, 30.0, 60.0] {
                let brute: Vec<bool> = (0..n * n)
                    .map(|i| {
                        line_of_sight(&dem, &e, &site, dem.cell_centre(i / n, i % n), h, 5.0)
                            .visible
                    })
                    .collect();
                let ours = vs.mask(h);
                let disagree: Vec<usize> = (0..n * n).filter(|&i| brute[i] != ours[i]).collect();
                let agree = 1.0 - disagree.len() as f64 / (n * n) as f64;
                assert!(agree >= 0.99, "seed {seed} h {h}: agreement {agree}");
                for &i in &disagree {
                    assert!(
                        on_edge(&brute, n, n, i / n, i % n),
                        "seed {seed} h {h}: cell {i} off-edge"
                    );
                }
                let visible = ours.iter().filter(|&&v| v).count();
                assert!(
                    visible > 0 && visible < n * n,
                    "seed {seed} h {h}: a test that cannot fail"
                );
            }
        }
    }

    #[test]
    fn summary_counts_visible_cells() {
        let dem = Dem::from_fn(5, 5, -84.0, 36.0, ARCSEC3, |_, c| {
            if c == 3 { 500.0 } else { 300.0 }
        });
        let site = PlacedSite::new(&dem, Site::new(dem.cell_centre(2, 0), 9.0)).unwrap();
        let vs = Viewshed::compute(&dem, &earth(), &site);
        let s = vs.summary(10.0);
        // Column 4 hides behind the wall in column 3; columns 0..=3 are seen.
        assert_eq!(s.visible_cells, 20);
        assert!((s.visible_fraction - 0.8).abs() < 1e-12);
        assert!(s.visible_area_km2 > 0.0);
    }
}
