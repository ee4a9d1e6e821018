//! Line of sight between a site (the radar on its tower) and one target,
//! by brute force: the reference every faster method is checked against.
//!
//! The antenna stands `antenna_height_m` above the bilinear ground at the
//! site; the target flies `height_m` above the bilinear ground below it. The
//! path is the great circle between them, sampled every `step_m` metres
//! (bilinear terrain at each sample); the target is visible iff no sample's
//! elevation slope ([`Earth::slope`]) exceeds the target's. Nothing here is
//! shared with [`crate::viewshed`] except the DEM, the earth model and the
//! slope: the path geometry (true great circle here, a straight line in grid
//! space there) and the sampling (uniform here, grid-line crossings there)
//! are independent.

use crate::dem::{Dem, GridPoint};
use crate::geodesy::{Earth, LonLat, great_circle_distance_m, intermediate};

/// Why a site or height was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TerrainError {
    #[error(
        "{field}: site {lon_deg} E, {lat_deg} N lies outside the DEM's posts \
         ({west}..{east} E, {south}..{north} N)"
    )]
    SiteOutsideDem {
        field: &'static str,
        lon_deg: f64,
        lat_deg: f64,
        west: f64,
        east: f64,
        south: f64,
        north: f64,
    },
    #[error("{field}: height must be finite and >= 0 m, got {value}")]
    NegativeHeight { field: &'static str, value: f64 },
}

/// The radar site: a position and the antenna height above ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Site {
    pub position: LonLat,
    pub antenna_height_m: f64,
}

impl Site {
    /// The paper's 9 m radar tower.
    pub const TOWER_HEIGHT_M: f64 = 9.0;

    pub fn new(position: LonLat, antenna_height_m: f64) -> Self {
        Self {
            position,
            antenna_height_m,
        }
    }
}

/// A site placed on a DEM: its grid position, ground and antenna altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlacedSite {
    pub site: Site,
    pub grid: GridPoint,
    pub ground_m: f64,
    /// Antenna altitude above the sphere (ground + tower).
    pub antenna_m: f64,
}

impl PlacedSite {
    /// Places `site` on `dem`; refuses a site outside the posts or a
    /// negative antenna height.
    pub fn new(dem: &Dem, site: Site) -> Result<Self, TerrainError> {
        check_height("antenna_height_m", site.antenna_height_m)?;
        let grid = dem.to_grid(site.position);
        let half = 0.5 * dem.cellsize_deg();
        let ground_m = dem.bilinear(grid).ok_or(TerrainError::SiteOutsideDem {
            field: "site",
            lon_deg: site.position.lon_deg,
            lat_deg: site.position.lat_deg,
            west: dem.west_deg() + half,
            east: dem.east_deg() - half,
            south: dem.south_deg() + half,
            north: dem.north_deg() - half,
        })?;
        Ok(Self {
            site,
            grid,
            ground_m,
            antenna_m: ground_m + site.antenna_height_m,
        })
    }
}

/// Refuses a negative or non-finite height, naming the field.
pub fn check_height(field: &'static str, value: f64) -> Result<(), TerrainError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(TerrainError::NegativeHeight { field, value })
    }
}

/// Outcome of one brute-force line-of-sight test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sight {
    pub visible: bool,
    /// Great-circle distance site to target (m).
    pub distance_m: f64,
    /// Lowest height above its ground at which the target would be visible
    /// (negative: visible even on the ground).
    pub min_visible_height_m: f64,
}

/// How terrain is read between posts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lookup {
    /// The bilinear surface: this crate's terrain model.
    Bilinear,
    /// The nearest post, as SPLAT! reads its SDF tiles: used only to explain
    /// where SPLAT! and our viewshed differ, never for results.
    NearestPost,
}

impl Lookup {
    fn read(self, dem: &Dem, p: LonLat) -> Option<f64> {
        let g = dem.to_grid(p);
        match self {
            Self::Bilinear => dem.bilinear(g),
            Self::NearestPost => dem
                .contains(g)
                .then(|| dem.at(g.row.round() as usize, g.col.round() as usize)),
        }
    }
}

/// Brute-force line of sight from `site` to a target `height_m` above the
/// ground at `target`, sampling the great circle every `step_m` metres.
/// A target outside the DEM's posts is reported as not visible.
pub fn line_of_sight(
    dem: &Dem,
    earth: &Earth,
    site: &PlacedSite,
    target: LonLat,
    height_m: f64,
    step_m: f64,
) -> Sight {
    line_of_sight_with(dem, earth, site, target, height_m, step_m, Lookup::Bilinear)
}

/// [`line_of_sight`] with a choice of terrain lookup (target ground and
/// obstacles; the antenna stays on the site's bilinear ground).
pub fn line_of_sight_with(
    dem: &Dem,
    earth: &Earth,
    site: &PlacedSite,
    target: LonLat,
    height_m: f64,
    step_m: f64,
    lookup: Lookup,
) -> Sight {
    let d = great_circle_distance_m(site.site.position, target);
    let Some(ground) = lookup.read(dem, target) else {
        return Sight {
            visible: false,
            distance_m: d,
            min_visible_height_m: f64::INFINITY,
        };
    };
    let n = (d / step_m).ceil().max(1.0) as usize;
    // Steepest terrain slope strictly between site and target.
    let horizon = (1..n)
        .map(|i| i as f64 / n as f64)
        .filter_map(|t| {
            let p = intermediate(site.site.position, target, t);
            // Off the posts (a great circle bulging past the edge): no obstacle.
            let z = lookup.read(dem, p)?;
            Some(earth.slope(t * d, z - site.antenna_m))
        })
        .fold(f64::NEG_INFINITY, f64::max);
    let min_h = if d == 0.0 || horizon == f64::NEG_INFINITY {
        f64::NEG_INFINITY
    } else {
        min_visible_height(earth, site.antenna_m, ground, d, horizon)
    };
    Sight {
        visible: height_m >= min_h,
        distance_m: d,
        min_visible_height_m: min_h,
    }
}

/// The height above `ground_m` at distance `d` whose slope equals `horizon`:
/// solve `slope(d, ground + h - antenna) = horizon` for `h`.
pub(crate) fn min_visible_height(
    earth: &Earth,
    antenna_m: f64,
    ground_m: f64,
    d: f64,
    horizon: f64,
) -> f64 {
    antenna_m - ground_m + d * horizon + earth.curvature_drop_m(d)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(n: usize, cell: f64) -> Dem {
        Dem::from_fn(n, n, -84.5, 36.0, cell, |_, _| 300.0)
    }

    #[test]
    fn site_outside_or_negative_height_is_refused() {
        let dem = flat(10, 0.01);
        let e = PlacedSite::new(&dem, Site::new(LonLat::new(-90.0, 36.05), 9.0)).unwrap_err();
        assert!(e.to_string().starts_with("site: site -90 E"), "{e}");
        let e = PlacedSite::new(&dem, Site::new(LonLat::new(-84.45, 36.05), -1.0)).unwrap_err();
        assert_eq!(
            e,
            TerrainError::NegativeHeight {
                field: "antenna_height_m",
                value: -1.0
            }
        );
        assert!(check_height("drone_heights_m", f64::NAN).is_err());
    }

    #[test]
    fn flat_ground_reproduces_the_radar_horizon() {
        // Flat ground of 30" cells, +-40 cells around the site (over 29 km
        // east-west, 37 km north-south): wider than the 25.4 km horizon of a
        // 10 m drone seen from 9 m.
        let dem = flat(81, 1.0 / 120.0);
        let earth = Earth::new(Earth::STANDARD_K).unwrap();
        let site = PlacedSite::new(&dem, Site::new(dem.cell_centre(40, 40), 9.0)).unwrap();
        let horizon = earth.radar_horizon_m(9.0, 10.0);
        for bearing in [0.0, 90.0, 135.0, 250.0] {
            for (d, want) in [(horizon - 100.0, true), (horizon + 100.0, false)] {
                let p = crate::geodesy::destination(site.site.position, bearing, d);
                let s = line_of_sight(&dem, &earth, &site, p, 10.0, 20.0);
                assert_eq!(s.visible, want, "bearing {bearing} d {d}");
            }
        }
    }

    #[test]
    fn nearest_post_lookup_moves_a_post_half_a_cell_nearer() {
        // A 20 m post one cell east of a site on flat ground: read bilinearly
        // it rises over a whole cell, read at the nearest post it stands from
        // half a cell on, so it hides more of the ground behind it.
        let cell = 1.0 / 1200.0;
        let dem = Dem::from_fn(5, 40, -84.5, 36.5, cell, |r, c| {
            if r == 2 && c == 11 { 320.0 } else { 300.0 }
        });
        let earth = Earth::new(Earth::STANDARD_K).unwrap();
        let site = PlacedSite::new(&dem, Site::new(dem.cell_centre(2, 10), 9.0)).unwrap();
        let target = dem.cell_centre(2, 30);
        let bil = line_of_sight_with(&dem, &earth, &site, target, 0.0, 2.0, Lookup::Bilinear);
        let near = line_of_sight_with(&dem, &earth, &site, target, 0.0, 2.0, Lookup::NearestPost);
        assert!(
            near.min_visible_height_m > bil.min_visible_height_m + 5.0,
            "{bil:?} {near:?}"
        );
    }

    #[test]
    fn min_visible_height_is_the_threshold() {
        let dem = Dem::from_fn(21, 21, -84.5, 36.0, 1.0 / 1200.0, |_, c| {
            if c == 12 { 400.0 } else { 300.0 }
        });
        let earth = Earth::new(Earth::STANDARD_K).unwrap();
        let site = PlacedSite::new(&dem, Site::new(dem.cell_centre(10, 5), 9.0)).unwrap();
        let target = dem.cell_centre(10, 18);
        let s = line_of_sight(&dem, &earth, &site, target, 0.0, 5.0);
        assert!(s.min_visible_height_m > 100.0, "behind a 100 m wall: {s:?}");
        let above = line_of_sight(
            &dem,
            &earth,
            &site,
            target,
            s.min_visible_height_m + 0.01,
            5.0,
        );
        let below = line_of_sight(
            &dem,
            &earth,
            &site,
            target,
            s.min_visible_height_m - 0.01,
            5.0,
        );
        assert!(above.visible && !below.visible);
    }
}
