//! Tables `viewshed` (one row per drone height), `ranges` (per azimuth and
//! height, with the one-drone verdicts), `splat_agreement` (per height, with
//! the SPLAT! version) and `summary` (site, earth, checks).

use turret_pipeline::prelude::*;
use turret_terrain::engagement::AzimuthEngagement;
use turret_terrain::ranges::DetectionRanges;

use super::claims::median_ranges;
use super::compute::{Results, SplatHeight, SplatOutcome};
use super::params::Params;

pub fn write(p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    out.write_table("viewshed", &mut viewshed_table(r)?)?;
    out.write_table("ranges", &mut ranges_table(r)?)?;
    out.write_table("splat_agreement", &mut splat_table(&r.splat)?)?;
    out.write_table("summary", &mut summary_table(p, r)?)
}

fn viewshed_table(r: &Results) -> anyhow::Result<DataFrame> {
    let hs = &r.heights;
    let col = |f: &dyn Fn(usize) -> f64| (0..hs.len()).map(f).collect::<Vec<f64>>();
    let count = |f: &dyn Fn(usize) -> usize| (0..hs.len()).map(|i| f(i) as u64).collect::<Vec<_>>();
    let medians: Vec<(f64, f64)> = hs.iter().map(median_ranges).collect();
    Ok(df!(
        "height_m" => col(&|i| hs[i].height_m),
        "cells" => count(&|i| hs[i].summary.cells),
        "visible_cells" => count(&|i| hs[i].summary.visible_cells),
        "visible_fraction" => col(&|i| hs[i].summary.visible_fraction),
        "visible_area_km2" => col(&|i| hs[i].summary.visible_area_km2),
        "farthest_visible_m" => col(&|i| hs[i].summary.farthest_visible_m),
        "radar_horizon_m" => col(&|i| hs[i].radar_horizon_m),
        "median_first_detection_m" => col(&|i| medians[i].0),
        "median_smooth_earth_first_detection_m" => col(&|i| medians[i].1),
        "min_first_detection_m" => col(&|i| hs[i].ranges.iter().map(|x| x.first_detection_m).fold(f64::INFINITY, f64::min)),
        "azimuths_visible_to_edge" => count(&|i| hs[i].ranges.iter().filter(|x| x.visible_to_edge).count()),
        "brute_force_disagreements" => count(&|i| r.brute.disagreements[i]),
    )?)
}

fn ranges_table(r: &Results) -> anyhow::Result<DataFrame> {
    let rows: Vec<(&DetectionRanges, &AzimuthEngagement)> = r
        .heights
        .iter()
        .flat_map(|h| h.ranges.iter().zip(&h.engagements))
        .collect();
    let col = |f: &dyn Fn(&DetectionRanges, &AzimuthEngagement) -> f64| {
        rows.iter().map(|(d, e)| f(d, e)).collect::<Vec<f64>>()
    };
    let flag = |f: &dyn Fn(&AzimuthEngagement) -> bool| {
        rows.iter().map(|(_, e)| f(e)).collect::<Vec<bool>>()
    };
    Ok(df!(
        "azimuth_deg" => col(&|d, _| d.azimuth_deg),
        "height_m" => col(&|d, _| d.height_m),
        "alpha_rad" => col(&|_, e| e.alpha_rad),
        "first_detection_m" => col(&|d, _| d.first_detection_m),
        "farthest_visible_m" => col(&|d, _| d.farthest_visible_m),
        "visible_to_edge" => rows.iter().map(|(d, _)| d.visible_to_edge).collect::<Vec<bool>>(),
        "ray_length_m" => col(&|d, _| d.end_m),
        "nearest_sample_m" => col(&|d, _| d.nearest_sample_m),
        "smooth_earth_first_detection_m" => col(&|_, e| e.flat_first_detection_m),
        "masking_gain_m" => col(&|_, e| e.masking_gain_m),
        "radial_region_m" => col(&|_, e| e.radial_limit_m),
        "tangent_region_m" => col(&|_, e| e.tangent_limit_m),
        "reaches_radial" => flag(&|e| e.reaches_radial),
        "reaches_tangent" => flag(&|e| e.reaches_tangent),
        "smooth_earth_reaches_tangent" => flag(&|e| e.flat_reaches_tangent),
        "critical_drone_speed_m_s" => col(&|_, e| e.critical_drone_speed_m_s),
        "resolvable" => flag(&|e| e.resolvable),
    )?)
}

/// One row per height when SPLAT! ran; one row saying why when it did not.
fn splat_table(s: &SplatOutcome) -> anyhow::Result<DataFrame> {
    let (status, rows): (String, &[SplatHeight]) = match s {
        SplatOutcome::NotRun(why) => (why.clone(), &[]),
        SplatOutcome::Ran { version, heights } => (format!("SPLAT! v{version}"), heights),
    };
    let n = rows.len().max(1);
    let col = |f: &dyn Fn(&SplatHeight) -> f64| {
        (0..n)
            .map(|i| rows.get(i).map(f))
            .collect::<Vec<Option<f64>>>()
    };
    let count = |f: &dyn Fn(&SplatHeight) -> usize| {
        (0..n)
            .map(|i| rows.get(i).map(|s| f(s) as u64))
            .collect::<Vec<Option<u64>>>()
    };
    let crit = |k: usize| {
        (0..n)
            .map(|i| rows.get(i).map(|s| s.meets_criterion()[k]))
            .collect::<Vec<Option<bool>>>()
    };
    Ok(df!(
        "splat" => vec![status; n],
        "height_m" => col(&|s| s.height_m),
        "cells" => count(&|s| s.agreement.cells),
        "compared" => count(&|s| s.agreement.compared),
        "agree" => count(&|s| s.agreement.agree),
        "agreement" => col(&|s| s.agreement.fraction()),
        "ours_only" => count(&|s| s.agreement.ours_only),
        "splat_only" => count(&|s| s.agreement.splat_only),
        "disagree_on_edge_fraction" => col(&|s| s.agreement.edge_fraction()),
        "no_verdict" => count(&|s| s.agreement.unclassified()),
        "no_verdict_site_marker" => count(&|s| s.no_verdict_marker),
        "no_verdict_other" => count(&|s| s.no_verdict_other),
        "off_edge" => count(&|s| s.off_edge.cells),
        "off_edge_explained_by_nearest_post" => count(&|s| s.off_edge.explained_by_nearest_post),
        "off_edge_explained_fraction" => col(&|s| s.off_edge.explained_fraction()),
        "criterion_a_agreement" => crit(0),
        "criterion_b_on_edge" => crit(1),
        "criterion_c_no_verdict" => crit(2),
    )?)
}

/// The site, the earth, the turret and the checks, one quantity per row.
fn summary_table(p: &Params, r: &Results) -> anyhow::Result<DataFrame> {
    let s = &r.site;
    let rows: Vec<(&str, f64, &str)> = vec![
        ("site_lon_deg", s.site.position.lon_deg, "deg"),
        ("site_lat_deg", s.site.position.lat_deg, "deg"),
        ("site_ground_m", s.ground_m, "m"),
        ("antenna_height_m", s.site.antenna_height_m, "m"),
        ("k", r.earth.k(), "1"),
        (
            "effective_earth_radius_m",
            r.earth.effective_radius_m(),
            "m",
        ),
        ("dem_rows", r.viewshed.nrows() as f64, "count"),
        ("dem_cols", r.viewshed.ncols() as f64, "count"),
        ("dem_cell_arcsec", r.cell_arcsec, "arcsec"),
        ("azimuths", p.n_azimuths as f64, "count"),
        ("turret_rate_deg_s", r.turret.turret_rate_deg_s, "deg/s"),
        ("drone_speed_m_s", r.turret.drone_speed_m_s, "m/s"),
        ("safety_radius_m", r.turret.safety_radius_m(), "m"),
        ("aim_deg", p.aim_deg, "deg"),
        ("brute_force_cells", r.brute.cells as f64, "count"),
        ("brute_force_step_m", r.brute.step_m, "m"),
        (
            "brute_force_max_threshold_diff_m",
            r.brute.max_threshold_diff_m,
            "m",
        ),
    ];
    Ok(df!(
        "quantity" => rows.iter().map(|r| r.0).collect::<Vec<_>>(),
        "value" => rows.iter().map(|r| r.1).collect::<Vec<_>>(),
        "unit" => rows.iter().map(|r| r.2).collect::<Vec<_>>(),
    )?)
}
