//! Everything `safety-regions-3d` computes: the four Fig. 6 regions and the
//! CIWS safety radius, the Jacobian against finite differences and its
//! singular set (SVD scan, Brent-refined minima), the tilted mount, and the
//! time-stepped evasion runs and sweep.

use std::f64::consts::PI;

use nalgebra::Vector3;
use turret_pipeline::prelude::*;
use turret_theory::regions_3d::evasion::{
    DronePolicy, EvasionConfig, EvasionRun, TurretKind, run_evasion,
};
use turret_theory::regions_3d::fig6_search as fs;
use turret_theory::regions_3d::kinematics::{
    JointState, SingularGrid, SingularSample, distance_to_singular_tilt, forward, jacobian,
    jacobian_fd, refine_singular_extension, refine_singular_tilts,
    smallest_singular_value_closed_form,
};
use turret_theory::regions_3d::{
    GeodesicSphere, PanTiltCylinder, TiltLimitCones, TiltedMount, safety_radius,
};

use super::axial::{AxialExtent, axial_extent};
use super::params::Params;

/// Relative threshold below which a singular value counts as zero.
const SINGULAR_EPS: f64 = 1e-9;

pub struct Results {
    pub regions: Regions,
    /// The CIWS safety radius v / omega, m.
    pub safety_radius: f64,
    pub jacobian: JacobianCheck,
    pub mount: MountCheck,
    /// The named evasion runs, in `EVASION_RUNS` order.
    pub runs: Vec<NamedRun>,
    /// The inside drone starts inside the pan cylinder and the outside one outside.
    pub evasion_geometry_ok: bool,
    pub sweep: Vec<SweepRow>,
    /// Fig. 6 A and C recomputed by search (no v / omega, no cone formula).
    pub fig6: Fig6Search,
    /// The sets far above and below the turret (Fig. 6 caption).
    pub axial: AxialExtent,
}

/// Fig. 6 A and C by search (B's extent along the axis is the `axial`
/// module's): see `turret_theory::regions_3d::fig6_search`.
pub struct Fig6Search {
    /// `(direction, searched sphere radius in m)`.
    pub sphere: Vec<([f64; 3], f64)>,
    /// Unreachable cone half-angles about +z and -z (deg), from a
    /// forward-kinematics scan of the reachable barrel directions.
    pub cone_half_angles_deg: (f64, f64),
}

/// The directions at which the sphere's radius is searched: the axes both
/// ways and one diagonal.
const SPHERE_DIRECTIONS: [[f64; 3]; 7] = [
    [1.0, 0.0, 0.0],
    [-1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, -1.0, 0.0],
    [0.0, 0.0, 1.0],
    [0.0, 0.0, -1.0],
    [
        0.577_350_269_189_625_8,
        0.577_350_269_189_625_8,
        0.577_350_269_189_625_8,
    ],
];

pub fn fig6_search(p: &Params, ctx: &ComputeContext) -> Fig6Search {
    let v = p.drone_speed_m_s;
    let dirs = turret_shp::points::fibonacci_sphere(p.n_search_directions);
    let omega = p.traverse_rate_deg_s.to_radians();
    let sphere = ctx.par_map(&SPHERE_DIRECTIONS, "Fig. 6A radius searches", |d| {
        let u = Vector3::new(d[0], d[1], d[2]);
        (*d, fs::sphere_radius_by_search(v, omega, &u, &dirs))
    });
    let (up, down) = fs::unreachable_cone_half_angles(
        p.tilt_min_deg.to_radians(),
        p.tilt_max_deg.to_radians(),
        36,
        111,
    );
    Fig6Search {
        sphere,
        cone_half_angles_deg: (up.to_degrees(), down.to_degrees()),
    }
}

/// The four Fig. 6 regions built from the params.
#[derive(Debug, Clone, Copy)]
pub struct Regions {
    pub sphere: GeodesicSphere,
    pub cylinder: PanTiltCylinder,
    pub cones: TiltLimitCones,
    pub mount: TiltedMount,
}

/// The printed Jacobian against finite differences, and its singular set.
pub struct JacobianCheck {
    pub samples: Vec<SingularSample>,
    pub fd_err: Vec<f64>,
    pub det_numeric: Vec<f64>,
    pub sigma_closed: Vec<f64>,
    pub singular: Vec<bool>,
    /// Worst finite-difference error, relative to 1 + |d|.
    pub worst_fd: f64,
    /// Worst |det J - (-d^2 sin phi)|, relative to (1 + |d|)^2.
    pub worst_det: f64,
    /// Grid points where the SVD and the analytic singular set disagree.
    pub mismatches: usize,
    /// Worst |sigma_min (SVD) - sigma_min (closed form)|.
    pub sigma_gap: f64,
    /// Brent minima of sigma_min along tilt: (joint state, sigma_min).
    pub minima: Vec<(JointState, f64)>,
    /// Each minimum's tilt offset from the nearest singular tilt (0 or pi), rad.
    pub minima_offsets: Vec<f64>,
    pub expected_minima: usize,
    pub n_at_zero: usize,
    pub n_at_pi: usize,
    pub worst_tilt: f64,
    pub worst_sigma: f64,
    /// Worst extension of the Brent minimum of |det J| along d.
    pub worst_d: f64,
}

/// Fig. 6D: the singular configurations of the tilted mount.
pub struct MountCheck {
    pub worst_sigma: f64,
    pub worst_dir: f64,
    pub min_regular: f64,
    /// Angle of the new pan axis from z, rad.
    pub moved: f64,
    /// Membership follows the axis.
    pub follows: bool,
}

/// A named run of the evasion demonstration.
pub struct NamedRun {
    pub name: &'static str,
    pub cfg: EvasionConfig,
    pub run: EvasionRun,
}

/// One (radius, height) point of the evasion sweep.
pub struct SweepRow {
    pub radius: f64,
    pub height: f64,
    pub in_cylinder: bool,
    pub in_sphere: bool,
    pub escaped: bool,
    pub caught_at: f64,
    pub min_miss_distance: f64,
}

pub fn compute(p: &Params, ctx: &ComputeContext) -> anyhow::Result<Results> {
    let regions = Regions::from_params(p);
    let runs = evasion_runs(p);
    let h = p.drone_height_m;
    let in_pos = Vector3::new(p.inside_radius_m, 0.0, h);
    let out_pos = Vector3::new(p.outside_radius_m, 0.0, h);
    let pan_radius = regions.cylinder.pan_radius;
    Ok(Results {
        regions,
        safety_radius: safety_radius(p.drone_speed_m_s, p.traverse_rate_deg_s),
        jacobian: jacobian_check(p)?,
        mount: mount_check(p, &regions),
        runs,
        evasion_geometry_ok: PanTiltCylinder::axial_distance(&in_pos) < pan_radius
            && PanTiltCylinder::axial_distance(&out_pos) >= pan_radius,
        sweep: sweep(p, &regions, ctx),
        fig6: fig6_search(p, ctx),
        axial: axial_extent(p, ctx),
    })
}

impl Regions {
    fn from_params(p: &Params) -> Self {
        let v = p.drone_speed_m_s;
        Self {
            sphere: GeodesicSphere::from_rates(v, p.traverse_rate_deg_s.to_radians()),
            cylinder: PanTiltCylinder::from_rates(
                v,
                p.pan_rate_deg_s.to_radians(),
                p.tilt_rate_deg_s.to_radians(),
            ),
            cones: TiltLimitCones::from_degrees(p.tilt_min_deg, p.tilt_max_deg),
            mount: TiltedMount::tilted(&nalgebra::Vector3::y_axis(), p.mount_tilt_deg.to_radians()),
        }
    }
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

fn jacobian_check(p: &Params) -> anyhow::Result<JacobianCheck> {
    let g = grid(p);
    let samples = g.scan();
    let scale = |q: &JointState| 1.0 + q.extension.abs();
    let fd_err: Vec<f64> = samples
        .iter()
        .map(|s| (jacobian(&s.q) - jacobian_fd(&s.q, 1e-6)).abs().max())
        .collect();
    let det_numeric: Vec<f64> = samples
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
        .zip(&det_numeric)
        .map(|(s, d)| (d - s.det).abs() / scale(&s.q).powi(2))
        .fold(0.0, f64::max);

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
    let minima_offsets: Vec<f64> = minima
        .iter()
        .map(|(q, _)| distance_to_singular_tilt(q.tilt))
        .collect();
    let worst_tilt = minima_offsets.iter().copied().fold(0.0, f64::max);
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
    Ok(JacobianCheck {
        samples,
        fd_err,
        det_numeric,
        sigma_closed,
        singular,
        worst_fd,
        worst_det,
        mismatches,
        sigma_gap,
        minima,
        minima_offsets,
        expected_minima,
        n_at_zero,
        n_at_pi,
        worst_tilt,
        worst_sigma,
        worst_d,
    })
}

/// Fig. 6D: the mounted robot reaches `R p(q)` with Jacobian `R J(q)`; its
/// singular configurations must exist and point along the rotated pan axis.
fn mount_check(p: &Params, r: &Regions) -> MountCheck {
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
    MountCheck {
        worst_sigma,
        worst_dir,
        min_regular,
        moved,
        follows,
    }
}

pub(super) fn evasion_config(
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

/// The named runs: inside and outside the pan cylinder against the pan-tilt
/// turret, inside against the geodesic turret, and a blindly circling drone.
fn evasion_runs(p: &Params) -> Vec<NamedRun> {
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
    specs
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
        .collect()
}

/// Escape in the time-stepped chase against pan-cylinder membership, over radii
/// on both sides of `v / omega_pan` and heights above the sphere.
fn sweep(p: &Params, r: &Regions, ctx: &ComputeContext) -> Vec<SweepRow> {
    let points: Vec<(f64, f64)> = p
        .sweep_radius_factors
        .iter()
        .flat_map(|&f| p.sweep_heights_m.iter().map(move |&h| (f, h)))
        .collect();
    ctx.par_map(&points, "evasion sweep", |&(f, h)| {
        let radius = f * r.cylinder.pan_radius;
        let run = run_evasion(&evasion_config(
            p,
            TurretKind::PanTilt,
            radius,
            h,
            p.sweep_horizon_s,
        ));
        let pos = Vector3::new(radius, 0.0, h);
        SweepRow {
            radius,
            height: h,
            in_cylinder: PanTiltCylinder::axial_distance(&pos) < r.cylinder.pan_radius,
            in_sphere: r.sphere.contains(&pos),
            escaped: run.caught_at.is_none(),
            caught_at: run.caught_at.unwrap_or(f64::NAN),
            min_miss_distance: run.min_miss_distance,
        }
    })
}
