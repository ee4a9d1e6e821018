//! Fig. 6 A-C as numbers found by search rather than by formula: the
//! sphere's and the cylinder's radii and the tilt-limit cones' half-angles.
//!
//! * Sphere (A) and cylinder (B): at a trial distance, fly the drone in every
//!   direction of a given set (the caller's; the stage can pass
//!   `turret_shp`'s Fibonacci spiral) for a short time `h` and measure, by finite
//!   differences, the fastest geodesic turn (A) or pan turn (B) it forces on
//!   a perfectly tracking turret. The safety radius is where that fastest
//!   rate equals the turret's rate: a root in the distance (argmin's Brent),
//!   for each sampled position. Neither `v / omega` nor the Jacobian enters.
//! * Cones (C): the barrel directions the turret can reach are scanned with
//!   the forward kinematics over pan and over tilt between its limits; the
//!   unreachable cone about +z (resp. -z) has as half-angle the smallest angle
//!   between +z (resp. -z) and any reachable direction.
//! * Axial extent (the Fig. 6 caption's "extend infinitely in the axial
//!   directions"): at a height `z`, [`per_axis_region_radius_by_search`] finds
//!   the distance from the pan axis at which a drone stops outpacing either
//!   axis (pan or tilt rate, both by finite differences), and
//!   [`cone_edge_by_search`] finds by bisection the distance from the axis at
//!   which a point first becomes reachable by a barrel within the tilt limits
//!   (the angle to the nearest barrel direction minimised with Brent over the
//!   elevation). Neither uses `v / omega` or the cone's half-angle formula.

use super::kinematics::{JointState, forward};
use crate::numeric::{find_root, minimise_1d};
use nalgebra::Vector3;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Finite-difference time step (s) of the rate searches.
const H: f64 = 1e-6;

/// Fastest geodesic rate (rad/s) a drone at `p` flying at `v` forces on a
/// tracking turret, over the velocity directions `dirs`.
fn fastest_geodesic_rate(p: &Vector3<f64>, v: f64, dirs: &[Vector3<f64>]) -> f64 {
    dirs.iter()
        .map(|u| p.angle(&(p + u * (v * H))) / H)
        .fold(0.0, f64::max)
}

/// Fastest pan rate (rad/s) a drone at `p` flying at `v` forces on a tracking
/// turret, over the velocity directions `dirs`.
fn fastest_pan_rate(p: &Vector3<f64>, v: f64, dirs: &[Vector3<f64>]) -> f64 {
    let pan = |q: &Vector3<f64>| q.y.atan2(q.x);
    dirs.iter()
        .map(|u| {
            let d = pan(&(p + u * (v * H))) - pan(p);
            (d + PI).rem_euclid(TAU) - PI
        })
        .map(|d| d.abs() / H)
        .fold(0.0, f64::max)
}

/// Fastest tilt rate (rad/s) a drone at `p` flying at `v` forces on a
/// tracking turret, over the velocity directions `dirs`: the rate of its
/// polar angle from the pan axis (the kinematics' tilt).
fn fastest_tilt_rate(p: &Vector3<f64>, v: f64, dirs: &[Vector3<f64>]) -> f64 {
    let polar = |q: &Vector3<f64>| q.x.hypot(q.y).atan2(q.z);
    dirs.iter()
        .map(|u| (polar(&(p + u * (v * H))) - polar(p)).abs() / H)
        .fold(0.0, f64::max)
}

/// The root in the distance `rho` from the pan axis, at height `z` and pan
/// `pan`, where `excess` (a rate over its limit, minus 1) changes sign.
fn axial_root(
    excess: &dyn Fn(&Vector3<f64>) -> f64,
    pan: f64,
    z: f64,
    lo: f64,
    hi: f64,
) -> Option<f64> {
    let at = |rho: f64| Vector3::new(rho * pan.cos(), rho * pan.sin(), z);
    // 1e-12 of the guess at the bracket's geometric middle (hi = 10 x guess)
    find_root(&|rho| excess(&at(rho)), lo, hi, 1e-13 * hi)
}

/// Distance from the turret, along unit `direction`, at which the fastest
/// geodesic rate equals `omega`: the Fig. 6A sphere's radius there.
pub fn sphere_radius_by_search(
    v: f64,
    omega: f64,
    direction: &Vector3<f64>,
    dirs: &[Vector3<f64>],
) -> f64 {
    let f = |r: f64| fastest_geodesic_rate(&(direction * r), v, dirs) - omega;
    let guess = v / omega;
    find_root(&f, 0.1 * guess, 10.0 * guess, 1e-12 * guess)
        .expect("the geodesic rate crosses omega")
}

/// Distance from the pan axis, at height `z` and pan `pan`, at which the
/// fastest pan rate equals `omega_pan`: the Fig. 6B cylinder's radius there.
pub fn cylinder_radius_by_search(
    v: f64,
    omega_pan: f64,
    pan: f64,
    z: f64,
    dirs: &[Vector3<f64>],
) -> f64 {
    let excess = |p: &Vector3<f64>| fastest_pan_rate(p, v, dirs) / omega_pan - 1.0;
    let guess = v / omega_pan;
    axial_root(&excess, pan, z, 0.1 * guess, 10.0 * guess).expect("the pan rate crosses omega_pan")
}

/// Distance from the pan axis, at height `z` and pan `pan`, of the edge of
/// the per-axis safety region: inside it a drone outpaces the pan axis or
/// the tilt axis (the union of the pan cylinder and the tilt sphere; near
/// `z = 0` the sphere can reach beyond the cylinder).
pub fn per_axis_region_radius_by_search(
    v: f64,
    omega_pan: f64,
    omega_tilt: f64,
    pan: f64,
    z: f64,
    dirs: &[Vector3<f64>],
) -> f64 {
    let excess = |p: &Vector3<f64>| {
        (fastest_pan_rate(p, v, dirs) / omega_pan).max(fastest_tilt_rate(p, v, dirs) / omega_tilt)
            - 1.0
    };
    let (lo, hi) = (
        0.1 * v / omega_pan.max(omega_tilt),
        10.0 * v / omega_pan.min(omega_tilt),
    );
    axial_root(&excess, pan, z, lo, hi).expect("the faster axis rate crosses its limit")
}

/// Angle (rad) between `p` and the nearest barrel direction a turret with
/// elevation limited to `[min_elevation, max_elevation]` can reach: Brent
/// over the elevation at the point's pan and at the opposite pan (the
/// limits' ends checked too, where a clamped minimum sits).
fn angle_to_reachable(p: &Vector3<f64>, min_elevation: f64, max_elevation: f64) -> f64 {
    let pan_p = p.y.atan2(p.x);
    [pan_p, pan_p + PI]
        .into_iter()
        .map(|pan| {
            let miss =
                |e: f64| angle_between(&forward(&JointState::new(pan, FRAC_PI_2 - e, 1.0)), p);
            let (_, inner) = minimise_1d(&miss, min_elevation, max_elevation, 1e-12);
            inner.min(miss(min_elevation)).min(miss(max_elevation))
        })
        .fold(f64::INFINITY, f64::min)
}

/// The angle between `a` and `b` from atan2 (accurate near 0, where the
/// arccosine of the dot product loses half the digits).
fn angle_between(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

/// The angle (rad) to the nearest barrel direction beyond which a point
/// counts as unreachable: well above Brent's resolution of the elevation
/// (about 1.5e-8 rad), far below any tolerance on a half-angle.
const REACH_EPS: f64 = 1e-7;

/// Distance from the pan axis, at height `z` (above the turret for the
/// cone about +z, below it for the cone about -z), at which a point first
/// becomes reachable by the barrel: bisection on "the nearest barrel
/// direction misses it by more than `REACH_EPS`" (0 if the point on the axis is
/// reachable, so there is no cone).
pub fn cone_edge_by_search(min_elevation: f64, max_elevation: f64, z: f64) -> f64 {
    let unreachable = |rho: f64| {
        angle_to_reachable(&Vector3::new(rho, 0.0, z), min_elevation, max_elevation) > REACH_EPS
    };
    if !unreachable(0.0) {
        return 0.0;
    }
    let mut hi = z.abs().max(1e-12);
    while unreachable(hi) {
        hi *= 2.0;
        assert!(
            hi < 1e9 * z.abs().max(1.0),
            "no reachable point at height {z}"
        );
    }
    let mut lo = 0.0;
    while hi - lo > 1e-12 * z.abs().max(1e-12) {
        let mid = 0.5 * (lo + hi);
        if unreachable(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Half-angles (rad) of the unreachable cones about +z and -z for a turret
/// whose barrel elevation is limited to `[min_elevation, max_elevation]`,
/// from a scan of `n_pan x n_tilt` reachable barrel directions (both limits
/// included).
pub fn unreachable_cone_half_angles(
    min_elevation: f64,
    max_elevation: f64,
    n_pan: usize,
    n_tilt: usize,
) -> (f64, f64) {
    let (mut up, mut down) = (PI, PI);
    for i in 0..n_pan.max(1) {
        let pan = TAU * i as f64 / n_pan.max(1) as f64;
        for k in 0..n_tilt.max(2) {
            let elevation = min_elevation
                + (max_elevation - min_elevation) * k as f64 / (n_tilt.max(2) - 1) as f64;
            // The kinematics' tilt is the polar angle from the pan axis.
            let barrel = forward(&JointState::new(pan, FRAC_PI_2 - elevation, 1.0));
            up = up.min(barrel.angle(&Vector3::z()));
            down = down.min(barrel.angle(&-Vector3::z()));
        }
    }
    (up, down)
}

#[cfg(test)]
mod tests {
    use super::super::regions::{GeodesicSphere, PanTiltCylinder, TiltLimitCones};
    use super::*;

    const V: f64 = 5.0;
    fn omega() -> f64 {
        115f64.to_radians()
    }

    /// Unit vectors on a latitude-longitude grid, 0.05 rad apart at most.
    fn grid_directions() -> Vec<Vector3<f64>> {
        let (n_lon, n_lat) = (126, 63);
        let mut out = vec![];
        for j in 0..=n_lat {
            let polar = PI * j as f64 / n_lat as f64;
            for i in 0..n_lon {
                let lon = TAU * i as f64 / n_lon as f64;
                out.push(Vector3::new(
                    polar.sin() * lon.cos(),
                    polar.sin() * lon.sin(),
                    polar.cos(),
                ));
            }
        }
        out
    }

    #[test]
    fn regions_3d_searched_sphere_radius_is_v_over_omega() {
        let dirs = grid_directions();
        let sphere = GeodesicSphere::from_rates(V, omega());
        for d in [
            Vector3::x(),
            Vector3::new(0.3, -0.5, 0.8).normalize(),
            -Vector3::z(),
        ] {
            let r = sphere_radius_by_search(V, omega(), &d, &dirs);
            // The fastest direction is missed by at most half a grid
            // spacing (0.025 rad): a relative error below 1e-3.
            assert!(
                (r / sphere.radius - 1.0).abs() < 1e-3,
                "{r} vs {}",
                sphere.radius
            );
        }
    }

    #[test]
    fn regions_3d_searched_cylinder_radius_does_not_depend_on_height() {
        let dirs = grid_directions();
        let cyl = PanTiltCylinder::from_rates(V, omega(), omega());
        for z in [-8.0, 0.0, 2.0, 30.0] {
            let rho = cylinder_radius_by_search(V, omega(), 0.7, z, &dirs);
            assert!((rho / cyl.pan_radius - 1.0).abs() < 1e-3, "z {z}: {rho}");
        }
    }

    #[test]
    fn regions_3d_per_axis_region_is_the_union_of_cylinder_and_tilt_sphere() {
        // Brute force on the definition: a tilt rate half the pan rate makes
        // the tilt sphere (radius v / omega_tilt) twice the cylinder's radius,
        // so near z = 0 the edge is sqrt(R_t^2 - z^2) and beyond R_t it is the
        // cylinder's v / omega_pan.
        let dirs = grid_directions();
        let (wp, wt) = (omega(), 0.5 * omega());
        let (rp, rt) = (V / wp, V / wt);
        for z in [0.0, 0.5 * rt, -0.8 * rt, 1.5 * rt, 40.0 * rt, -40.0 * rt] {
            let rho = per_axis_region_radius_by_search(V, wp, wt, 0.3, z, &dirs);
            let expect = rp.max((rt * rt - z * z).max(0.0).sqrt());
            assert!(
                (rho / expect - 1.0).abs() < 2e-3,
                "z {z}: {rho} vs {expect}"
            );
        }
    }

    #[test]
    fn regions_3d_searched_cone_edges_grow_with_height() {
        // The edge at height z is |z| tan(half-angle) for either cone, and a
        // turret that can reach the zenith has no upper cone.
        let cones = TiltLimitCones::from_degrees(-25.0, 85.0);
        for z in [1.0, 7.5, 300.0] {
            let up = cone_edge_by_search(cones.min_elevation, cones.max_elevation, z);
            let down = cone_edge_by_search(cones.min_elevation, cones.max_elevation, -z);
            let (eu, ed) = (z * 5f64.to_radians().tan(), z * 65f64.to_radians().tan());
            // REACH_EPS in angle is 1.2e-6 of the upper edge
            assert!((up / eu - 1.0).abs() < 1e-5, "z {z}: {up} vs {eu}");
            assert!((down / ed - 1.0).abs() < 1e-5, "z {z}: {down} vs {ed}");
        }
        assert_eq!(cone_edge_by_search(-0.4, FRAC_PI_2, 10.0), 0.0);
    }

    #[test]
    fn regions_3d_searched_cones_follow_the_tilt_limits() {
        let cones = TiltLimitCones::from_degrees(-25.0, 85.0);
        let (up, down) =
            unreachable_cone_half_angles(cones.min_elevation, cones.max_elevation, 36, 111);
        assert!((up.to_degrees() - 5.0).abs() < 1e-9, "{}", up.to_degrees());
        assert!(
            (down.to_degrees() - 65.0).abs() < 1e-9,
            "{}",
            down.to_degrees()
        );
        assert!((up - cones.upper_half_angle()).abs() < 1e-12);
        assert!((down - cones.lower_half_angle()).abs() < 1e-12);
        // A direction just inside either cone is never a barrel direction.
        for (polar, inside) in [(0.999 * up, true), (1.001 * up, false)] {
            let d = Vector3::new(polar.sin(), 0.0, polar.cos());
            assert_eq!(cones.in_upper_cone(&d), inside, "polar {polar}");
        }
    }
}
