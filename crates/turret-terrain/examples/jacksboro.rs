//! Terrain masking on the Jacksboro DEM from the default site, printed as
//! the tables the `terrain-masking` stage will write: viewshed summary per
//! drone height, per-azimuth range statistics, and the one-drone verdicts.
//!
//! `cargo run -p turret-terrain --example jacksboro [n_azimuths]`

use std::path::Path;
use turret_terrain::engagement::{TurretDrone, engage};
use turret_terrain::ranges::{azimuth_profile, azimuths};
use turret_terrain::viewshed::Viewshed;
use turret_terrain::{Dem, Earth, PlacedSite, Site};

const HEIGHTS_M: [f64; 4] = [10.0, 30.0, 60.0, 120.0];

/// The median of `v` (shared with the stage's tables).
fn median(v: Vec<f64>) -> f64 {
    turret_numeric::stats::median(&v)
}

fn main() {
    let n_az: usize = std::env::args()
        .nth(1)
        .map_or(360, |s| s.parse().expect("n_azimuths"));
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/terrain/jacksboro_fault_dem.asc");
    let dem = Dem::read_asc(&path).expect("DEM");
    let earth = Earth::new(Earth::STANDARD_K).unwrap();
    let site = Site::new(
        dem.cell_centre(dem.nrows() / 2, dem.ncols() / 2),
        Site::TOWER_HEIGHT_M,
    );
    let placed = PlacedSite::new(&dem, site).unwrap();
    println!(
        "site {:?}, ground {:.1} m, antenna {:.1} m",
        site.position, placed.ground_m, placed.antenna_m
    );

    let t = std::time::Instant::now();
    let vs = Viewshed::compute(&dem, &earth, &placed);
    println!(
        "viewshed of {} cells in {:.2} s",
        dem.nrows() * dem.ncols(),
        t.elapsed().as_secs_f64()
    );
    println!("height_m  visible_cells  visible_%  area_km2  farthest_km  flat_horizon_km");
    for h in HEIGHTS_M {
        let s = vs.summary(h);
        println!(
            "{h:8}  {:13}  {:9.2}  {:8.1}  {:11.2}  {:15.2}",
            s.visible_cells,
            100.0 * s.visible_fraction,
            s.visible_area_km2,
            s.farthest_visible_m / 1000.0,
            earth.radar_horizon_m(site.antenna_height_m, h) / 1000.0
        );
    }

    let profiles: Vec<_> = azimuths(n_az)
        .into_iter()
        .map(|az| azimuth_profile(&dem, &earth, &placed, az))
        .collect();
    println!("\nper-azimuth ({n_az}): medians and extremes (m)");
    println!(
        "height_m  first_det_med  first_det_min  first_det_max  farthest_med  flat_med  to_edge  nearest_sample_max"
    );
    for h in HEIGHTS_M {
        let r: Vec<_> = profiles.iter().map(|p| p.ranges(h)).collect();
        let fd: Vec<f64> = r.iter().map(|x| x.first_detection_m).collect();
        let flat: Vec<f64> = r
            .iter()
            .map(|x| turret_terrain::ranges::flat_first_detection_m(&earth, 9.0, h, x.end_m))
            .collect();
        println!(
            "{h:8}  {:13.0}  {:13.0}  {:13.0}  {:12.0}  {:8.0}  {:7}  {:18.1}",
            median(fd.clone()),
            fd.iter().cloned().fold(f64::INFINITY, f64::min),
            fd.iter().cloned().fold(0.0, f64::max),
            median(r.iter().map(|x| x.farthest_visible_m).collect()),
            median(flat),
            r.iter().filter(|x| x.visible_to_edge).count(),
            r.iter().map(|x| x.nearest_sample_m).fold(0.0, f64::max),
        );
    }

    let turret = TurretDrone::CIWS;
    println!(
        "\none drone, CIWS {} deg/s vs {} m/s: safety radius {:.3} m, aim north",
        turret.turret_rate_deg_s,
        turret.drone_speed_m_s,
        turret.safety_radius_m()
    );
    println!(
        "height_m  reach_radial  reach_tangent  flat_reach  resolvable  min_critical_speed_m_s (az)  median_masking_gain_m"
    );
    for h in HEIGHTS_M {
        let r: Vec<_> = profiles.iter().map(|p| p.ranges(h)).collect();
        let e = engage(&r, 0.0, &turret, &earth, site.antenna_height_m);
        let crit = e
            .iter()
            .min_by(|a, b| {
                a.critical_drone_speed_m_s
                    .total_cmp(&b.critical_drone_speed_m_s)
            })
            .unwrap();
        println!(
            "{h:8}  {:12}  {:13}  {:10}  {:10}  {:16.0} ({:5.1})  {:21.0}",
            e.iter().filter(|x| x.reaches_radial).count(),
            e.iter().filter(|x| x.reaches_tangent).count(),
            e.iter().filter(|x| x.flat_reaches_tangent).count(),
            e.iter().filter(|x| x.resolvable).count(),
            crit.critical_drone_speed_m_s,
            crit.azimuth_deg,
            median(e.iter().map(|x| x.masking_gain_m).collect()),
        );
    }
}
