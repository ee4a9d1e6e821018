//! Tables `regions`, `jacobian`, `singular_minima`, `evasion`,
//! `evasion_sweep`, `axial_extent` and `axial_chase`.

use nalgebra::Vector3;
use turret_pipeline::prelude::*;

use super::axial::AxialExtent;
use super::compute::Results;
use super::compute::{JacobianCheck, NamedRun, SweepRow};
use super::params::Params;

pub fn write(p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    out.write_table("regions", &mut regions_table(p, r)?)?;
    let j = &r.jacobian;
    out.write_table("jacobian", &mut jacobian_table(j)?)?;
    out.write_table("singular_minima", &mut minima_table(j)?)?;
    out.write_table("evasion", &mut evasion_table(&r.runs)?)?;
    out.write_table("evasion_sweep", &mut sweep_table(&r.sweep)?)?;
    out.write_table("axial_extent", &mut axial_table(&r.axial)?)?;
    out.write_table("axial_chase", &mut chase_table(&r.axial)?)
}

fn axial_table(a: &AxialExtent) -> anyhow::Result<DataFrame> {
    let h = &a.heights;
    let col = |f: &dyn Fn(&super::axial::AxialHeight) -> f64| h.iter().map(f).collect::<Vec<_>>();
    Ok(df!(
        "height_m" => col(&|x| x.height),
        "height_over_safety_radius" => col(&|x| x.height.signum() * x.factor),
        "region_radius_m" => col(&|x| x.region_radius),
        "region_radius_rel_change" => col(&|x| x.region_radius_rel_change),
        "cone" => h.iter().map(|x| if x.height > 0.0 { "upper" } else { "lower" }).collect::<Vec<_>>(),
        "cone_half_angle_deg" => col(&|x| x.cone_half_angle_deg),
        "cone_change_deg" => col(&|x| x.cone_change_deg),
    )?)
}

fn chase_table(a: &AxialExtent) -> anyhow::Result<DataFrame> {
    let c = &a.chases;
    Ok(df!(
        "height_m" => c.iter().map(|x| x.height).collect::<Vec<_>>(),
        "radius_over_edge" => c.iter().map(|x| x.radius_factor).collect::<Vec<_>>(),
        "radius_m" => c.iter().map(|x| x.radius).collect::<Vec<_>>(),
        "escaped" => c.iter().map(|x| x.escaped).collect::<Vec<_>>(),
        "caught_at_s" => c.iter().map(|x| x.caught_at).collect::<Vec<_>>(),
        "min_miss_distance_m" => c.iter().map(|x| x.min_miss_distance).collect::<Vec<_>>(),
    )?)
}

fn regions_table(p: &Params, res: &Results) -> anyhow::Result<DataFrame> {
    let (r, radius) = (&res.regions, res.safety_radius);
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
    Ok(df!(
        "quantity" => rows.iter().map(|r| r.0).collect::<Vec<_>>(),
        "value" => rows.iter().map(|r| r.1).collect::<Vec<_>>(),
        "unit" => rows.iter().map(|r| r.2).collect::<Vec<_>>(),
    )?)
}

fn jacobian_table(j: &JacobianCheck) -> anyhow::Result<DataFrame> {
    let samples = &j.samples;
    Ok(df!(
        "pan" => samples.iter().map(|s| s.q.pan).collect::<Vec<_>>(),
        "tilt" => samples.iter().map(|s| s.q.tilt).collect::<Vec<_>>(),
        "extension" => samples.iter().map(|s| s.q.extension).collect::<Vec<_>>(),
        "det" => samples.iter().map(|s| s.det).collect::<Vec<_>>(),
        "det_numeric" => &j.det_numeric,
        "sigma_min" => samples.iter().map(|s| s.sigma_min).collect::<Vec<_>>(),
        "sigma_min_closed_form" => &j.sigma_closed,
        "fd_max_abs_error" => &j.fd_err,
        "singular" => &j.singular,
    )?)
}

fn minima_table(j: &JacobianCheck) -> anyhow::Result<DataFrame> {
    let minima = &j.minima;
    Ok(df!(
        "pan" => minima.iter().map(|(q, _)| q.pan).collect::<Vec<_>>(),
        "extension" => minima.iter().map(|(q, _)| q.extension).collect::<Vec<_>>(),
        "tilt_found" => minima.iter().map(|(q, _)| q.tilt).collect::<Vec<_>>(),
        "sigma_min" => minima.iter().map(|(_, c)| *c).collect::<Vec<_>>(),
        "distance_to_singular_tilt" => &j.minima_offsets,
    )?)
}

fn evasion_table(runs: &[NamedRun]) -> anyhow::Result<DataFrame> {
    let mut cols: (Vec<&str>, Vec<f64>, Vec<f64>, Vec<f64>) = Default::default();
    let mut xyz: [Vec<f64>; 6] = Default::default();
    for nr in runs {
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
    Ok(df!(
        "run" => cols.0, "time" => cols.1, "aim_error_deg" => cols.2, "miss_distance_m" => cols.3,
        "drone_x" => dx, "drone_y" => dy, "drone_z" => dz, "aim_x" => ax, "aim_y" => ay, "aim_z" => az,
    )?)
}

fn sweep_table(rows: &[SweepRow]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "radius_m" => rows.iter().map(|r| r.radius).collect::<Vec<_>>(),
        "height_m" => rows.iter().map(|r| r.height).collect::<Vec<_>>(),
        "in_cylinder" => rows.iter().map(|r| r.in_cylinder).collect::<Vec<_>>(),
        "in_sphere" => rows.iter().map(|r| r.in_sphere).collect::<Vec<_>>(),
        "escaped" => rows.iter().map(|r| r.escaped).collect::<Vec<_>>(),
        "caught_at_s" => rows.iter().map(|r| r.caught_at).collect::<Vec<_>>(),
        "min_miss_distance_m" => rows.iter().map(|r| r.min_miss_distance).collect::<Vec<_>>(),
    )?)
}
