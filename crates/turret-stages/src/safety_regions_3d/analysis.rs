//! The computations behind the tables and claims of `safety-regions-3d`.

use super::{Params, Regions};
use turret_pipeline::prelude::*;
use nalgebra::Vector3;
use std::f64::consts::PI;
use turret_theory::regions_3d::evasion::{
    DronePolicy, EvasionConfig, EvasionRun, TurretKind, run_evasion,
};
use turret_theory::regions_3d::kinematics::{
    JointState, SingularGrid, distance_to_singular_tilt, forward, jacobian, jacobian_fd,
    refine_singular_extension, refine_singular_tilts, smallest_singular_value_closed_form,
};
use turret_theory::regions_3d::{PanTiltCylinder, safety_radius};

/// Relative threshold below which a singular value counts as zero.
const SINGULAR_EPS: f64 = 1e-9;

pub(super) fn regions_table(p: &Params, r: &Regions, ctx: &mut StageContext) -> anyhow::Result<()> {
    let radius = safety_radius(p.drone_speed_m_s, p.traverse_rate_deg_s);
    ctx.report("safety-radius-ciws", Reproduced::Value(radius));
    let axis = r.mount.pan_axis();
    let rows: [(&str, f64, &str); 14] = [
        ("drone_speed", p.drone_speed_m_s, "m/s"),
        ("traverse_rate", p.traverse_rate_deg_s, "deg/s"),
        (
            "traverse_rate_rad",
            p.traverse_rate_deg_s.to_radians(),
            "rad/s",
        ),
        ("safety_radius", radius, "m"),
        ("sphere_radius", r.sphere.radius, "m"),
        ("cylinder_pan_radius", r.cylinder.pan_radius, "m"),
        ("cylinder_tilt_radius", r.cylinder.tilt_radius, "m"),
        (
            "cone_upper_half_angle",
            r.cones.upper_half_angle().to_degrees(),
            "deg",
        ),
        (
            "cone_lower_half_angle",
            r.cones.lower_half_angle().to_degrees(),
            "deg",
        ),
        ("mount_tilt", p.mount_tilt_deg, "deg"),
        ("mount_axis_x", axis.x, ""),
        ("mount_axis_y", axis.y, ""),
        ("mount_axis_z", axis.z, ""),
        (
            "mount_axis_angle_from_z",
            axis.angle(&Vector3::z()).to_degrees(),
            "deg",
        ),
    ];
    let mut df = df!(
        "quantity" => rows.iter().map(|r| r.0).collect::<Vec<_>>(),
        "value" => rows.iter().map(|r| r.1).collect::<Vec<_>>(),
        "unit" => rows.iter().map(|r| r.2).collect::<Vec<_>>(),
    )?;
    ctx.write_table("regions", &mut df)
}

fn grid(p: &Params) -> SingularGrid {
    SingularGrid {
        n_pan: p.n_pan,
        n_tilt: p.n_tilt,
        n_extension: p.n_extension,
        max_extension: p.max_extension_m,
    }
}

/// Is `q` on the analytic singular set (tilt 0 or pi, or zero extension)?
fn on_singular_set(q: &JointState) -> bool {
    distance_to_singular_tilt(q.tilt) < 1e-12 || q.extension.abs() < 1e-12
}

pub(super) fn jacobian_checks(p: &Params, ctx: &mut StageContext) -> anyhow::Result<()> {
    let g = grid(p);
    let samples = g.scan();
    let scale = |q: &JointState| 1.0 + q.extension.abs();
    let fd_err: Vec<f64> = samples
        .iter()
        .map(|s| (jacobian(&s.q) - jacobian_fd(&s.q, 1e-6)).abs().max())
        .collect();
    let det_num: Vec<f64> = samples
        .iter()
        .map(|s| jacobian(&s.q).determinant())
        .collect();
    let sigma_closed: Vec<f64> = samples
        .iter()
        .map(|s| smallest_singular_value_closed_form(&s.q))
        .collect();
    let singular: Vec<bool> = samples
        .iter()
        .map(|s| s.sigma_min < SINGULAR_EPS * scale(&s.q))
        .collect();

    // The printed matrix (our `jacobian`, entry for entry) against finite
    // differences of the nalgebra forward kinematics.
    let worst_fd = samples
        .iter()
        .zip(&fd_err)
        .map(|(s, e)| e / scale(&s.q))
        .fold(0.0, f64::max);
    let worst_det = samples
        .iter()
        .zip(&det_num)
        .map(|(s, d)| (d - s.det).abs() / scale(&s.q).powi(2))
        .fold(0.0, f64::max);
    let jac_ok = worst_fd < 1e-6 && worst_det < 1e-9;
    ctx.report(
        "jacobian",
        Reproduced::holds(
            jac_ok,
            format!(
                "printed J = finite-difference derivative of R_z R_y T_d over {} grid points (max rel. error {worst_fd:.1e}); det J = -d^2 sin(phi) (max error {worst_det:.1e})",
                samples.len()
            ),
        ),
    );

    // Singular set: grid points where the SVD says sigma_min = 0 must be exactly
    // the analytic set; Brent-refined minima must sit at phi in {0, pi}, d = 0.
    let mismatches = samples
        .iter()
        .zip(&singular)
        .filter(|(s, z)| **z != on_singular_set(&s.q))
        .count();
    let sigma_gap = samples
        .iter()
        .zip(&sigma_closed)
        .map(|(s, c)| (s.sigma_min - c).abs())
        .fold(0.0, f64::max);
    let minima = refine_singular_tilts(&g).map_err(|e| anyhow::anyhow!("Brent along tilt: {e}"))?;
    let worst_tilt = minima
        .iter()
        .map(|(q, _)| distance_to_singular_tilt(q.tilt))
        .fold(0.0, f64::max);
    let worst_sigma = minima
        .iter()
        .map(|(q, c)| c / q.extension)
        .fold(0.0, f64::max);
    let n_at_zero = minima
        .iter()
        .filter(|(q, _)| {
            q.tilt
                .rem_euclid(2.0 * PI)
                .min(2.0 * PI - q.tilt.rem_euclid(2.0 * PI))
                < 1e-6
        })
        .count();
    let n_at_pi = minima.len() - n_at_zero;
    let expected_minima = g.n_pan * (g.n_extension - 1) * 2;
    let mut worst_d = 0.0f64;
    for i in 0..g.n_pan {
        // off-grid tilts so the extension search is not helped by the grid
        for tilt in [0.3, 1.234, 2.0, -1.0] {
            let (d, _) = refine_singular_extension(g.pan(i), tilt, g.max_extension)
                .map_err(|e| anyhow::anyhow!("Brent along extension: {e}"))?;
            worst_d = worst_d.max(d);
        }
    }
    let sing_ok = mismatches == 0
        && sigma_gap < 1e-9
        && minima.len() == expected_minima
        && n_at_zero == n_at_pi
        && worst_tilt < 1e-6
        && worst_sigma < 1e-6
        && worst_d < 1e-6;
    ctx.report(
        "singularities",
        Reproduced::holds(
            sing_ok,
            format!(
                "SVD over {} grid points: sigma_min = 0 exactly on phi in {{0, pi}} or d = 0 ({mismatches} mismatches); {} Brent minima along tilt, {n_at_zero} at phi = 0 and {n_at_pi} at phi = pi (max offset {worst_tilt:.1e} rad); min |det J| along d at d = {worst_d:.1e}",
                samples.len(),
                minima.len()
            ),
        ),
    );

    let mut df = df!(
        "pan" => samples.iter().map(|s| s.q.pan).collect::<Vec<_>>(),
        "tilt" => samples.iter().map(|s| s.q.tilt).collect::<Vec<_>>(),
        "extension" => samples.iter().map(|s| s.q.extension).collect::<Vec<_>>(),
        "det" => samples.iter().map(|s| s.det).collect::<Vec<_>>(),
        "det_numeric" => det_num,
        "sigma_min" => samples.iter().map(|s| s.sigma_min).collect::<Vec<_>>(),
        "sigma_min_closed_form" => sigma_closed,
        "fd_max_abs_error" => fd_err,
        "singular" => singular,
    )?;
    ctx.write_table("jacobian", &mut df)?;
    let mut minima_df = df!(
        "pan" => minima.iter().map(|(q, _)| q.pan).collect::<Vec<_>>(),
        "extension" => minima.iter().map(|(q, _)| q.extension).collect::<Vec<_>>(),
        "tilt_found" => minima.iter().map(|(q, _)| q.tilt).collect::<Vec<_>>(),
        "sigma_min" => minima.iter().map(|(_, c)| *c).collect::<Vec<_>>(),
        "distance_to_singular_tilt" => minima.iter().map(|(q, _)| distance_to_singular_tilt(q.tilt)).collect::<Vec<_>>(),
    )?;
    ctx.write_table("singular_minima", &mut minima_df)
}

/// Fig. 6D: the mounted robot reaches `R p(q)` with Jacobian `R J(q)`; its
/// singular configurations must exist and point along the rotated pan axis.
pub(super) fn tilted_mount_check(
    p: &Params,
    r: &Regions,
    ctx: &mut StageContext,
) -> anyhow::Result<()> {
    let rot = r.mount.rotation;
    let axis = r.mount.pan_axis().into_inner();
    let g = grid(p);
    let (mut worst_dir, mut worst_sigma, mut min_regular) = (0.0f64, 0.0f64, f64::INFINITY);
    for i in 0..g.n_pan {
        for tilt in [0.0, PI] {
            let q = JointState::new(g.pan(i), tilt, g.max_extension);
            let world_jac = rot.matrix() * jacobian(&q);
            worst_sigma = worst_sigma.max(world_jac.svd(false, false).singular_values.min());
            let dir = rot * forward(&q).normalize();
            worst_dir = worst_dir.max(dir.cross(&axis).norm());
        }
        let q = JointState::new(g.pan(i), 1.0, g.max_extension);
        min_regular = min_regular.min(
            (rot.matrix() * jacobian(&q))
                .svd(false, false)
                .singular_values
                .min(),
        );
    }
    let moved = axis.angle(&Vector3::z());
    // Membership follows the axis: high on the old axis is no longer safe.
    let high_old = Vector3::new(
        0.5 * r.cylinder.pan_radius,
        0.0,
        3.0 * p.display_half_length_m,
    );
    let high_new = axis * 3.0 * p.display_half_length_m
        + rot * Vector3::new(0.5 * r.cylinder.pan_radius, 0.0, 0.0);
    let follows = r.cylinder.contains(&high_old)
        && r.mount.cylinder_contains(&r.cylinder, &high_new)
        && (moved < 1e-9 || !r.mount.cylinder_contains(&r.cylinder, &high_old));
    let ok =
        worst_sigma < 1e-9 && worst_dir < 1e-9 && min_regular > 1e-3 && moved > 1e-9 && follows;
    ctx.report(
        "tilted-mount",
        Reproduced::holds(
            ok,
            format!(
                "mount tilted {:.1} deg: singular configurations (sigma_min of R J = {worst_sigma:.1e}) point along the new pan axis (off by {worst_dir:.1e}); sigma_min at tilt 1 rad = {min_regular:.3}",
                moved.to_degrees()
            ),
        ),
    );
    Ok(())
}

/// The named runs of the evasion demonstration.
pub(crate) struct NamedRun {
    pub name: &'static str,
    pub cfg: EvasionConfig,
    pub run: EvasionRun,
}

fn evasion_config(
    p: &Params,
    kind: TurretKind,
    radius: f64,
    height: f64,
    horizon: f64,
) -> EvasionConfig {
    EvasionConfig {
        kind,
        policy: DronePolicy::KeepLead,
        drone_radius: radius,
        drone_height: height,
        drone_speed: p.drone_speed_m_s,
        lead: p.lead_deg.to_radians(),
        pan_rate: match kind {
            TurretKind::PanTilt => p.pan_rate_deg_s.to_radians(),
            TurretKind::Geodesic => p.traverse_rate_deg_s.to_radians(),
        },
        tilt_rate: p.tilt_rate_deg_s.to_radians(),
        dt: p.dt_s,
        horizon,
        catch_distance: p.catch_distance_m,
        record_every: p.record_every,
    }
}

pub(super) fn evasion(
    p: &Params,
    r: &Regions,
    ctx: &mut StageContext,
) -> anyhow::Result<Vec<NamedRun>> {
    let h = p.drone_height_m;
    let specs = [
        ("inside_pan_tilt", TurretKind::PanTilt, p.inside_radius_m),
        ("outside_pan_tilt", TurretKind::PanTilt, p.outside_radius_m),
        ("inside_geodesic", TurretKind::Geodesic, p.inside_radius_m),
        (
            "inside_blind_circling",
            TurretKind::PanTilt,
            p.inside_radius_m,
        ),
    ];
    let runs: Vec<NamedRun> = specs
        .iter()
        .map(|&(name, kind, radius)| {
            let mut cfg = evasion_config(p, kind, radius, h, p.horizon_s);
            if name.ends_with("blind_circling") {
                cfg.policy = DronePolicy::ConstantCircling;
            }
            NamedRun {
                name,
                cfg,
                run: run_evasion(&cfg),
            }
        })
        .collect();
    let [inside, outside, geodesic, blind] = [&runs[0], &runs[1], &runs[2], &runs[3]];
    let in_pos = Vector3::new(p.inside_radius_m, 0.0, h);
    let out_pos = Vector3::new(p.outside_radius_m, 0.0, h);
    let geometry_ok = PanTiltCylinder::axial_distance(&in_pos) < r.cylinder.pan_radius
        && PanTiltCylinder::axial_distance(&out_pos) >= r.cylinder.pan_radius;
    let evades =
        inside.run.caught_at.is_none() && inside.run.min_miss_distance >= p.catch_distance_m;
    let ok = geometry_ok && evades && outside.run.caught_at.is_some();
    let fmt_t = |t: Option<f64>| t.map_or("never".to_string(), |t| format!("at {t:.2} s"));
    ctx.report(
        "evasion",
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
        ),
    );
    let mut cols: (Vec<&str>, Vec<f64>, Vec<f64>, Vec<f64>) = Default::default();
    let mut xyz: [Vec<f64>; 6] = Default::default();
    for nr in &runs {
        for s in &nr.run.trace {
            cols.0.push(nr.name);
            cols.1.push(s.t);
            cols.2.push(s.aim_error.to_degrees());
            cols.3.push(s.miss_distance);
            for (k, v) in [s.drone.x, s.drone.y, s.drone.z, s.aim.x, s.aim.y, s.aim.z]
                .into_iter()
                .enumerate()
            {
                xyz[k].push(v);
            }
        }
    }
    let [dx, dy, dz, ax, ay, az] = xyz;
    let mut df = df!(
        "run" => cols.0, "time" => cols.1, "aim_error_deg" => cols.2, "miss_distance_m" => cols.3,
        "drone_x" => dx, "drone_y" => dy, "drone_z" => dz, "aim_x" => ax, "aim_y" => ay, "aim_z" => az,
    )?;
    ctx.write_table("evasion", &mut df)?;
    sweep(p, r, ctx)?;
    Ok(runs)
}

/// Escape in the time-stepped chase against pan-cylinder membership, over radii
/// on both sides of `v / omega_pan` and heights above the sphere.
fn sweep(p: &Params, r: &Regions, ctx: &mut StageContext) -> anyhow::Result<()> {
    let pb = ctx.progress(
        (p.sweep_radius_factors.len() * p.sweep_heights_m.len()) as u64,
        "evasion sweep",
    );
    let mut rows: Vec<(f64, f64, bool, bool, bool, f64, f64)> = Vec::new();
    for &f in &p.sweep_radius_factors {
        for &h in &p.sweep_heights_m {
            let radius = f * r.cylinder.pan_radius;
            let run = run_evasion(&evasion_config(
                p,
                TurretKind::PanTilt,
                radius,
                h,
                p.sweep_horizon_s,
            ));
            let pos = Vector3::new(radius, 0.0, h);
            let in_cyl = PanTiltCylinder::axial_distance(&pos) < r.cylinder.pan_radius;
            rows.push((
                radius,
                h,
                in_cyl,
                r.sphere.contains(&pos),
                run.caught_at.is_none(),
                run.caught_at.unwrap_or(f64::NAN),
                run.min_miss_distance,
            ));
            pb.inc(1);
        }
    }
    pb.finish_and_clear();
    let agree = rows.iter().all(|r| r.2 == r.4);
    let escapes_outside_sphere = rows.iter().filter(|r| r.4 && !r.3).count();
    let n_escape = rows.iter().filter(|r| r.4).count();
    ctx.report(
        "cylinder",
        Reproduced::holds(
            agree && escapes_outside_sphere > 0,
            format!(
                "time-stepped chase at {} (radius, height) points: escape iff inside the {:.3} m pan cylinder ({}); {n_escape} escapes, {escapes_outside_sphere} of them outside the {:.3} m sphere",
                rows.len(),
                r.cylinder.pan_radius,
                if agree { "all agree" } else { "MISMATCH" },
                r.sphere.radius
            ),
        ),
    );
    let mut df = df!(
        "radius_m" => rows.iter().map(|r| r.0).collect::<Vec<_>>(),
        "height_m" => rows.iter().map(|r| r.1).collect::<Vec<_>>(),
        "in_cylinder" => rows.iter().map(|r| r.2).collect::<Vec<_>>(),
        "in_sphere" => rows.iter().map(|r| r.3).collect::<Vec<_>>(),
        "escaped" => rows.iter().map(|r| r.4).collect::<Vec<_>>(),
        "caught_at_s" => rows.iter().map(|r| r.5).collect::<Vec<_>>(),
        "min_miss_distance_m" => rows.iter().map(|r| r.6).collect::<Vec<_>>(),
    )?;
    ctx.write_table("evasion_sweep", &mut df)
}
