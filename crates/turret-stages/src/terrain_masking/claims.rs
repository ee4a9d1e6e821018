//! The claims of `terrain-masking`, each judged by the criterion its TOML
//! entry declares: masking shortens detection, the viewshed reproduces
//! SPLAT!'s, and no drone first detected on real terrain reaches the turret.

use turret_numeric::stats::median;
use turret_pipeline::prelude::*;

use super::compute::{HeightResult, Results, SplatOutcome};
use super::params::Params;

pub fn claims(p: &Params, r: &Results) -> Claims {
    claims_from([
        ("masking-shortens-detection", masking_shortens(p, r)),
        ("splat-agreement", splat_agreement(r)),
        ("first-detected-still-reaches", first_detected(r)),
    ])
}

/// Median first-detection range over azimuths, with terrain and on a smooth
/// earth capped by the same DEM edge.
pub fn median_ranges(h: &HeightResult) -> (f64, f64) {
    (
        median(
            &h.engagements
                .iter()
                .map(|e| e.first_detection_m)
                .collect::<Vec<_>>(),
        ),
        median(
            &h.engagements
                .iter()
                .map(|e| e.flat_first_detection_m)
                .collect::<Vec<_>>(),
        ),
    )
}

fn masking_shortens(p: &Params, r: &Results) -> Reproduced {
    let Some(h) = r.heights.iter().find(|h| h.height_m == p.claim_height_m) else {
        return Reproduced::holds(false, "claim height not computed");
    };
    let (terrain, flat) = median_ranges(h);
    // The smooth-earth range is capped where the ray leaves the DEM (table
    // `ranges`, column `ray_length_m`): say how far that is from the site.
    let edge =
        |pick: fn(f64, f64) -> f64, start: f64| h.ranges.iter().map(|x| x.end_m).fold(start, pick);
    Reproduced::holds(
        terrain <= 0.5 * flat,
        format!(
            "h = {} m, {} azimuths: median first detection {:.0} m with terrain vs {:.0} m on a smooth earth (ratio {:.3}); \
             the DEM edge, which caps the smooth-earth range, lies {:.0}-{:.0} m from the site along them",
            h.height_m,
            h.engagements.len(),
            terrain,
            flat,
            terrain / flat,
            edge(f64::min, f64::INFINITY),
            edge(f64::max, 0.0),
        ),
    )
}

fn splat_agreement(r: &Results) -> Reproduced {
    let (version, heights) = match &r.splat {
        SplatOutcome::NotRun(why) => {
            return Reproduced::not_run(format!(
                "{why}; tools/splat-install.sh installs it (Debian's `splat` package, as root)"
            ));
        }
        SplatOutcome::Ran { version, heights } => (version, heights),
    };
    let pass = |i: usize| heights.iter().all(|s| s.meets_criterion()[i]);
    let verdict = |ok: bool| if ok { "holds" } else { "fails" };
    let agree = heights
        .iter()
        .map(|s| s.agreement.fraction())
        .fold(1.0, f64::min);
    let edge = heights
        .iter()
        .map(|s| s.agreement.edge_fraction())
        .fold(1.0, f64::min);
    let no_verdict = heights
        .iter()
        .map(|s| s.agreement.unclassified())
        .max()
        .unwrap_or(0);
    let cells = heights.first().map_or(0, |s| s.agreement.cells);
    let listed: Vec<String> = heights.iter().map(|s| format!("{}", s.height_m)).collect();
    Reproduced::holds(
        pass(0) && pass(1) && pass(2),
        format!(
            "SPLAT! v{version}, h = {} m: lowest cell agreement {:.2} % ((a) >= 95 %: {}), \
             lowest share of disagreements on our edges {:.1} % ((b) >= 90 %: {}), \
             at most {no_verdict} of {cells} cells without a verdict ((c) <= 0.1 %: {})",
            listed.join("/"),
            100.0 * agree,
            verdict(pass(0)),
            100.0 * edge,
            verdict(pass(1)),
            verdict(pass(2)),
        ),
    )
}

fn first_detected(r: &Results) -> Reproduced {
    let all = || r.heights.iter().flat_map(|h| &h.engagements);
    let reaching = all().filter(|e| e.reaches_tangent).count();
    let resolvable = all().filter(|e| e.resolvable).count();
    let nearest = all()
        .map(|e| e.first_detection_m)
        .fold(f64::INFINITY, f64::min);
    let largest_region = all().map(|e| e.tangent_limit_m).fold(0.0, f64::max);
    let slowest = all().min_by(|a, b| {
        a.critical_drone_speed_m_s
            .total_cmp(&b.critical_drone_speed_m_s)
    });
    let critical = slowest.map_or(String::new(), |e| {
        format!(
            "; masking would matter above {:.0} m/s (h = {} m, azimuth {:.0} deg)",
            e.critical_drone_speed_m_s, e.height_m, e.azimuth_deg
        )
    });
    Reproduced::holds(
        reaching == 0,
        format!(
            "{reaching} of {} (height, azimuth) pairs reach; nearest first detection {nearest:.0} m vs tangent region <= {largest_region:.1} m \
             (v/omega = {:.2} m); as resolvable at {:.0} arc-seconds: {resolvable} pairs have terrain samples inside the region{critical}",
            all().count(),
            r.turret.safety_radius_m(),
            r.cell_arcsec,
        ),
    )
}
