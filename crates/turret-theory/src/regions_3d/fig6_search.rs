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

use super::kinematics::{JointState, forward};
use crate::numeric::find_root;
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
    let at = |rho: f64| Vector3::new(rho * pan.cos(), rho * pan.sin(), z);
    let f = |rho: f64| fastest_pan_rate(&at(rho), v, dirs) - omega_pan;
    let guess = v / omega_pan;
    find_root(&f, 0.1 * guess, 10.0 * guess, 1e-12 * guess).expect("the pan rate crosses omega_pan")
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
