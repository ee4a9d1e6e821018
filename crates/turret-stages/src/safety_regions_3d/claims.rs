//! The claims of `safety-regions-3d`, judged on the computed checks with the
//! thresholds below (numerical accuracy, not tolerances on published values).

use turret_pipeline::prelude::*;

use super::compute::Results;
use super::params::Params;

pub fn claims(p: &Params, r: &Results) -> Claims {
    claims_from([
        ("safety-radius-ciws", Reproduced::Value(r.safety_radius)),
        ("jacobian", jacobian(r)),
        ("singularities", singularities(r)),
        ("tilted-mount", tilted_mount(r)),
        ("evasion", evasion(p, r)),
        ("cylinder", cylinder(r)),
        ("sphere-radius", Reproduced::Value(mean(&sphere_radii(r)))),
        (
            "sphere-isotropic",
            Reproduced::Value(spread(&sphere_radii(r))),
        ),
        (
            "cone-upper-half-angle",
            Reproduced::Value(r.fig6.cone_half_angles_deg.0),
        ),
        (
            "cone-lower-half-angle",
            Reproduced::Value(r.fig6.cone_half_angles_deg.1),
        ),
        ("fig6-axially-infinite", axially_infinite(p, r)),
    ])
}

fn sphere_radii(r: &Results) -> Vec<f64> {
    r.fig6.sphere.iter().map(|s| s.1).collect()
}

fn mean(xs: &[f64]) -> f64 {
    xs.iter().sum::<f64>() / xs.len() as f64
}

/// (max - min) / mean: zero for a radius that does not depend on where it
/// is measured.
fn spread(xs: &[f64]) -> f64 {
    let (lo, hi) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
            (l.min(x), h.max(x))
        });
    (hi - lo) / mean(xs)
}

fn jacobian(r: &Results) -> Reproduced {
    let j = &r.jacobian;
    let (worst_fd, worst_det) = (j.worst_fd, j.worst_det);
    Reproduced::holds(
        worst_fd < 1e-6 && worst_det < 1e-9,
        format!(
            "printed J = finite-difference derivative of R_z R_y T_d over {} grid points (max rel. error {worst_fd:.1e}); det J = -d^2 sin(phi) (max error {worst_det:.1e})",
            j.samples.len()
        ),
    )
}

fn singularities(r: &Results) -> Reproduced {
    let j = &r.jacobian;
    let (mismatches, n_at_zero, n_at_pi, worst_tilt, worst_d) = (
        j.mismatches,
        j.n_at_zero,
        j.n_at_pi,
        j.worst_tilt,
        j.worst_d,
    );
    let ok = mismatches == 0
        && j.sigma_gap < 1e-9
        && j.minima.len() == j.expected_minima
        && n_at_zero == n_at_pi
        && worst_tilt < 1e-6
        && j.worst_sigma < 1e-6
        && worst_d < 1e-6;
    Reproduced::holds(
        ok,
        format!(
            "SVD over {} grid points: sigma_min = 0 exactly on phi in {{0, pi}} or d = 0 ({mismatches} mismatches); {} Brent minima along tilt, {n_at_zero} at phi = 0 and {n_at_pi} at phi = pi (max offset {worst_tilt:.1e} rad); min |det J| along d at d = {worst_d:.1e}",
            j.samples.len(),
            j.minima.len()
        ),
    )
}

fn tilted_mount(r: &Results) -> Reproduced {
    let m = &r.mount;
    let (worst_sigma, worst_dir, min_regular) = (m.worst_sigma, m.worst_dir, m.min_regular);
    let ok =
        worst_sigma < 1e-9 && worst_dir < 1e-9 && min_regular > 1e-3 && m.moved > 1e-9 && m.follows;
    Reproduced::holds(
        ok,
        format!(
            "mount tilted {:.1} deg: singular configurations (sigma_min of R J = {worst_sigma:.1e}) point along the new pan axis (off by {worst_dir:.1e}); sigma_min at tilt 1 rad = {min_regular:.3}",
            m.moved.to_degrees()
        ),
    )
}

fn evasion(p: &Params, r: &Results) -> Reproduced {
    let [inside, outside, geodesic, blind] = [&r.runs[0], &r.runs[1], &r.runs[2], &r.runs[3]];
    let h = p.drone_height_m;
    let evades =
        inside.run.caught_at.is_none() && inside.run.min_miss_distance >= p.catch_distance_m;
    let ok = r.evasion_geometry_ok && evades && outside.run.caught_at.is_some();
    let fmt_t = |t: Option<f64>| t.map_or("never".to_string(), |t| format!("at {t:.2} s"));
    Reproduced::holds(
        ok,
        format!(
            "drone {:.2} m from the pan axis at {h} m height: not caught in {} s, min aim error {:.2} deg (bound {:.2}), min miss {:.2} m; same drone at {:.2} m caught {}; inside drone vs geodesic turret caught {}; blindly circling inside drone caught {}",
            p.inside_radius_m,
            p.horizon_s,
            inside.run.min_aim_error.to_degrees(),
            inside.run.polar_angle_bound.to_degrees(),
            inside.run.min_miss_distance,
            p.outside_radius_m,
            fmt_t(outside.run.caught_at),
            fmt_t(geodesic.run.caught_at),
            fmt_t(blind.run.caught_at),
        ),
    )
}

fn cylinder(r: &Results) -> Reproduced {
    let rows = &r.sweep;
    let agree = rows.iter().all(|s| s.in_cylinder == s.escaped);
    let escapes_outside_sphere = rows.iter().filter(|s| s.escaped && !s.in_sphere).count();
    let n_escape = rows.iter().filter(|s| s.escaped).count();
    Reproduced::holds(
        agree && escapes_outside_sphere > 0,
        format!(
            "time-stepped chase at {} (radius, height) points: escape iff inside the {:.3} m pan cylinder ({}); {n_escape} escapes, {escapes_outside_sphere} of them outside the {:.3} m sphere",
            rows.len(),
            r.regions.cylinder.pan_radius,
            if agree { "all agree" } else { "MISMATCH" },
            r.regions.sphere.radius
        ),
    )
}

/// "The cone and cylinder sets extend infinitely in the axial directions":
/// every height's searched region radius and cone half-angle against those
/// at the lowest height on its side, and escape iff inside in every chase.
/// The value is the largest relative change of the region's radius.
fn axially_infinite(p: &Params, r: &Results) -> Reproduced {
    let a = &r.axial;
    let (mut radius_change, mut cone_change) = (0.0f64, 0.0f64);
    for h in &a.heights {
        radius_change = radius_change.max(h.region_radius_rel_change.abs());
        cone_change = cone_change.max(h.cone_change_deg.abs());
    }
    let wrong: Vec<String> = a
        .chases
        .iter()
        .filter(|c| c.escaped != (c.radius_factor < 1.0))
        .map(|c| format!("{:.2} x edge at {:.1} m", c.radius_factor, c.height))
        .collect();
    let ok = radius_change <= p.axial_radius_tolerance
        && cone_change <= p.axial_cone_tolerance_deg
        && wrong.is_empty();
    let side = |above: bool| {
        a.heights
            .iter()
            .filter(|h| (h.height > 0.0) == above)
            .map(|h| format!("{:.4}", h.cone_half_angle_deg))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let (lo, hi) = a.heights.iter().fold((f64::INFINITY, 0.0f64), |(l, u), h| {
        (l.min(h.height.abs()), u.max(h.height.abs()))
    });
    Reproduced::holds_at(
        ok,
        radius_change,
        format!(
            "at {} heights from {lo:.1} to {hi:.1} m above and below the turret: searched per-axis region radius {:.4} m at the lowest, largest relative change {radius_change:.1e} (limit {:.0e}); cone half-angles above {} deg and below {} deg, largest change {cone_change:.1e} deg (limit {} deg); chases at {:?} x the edge: {}",
            a.heights.len(),
            a.heights[0].region_radius,
            p.axial_radius_tolerance,
            side(true),
            side(false),
            p.axial_cone_tolerance_deg,
            p.axial_chase_radius_factors,
            if wrong.is_empty() {
                format!("escape inside and caught outside in all {}", a.chases.len())
            } else {
                format!("WRONG at {}", wrong.join("; "))
            }
        ),
    )
}
